#!/usr/bin/env bash
# fmusim's FMU-state files with both archives, Co-Simulation and Model Exchange (issue 24): for
# each, a run to t1 that saves its final state (--final-fmu-state-file), a run from that file
# to t2 (--initial-fmu-state-file, --start-time t1), and an uninterrupted run to t2. Every run
# must end with rc 0 (fmusim 0.0.39 passes the state handle to FreeFMUState: the FMU tolerates
# it) and the restarted run's output must equal the uninterrupted run's at the same times. The
# times are powers of two: fmusim computes communication points as start + k * interval, which
# only then are the same numbers in both runs. Model Exchange uses fmusim's Euler (CVODE restarts
# its own history, so a restart cannot continue its steps exactly).
# fmusim is not on a package registry: build it with ../shared/tools/build_fmusim.sh, then
#   FMUSIM=~/.cache/fmitools/bin/fmusim bash scripts/fmusim_state_files.sh
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
fmusim="${FMUSIM:-$HOME/.cache/fmitools/bin/fmusim}"
[ -x "$fmusim" ] || { echo "fmusim not found at $fmusim (../shared/tools/build_fmusim.sh builds it)" >&2; exit 2; }
h=0.0009765625 t1=0.009765625 t2=0.01953125
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failed=0
for fmu in VibrationTable.fmu VibrationTable-fmi3.fmu; do
  for it in cs me; do
    solver=(); [ "$it" = me ] && solver=(--solver euler)
    common=(--interface-type "$it" "${solver[@]}" --output-interval "$h")
    "$fmusim" "${common[@]}" --stop-time "$t1" --final-fmu-state-file "$work/state.bin" \
      --output-file /dev/null "$root/out/$fmu" >"$work/save.log" 2>&1 || { echo "$fmu $it: saving failed (rc $?)"; failed=1; continue; }
    "$fmusim" "${common[@]}" --start-time "$t1" --stop-time "$t2" --initial-fmu-state-file "$work/state.bin" \
      --output-file "$work/restarted.csv" "$root/out/$fmu" >"$work/restore.log" 2>&1 || { echo "$fmu $it: restoring failed (rc $?)"; failed=1; continue; }
    "$fmusim" "${common[@]}" --stop-time "$t2" --output-file "$work/full.csv" "$root/out/$fmu" >/dev/null 2>&1
    # Rows of the restarted run (after its header) against the uninterrupted run's rows at the same times.
    if awk -F, 'NR == FNR { if (FNR > 1) row[$1] = $0; next } FNR > 1 { n++; if (row[$1] != $0) bad++ }
                END { exit !(n > 0 && bad == 0) }' "$work/full.csv" "$work/restarted.csv"; then
      echo "$fmu $it: rc 0 saving and restoring; the restarted run equals the uninterrupted one ($(($(wc -l <"$work/restarted.csv") - 1)) rows)"
    else
      echo "$fmu $it: the restarted run differs from the uninterrupted one"; failed=1
    fi
  done
done
exit "$failed"
