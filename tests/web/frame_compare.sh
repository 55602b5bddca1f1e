#!/usr/bin/env bash
# phong-lab's browser frame against three.js's and a plain WebGL2 page's
# (tests/web/frame_compare.mjs says what each page draws and how it is
# timed): builds the site as it ships (scripts/site.sh, wasm-opt'd), serves
# it, and writes OUT (default target/web-compare/frame_compare.json) and a
# table. PHONG_LAB_SITE=DIR times an existing site build instead; FRAMES and
# ROUNDS change the count (200 frames, 2 rounds). A measurement, not a test:
# run it on an otherwise idle machine. Needs what tests/web/run.sh needs.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-target/web-compare/frame_compare.json}
mkdir -p "$(dirname "$out")"
site=${PHONG_LAB_SITE:-}
if [ -z "$site" ]; then
  root=target/web-compare/root
  rm -rf "$root" && mkdir -p "$root"
  scripts/site.sh "$root/phong-lab"
  site=$root/phong-lab
fi
# The native binary prints naga's GLSL and the uniform block; built as
# `cargo test` builds it (tests/web/run.sh says why).
cargo test --no-run --test it
native=target/debug/phong-lab

port=${PHONG_LAB_WEB_PORT:-8766}
# shellcheck source=tests/web/serve.sh
. tests/web/serve.sh
serve "$site" "$port"
node tests/web/frame_compare.mjs "http://127.0.0.1:$port/app" "$native" "$out"
