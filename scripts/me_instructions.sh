#!/usr/bin/env bash
# Instructions of one Model Exchange evaluation (set time, set the 12 states, get their
# derivatives) through FMI 2.0 and FMI 3.0, against the model's own f on the same states, counted
# by callgrind (examples/me_cost.rs): each figure is (count with N rounds - count with 0 rounds) / N,
# so loading, instantiation and the trajectory run cancel out. Issue 21's target: ME <= 1.5 x f.
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-20000}
cargo build --release --quiet --lib --example me_cost
count() {
  valgrind --tool=callgrind --callgrind-out-file=/dev/null target/release/examples/me_cost "$1" "$2" 2>&1 \
    | sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
declare -A per
for which in f fmi2 fmi3; do
  base=$(count "$which" 0)
  full=$(count "$which" "$rounds")
  per[$which]=$(( (full - base) / rounds ))
done
echo "instructions per evaluation ($rounds rounds on 1000 states of the start-up, callgrind):"
echo "  model's f (VibrationTable::derivatives)            ${per[f]}"
awk -v m="${per[fmi2]}" -v f="${per[f]}" 'BEGIN { printf "  FMI 2.0 SetTime + SetContinuousStates + GetDerivatives %d  (%.2f x f)\n", m, m / f }'
awk -v m="${per[fmi3]}" -v f="${per[f]}" 'BEGIN { printf "  FMI 3.0 SetTime + SetContinuousStates + GetContinuousStateDerivatives %d  (%.2f x f)\n", m, m / f }'
