#!/usr/bin/env bash
# Builds the wasm package and serves the demo on http://localhost:${PORT:-8080}/
# (HOST=0.0.0.0 scripts/serve.sh: on every interface, for the other machines on the LAN).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build-pkg.sh
exec node scripts/serve.mjs "${PORT:-8080}"
