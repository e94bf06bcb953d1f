#!/usr/bin/env bash
# Make (or update) a virtual environment with exactly the locked package versions.
#   bash scripts/install.sh VENV LOCK [--with-uucv]
#     VENV        folder of the environment (.venv, .venv-ref, ...), created when missing
#     LOCK        main | dev | reference: requirements/LOCK.txt (hash-checked, exact versions)
#     --with-uucv also install this checkout into it, editable, without touching the lock's set
# Every install path of the project (scripts/run_paper.sh, scripts/test.sh, .ci/run) goes through
# here, so a fresh machine gets the same tested set on any later day.  The lock is refreshed with
# scripts/lock.sh (docs/contributing.md, "Dependencies and the lock").
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 2 ] || { echo "usage: bash scripts/install.sh VENV main|dev|reference [--with-uucv]" >&2; exit 2; }
VENV=$1 LOCK=requirements/$2.txt WITH_UUCV=${3:-}
[ -f "$LOCK" ] || { echo "scripts/install.sh: $LOCK: no such lock file" >&2; exit 2; }
PY=${PYTHON:-python3}
[ -x "$VENV/bin/python" ] || "$PY" -m venv "$VENV"
PIP=("$VENV/bin/python" -m pip --disable-pip-version-check)
"${PIP[@]}" install -q --require-hashes -r requirements/bootstrap.txt
"${PIP[@]}" install -q --require-hashes -r "$LOCK"
if [ "$WITH_UUCV" = "--with-uucv" ]; then
  # The build backend is the locked setuptools already in the environment.
  PYTHONWARNINGS=ignore "${PIP[@]}" install -q --no-deps --no-build-isolation -e .
  # The checkout's bytecode, compiled once here: an environment that sets
  # PYTHONDONTWRITEBYTECODE (as some CI and container images do) still reads the caches, so a
  # process started alone (an agent, a board) does not compile every module at every start
  # (docs/benchmarks.md, Start-up).  A file edited later is compiled in memory as before.
  "$VENV/bin/python" -m compileall -q -j 0 agents fuzzylang uucv uucv_common world >/dev/null
fi
