#!/usr/bin/env bash
# Builds dist/, a folder a teacher can put on any static host, under any
# sub-path (every URL in it is relative; no server code):
#   dist/index.html        a small index: the viewer, its bench page, the docs
#   dist/app/              the viewer (wasm-opt'd), and its bench page (?bench=…)
#   dist/docs/*.html       docs/*.md as HTML, with their images
# The browser test (tests/web/run.sh) tests this folder.
#
# usage: scripts/site.sh [OUT]   (OUT: dist)
# Needs the wasm32 target, wasm-bindgen-cli matching Cargo.lock and node with
# tests/web's npm packages (marked, binaryen 132): scripts/test.sh
# --setup-only installs them. wasm-opt takes about 8–12 min on 2 cores; set
# PHONG_LAB_SITE_WASM_OPT=0 to skip it for a quick local look (not what ships).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-dist}

# OUT is emptied first, so it must be new, empty, or an earlier site (its
# marker file): never a folder of someone's own.
if [ -d "$out" ] && [ -n "$(ls -A "$out")" ] && [ ! -e "$out/.phong-lab-site" ]; then
  echo "scripts/site.sh: $out exists, is not empty and is not an earlier site; give another folder" >&2
  exit 1
fi
cargo build --profile web --target wasm32-unknown-unknown --bin phong-lab
rm -rf "$out" && mkdir -p "$out/app" "$out/docs" && touch "$out/.phong-lab-site"
wasm-bindgen --target web --no-typescript --out-dir "$out/app" --out-name phong-lab \
  target/wasm32-unknown-unknown/web/phong-lab.wasm

(cd tests/web && { npm ls --all >/dev/null 2>&1 || npm ci --no-audit --no-fund; })
if [ "${PHONG_LAB_SITE_WASM_OPT:-1}" != 0 ]; then
  # npm's binaryen 132: Debian's wasm-opt 108 breaks the module (docs/web.md).
  # The features are the ones rustc 1.95 emits for wasm32 by default.
  tests/web/node_modules/.bin/wasm-opt -Oz --enable-bulk-memory --enable-nontrapping-float-to-int \
    --enable-sign-ext --enable-mutable-globals --enable-reference-types --enable-multivalue \
    "$out/app/phong-lab_bg.wasm" -o "$out/app/phong-lab_bg.wasm"
fi

# index.html without trunk: its rust link becomes the module loader trunk writes.
sed 's|<link data-trunk rel="rust"[^>]*>|<script type="module">import init from "./phong-lab.js"; init();</script>|' \
  index.html >"$out/app/index.html"

node tests/web/site_pages.mjs docs "$out"
echo "wrote $out/ ($(du -sh "$out" | cut -f1)): serve it from any static host, e.g. python3 -m http.server -d $out"
