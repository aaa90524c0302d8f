#!/usr/bin/env bash
# Coverage-guided fuzzing (libFuzzer through cargo-fuzz, nightly toolchain, AddressSanitizer) of
# the FMU-state deserializer (every model's) and of random call sequences through the exported functions
# (fuzz/fuzz_targets/). Usage: scripts/fuzz.sh [SECONDS per target, default 60] [TARGET...]
# Installs cargo-fuzz from crates.io when it is missing. Each target starts from its committed
# seeds (fuzz/seeds/<target>) and keeps what it finds in target/fuzz-corpus/<target>; a crash
# stops the run with the input saved under fuzz/artifacts/<target>/.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
seconds="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(deserialize call_sequence call_sequence_fmi3)

if ! cargo fuzz --version >/dev/null 2>&1; then
  echo "installing cargo-fuzz (crates.io)"
  cargo install --quiet --locked cargo-fuzz
fi
for t in "${targets[@]}"; do
  corpus="$root/target/fuzz-corpus/$t"
  mkdir -p "$corpus"
  echo "== fuzz $t for ${seconds} s"
  log="$root/target/fuzz-corpus/$t.log"
  # -print_final_stats: executions and coverage (cov: edges, ft: features) at the end.
  if ! cargo +nightly fuzz run "$t" "$corpus" "fuzz/seeds/$t" -- \
    -max_total_time="$seconds" -print_final_stats=1 -max_len=4096 >"$log" 2>&1; then
    tail -n 40 "$log"
    echo "fuzz $t failed: the input is saved under fuzz/artifacts/$t/" >&2
    exit 1
  fi
  grep -E "^#[0-9]+ +DONE|stat::number_of_executed_units|stat::average_exec_per_sec|stat::peak_rss_mb" "$log" || true
done
