#!/usr/bin/env bash
# Every test, from a fresh Debian machine: installs what the tests need
# (skipping what is already there), then runs `cargo test` and the browser
# test (tests/web/run.sh), and prints each step's time at the end.
# Run `scripts/test.sh --help` for the details.
set -euo pipefail
cd "$(dirname "$0")/.."

usage() {
  cat <<'EOF'
Usage: scripts/test.sh [--setup-only]

Installs what the tests need, skipping what is already there, then runs
`cargo test` and `tests/web/run.sh` (the browser test). Prints the tools'
versions at the start and each step's time at the end.

What it installs or checks:
  apt (only as root; otherwise it prints the `sudo apt-get install -y ...`
  line to run and stops): mesa-vulkan-drivers (lavapipe: Vulkan on the CPU,
  which the tests render on), chromium, nodejs and npm, python3, curl, and
  gcc where there is no C linker;
  rustup where there is none (from
  https://static.rust-lang.org/rustup/rustup-init.sh), then the toolchain,
  components and targets that rust-toolchain.toml names;
  wasm-bindgen-cli at the version of wasm-bindgen in Cargo.lock (cargo
  install, about 2.5 min);
  the browser test's npm packages (npm ci in tests/web, from its
  package-lock.json).

Options:
  --setup-only   install and check only; run no test (CI calls this first)
  -h, --help     this text

Environment:
  PHONG_LAB_MODELS   passed through to the tests (the real glTF models that
                     tests/it/gltf.rs loads; unset, those checks skip)
  XDG_RUNTIME_DIR    set to a private temporary folder when unset (Mesa
                     warns otherwise)
  CHROMIUM           the browser the browser test drives (default
                     /usr/bin/chromium)
EOF
}

setup_only=0
for arg in "$@"; do
  case $arg in
    --setup-only) setup_only=1 ;;
    -h | --help) usage; exit 0 ;;
    *) echo "scripts/test.sh: unknown argument '$arg'" >&2; usage >&2; exit 2 ;;
  esac
done

# ---- timing: each step's time, printed at exit (also when a step fails) ----

steps_title="scripts/test.sh: step times"
# shellcheck source=scripts/steps.sh
. scripts/steps.sh
tmp_runtime_dir=""
remove_runtime_dir() {
  if [ -n "$tmp_runtime_dir" ]; then
    rm -rf "$tmp_runtime_dir"
  fi
}
steps_on_exit_hooks+=(remove_runtime_dir)

# ---- versions ----

print_versions() {
  local v
  echo "versions:"
  v=$(rustc --version 2>/dev/null) || v="missing"
  echo "  rustc        $v"
  v=$(cargo --version 2>/dev/null) || v="missing"
  echo "  cargo        $v"
  v=$(node --version 2>/dev/null) || v="missing"
  echo "  node         $v"
  v=$(npm --version 2>/dev/null) || v="missing"
  echo "  npm          $v"
  # Debian's launcher script prints a harmless shell error on stderr.
  v=$("${CHROMIUM:-/usr/bin/chromium}" --version 2>/dev/null) || v="missing"
  echo "  chromium     $v"
  v=$(python3 --version 2>/dev/null) || v="missing"
  echo "  python3      $v"
  v=$(wasm-bindgen --version 2>/dev/null) || v="missing"
  echo "  wasm-bindgen $v (Cargo.lock: $wbg_version)"
  v=$(dpkg-query -W -f '${Version}' mesa-vulkan-drivers 2>/dev/null) || v=""
  echo "  lavapipe     mesa-vulkan-drivers ${v:-missing}"
}

# ---- setup steps ----

have() { command -v "$1" >/dev/null 2>&1; }

deb_installed() {
  [ "$(dpkg-query -W -f '${db:Status-Status}' "$1" 2>/dev/null)" = installed ]
}

