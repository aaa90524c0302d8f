#!/usr/bin/env bash
# Runs the C-ABI test suites (bad_input, robustness, c_api, fmi3, companions) under valgrind memcheck: any invalid
# read/write, use of uninitialised memory or definite leak fails the run. The long numerical
# runs and the 10,000-cycle memory test shorten themselves under UNDER_VALGRIND (they add time,
# not boundary coverage). About a minute.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v valgrind >/dev/null 2>&1; then
  echo "valgrind not installed: skipping the memcheck run" >&2
  exit 0
fi
bins=$(cargo test --no-run --message-format=json --test bad_input --test robustness --test c_api --test fmi3 --test companions 2>/dev/null \
  | python3 -c 'import json,sys
for line in sys.stdin:
    m = json.loads(line)
    if m.get("reason") == "compiler-artifact" and m.get("executable") and m["target"]["kind"] == ["test"]:
        print(m["executable"])')
export UNDER_VALGRIND=1
for bin in $bins; do
  echo "== valgrind $(basename "$bin")"
  valgrind -q --error-exitcode=9 --leak-check=full --errors-for-leak-kinds=definite \
    --show-leak-kinds=definite "$bin" --test-threads=1 -q
done
