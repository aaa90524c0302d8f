#!/usr/bin/env bash
# The Windows library and test programs, run for real under Wine (issue 9):
#   1. the crate's unit tests and the C-ABI integration tests, built for x86_64-pc-windows-gnu by
#      Debian's rustc-web (-Zbuild-std, profile cross-test: release without LTO, quick to link)
#      and run by Wine (.cargo/config.toml's runner);
#   2. the cross-platform exchange (tests/exchange.rs): Linux writes its start-up figures and a
#      serialized FMU state, Windows restores Linux's and checks, Linux restores Windows' and checks;
#   3. the drive package (out/VibrationTablePlant-drive.ssp, tests/ssp_plant.rs) run by a small
#      SSP master on the package's own linux64 binaries, then on its win64 binaries under Wine,
#      each comparing its trajectory with the other's bit for bit (needs build_fmu's output).
# Needs the cross toolchains: bash scripts/setup_cross.sh.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
target=x86_64-pc-windows-gnu
cross=(env RUSTC=/usr/bin/rustc RUSTC_BOOTSTRAP=1 /usr/bin/cargo)

# One wineserver for the whole run (persistent until this script ends) instead of one started
# and stopped around each test program: a program starting while the previous one's server shuts
# down loses its connection ("wine client error: recvmsg: Connection reset by peer").
export WINEPREFIX="${WINEPREFIX:-$root/target/wine/prefix}"
mkdir -p "$WINEPREFIX"
wineserver=/usr/lib/wine/wineserver64
[ -x "$wineserver" ] || wineserver="$(command -v wineserver)"
"$wineserver" -p
trap '"$wineserver" -k 2>/dev/null || true' EXIT

echo "== Windows: unit and C-ABI tests under Wine"
"${cross[@]}" test --profile cross-test -Zbuild-std=std,panic_unwind --target "$target" --no-fail-fast --lib \
  --test c_api --test bad_input --test call_sequence --test robustness --test no_alloc --test fmi3 --test importer_habits --test companions

echo "== Linux <-> Windows: start-up figures and serialized FMU states"
exchange="$root/target/exchange"
rm -rf "$exchange"
mkdir -p "$exchange"
export VIBTABLE_EXCHANGE_DIR="$exchange"
cargo test --release --quiet --test exchange -- --nocapture
VIBTABLE_EXCHANGE_PEERS=linux "${cross[@]}" test --profile cross-test -Zbuild-std=std,panic_unwind --target "$target" \
  --quiet --test exchange -- --nocapture
VIBTABLE_EXCHANGE_PEERS=windows cargo test --release --quiet --test exchange -- --nocapture

echo "== Linux <-> Windows: the drive package on each platform's binaries"
cargo test --release --quiet --test ssp_plant -- --ignored --nocapture
VIBTABLE_EXCHANGE_PEERS=linux "${cross[@]}" test --profile cross-test -Zbuild-std=std,panic_unwind --target "$target" \
  --quiet --test ssp_plant -- --ignored --nocapture
VIBTABLE_EXCHANGE_PEERS=windows cargo test --release --quiet --test ssp_plant -- --ignored --nocapture
