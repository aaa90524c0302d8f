#!/usr/bin/env bash
# Installs the Debian packages the tests and benchmarks need beyond the machine's image:
# Chromium, for the test that renders the FMU's documentation page in a real browser; Intel TBB's
# runtime, which ecospy's Ecos library links (python/tests/test_importers.py); and
# SUNDIALS' CVODE runtime library for the in-process CVODE benchmark (examples/cvode_peer.rs;
# the small runtime packages only: the -dev package would pull PETSc and MPI). Idempotent.
set -euo pipefail
need=()
command -v chromium >/dev/null 2>&1 || need+=(chromium)
# (grep without -q reads all of ldconfig's output: an early exit would fail the pipe.)
ldconfig -p | grep libtbb.so.12 >/dev/null || need+=(libtbb12)
if ! ldconfig -p | grep libsundials_cvode.so.6 >/dev/null; then
  need+=(libsundials-cvode6 libsundials-nvecserial6 libsundials-sunmatrix4 libsundials-sunlinsol3)
fi
if [ ${#need[@]} -eq 0 ]; then
  exit 0
fi
echo "installing ${need[*]} (Debian packages)"
# shellcheck source=scripts/apt.sh
source "$(dirname "$0")/apt.sh"
apt_install "${need[@]}"
