#!/usr/bin/env bash
# Runs every test: formatting and lints, the Rust unit and C-ABI tests, the FMU for every platform
# (linux64, win64, darwin64, aarch64-linux) with the Windows tests under Wine and the ARM Linux ones
# under qemu-user, then the packaged FMU in fmpy, and its WebAssembly component in wasmtime, node and
# (the book's page) headless Chromium.
# Sets up the Python environment, the cross toolchains, mdBook and jco first (scripts/setup_*.sh),
# so it works on a fresh clone.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"

# Each section prints the second it starts at and the summary its times. With
# `--write-times` (or VIBTABLE_WRITE_TEST_TIMES=1) they also go to benchmarks/test_times.txt,
# the one place they are written down (the book includes it); a plain run leaves that tracked
# file alone. CI's limit is 90 minutes; a clean clone should take under 25.
write_times="${VIBTABLE_WRITE_TEST_TIMES:-}"
[ "${1:-}" = "--write-times" ] && write_times=1
times=()
current=""
started=0
section() {
  if [ -n "$current" ]; then
    times+=("$(printf '%-52s %5d s' "$current" $((SECONDS - started)))")
  fi
  current="$1"
  started=$SECONDS
  echo "== $1 (at ${SECONDS} s)"
}

section "set-up: Python, system packages, cross toolchains, mdBook, jco"
bash scripts/setup_python.sh
bash scripts/setup_system.sh
bash scripts/setup_cross.sh
bash scripts/setup_book.sh
bash scripts/setup_wasm.sh

section "cargo fmt --check"
cargo fmt --all -- --check
section "cargo clippy"
cargo clippy --all-targets --quiet -- -D warnings

section "Rust tests (unit, C ABI)"
# Tests that cannot run some of their checks list them here (tests/common: skipped).
skipped_list="target/tmp/skipped.txt"
rm -f "$skipped_list"
if cargo nextest --version >/dev/null 2>&1; then
  cargo nextest run --no-fail-fast
else
  cargo test --no-fail-fast
fi

section "C-ABI tests under valgrind memcheck"
bash scripts/valgrind_c_abi.sh

section "package the FMU for every platform and run its main job"
cargo run --release --quiet --bin build_fmu -- --platforms all

section "Windows and ARM Linux tests (Wine, qemu-user)"
bash scripts/cross_tests.sh

section "fuzzing, a short run of each target"
bash scripts/fuzz.sh 15

section "Python tests (fmpy)"
.venv/bin/python -m pytest -q -rs python/tests
section "done"
summary() {
  echo "./scripts/test.sh, section times of the last complete run ($(date -u +%Y-%m-%d), $(nproc) cores${CI:+, CI=true})"
  printf '%s\n' "${times[@]}"
  printf '%-52s %5d s\n' "all tests" "$SECONDS"
}
summary
if [ -n "$write_times" ]; then
  summary >benchmarks/test_times.txt
fi
if [ -s "$skipped_list" ]; then
  echo "== checks skipped, with the reason (each test said so where it ran):"
  sort -u "$skipped_list" | sed 's/^/  /'
fi
echo "== all tests passed in ${SECONDS} s${write_times:+ (section times: benchmarks/test_times.txt)}"
