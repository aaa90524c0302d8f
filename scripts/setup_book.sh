#!/usr/bin/env bash
# Installs mdBook, which renders the manual (docs/book), at the version the book is written and
# tested for: built from crates.io's source by cargo (no prebuilt binary is reachable here),
# without the `serve` and `watch` features (a local web server and a file watcher: not needed
# to build, and they add half again to the compile time; about 1.5 minutes on 2 cores), into
# cargo's bin directory. Skipped when that version is already there or on PATH. The same
# version is pinned in build_fmu/book.rs and python/tests/test_book.py, which look in the same
# places ($MDBOOK first).
set -euo pipefail
version=0.5.4
for exe in "${MDBOOK:-}" "$(command -v mdbook || true)" "${CARGO_HOME:-$HOME/.cargo}/bin/mdbook"; do
  if [ -n "$exe" ] && [ -x "$exe" ] && [ "$("$exe" --version 2>/dev/null)" = "mdbook v$version" ]; then
    exit 0
  fi
done
echo "installing mdbook $version (cargo install, from source)"
cargo install --locked "mdbook@$version" --no-default-features --features search
