#!/usr/bin/env bash
# OMSimulator's command line on the plant's SSP packages (issue 31, item 2), against Ecos and
# the monolithic plants; writes benchmarks/omsimulator_ssp.txt, which the compatibility table in
# docs/book/src/coupling.md quotes. OMSimulator 3.0 (acb56d9d) is built from source when it is
# not there yet, by ../shared/tools/build_omsimulator.sh (about 3 to 10 minutes on 2 cores) from
# bare clones of OpenModelica/OMSimulator and OpenModelica/OMSimulator-3rdParty named by OMS_GIT
# and OMS3P_GIT. Not part of ./scripts/test.sh: CI has no copy of those repositories; its pytest
# run reports the OMSimulator test as skipped, with this command.
# Needs build_fmu's out/ (the packages) and .venv (ecospy, scipy).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
exe="${OMSIMULATOR:-$HOME/.cache/fmitools/omsimulator/install/bin/OMSimulator}"
if [ ! -x "$exe" ]; then
  : "${OMS_GIT:?OMSimulator is not built: set OMS_GIT and OMS3P_GIT to bare clones of OpenModelica/OMSimulator and -3rdParty}"
  : "${OMS3P_GIT:?set OMS3P_GIT too}"
  bash "$root/../shared/tools/build_omsimulator.sh"
fi
export OMSIMULATOR="$exe"
"$exe" --version
.venv/bin/python -m pytest -q -rs python/tests/test_ssp.py -k omsimulator
{
  echo "# bash scripts/omsimulator_ssp.sh ($(date -u +%Y-%m-%d), $("$exe" --version | head -n 1))"
  .venv/bin/python -c "from vibtable import ssp; print(ssp.omsimulator_report())"
} | tee benchmarks/omsimulator_ssp.txt