setup_apt() {
  local need=()
  # lavapipe: Vulkan on the CPU, which the native tests render on.
  deb_installed mesa-vulkan-drivers || need+=(mesa-vulkan-drivers)
  # The browser test: Chromium (tests/web/test.mjs runs $CHROMIUM or
  # /usr/bin/chromium), driven by Playwright from node.
  if [ -n "${CHROMIUM:-}" ]; then
    [ -x "$CHROMIUM" ] || { echo "CHROMIUM=$CHROMIUM is not an executable" >&2; return 1; }
  else
    [ -x /usr/bin/chromium ] || need+=(chromium)
  fi
  have node || need+=(nodejs)
  have npm || need+=(npm)
  # Serves the page to the browser test.
  have python3 || need+=(python3)
  # The browser test waits for the server with it; rustup's installer needs it.
  have curl || need+=(curl)
  # rustc links with the system's C compiler driver.
  have cc || need+=(gcc libc6-dev)
  if [ ${#need[@]} -eq 0 ]; then
    note="present"
    echo "apt packages: all present"
    return
  fi
  if [ "$(id -u)" -ne 0 ]; then
    echo "missing Debian packages: ${need[*]}. Install them with:" >&2
    echo "  sudo apt-get install -y ${need[*]}" >&2
    echo "then run scripts/test.sh again." >&2
    return 1
  fi
  echo "installing (apt-get): ${need[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq "${need[@]}" >/dev/null
  note="installed ${need[*]}"
}

# The single-line array `KEY = ["a", "b"]` of rust-toolchain.toml, as words.
toolchain_list() {
  sed -n "s/^[[:space:]]*$1[[:space:]]*=[[:space:]]*\[\(.*\)\].*/\1/p" rust-toolchain.toml | tr -d '" ' | tr ',' ' '
}

setup_rust() {
  local cargo_bin="${CARGO_HOME:-$HOME/.cargo}/bin"
  local did=()
  if ! have rustup && [ -x "$cargo_bin/rustup" ]; then
    export PATH="$cargo_bin:$PATH"
  fi
  if ! have rustup; then
    echo "installing rustup (https://static.rust-lang.org/rustup/rustup-init.sh) into $cargo_bin"
    curl --proto '=https' --tlsv1.2 -sSf https://static.rust-lang.org/rustup/rustup-init.sh |
      sh -s -- -y --no-modify-path --profile minimal --default-toolchain none
    export PATH="$cargo_bin:$PATH"
    echo "note: rustup is in $cargo_bin; put it on your PATH to run cargo yourself (. \"${CARGO_HOME:-\$HOME/.cargo}/env\")"
    did+=(rustup)
  fi
  # rust-toolchain.toml names the toolchain; `rustup toolchain install` with
  # no name installs it with the components and targets listed there.
  if ! RUSTUP_AUTO_INSTALL=0 rustup show active-toolchain >/dev/null 2>&1; then
    echo "installing the Rust toolchain that rust-toolchain.toml names"
    rustup toolchain install
    did+=(toolchain)
  fi
  local c t missing_c=() missing_t=()
  local components targets
  components=$(rustup component list --installed)
  targets=$(rustup target list --installed)
  for c in $(toolchain_list components); do
    grep -Eq "^$c(-[a-z0-9_]+-[a-z0-9_]+-[a-z0-9_-]+)?\$" <<<"$components" || missing_c+=("$c")
  done
  for t in $(toolchain_list targets); do
    grep -qx "$t" <<<"$targets" || missing_t+=("$t")
  done
  if [ ${#missing_c[@]} -gt 0 ]; then
    echo "installing Rust components: ${missing_c[*]}"
    rustup component add "${missing_c[@]}"
    did+=("${missing_c[@]}")
  fi
  if [ ${#missing_t[@]} -gt 0 ]; then
    echo "installing Rust targets: ${missing_t[*]}"
    rustup target add "${missing_t[@]}"
    did+=("${missing_t[@]}")
  fi
  echo "Rust: $(rustup show active-toolchain)"
  if [ ${#did[@]} -eq 0 ]; then
    note="present"
  else
    note="installed ${did[*]}"
  fi
}

# wasm-bindgen-cli must match the wasm-bindgen in Cargo.lock.
wbg_version=$(grep -A1 '^name = "wasm-bindgen"$' Cargo.lock | sed -n 's/^version = "\(.*\)"/\1/p' || true)

setup_wasm_bindgen() {
  [ -n "$wbg_version" ] || { echo "no wasm-bindgen in Cargo.lock" >&2; return 1; }
  if [ "$(wasm-bindgen --version 2>/dev/null)" = "wasm-bindgen $wbg_version" ]; then
    note="present"
    echo "wasm-bindgen-cli $wbg_version: present"
    return
  fi
  echo "installing wasm-bindgen-cli $wbg_version with cargo install (about 2.5 min)"
  # No --locked: with it, the install fails to resolve webpki-roots.
  cargo install -q wasm-bindgen-cli --version "$wbg_version"
  local got
  got=$(wasm-bindgen --version 2>/dev/null) || got="none on PATH"
  if [ "$got" != "wasm-bindgen $wbg_version" ]; then
    echo "after cargo install, wasm-bindgen on PATH is '$got' ($(command -v wasm-bindgen || true)), not $wbg_version:" >&2
    echo "put ${CARGO_HOME:-$HOME/.cargo}/bin first on PATH" >&2
    return 1
  fi
  note="installed $wbg_version"
}

setup_npm() {
  # `npm ls` fails when a package is missing, extra or of another version.
  if (cd tests/web && npm ls --all >/dev/null 2>&1); then
    note="present"
    echo "npm packages (tests/web): current"
    return
  fi
  echo "installing npm packages in tests/web (npm ci, from package-lock.json)"
  (cd tests/web && npm ci --no-audit --no-fund)
  note="installed"
}

# ---- run ----

print_versions
if [ -n "${PHONG_LAB_MODELS:-}" ]; then
  echo "PHONG_LAB_MODELS=$PHONG_LAB_MODELS"
else
  echo "PHONG_LAB_MODELS unset: the real-model glTF checks will skip"
fi
echo

step "apt packages" setup_apt
step "Rust toolchain" setup_rust
step "wasm-bindgen-cli" setup_wasm_bindgen
step "npm packages" setup_npm

installed_any=0
for r in "${step_results[@]}"; do
  [ "$r" = present ] || installed_any=1
done
if [ $installed_any -eq 1 ]; then
  echo
  print_versions
fi

if [ $setup_only -eq 1 ]; then
  exit 0
fi

# Mesa warns when XDG_RUNTIME_DIR is unset; give it a private one.
if [ -z "${XDG_RUNTIME_DIR:-}" ]; then
  tmp_runtime_dir=$(mktemp -d)
  chmod 700 "$tmp_runtime_dir"
  export XDG_RUNTIME_DIR="$tmp_runtime_dir"
fi

echo
step "cargo test" cargo test
step "tests/web/run.sh" tests/web/run.sh
