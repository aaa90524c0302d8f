#!/usr/bin/env bash
# Creates the project's Python environment (.venv) with what the Python tests, examples and
# benchmarks need. Idempotent: re-running only installs what is missing.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
venv="$root/.venv"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check --upgrade pip
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r "$root/scripts/requirements.txt"
# The project's Python package (python/vibtable), editable: the examples, tests and benchmarks
# import it, and changes to its sources take effect without reinstalling.
if ! "$venv/bin/python" -c "import vibtable, pathlib, sys; sys.exit(pathlib.Path(vibtable.__file__).resolve() != pathlib.Path('$root/python/vibtable/__init__.py').resolve())" 2>/dev/null; then
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check --no-deps -e "$root/python"
fi
echo "python environment ready: $venv"
