#!/usr/bin/env bash
# The browser test: builds the viewer for wasm32 with the "web" profile,
# binds it with wasm-bindgen, serves it on localhost, and drives it in
# headless Chromium (tests/web/test.mjs). Needs: the wasm32 target,
# wasm-bindgen-cli matching Cargo.lock, node, chromium, python3, curl
# (scripts/test.sh installs them, then runs this).
# wasm-opt is left out here (8 to 12 min on 2 cores); the size build runs it.
set -euo pipefail
cd "$(dirname "$0")/../.."

dist=target/web-test/dist
cargo build --profile web --target wasm32-unknown-unknown --bin phong-lab
rm -rf "$dist" && mkdir -p "$dist"
wasm-bindgen --target web --no-typescript --out-dir "$dist" --out-name phong-lab \
  target/wasm32-unknown-unknown/web/phong-lab.wasm
# index.html without trunk: its rust link becomes the module loader trunk would write.
sed 's|<link data-trunk rel="rust"[^>]*>|<script type="module">import init from "./phong-lab.js"; init();</script>|' \
  index.html >"$dist/index.html"

# The native renderer the pixels are compared with, built as `cargo test`
# builds it: with the dev-dependencies' features unified in. A plain `cargo
# build --bin` unifies them differently and would compile eframe, rfd and
# their dependencies a second time; after `cargo test` this is a no-op.
cargo test --no-run --test it
native=target/debug/phong-lab

# The npm packages, unless node_modules already matches (scripts/test.sh
# installs them first; `npm ls` fails on a missing, extra or other version).
(cd tests/web && { npm ls --all >/dev/null 2>&1 || npm ci --no-audit --no-fund; })

port=${PHONG_LAB_WEB_PORT:-8765}
python3 -m http.server --bind 127.0.0.1 "$port" --directory "$dist" >/dev/null 2>&1 &
server=$!
trap 'kill $server 2>/dev/null || true' EXIT
for _ in $(seq 50); do
  curl -fs "http://127.0.0.1:$port/" >/dev/null 2>&1 && break
  sleep 0.1
done
node tests/web/test.mjs "http://127.0.0.1:$port" "$native"
