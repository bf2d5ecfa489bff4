#!/usr/bin/env bash
# The demo: installs what is missing (scripts/setup.sh), builds the npm package into pkg/
# (scripts/build.sh), then serves the demo page at http://127.0.0.1:8080/ until stopped.
#
# Usage: bash scripts/demo.sh            (PORT=8081 bash scripts/demo.sh for another port)
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

bash "$ROOT/scripts/setup.sh"
bash "$ROOT/scripts/build.sh"
exec node "$ROOT/www/dev-server.mjs" --port "${PORT:-8080}"
