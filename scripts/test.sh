#!/usr/bin/env bash
# Runs every test of rgeofield, in order, stopping at the first stage that fails:
#
#   setup         scripts/setup.sh (installs what is missing; quiet when nothing is)
#   lint          cargo fmt --check; cargo clippy (native, all targets; wasm, the library) with
#                 warnings as errors; scripts/check-msrv.mjs (rust-version covers Cargo.lock)
#   native        cargo test: unit tests, the native test binary tests/native/ (its modules follow src/),
#                 doc-tests
#   wasm-node     the wasm tests in Node.js (wasm-bindgen-test-runner; tests/wasm_node.rs …)
#   wasm-browser  the wasm tests configured run_in_browser, in headless Chromium (tests/wasm_browser.rs)
#   build         scripts/build.sh: the npm package in pkg/
#   package       node --test tests/js/ tests/types/: the packed package installed into a fresh
#                 project; the CLI; tsc --strict on a consumer of each entry point, no `any` in
#                 the .d.ts, publint and attw; a Vite build of a page loading the wasm in Chromium
#   e2e           node --test tests/e2e/: the LAR-backend client against the dev server, and the
#                 demo page in headless Chromium (playwright-core) against the dev server on a free
#                 loopback port, base map off; screenshot and timings in tests/artifacts/
#
# Each stage's output is shown and kept in target/test-logs/STAGE.log; a summary with the
# pass counts and times of each stage ends the run. Exit status: 0 when every stage passed.
#
# Adding a stage: write a function `stage_NAME` (it runs with `set -e`; its output is logged and
# counted), and add `NAME:KIND` to STAGES below, where KIND says how its output is counted:
# cargo (`test result:` lines), node (node --test summary) or none (no tests, e.g. a build).
#
# Usage: bash scripts/test.sh [STAGE...]   (default: every stage, in order)
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
LOG_DIR="$ROOT/target/test-logs"
export PATH="$HOME/.cargo/bin:$PATH"
export CARGO_TERM_COLOR="${CARGO_TERM_COLOR:-never}"
unset RGEOFIELD_BLESS # tests compare with the golden files; they never rewrite them here

STAGES=(
  setup:none
  lint:none
  native:cargo
  wasm-node:cargo
  wasm-browser:cargo
  build:none
  package:node
  e2e:node
)

# ---------------------------------------------------------------------------------------------
# Stages

stage_setup() {
  bash "$ROOT/scripts/setup.sh"
}

stage_lint() {
  cargo fmt --check
  cargo clippy --all-targets -- -D warnings
  cargo clippy --target wasm32-unknown-unknown --lib -- -D warnings
  node "$ROOT/scripts/check-msrv.mjs"
}

stage_native() {
  cargo test --no-fail-fast
}

# Every wasm test binary that is not configured for a browser runs in Node;
# WASM_BINDGEN_TEST_ONLY_NODE makes the runner skip the run_in_browser ones.
stage_wasm-node() {
  WASM_BINDGEN_TEST_ONLY_NODE=1 \
    CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner \
    cargo test --no-fail-fast --target wasm32-unknown-unknown --tests
}

# The run_in_browser test binaries, in headless Chromium through chromedriver; Chromium's flags
# are in webdriver.json (the runner reads it from the crate root and adds --no-sandbox itself).
# WASM_BINDGEN_TEST_ONLY_WEB makes the runner skip the Node-only binaries.
stage_wasm-browser() {
  WASM_BINDGEN_TEST_ONLY_WEB=1 \
    CHROMEDRIVER="${CHROMEDRIVER:-/usr/bin/chromedriver}" \
    CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner \
    cargo test --no-fail-fast --target wasm32-unknown-unknown --tests
}

stage_build() {
  bash "$ROOT/scripts/build.sh"
}

# One test file at a time: the Vite consumer test's page in Chromium hung in a clean clone while
# the CLI's tile workers and the other files ran beside it (two cores).
stage_package() {
  node --test --test-reporter=spec --test-concurrency=1 "$ROOT/tests/js/" "$ROOT/tests/types/"
}

# One test file at a time: the browser tests and the client tests share two cores.
stage_e2e() {
  node --test --test-reporter=spec --test-concurrency=1 "$ROOT/tests/e2e/"
}

