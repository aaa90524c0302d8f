#!/usr/bin/env bash
# Links the CVODE that fmusim uses (SUNDIALS 7.3.0, static, Release -O3, error checks off: built
# by ../shared/tools/build_fmusim.sh) into one shared library, target/sundials-7.3/
# libsundials_cvode.so, so that the in-process benchmark (examples/cvode_peer.rs) runs CVODE as
# fmusim has it: Debian's libsundials-cvode6 takes the very same steps about 3 times slower.
# Not in CI (fmusim's sources are fetched by hand). FMITOOLS_BUILD names another build directory.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${FMITOOLS_BUILD:-$HOME/.cache/fmitools/build}"
lib="$build/fmusim/Reference-FMUs/build/cvode-x86_64-linux/install/lib"
if [ ! -f "$lib/libsundials_cvode.a" ]; then
  echo "no SUNDIALS build at $lib: run ../shared/tools/build_fmusim.sh first" >&2
  exit 1
fi
mkdir -p target/sundials-7.3
# libsundials_cvode.a carries CVODE with the serial N_Vector, the dense matrix and linear solver;
# libsundials_core.a the context, logger and the rest it calls.
gcc -shared -o target/sundials-7.3/libsundials_cvode.so \
  -Wl,--whole-archive "$lib/libsundials_cvode.a" -Wl,--no-whole-archive "$lib/libsundials_core.a" \
  -Wl,-u,SUNContext_Create -Wl,-u,SUNContext_Free -Wl,-u,SUNDIALSGetVersion -lm
echo "wrote target/sundials-7.3/libsundials_cvode.so"
