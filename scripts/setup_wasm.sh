#!/usr/bin/env bash
# Installs the JavaScript side of the FMU's WebAssembly component (issue 40): node and npm
# (Debian's, when missing) and, into scripts/node/node_modules, the npm packages of
# scripts/node/package-lock.json: jco 1.42.0, which transpiles the component for node and the
# book's page. The component's own tools (wasm-tools, wasmtime-py) come with the Python
# environment (scripts/requirements.txt), its compiler with scripts/setup_cross.sh. Idempotent.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
need=()
command -v node >/dev/null 2>&1 || need+=(nodejs)
command -v npm >/dev/null 2>&1 || need+=(npm)
if [ ${#need[@]} -gt 0 ]; then
  echo "installing ${need[*]} (Debian packages)"
  # shellcheck source=scripts/apt.sh
  source "$root/scripts/apt.sh"
  apt_install --no-install-recommends "${need[@]}"
fi
jco="$root/scripts/node/node_modules/.bin/jco"
if [ ! -x "$jco" ] || [ "$("$jco" --version 2>/dev/null)" != "1.42.0" ]; then
  echo "installing jco 1.42.0 (npm ci in scripts/node)"
  (cd "$root/scripts/node" && npm ci --no-audit --no-fund --loglevel=error)
fi
