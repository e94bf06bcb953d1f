#!/usr/bin/env bash
# Install everything the tests need (the locked versions) and run the test suite.
#   .venv      uucv with its dev and plot extras      (requirements/dev.txt)
#   .venv-ref  pyfuzzylite, the GPL reference engine  (requirements/reference.txt; numpy<2),
#              used only by tests, in a subprocess
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install.sh .venv dev --with-uucv
bash scripts/install.sh .venv-ref reference
export UUCV_FUZZYLITE_PYTHON="$PWD/.venv-ref/bin/python"
export RERUN_ANALYTICS=0
.venv/bin/python -m ruff check . || { echo "ruff found problems"; exit 1; }
set +e
.venv/bin/python -m pytest "$@"
rc=$?
set -e
# pytest exits 5 when it collected no tests: that is a failure of this script, not a pass.
exit $rc
