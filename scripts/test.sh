#!/usr/bin/env bash
# Runs every test: formatting and lints, the Rust unit and C-ABI tests, the three-platform FMU
# (linux64, win64, darwin64) with the Windows tests under Wine, then the packaged FMU in fmpy.
# Sets up the Python environment and the cross toolchains first (scripts/setup_python.sh,
# scripts/setup_cross.sh), so it works on a fresh clone.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"

# Each section prints the seconds it took (CI must stay under 30 minutes).
section() {
  echo "== $1 (at ${SECONDS} s)"
}

bash scripts/setup_python.sh
bash scripts/setup_system.sh
bash scripts/setup_cross.sh

section "cargo fmt --check"
cargo fmt --all -- --check
section "cargo clippy"
cargo clippy --all-targets --quiet -- -D warnings

section "Rust tests (unit, C ABI)"
if cargo nextest --version >/dev/null 2>&1; then
  cargo nextest run --no-fail-fast
else
  cargo test --no-fail-fast
fi

section "C-ABI tests under valgrind memcheck"
bash scripts/valgrind_c_abi.sh

section "package the FMU for every platform and run its main job"
cargo run --release --quiet --bin build_fmu -- --platforms all

section "Windows tests under Wine"
bash scripts/wine_tests.sh

section "fuzzing, a short run of each target"
bash scripts/fuzz.sh 15

section "Python tests (fmpy)"
.venv/bin/python -m pytest -q python/tests
echo "== all tests passed in ${SECONDS} s"