# ---------------------------------------------------------------------------------------------
# Counting: each prints "PASSED FAILED SKIPPED" for a log.

count_cargo() {
  awk '/^test result: / {
         for (i = 1; i <= NF; i++) {
           if ($(i + 1) ~ /^passed/) p += $i
           if ($(i + 1) ~ /^failed/) f += $i
           if ($(i + 1) ~ /^ignored/) s += $i
         }
       }
       END { print p + 0, f + 0, s + 0 }' "$1"
}

# node --test's summary: "ℹ pass N" (spec reporter) or "# pass N" (TAP); todo counts as skipped.
count_node() {
  awk '$2 == "pass" { p = $3 } $2 == "fail" { f = $3 } $2 == "skipped" || $2 == "todo" { s += $3 }
       END { print p + 0, f + 0, s + 0 }' "$1"
}

count_none() {
  echo "- - -"
}

# ---------------------------------------------------------------------------------------------
# Running and reporting

SUMMARY=()
TOTAL_PASSED=0
TOTAL_FAILED=0
TOTAL_SKIPPED=0

# run_stage NAME KIND: runs stage_NAME with its output shown and logged; records the result and
# sets STAGE_STATUS, non-zero when the stage failed (its own exit status, or a test stage that ran
# no test). Call it as a plain command, never under `if`, `!`, `&&` or `||`: bash ignores
# `set -e` in everything such a context runs, and the stage would go on past a failing command.
STAGE_STATUS=0
run_stage() {
  local name="$1" kind="$2" log="$LOG_DIR/$1.log"
  local start status passed failed skipped seconds verdict
  echo
  echo "==> test.sh: stage $name"
  start=$(date +%s)
  set +e
  (set -e; "stage_$name") 2>&1 | tee "$log"
  status=${PIPESTATUS[0]}
  set -e
  seconds=$(($(date +%s) - start))
  read -r passed failed skipped < <("count_$kind" "$log")
  verdict=passed
  if [[ $status -ne 0 ]]; then
    verdict="FAILED (exit $status)"
  elif [[ "$kind" != none && "$passed" == 0 ]]; then
    verdict="FAILED (ran no test)"
    status=1
  fi
  if [[ "$kind" != none ]]; then
    TOTAL_PASSED=$((TOTAL_PASSED + passed))
    TOTAL_FAILED=$((TOTAL_FAILED + failed))
    TOTAL_SKIPPED=$((TOTAL_SKIPPED + skipped))
  fi
  if [[ $status -ne 0 && ( "$failed" == - || "$failed" == 0 ) ]]; then
    TOTAL_FAILED=$((TOTAL_FAILED + 1)) # a failed stage counts as a failure even without a test count
  fi
  SUMMARY+=("$(printf '%-13s %-22s %7s %7s %7s %6ss' "$name" "$verdict" "$passed" "$failed" "$skipped" "$seconds")")
  STAGE_STATUS=$status
}

print_summary() {
  echo
  echo "==> test.sh: summary (logs in ${LOG_DIR#"$ROOT"/}/)"
  printf '%-13s %-22s %7s %7s %7s %7s\n' stage result passed failed skipped time
  local line
  for line in "${SUMMARY[@]}"; do
    echo "$line"
  done
  echo "total: $TOTAL_PASSED passed, $TOTAL_FAILED failed, $TOTAL_SKIPPED skipped"
}

main() {
  cd "$ROOT"
  mkdir -p "$LOG_DIR"
  local wanted=("$@") entry name kind known=" ${STAGES[*]%%:*} "
  for name in "${wanted[@]}"; do
    [[ "$known" == *" $name "* ]] || { echo "test.sh: no stage '$name'; stages:$known" >&2; exit 2; }
  done
  for entry in "${STAGES[@]}"; do
    name="${entry%%:*}"
    kind="${entry#*:}"
    if [[ ${#wanted[@]} -gt 0 && ! " ${wanted[*]} " =~ " $name " ]]; then
      continue
    fi
    run_stage "$name" "$kind"
    if [[ $STAGE_STATUS -ne 0 ]]; then
      print_summary
      echo "test.sh: stage '$name' failed; its output is in ${LOG_DIR#"$ROOT"/}/$name.log" >&2
      exit 1
    fi
  done
  print_summary
}

main "$@"
