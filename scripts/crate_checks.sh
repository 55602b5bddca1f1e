#!/usr/bin/env bash
# The crate as others use it (.ci/run runs this): the library without the
# program, each feature alone, the docs, the examples, the package, and the
# desktop targets beside Linux. Each check prints what it proves.
set -euo pipefail
cd "$(dirname "$0")/.."

say() { printf '\n== %s\n' "$*"; }

say "the library alone: cargo build --lib --no-default-features"
cargo build --lib --no-default-features
# egui_kittest, a dev-dependency, brings eframe into any `cargo test`, so
# the proof is the library's own normal dependency tree.
tree=$(cargo tree -e normal --no-default-features --prefix none --format '{p}')
for crate in eframe egui egui_plot clap rfd notify plotters indicatif anyhow rspirv env_logger; do
  if grep -qE "^$crate v" <<<"$tree"; then
    echo "the library without default features depends on $crate:" >&2
    cargo tree -e normal --no-default-features -i "$crate" >&2
    exit 1
  fi
done
echo "no eframe, egui, egui_plot, clap, rfd, notify, plotters, indicatif, anyhow, rspirv or env_logger in its tree"

for feature in bench viewer cli; do
  say "feature $feature alone: cargo check --lib --no-default-features --features $feature"
  cargo check --lib --no-default-features --features "$feature"
done

say "the docs, warnings denied: cargo doc --no-deps"
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --lib

say "the examples: cargo build --examples"
cargo build --examples

say "the package: no test data, nothing over 1 MiB, and it builds"
list=$(cargo package --list --allow-dirty)
if grep -qE '^(tests|fuzz|docs/bench)/' <<<"$list"; then
  echo "the package holds test data:" >&2
  grep -E '^(tests|fuzz|docs/bench)/' <<<"$list" >&2
  exit 1
fi
while read -r f; do
  [ -f "$f" ] && [ "$(stat -c %s "$f")" -gt 1048576 ] && { echo "packaged file over 1 MiB: $f" >&2; exit 1; }
done <<<"$list"
echo "$(wc -l <<<"$list") files, none from tests/, fuzz/ or docs/bench/, none over 1 MiB"
cargo package --allow-dirty

say "Windows and macOS, default features: cargo check (not linked: no linker for them here)"
for target in x86_64-pc-windows-msvc aarch64-apple-darwin; do
  cargo check --target "$target" --bin phong-lab
done
