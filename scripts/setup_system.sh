#!/usr/bin/env bash
# Installs the Debian packages the tests and benchmarks need beyond the machine's image:
# Chromium, for the test that renders the FMU's documentation page in a real browser, and
# SUNDIALS' CVODE runtime library for the in-process CVODE benchmark (examples/cvode_peer.rs;
# the small runtime packages only: the -dev package would pull PETSc and MPI). Idempotent.
set -euo pipefail
need=()
command -v chromium >/dev/null 2>&1 || need+=(chromium)
if ! ldconfig -p | grep -q libsundials_cvode.so.6; then
  need+=(libsundials-cvode6 libsundials-nvecserial6 libsundials-sunmatrix4 libsundials-sunlinsol3)
fi
if [ ${#need[@]} -eq 0 ]; then
  exit 0
fi
sudo=""
if [ "$(id -u)" != 0 ]; then sudo="sudo"; fi
echo "installing ${need[*]} (Debian packages)"
$sudo apt-get update -q >/dev/null
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q "${need[@]}" >/dev/null
