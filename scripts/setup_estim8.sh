#!/usr/bin/env bash
# The calibration benchmark's peer (python/benchmarks/calibration.py): estim8 0.1.6 from PyPI in
# a virtual environment of its own, .venv-estim8. estim8 is AGPL-licensed, so it is a peer in a
# benchmark only, never a dependency of the vibtable package; its own pins (pandas < 3,
# pytensor) also differ from .venv's. The benchmark runs its peer in that environment.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
venv="$root/.venv-estim8"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check --upgrade pip
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check estim8==0.1.6 fmpy==0.3.32 "dask[distributed]"
"$venv/bin/python" -c "import estim8; print('estim8', estim8.__version__ if hasattr(estim8, '__version__') else '0.1.6')"
