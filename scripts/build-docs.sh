#!/usr/bin/env bash
# Builds the three API references into site/docs/ (scripts/build-site.sh runs it; every link in
# them is checked by scripts/check-links.mjs, which tests/e2e/site.test.mjs runs on the site):
#   docs/index.html  the page linking the three (docs/index.html, copied)
#   docs/js/         TypeDoc of the npm package's declarations: pkg/snakelab.d.ts (the classes,
#                    every config field with its @default) and pkg/element.d.ts (the element and
#                    its events, from www/events.js); typedoc.json says how
#   docs/rust/       rustdoc of the crate, default features (cargo doc --no-deps; warnings are
#                    errors, as in the test command)
#   docs/python/     pdoc of the Python package, imported from .venv-py after `maturin develop`
# Needs pkg/ (scripts/build-pkg.sh; not rebuilt here), npm's devDependencies (scripts/setup.sh)
# and .venv-py with pdoc (scripts/setup.sh python).
#   scripts/build-docs.sh [out]    out defaults to site/docs
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-site/docs}
section() { echo "build-docs: [${SECONDS}s] $*"; }

for file in pkg/snakelab.d.ts pkg/element.d.ts pkg/www/events.d.ts; do
  if [ ! -f "$file" ]; then
    echo "build-docs: no $file: run scripts/build-pkg.sh first" >&2
    exit 1
  fi
done
if [ ! -x .venv-py/bin/pdoc ] || [ ! -x .venv-py/bin/maturin ]; then
  echo "build-docs: no pdoc or maturin in .venv-py: run scripts/setup.sh python first" >&2
  exit 1
fi

rm -rf "$out"
mkdir -p "$out"
cp docs/index.html "$out"/index.html

section "TypeDoc: the npm package's .d.ts into $out/js"
# typedoc.json sets the entry points and makes a warning (an unresolved {@link}, say) an error.
node_modules/.bin/typedoc --logLevel Warn --out "$out"/js

section "rustdoc: the crate into $out/rust"
# The test command's habits section documents with the bench feature; the reference is of the
# crate as published (default features), so cargo documents it again here (about 6 s of CPU).
RUSTDOCFLAGS="-D warnings" cargo doc --quiet --no-deps
doc="${CARGO_TARGET_DIR:-target}"/doc
mkdir -p "$out"/rust/src
# The crate's pages and rustdoc's shared files; not the pages of other crates a `cargo doc`
# without --no-deps may have left in the same folder (they are not part of this reference).
for item in snakelab static.files search.index search-index.js crates.js src-files.js help.html settings.html trait.impl type.impl; do
  if [ -e "$doc/$item" ]; then cp -r "$doc/$item" "$out"/rust/; fi
done
cp -r "$doc"/src/snakelab "$out"/rust/src/
# rustdoc's help and settings pages link to the folder's index.html, which it writes only for
# a workspace of several crates: point it at the crate's.
cat > "$out"/rust/index.html <<'HTML'
<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>snakelab: the Rust crate</title>
<meta http-equiv="refresh" content="0; url=snakelab/index.html"></head>
<body><p>The crate's reference: <a href="snakelab/index.html">snakelab</a>.</p></body></html>
HTML

section "pdoc: the Python package into $out/python"
# pdoc imports the package, so the extension module must be built from this source first (a
# no-op build when the test command's Python section or an earlier run made it).
(cd python && VIRTUAL_ENV="$PWD/../.venv-py" ../.venv-py/bin/maturin develop --quiet --profile learning)
# The package and each public module (the package's __all__ keeps pdoc from walking them itself;
# snakelab.experiment and snakelab.codesign hold the Ray drivers).
modules=(snakelab)
for file in python/snakelab/[!_]*.py; do modules+=("snakelab.$(basename "$file" .py)"); done
.venv-py/bin/pdoc --docformat restructuredtext --footer-text "snakelab $(scripts/version.sh)" \
  --output-directory "$out"/python "${modules[@]}"
section "built $out/ ($(du -sk "$out" | cut -f1) KiB, $(find "$out" -name '*.html' | wc -l) pages)"
