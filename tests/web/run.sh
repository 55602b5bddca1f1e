#!/usr/bin/env bash
# The browser test: builds the site a teacher hosts (scripts/site.sh: the
# wasm-opt'd viewer, its bench page, the docs and an index), serves it on
# localhost under a sub-path (/class/phong-lab/, as a static host would), and
# drives it in headless Chromium (tests/web/test.mjs): what is tested is what
# ships. Needs: the wasm32 target, wasm-bindgen-cli matching Cargo.lock,
# node, chromium, python3, curl (scripts/test.sh installs them, then runs this).
# PHONG_LAB_SITE_WASM_OPT=0 skips wasm-opt (8-12 min) for a quick local run.
set -euo pipefail
cd "$(dirname "$0")/../.."

root=target/web-test/root
rm -rf "$root" && mkdir -p "$root/class"
scripts/site.sh "$root/class/phong-lab"

# The native renderer the pixels are compared with, built as `cargo test`
# builds it: with the dev-dependencies' features unified in. A plain `cargo
# build --bin` unifies them differently and would compile eframe, rfd and
# their dependencies a second time; after `cargo test` this is a no-op.
cargo test --no-run --test it
native=target/debug/phong-lab

port=${PHONG_LAB_WEB_PORT:-8765}
# shellcheck source=tests/web/serve.sh
. tests/web/serve.sh
serve "$root" "$port"
node tests/web/test.mjs "http://127.0.0.1:$port/class/phong-lab/app" "$native"
