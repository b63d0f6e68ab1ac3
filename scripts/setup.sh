#!/usr/bin/env bash
# Installs what building and testing need on a fresh machine of this kind; each step is skipped
# when its tool is already there, so running it again costs seconds.
#   scripts/setup.sh          C/C++ compilers, wasm target, wasm-bindgen CLI, npm packages,
#                             onnxruntime venv
#   scripts/setup.sh browser  ...and Debian's chromium + chromium-driver for the browser tests,
#                             and shellcheck (what scripts/test.sh needs beyond building)
#   scripts/setup.sh python   ...and .venv-py, the Python package's venv (python/requirements.txt)
set -euo pipefail
cd "$(dirname "$0")/.."

# A C and a C++ compiler: rustc links with `cc` (the cargo install below too), and the C export
# tests (tests/export_c.rs, tests/maze_export.rs) compile the headers with `cc` and `c++` (they
# fail without them; SNAKELAB_SKIP_CC=1 skips them on purpose).
if ! command -v cc >/dev/null || ! command -v c++ >/dev/null; then
  echo "setup: installing Debian build-essential and g++"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq build-essential g++ >/dev/null
fi

# The CLI must be the exact version of the wasm-bindgen crate (Cargo.toml pins it with `=`).
WASM_BINDGEN_VERSION=$(sed -n 's/^wasm-bindgen = "=\(.*\)"/\1/p' Cargo.toml)

if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  rustup target add wasm32-unknown-unknown
fi

# rustfmt and clippy come with rustup's default profile; add them where a minimal one left them out.
for component in rustfmt clippy; do
  if ! cargo "${component/rustfmt/fmt}" --version >/dev/null 2>&1; then
    rustup component add "$component"
  fi
done

if [ "$(wasm-bindgen --version 2>/dev/null | awk '{print $2}')" != "$WASM_BINDGEN_VERSION" ]; then
  # Without --locked: with it, a pinned dependency is missing from the index (BUILD-NOTES).
  echo "setup: installing wasm-bindgen-cli $WASM_BINDGEN_VERSION (takes 6-11 minutes on 2 cores)"
  cargo install wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION"
fi

# Every devDependency (binaryen is npm's wasm-opt, which scripts/build-pkg.sh runs on every package):
# npm ci again whenever package-lock.json is newer than the install it made.
if [ ! -f node_modules/.package-lock.json ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  npm ci --no-audit --no-fund
fi

# onnxruntime in a cached venv, for the ONNX export check in scripts/test.sh.
scripts/onnx-venv.sh >/dev/null

if [ "${1:-}" = browser ]; then
  if [ ! -x /usr/bin/chromium ] || [ ! -x /usr/bin/chromedriver ]; then
    echo "setup: installing Debian chromium and chromium-driver"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium chromium-driver >/dev/null
  fi
  # Debian's shellcheck, which the test command runs on every shell script (actionlint is npm's).
  if ! command -v shellcheck >/dev/null; then
    echo "setup: installing Debian shellcheck"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq shellcheck >/dev/null
  fi
fi

# The Python package's venv, pinned by python/requirements.txt (maturin, gymnasium, ray, numpy,
# pytest; about 1 minute with pip's cache, several without). Rebuilt only when the pins change.
if [[ " $* " == *" python "* ]] && ! cmp -s python/requirements.txt .venv-py/requirements.txt; then
  echo "setup: creating .venv-py from python/requirements.txt"
  rm -rf .venv-py
  python3 -m venv .venv-py
  .venv-py/bin/pip install --quiet --disable-pip-version-check -r python/requirements.txt
  cp python/requirements.txt .venv-py/requirements.txt
fi
