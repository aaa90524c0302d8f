#!/usr/bin/env bash
# Installs the cross toolchains that build the FMU's Windows, macOS and ARM Linux binaries on a
# Debian (bookworm) machine, from Debian's and PyPI's registries only (issues 9 and 31):
#   - rustc-web / cargo-web / rust-web-src (1.96): a compiler whose standard-library sources
#     let `-Zbuild-std` build std for x86_64-pc-windows-gnu, x86_64-apple-darwin, aarch64-apple-darwin,
#     aarch64-unknown-linux-gnu;
#   - gcc-aarch64-linux-gnu with libc6-dev-arm64-cross: the ARM Linux linker and glibc 2.36;
#   - qemu-user: runs the ARM Linux test programs here (qemu-aarch64 -L /usr/aarch64-linux-gnu);
#   - gcc-mingw-w64-x86-64: the Windows linker (and the test-only bcryptprimitives stand-in);
#   - wine64 / wine 8.0: runs the Windows library and test programs here;
#   - llvm (llvm-lipo, llvm-strip, llvm-objdump, llvm-nm): universal dylib, its symbols stripped, export and dependency checks;
#   - the PyPI package ziglang in .venv-cross: its macOS libSystem.tbd text stubs.
# macOS linking uses rust-lld from the rustup toolchain (ld64.lld flavour).
# Idempotent and quiet when everything is present.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"

# Debian's rustc-web installs /usr/bin/rustc and /usr/bin/cargo (rustup's proxies stay first on
# PATH); rust-web-src puts the std sources under its sysroot. They must be the same version.
need=()
[ -x /usr/bin/rustc ] && /usr/bin/rustc --version 2>/dev/null | grep -q . || need+=(rustc-web)
[ -x /usr/bin/cargo ] || need+=(cargo-web)
[ -f /usr/lib/rustlib/src/rust/library/std/Cargo.toml ] || need+=(rust-web-src)
command -v x86_64-w64-mingw32-gcc >/dev/null 2>&1 || need+=(gcc-mingw-w64-x86-64)
[ -x /usr/lib/wine/wine64 ] || need+=(wine wine64)
command -v aarch64-linux-gnu-gcc >/dev/null 2>&1 || need+=(gcc-aarch64-linux-gnu)
[ -f /usr/aarch64-linux-gnu/lib/libc.so.6 ] || need+=(libc6-dev-arm64-cross)
command -v qemu-aarch64 >/dev/null 2>&1 || need+=(qemu-user)
command -v llvm-lipo >/dev/null 2>&1 || compgen -G "/usr/bin/llvm-lipo-*" >/dev/null || need+=(llvm)

if [ ${#need[@]} -gt 0 ]; then
  echo "installing cross toolchains (Debian packages): ${need[*]}"
  # shellcheck source=scripts/apt.sh
  source "$root/scripts/apt.sh"
  apt_install --no-install-recommends "${need[@]}"
fi
compiler="$(/usr/bin/rustc --version | awk '{print $2}')"
sources="$(dpkg-query -W -f='${Version}' rust-web-src 2>/dev/null | sed 's/[+~].*//')"
if [ -n "$sources" ] && [ "$compiler" != "$sources" ]; then
  echo "setup_cross: /usr/bin/rustc is $compiler but rust-web-src is $sources; they must match" >&2
  exit 1
fi

venv="$root/.venv-cross"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
if ! "$venv/bin/python" -c "import ziglang" >/dev/null 2>&1; then
  echo "installing ziglang (PyPI) for the macOS libSystem stubs"
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check ziglang
fi
