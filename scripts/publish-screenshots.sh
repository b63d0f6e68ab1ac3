#!/usr/bin/env bash
# Copies the README's robot pictures, which the browser tests take into the ignored
# target/screenshots/ (tests/e2e/browser.mjs, robotScreenshot), to the committed docs/screenshots/.
# Run the browser tests first; then review and commit docs/screenshots/.
set -euo pipefail
cd "$(dirname "$0")/.."
shopt -s nullglob
shots=(target/screenshots/*.png)
if [ ${#shots[@]} -eq 0 ]; then
  echo "publish-screenshots: no target/screenshots/*.png: run the browser tests first" >&2
  echo "  (node --test --test-concurrency=1 tests/e2e/)" >&2
  exit 1
fi
mkdir -p docs/screenshots
for shot in "${shots[@]}"; do
  cp "$shot" docs/screenshots/
  echo "publish-screenshots: docs/screenshots/$(basename "$shot")"
done
