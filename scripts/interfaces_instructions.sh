#!/usr/bin/env bash
# Instructions executed by one 2 s Co-Simulation run at 1e-4 s (20,000 DoSteps, ten outputs read
# after each) through FMI 2.0 and through FMI 3.0 on the same library, counted by callgrind:
# a figure without the wall clock's noise, for the manual's comparison of the two interfaces
# (written to benchmarks/interfaces_instructions.txt, which the book includes).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet --lib --example interfaces
count() {
  valgrind --tool=callgrind --callgrind-out-file=/dev/null target/release/examples/interfaces --once "$1" 2>&1 \
    | sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
fmi2=$(count fmi2)
fmi3=$(count fmi3)
{
  echo "instructions, whole process (load, instantiate, 20,000 steps of 1e-4 s, ten outputs read after each): FMI 2.0 $fmi2, FMI 3.0 $fmi3"
  awk -v a="$fmi2" -v b="$fmi3" 'BEGIN { printf "FMI 3.0 / FMI 2.0 = %.4f; difference per communication step = %.0f instructions\n", b / a, (b - a) / 20000 }'
} | tee benchmarks/interfaces_instructions.txt
