#!/usr/bin/env bash
# Instructions per step of the built-in stepper on the 2 s start-up (landing every 0.01 s, as a
# Co-Simulation master drives it), counted by callgrind (examples/step_cost.rs), split into the
# model's work (f and its Jacobian, replayed as often as the run called them) and the stepper's
# own (stage sums, W and its solves, error control, step-size control). Each figure is a
# difference of two counts, so loading and start-up cancel out:
#   per step = (count of the 2 s run - count of a 0.01 s run) / (steps of 2 s - steps of 0.01 s)
#   model    = (count of the 2 s run with its replay - count without) / steps of 2 s
# Writes benchmarks/step_instructions.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
stop=${1:-2}
tol=${2:-1e-6}
cargo build --release --quiet --example step_cost
run() { # method stop [replay] -> "instructions steps f"
  local log
  log=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null target/release/examples/step_cost "$1" "$2" "$tol" 1 ${3:-} 2>&1)
  local ir steps f
  ir=$(sed -n 's/.*Collected : \([0-9]*\).*/\1/p' <<<"$log")
  steps=$(sed -n 's/.*: \([0-9]*\) steps (\([0-9]*\) rejected).*/\1 \2/p' <<<"$log" | awk '{print $1 + $2}')
  f=$(sed -n 's/.*rejected), \([0-9]*\) f,.*/\1/p' <<<"$log")
  echo "$ir $steps $f"
}
{
  echo "instructions per step attempt, ${stop} s start-up at tolerance $tol landing every 0.01 s (callgrind, examples/step_cost.rs):"
  printf "  %-30s %8s %8s %10s %10s %10s %7s\n" method attempts "f/step" "per step" model stepper "share"
  for method in rodas5p auto; do
    read -r base_ir base_steps _ <<<"$(run "$method" 0.01)"
    read -r ir steps f <<<"$(run "$method" "$stop")"
    read -r replay_ir _ _ <<<"$(run "$method" "$stop" replay)"
    awk -v m="$method" -v b="$base_ir" -v bs="$base_steps" -v i="$ir" -v s="$steps" -v f="$f" -v r="$replay_ir" 'BEGIN {
      per = (i - b) / (s - bs); model = (r - i) / s; own = per - model
      name = (m == "auto") ? "auto (DOP853 here)" : "Rodas5P (default)"
      printf "  %-30s %8d %8.2f %10.0f %10.0f %10.0f %6.1f%%\n", name, s, f / s, per, model, own, 100 * own / per }'
  done
  echo "  (model = f and Jacobian evaluations; stepper = the rest of a step: stage sums, W, solves, control)"
} | tee benchmarks/step_instructions.txt
