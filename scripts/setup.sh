#!/usr/bin/env bash
# Installs what building and testing rgeofield needs, on a fresh Debian 12 machine or an
# already set-up one (every step checks first and does nothing when it is done):
#
#   - the wasm32-unknown-unknown Rust target;
#   - wasm-bindgen-cli at exactly the version of `wasm-bindgen` in Cargo.lock;
#   - Chromium and chromedriver from Debian (for the browser tests), when missing;
#   - www/node_modules from www/package-lock.json (binaryen's wasm-opt, playwright-core, leaflet);
#   - pygeoapi (PYGEOAPI_VERSION) in a Python virtual environment, target/pygeoapi-venv: the OGC
#     API – Features server that tests/e2e/ogc.test.mjs starts on loopback (Python >= 3.10).
#
# Quiet when nothing is missing (one line per install otherwise); on failure it says which step
# failed and why. Usage: bash scripts/setup.sh
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
LOG_DIR="$ROOT/target/setup-logs"
export PATH="$HOME/.cargo/bin:$PATH"

die() {
  echo "setup.sh: $*" >&2
  exit 1
}

# run_logged NAME CMD...: runs CMD with its output in $LOG_DIR/NAME.log; on failure shows the
# end of the log.
run_logged() {
  local name="$1"
  shift
  mkdir -p "$LOG_DIR"
  local log="$LOG_DIR/$name.log"
  if ! "$@" >"$log" 2>&1; then
    echo "setup.sh: '$*' failed; the last lines of $log:" >&2
    tail -n 30 "$log" >&2
    return 1
  fi
}

# The version of a package in Cargo.lock (the `version = ` line after `name = "NAME"`).
locked_version() {
  awk -v name="$1" '
    $0 == "name = \"" name "\"" { found = 1; next }
    found && /^version = / { gsub(/^version = "|"$/, ""); print; exit }
  ' "$ROOT/Cargo.lock"
}

setup_wasm_target() {
  command -v rustup >/dev/null || die "rustup is not installed (needed for the wasm32 target)"
  if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
    run_logged rustup-target rustup target add wasm32-unknown-unknown ||
      die "cannot add the wasm32-unknown-unknown target"
  fi
}

setup_wasm_bindgen() {
  local want have
  want="$(locked_version wasm-bindgen)"
  [[ -n "$want" ]] || die "no wasm-bindgen in Cargo.lock (run 'cargo generate-lockfile' first?)"
  have="$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)"
  if [[ "$have" == "$want" ]] && command -v wasm-bindgen-test-runner >/dev/null; then
    return
  fi
  # --locked is tried first; for some releases (0.2.130) its lockfile pins a crate version that
  # the registry no longer has, and the unlocked install works.
  # Its log is kept, but a failure is expected and not shown.
  mkdir -p "$LOG_DIR"
  echo "setup.sh: installing wasm-bindgen-cli $want (a few minutes)" >&2
  if ! cargo install --locked --force wasm-bindgen-cli --version "=$want" \
    >"$LOG_DIR/wasm-bindgen-cli-locked.log" 2>&1; then
    run_logged wasm-bindgen-cli cargo install --force wasm-bindgen-cli --version "=$want" ||
      die "cannot install wasm-bindgen-cli $want (with --locked: see $LOG_DIR/wasm-bindgen-cli-locked.log)"
  fi
  have="$(wasm-bindgen --version | awk '{print $2}')"
  [[ "$have" == "$want" ]] || die "installed wasm-bindgen $have, but Cargo.lock has $want"
}

setup_chromium() {
  if [[ -x /usr/bin/chromium && -x /usr/bin/chromedriver ]]; then
    return
  fi
  [[ "$(id -u)" == 0 ]] || die "Chromium is missing and installing it needs root (apt-get)"
  export DEBIAN_FRONTEND=noninteractive
  echo "setup.sh: installing chromium and chromium-driver from Debian" >&2
  run_logged apt-update apt-get update || die "apt-get update failed"
  run_logged apt-chromium apt-get install -y --no-install-recommends chromium chromium-driver ||
    die "cannot install chromium and chromium-driver"
}

setup_node_modules() {
  command -v npm >/dev/null || die "npm is not installed (Node.js >= 20 is needed)"
  local www="$ROOT/www"
  [[ -f "$www/package-lock.json" ]] || die "www/package-lock.json is missing"
  # npm ci wipes and reinstalls node_modules; skip it while the installed tree matches the lock
  # (npm writes node_modules/.package-lock.json after each install).
  local stamp="$www/node_modules/.package-lock.json"
  if [[ -f "$stamp" && "$stamp" -nt "$www/package-lock.json" && -x "$www/node_modules/.bin/wasm-opt" ]]; then
    return
  fi
  (cd "$www" && run_logged npm-ci npm ci --no-audit --no-fund) || die "npm ci in www/ failed"
}

# The pygeoapi the OGC e2e test serves with, and flask-cors (its optional CORS support: the page
# fetches from another loopback port); their other dependencies are resolved by pip.
PYGEOAPI_VERSION=0.21.0
FLASK_CORS_VERSION=6.0.5

setup_pygeoapi() {
  local venv="$ROOT/target/pygeoapi-venv"
  if [[ -x "$venv/bin/pygeoapi" ]] &&
    [[ "$("$venv/bin/python" -c 'import importlib.metadata as m; print(m.version("pygeoapi"), m.version("flask-cors"))' 2>/dev/null)" == "$PYGEOAPI_VERSION $FLASK_CORS_VERSION" ]]; then
    return
  fi
  command -v python3 >/dev/null || die "python3 is not installed (pygeoapi needs Python >= 3.10)"
  python3 -c 'import sys; sys.exit(sys.version_info < (3, 10))' || die "pygeoapi needs Python >= 3.10, found $(python3 --version)"
  echo "setup.sh: installing pygeoapi $PYGEOAPI_VERSION into target/pygeoapi-venv (a few minutes)" >&2
  run_logged pygeoapi-venv python3 -m venv "$venv" || die "cannot make the virtual environment $venv (python3-venv missing?)"
  run_logged pygeoapi-pip "$venv/bin/python" -m pip install --disable-pip-version-check \
    "pygeoapi==$PYGEOAPI_VERSION" "flask-cors==$FLASK_CORS_VERSION" ||
    die "cannot install pygeoapi $PYGEOAPI_VERSION and flask-cors $FLASK_CORS_VERSION into $venv"
}

STEPS=(wasm-target wasm-bindgen chromium node-modules pygeoapi)

main() {
  local steps=("$@")
  [[ ${#steps[@]} -gt 0 ]] || steps=("${STEPS[@]}")
  local step
  for step in "${steps[@]}"; do
    [[ " ${STEPS[*]} " == *" $step "* ]] || die "unknown step '$step'; expected one of ${STEPS[*]}"
    "setup_${step//-/_}"
  done
}

main "$@"
