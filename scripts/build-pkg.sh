#!/usr/bin/env bash
# Builds the npm package into pkg/ (ES module + .d.ts + package.json) and vendors the page's
# chart library into www/vendor/. Needs scripts/setup.sh first.
#   SNAKELAB_FEATURES=bench scripts/build-pkg.sh   builds with those cargo features into
#   pkg-bench/ instead (features joined by '-'), so pkg/ never carries the benchmark handles.
set -euo pipefail
cd "$(dirname "$0")/.."

features=${SNAKELAB_FEATURES:-}
pkg=pkg${features:+-${features//,/-}}
# `cargo rustc --crate-type cdylib` so LTO applies: cargo ignores `lto` for a crate that is
# both cdylib and rlib (cargo issue 9672). The flags are .cargo/config.toml's (simd128) and two
# path remappings: the source paths panic locations carry become `crates/...` and `snakelab/...`
# instead of this machine's (/root/.cargo/registry/src/index.crates.io-<hash>/...), so the
# package's bits do not depend on where it was built, and it is smaller by those strings. The
# `wasm` profile is release with the physics crates optimised for size (Cargo.toml says why).
simd=$(sed -n 's/^rustflags = \["-C", "target-feature=\(.*\)"\]$/\1/p' .cargo/config.toml)
if [ "$simd" != "+simd128" ]; then
  echo "build-pkg: could not read the wasm target-feature from .cargo/config.toml" >&2
  exit 1
fi
CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS="-C target-feature=$simd \
--remap-path-prefix=${CARGO_HOME:-$HOME/.cargo}/registry/src=crates --remap-path-prefix=$PWD=snakelab" \
  cargo rustc --quiet --lib --profile wasm --target wasm32-unknown-unknown --crate-type cdylib \
  ${features:+--features "$features"}
rm -rf "$pkg"
# Without the name section (function names for stack traces: 0.2-0.4 MB, BENCHMARKS.md "Package
# size") and the producers section; a trap still names its kind ("unreachable").
wasm-bindgen --target web --remove-name-section --remove-producers-section \
  --out-dir "$pkg" --out-name snakelab "${CARGO_TARGET_DIR:-target}"/wasm32-unknown-unknown/wasm/snakelab.wasm
# The TypeScript of every type crossing the boundary, from the Rust types themselves (specta,
# behind the `ts` feature so neither the wasm build nor the tests compile it): the classes'
# `unchecked_*_type` names and the facades' declarations refer to these.
cargo run --quiet --features ts --example typescript >> "$pkg"/snakelab.d.ts
wasm_opt=node_modules/.bin/wasm-opt
if [ ! -x "$wasm_opt" ]; then
  echo "build-pkg: no $wasm_opt: run scripts/setup.sh (npm ci installs binaryen)" >&2
  exit 1
fi
# npm's binaryen (a devDependency; Debian's 108 does not know the features rustc now emits and
# breaks the module) at -O3, for speed as the crate is built: it takes the package under its
# 1.3 MB gzipped limit below (-O3 1,286,183 vs 1,307,207 bytes without it, measured 2026-12-24;
# -Oz gains only 1.4 KB more) in about 2 minutes here. No --fast-math: the floats must keep
# their bits (the wasm goldens in tests/node run on this output).
"$wasm_opt" -O3 --enable-simd --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext \
  --enable-mutable-globals --enable-reference-types --enable-multivalue \
  -o "$pkg/snakelab_bg.wasm" "$pkg/snakelab_bg.wasm"

# The <snake-lab> element's files (not the demo pages) into the package's www/. There the wasm
# glue is one folder up, not in ../pkg/: www/wasm.js, the one module that says where it is, is
# rewritten to match.
copy_element() {
  local dest=$1/www
  mkdir -p "$dest"
  cp -r www/*.js www/style.css www/tasks www/runs www/vendor "$dest"/
  sed -i "s#'\.\./pkg/#'../#g" "$dest"/wasm.js
  if grep -q "'\.\./pkg/" "$dest"/wasm.js || ! grep -q "from '\.\./snakelab\.js'" "$dest"/wasm.js; then
    echo "build-pkg: could not point $dest/wasm.js at the package's snakelab.js" >&2
    exit 1
  fi
}

# The one version (Cargo.toml's [workspace.package], as cargo reads it).
VERSION=$(scripts/version.sh)
REPO=$(sed -n 's/^repository = "\(.*\)"/\1/p' Cargo.toml | head -1)
cat > "$pkg"/package.json <<JSON
{
  "name": "snakelab",
  "version": "$VERSION",
  "description": "Snake-like robots that learn to move by reinforcement learning, in WebAssembly.",
  "keywords": ["reinforcement-learning", "robotics", "snake-robot", "q-learning", "dqn", "sac", "webassembly", "wasm", "custom-element", "education"],
  "license": "MIT OR Apache-2.0",
  "repository": { "type": "git", "url": "git+$REPO.git" },
  "homepage": "$REPO#readme",
  "bugs": { "url": "$REPO/issues" },
  "engines": { "node": ">=20" },
  "type": "module",
  "module": "./snakelab.js",
  "types": "./snakelab.d.ts",
  "exports": {
    ".": {
      "types": "./snakelab.d.ts",
      "node": "./node.js",
      "default": "./snakelab.js"
    },
    "./element": {
      "types": "./element.d.ts",
      "default": "./element.js"
    },
    "./snakelab_bg.wasm": {
      "types": "./snakelab_bg.wasm.d.ts",
      "default": "./snakelab_bg.wasm"
    },
    "./package.json": "./package.json"
  },
  "files": ["snakelab.js", "snakelab.d.ts", "snakelab_bg.wasm", "snakelab_bg.wasm.d.ts", "node.js", "node.d.ts",
            "element.js", "element.d.ts", "www/", "README.md", "LICENSE-MIT", "LICENSE-APACHE"],
  "sideEffects": ["./node.js", "./element.js", "./www/snake-lab.js"]
}
JSON
# Node has no fetch for file URLs: instantiate from the bytes, synchronously, at import time.
# The default export still works, so `await init()` is harmless in both worlds.
cat > "$pkg"/node.js <<'JS'
import { readFileSync } from 'node:fs';
import init, { initSync } from './snakelab.js';

initSync({ module: readFileSync(new URL('./snakelab_bg.wasm', import.meta.url)) });

export * from './snakelab.js';
export default init;
JS
cat > "$pkg"/node.d.ts <<'TS'
export * from './snakelab.js';
export { default } from './snakelab.js';
TS
cp npm/README.md npm/element.js npm/element.d.ts LICENSE-MIT LICENSE-APACHE "$pkg"/

mkdir -p www/vendor
cp node_modules/uplot/dist/uPlot.esm.js node_modules/uplot/dist/uPlot.min.css www/vendor/
copy_element "$pkg"
# The events' detail types for element.d.ts, declared from the JSDoc of www/events.js (the one
# place they are written down).
node_modules/.bin/tsc --allowJs --declaration --emitDeclarationOnly --skipLibCheck --lib ESNext,DOM \
  --target ES2022 --module ES2022 --moduleResolution bundler --outDir "$pkg"/www www/events.js
wasm_bytes=$(wc -c < "$pkg"/snakelab_bg.wasm)
gzipped=$(gzip -9 < "$pkg"/snakelab_bg.wasm | wc -c)
echo "built $pkg/ (wasm $wasm_bytes bytes, $gzipped gzipped) and www/vendor/"
# The default package's size limit, decided: built for speed (opt-level 3), at most 1.3 MB
# gzipped (BENCHMARKS.md "Package size"). Fails the build, so every test path (scripts/test.sh
# runs this first) stops when a change crosses it. The benchmark package carries extra handles
# and is not shipped, so it is not held to it.
max_gzipped=1300000
if [ -z "$features" ] && [ "$gzipped" -gt "$max_gzipped" ]; then
  echo "build-pkg: $pkg/snakelab_bg.wasm is $gzipped bytes gzipped (gzip -9), over the limit of $max_gzipped" >&2
  exit 1
fi
