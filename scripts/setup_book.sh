#!/usr/bin/env bash
# Installs what renders the manual (docs/book), at the versions the book is written and tested
# for, each skipped when already there:
#   - mdBook 0.5.4, built from crates.io's source by cargo (no prebuilt binary is reachable here),
#     without the `serve` and `watch` features (a local web server and a file watcher: not needed
#     to build, and they add half again to the compile time; about 1.5 minutes on 2 cores);
#   - mdbook-katex 0.10.0, the preprocessor that renders the equations at build time (KaTeX 0.16.4
#     run by QuickJS inside it; about 1.3 minutes on 2 cores);
#   - Debian's libjs-katex and fonts-katex (KaTeX 0.16.4's stylesheet and fonts), copied into
#     docs/book/src/katex/ (not tracked), from where mdBook serves them with the book: the pages
#     load nothing from the network. The stylesheet keeps only the .ttf fonts Debian ships.
# Both programs go to cargo's bin directory. The mdBook version is pinned in build_fmu/book.rs
# and python/tests/test_book.py too, which look in the same places ($MDBOOK first).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${CARGO_HOME:-$HOME/.cargo}/bin"

installed() { # installed NAME VERSION-LINE [ENV-OVERRIDE]
  local exe
  for exe in "${3:-}" "$(command -v "$1" || true)" "$bin/$1"; do
    if [ -n "$exe" ] && [ -x "$exe" ] && [ "$("$exe" --version 2>/dev/null)" = "$2" ]; then
      return 0
    fi
  done
  return 1
}
if ! installed mdbook "mdbook v0.5.4" "${MDBOOK:-}"; then
  echo "installing mdbook 0.5.4 (cargo install, from source)"
  cargo install --locked "mdbook@0.5.4" --no-default-features --features search
fi
# Not --locked: its lock file pins mdbook-preprocessor 0.5.3, and a preprocessor built against
# another mdBook than the one calling it warns on every build (which the book's build refuses);
# resolved anew it takes 0.5.4's.
if ! installed mdbook-katex "mdbook-katex 0.10.0"; then
  echo "installing mdbook-katex 0.10.0 (cargo install, from source)"
  cargo install "mdbook-katex@0.10.0"
fi

katex=/usr/share/javascript/katex
if [ ! -f "$katex/katex.min.css" ] || [ ! -f /usr/share/fonts/truetype/katex/KaTeX_Main-Regular.ttf ]; then
  echo "installing KaTeX's stylesheet and fonts (Debian packages libjs-katex, fonts-katex)"
  # shellcheck source=scripts/apt.sh
  source "$root/scripts/apt.sh"
  apt_install --no-install-recommends libjs-katex fonts-katex
fi
version="$(dpkg-query -W -f='${Version}' libjs-katex | sed 's/[+~].*//')"
if [ "$version" != "0.16.4" ]; then
  echo "setup_book: libjs-katex is $version; mdbook-katex 0.10.0 renders with KaTeX 0.16.4" >&2
  exit 1
fi
out="$root/docs/book/src/katex"
mkdir -p "$out/fonts"
cp -f /usr/share/fonts/truetype/katex/*.ttf "$out/fonts/"
# Each @font-face lists woff2, woff and ttf; Debian ships the ttf files only.
sed -E "s#url\(fonts/[^)]*\.woff2?\) format\('woff2?'\),##g" "$katex/katex.min.css" >"$out/katex.css"
