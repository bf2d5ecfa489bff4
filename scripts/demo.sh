#!/usr/bin/env bash
# The demo: installs what is missing (scripts/setup.sh), builds the npm package into pkg/
# (scripts/build.sh), then serves the demo map at http://127.0.0.1:8080/ until stopped: the
# potential field of the bundled Lafayette, Indiana restrictions over an OpenStreetMap base map,
# with the LAR-backend API (/locs, /adds, /test) served by the same dev server (www/README.md).
#
# Usage: bash scripts/demo.sh
#   PORT=8081 bash scripts/demo.sh                  another port
#   RGEOFIELD_TILES=none bash scripts/demo.sh       no base map (offline machines)
#   RGEOFIELD_TILES='http://127.0.0.1:9000/{z}/{x}/{y}.png' bash scripts/demo.sh   other tiles
# The page's query string overrides these (e.g. http://127.0.0.1:8080/?tiles=none).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

# Only what the demo needs: the test tools (Chromium, the OGC server for the e2e) are the tests'.
bash "$ROOT/scripts/setup.sh" wasm-target wasm-bindgen node-modules
bash "$ROOT/scripts/build.sh"
exec node "$ROOT/www/dev-server.mjs" --port "${PORT:-8080}"
