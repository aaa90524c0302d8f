#!/usr/bin/env bash
# Installs mdBook, which renders the manual (docs/book), at the version the book is written and
# tested for: built from crates.io's source by cargo (no prebuilt binary is reachable here),
# without the `serve` and `watch` features (a local web server and a file watcher: not needed
# to build, and they double the compile time; about 1.5 minutes on 2 cores). Skipped when that
# version is already installed. The same version is pinned in build_fmu/book.rs and
# python/tests/test_book.py.
set -euo pipefail
version=0.5.4
have="$(mdbook --version 2>/dev/null || "${CARGO_HOME:-$HOME/.cargo}/bin/mdbook" --version 2>/dev/null || true)"
if [ "$have" = "mdbook v$version" ]; then
  exit 0
fi
echo "installing mdbook $version (cargo install, from source)"
cargo install --locked "mdbook@$version" --no-default-features --features search
