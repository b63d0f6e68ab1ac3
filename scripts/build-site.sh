#!/usr/bin/env bash
# Builds the static site into site/ and site.zip: the demo page, every embed page, the element
# (www/ with its vendored chart library), the wasm package's JS and wasm, and under docs/ the API
# references for JS/TS, Rust and Python (scripts/build-docs.sh, which needs .venv-py: run
# scripts/setup.sh python once). Every URL in it is
# relative, so the folder works as it is from any path of any static server with no special
# headers (a course's file area, `python3 -m http.server`, GitHub Pages). Builds pkg/ first when
# it is missing (scripts/build-pkg.sh; run that yourself after changing Rust).
#   scripts/build-site.sh    then e.g.  python3 -m http.server -d site   or upload site.zip
set -euo pipefail
cd "$(dirname "$0")/.."

if [ ! -f pkg/snakelab_bg.wasm ] || [ ! -f pkg/element.d.ts ] || [ ! -f www/vendor/uPlot.esm.js ]; then scripts/build-pkg.sh; fi

rm -rf site site.zip
mkdir -p site/www site/pkg
cp index.html site/
cp www/*.html www/*.js www/style.css site/www/
cp -r www/tasks www/runs www/vendor www/agents site/www/
cp pkg/snakelab.js pkg/snakelab_bg.wasm site/pkg/
cp LICENSE-MIT LICENSE-APACHE site/
# GitHub Pages serves the folder as it is (no Jekyll pass over it).
touch site/.nojekyll
scripts/build-docs.sh site/docs

# Nothing may point outside the folder or at the site's root: no absolute paths in src/href,
# no import from a path starting with '/'.
if grep -rnE "(src|href)=\"/|from '/|import\('/" site --include=*.html --include=*.js; then
  echo "build-site: the lines above use a root-relative URL; the site must work from any sub-path" >&2
  exit 1
fi

if command -v zip >/dev/null; then
  zip -qr site.zip site
else
  python3 -c "import shutil; shutil.make_archive('site', 'zip', '.', 'site')"
fi
echo "built site/ ($(du -sk site | cut -f1) KiB, $(find site -type f | wc -l) files) and site.zip ($(du -k site.zip | cut -f1) KiB)"
