#!/usr/bin/env bash
# The other platforms' library and test programs, run for real here (issues 9 and 31):
#   1. the crate's unit tests and the C-ABI integration tests, built by Debian's rustc-web
#      (-Zbuild-std, profile cross-test: release without LTO, quick to link) for
#      x86_64-pc-windows-gnu, run by Wine, and for aarch64-unknown-linux-gnu, run by qemu-user
#      (.cargo/config.toml's runners);
#   2. the cross-platform exchange (tests/exchange.rs): x86_64 Linux writes its start-up figures
#      and a serialized FMU state; Windows and ARM Linux each restore it, check, and step it on;
#      x86_64 Linux then restores theirs, checks, and brings its own state back from each; last,
#      the FMI 3.0 archive's packaged aarch64-linux binary runs the same checks under qemu;
#   3. the drive package (out/VibrationTablePlant-drive.ssp, tests/ssp_plant.rs) run by a small
#      SSP master on the package's own linux64 binaries, then on its win64 binaries under Wine,
#      each comparing its trajectory with the other's bit for bit (needs build_fmu's output; the
#      package's FMI 2.0 archives have no ARM Linux binary).
# Needs the cross toolchains: bash scripts/setup_cross.sh.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
windows=x86_64-pc-windows-gnu
arm=aarch64-unknown-linux-gnu
cross() {
  local target="$1"
  shift
  # Without the packager's feature: its binary and crates are not built for the other targets.
  env RUSTC=/usr/bin/rustc RUSTC_BOOTSTRAP=1 /usr/bin/cargo test --profile cross-test -Zbuild-std=std,panic_unwind \
    --no-default-features --target "$target" "$@"
}
suites=(--lib --test c_api --test bad_input --test call_sequence --test robustness --test no_alloc --test fmi3
  --test importer_habits --test companions)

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
cross "$windows" --no-fail-fast "${suites[@]}"

echo "== ARM Linux: unit and C-ABI tests under qemu-user"
cross "$arm" --no-fail-fast "${suites[@]}"

echo "== x86_64 Linux <-> Windows, ARM Linux: start-up figures and serialized FMU states"
exchange="$root/target/exchange"
rm -rf "$exchange"
mkdir -p "$exchange"
export VIBTABLE_EXCHANGE_DIR="$exchange"
cargo test --release --quiet --test exchange -- --nocapture
VIBTABLE_EXCHANGE_PEERS=x86_64-linux cross "$windows" --quiet --test exchange -- --nocapture
VIBTABLE_EXCHANGE_PEERS=x86_64-linux cross "$arm" --quiet --test exchange -- --nocapture
VIBTABLE_EXCHANGE_PEERS=x86_64-windows,aarch64-linux VIBTABLE_EXCHANGE_RETURNS=x86_64-windows,aarch64-linux \
  cargo test --release --quiet --test exchange -- --nocapture

echo "== ARM Linux: the FMI 3.0 archive's own aarch64-linux binary against x86_64 Linux"
# The shipped file itself (release profile, as build_fmu packaged it), not the test build:
# the same figures, state bytes and continuation as x86_64. Every FMI 3.0 archive carries this
# very file (python/tests/test_companions.py compares their binaries).
packaged="$root/target/exchange/aarch64-linux-packaged"
mkdir -p "$packaged"
python3 -c 'import sys, zipfile; zipfile.ZipFile(sys.argv[1]).extract(sys.argv[2], sys.argv[3])' \
  out/VibrationTable-fmi3.fmu binaries/aarch64-linux/VibrationTable.so "$packaged"
VIBTABLE_LIBRARY="$packaged/binaries/aarch64-linux/VibrationTable.so" VIBTABLE_EXCHANGE_PEERS=x86_64-linux \
  cross "$arm" --quiet --test exchange -- --nocapture

echo "== Linux <-> Windows: the drive package on each platform's binaries"
cargo test --release --quiet --test ssp_plant -- --ignored --nocapture
VIBTABLE_EXCHANGE_PEERS=linux cross "$windows" --quiet --test ssp_plant -- --ignored --nocapture
VIBTABLE_EXCHANGE_PEERS=windows cargo test --release --quiet --test ssp_plant -- --ignored --nocapture
