#!/usr/bin/env bash
# Install everything the tests need into fresh virtual environments and run the test suite.
#   .venv      uucv with its dev extra (numpy 2)
#   .venv-ref  pyfuzzylite, the GPL reference engine (pins numpy<2), used only by tests
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-python3}
[ -x .venv/bin/python ] || "$PY" -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q -e '.[dev,plot]'
if [ ! -x .venv-ref/bin/python ] || ! .venv-ref/bin/python -c 'import fuzzylite' 2>/dev/null; then
  "$PY" -m venv .venv-ref
  .venv-ref/bin/python -m pip install -q 'pyfuzzylite==8.0.6'
fi
export UUCV_FUZZYLITE_PYTHON="$PWD/.venv-ref/bin/python"
.venv/bin/python -m ruff check . || { echo "ruff found problems"; exit 1; }
set +e
.venv/bin/python -m pytest "$@"
rc=$?
set -e
# pytest exits 5 when it collected no tests: that is a failure of this script, not a pass.
exit $rc
