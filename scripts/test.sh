#!/usr/bin/env bash
# Runs every test: formatting and lints, the Rust unit and C-ABI tests, the three-platform FMU
# (linux64, win64, darwin64) with the Windows tests under Wine, then the packaged FMU in fmpy.
# Sets up the Python environment and the cross toolchains first (scripts/setup_python.sh,
# scripts/setup_cross.sh), so it works on a fresh clone.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"

bash scripts/setup_python.sh
bash scripts/setup_system.sh
bash scripts/setup_cross.sh

echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy"
cargo clippy --all-targets --quiet -- -D warnings

echo "== Rust tests (unit, C ABI)"
if cargo nextest --version >/dev/null 2>&1; then
  cargo nextest run --no-fail-fast
else
  cargo test --no-fail-fast
fi

echo "== C-ABI tests under valgrind memcheck"
bash scripts/valgrind_c_abi.sh

echo "== package the FMU for every platform and run its main job"
cargo run --release --quiet --bin build_fmu -- --platforms all

bash scripts/wine_tests.sh

echo "== Python tests (fmpy)"
.venv/bin/python -m pytest -q python/tests
