#!/usr/bin/env bash
# Cargo's runner for x86_64-pc-windows-gnu programs (tests, examples): runs them under Wine 8.0
# with the test-only bcryptprimitives.dll stand-in (tests/wine/bcryptprimitives.c) beside the
# program, in a Wine prefix of the project's own (target/wine/prefix) so nothing outside
# target/ is touched.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
exe="$1"
shift
standin="$root/target/wine/bcryptprimitives.dll"
if [ ! -f "$standin" ] || [ "$root/tests/wine/bcryptprimitives.c" -nt "$standin" ]; then
  mkdir -p "$root/target/wine"
  x86_64-w64-mingw32-gcc -shared -O2 -o "$standin" "$root/tests/wine/bcryptprimitives.c" -ladvapi32
fi
cp -f "$standin" "$(dirname "$exe")/bcryptprimitives.dll"
export WINEPREFIX="${WINEPREFIX:-$root/target/wine/prefix}"
export WINEDEBUG="${WINEDEBUG:--all}"
export WINEDLLOVERRIDES="${WINEDLLOVERRIDES:-mscoree,mshtml=}"
wine64=/usr/lib/wine/wine64
[ -x "$wine64" ] || wine64="$(command -v wine64 || command -v wine)"
exec "$wine64" "$exe" "$@"
