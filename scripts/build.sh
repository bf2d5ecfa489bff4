#!/usr/bin/env bash
# Builds the npm package of rgeofield into pkg/ (gitignored):
#
#   1. cargo build --release --target wasm32-unknown-unknown   (simd128: .cargo/config.toml)
#   2. wasm-bindgen twice: --target web (browsers, bundlers) and
#      --target experimental-nodejs-module (Node ESM, instantiated on import)
#   3. wasm-opt -O3 -ocimfs=0 --low-memory-unused (npm binaryen in www/node_modules; Debian's is too old for this wasm)
#   4. pkg/ assembled from the template in www/package/, version from Cargo.toml:
#        pkg/package.json, README.md
#        pkg/rgeofield.js, rgeofield.d.ts      web build   (exports: browser, default); the
#                                              glue without its doc comments (in the .d.ts)
#        pkg/node/index.js, index.d.ts         Node build  (exports: node), wraps node/rgeofield.js
#        pkg/rgeofield_bg.wasm                 one wasm, shared by both builds
#        pkg/leaflet.js, leaflet.d.ts          the Leaflet layer (exports: ./leaflet), from the template
#        pkg/sources.js, sources.d.ts          LAR-backend client, area loader (exports: ./sources)
#        pkg/maplibre.js, openlayers.js, controls.js and their .d.ts   the other map layers and the
#                                              controls (exports: ./maplibre, ./openlayers, ./controls),
#                                              on the shared core (layer-core.js, tile-scheduler.js, …)
#   5. prints raw and gzipped sizes, and fails when the wasm and the web glue pass 256 KiB
#      gzipped.
#
# Needs what scripts/setup.sh installs. Usage: bash scripts/build.sh
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PKG="$ROOT/pkg"
TEMPLATE="$ROOT/www/package"
STAGE="$ROOT/target/bindgen"
WASM_OPT="$ROOT/www/node_modules/.bin/wasm-opt"
export PATH="$HOME/.cargo/bin:$PATH"

# Features the release wasm uses (rustc's wasm32 defaults plus simd128); wasm-opt must accept
# all of them. `wasm-opt --print-features FILE` shows what a build needs.
WASM_FEATURES=(
  --enable-simd
  --enable-bulk-memory
  --enable-nontrapping-float-to-int
  --enable-sign-ext
  --enable-reference-types
  --enable-multivalue
  --enable-mutable-globals
)

die() {
  echo "build.sh: $*" >&2
  exit 1
}

check_tools() {
  command -v wasm-bindgen >/dev/null || die "wasm-bindgen not found; run scripts/setup.sh"
  [[ -x "$WASM_OPT" ]] || die "$WASM_OPT not found; run scripts/setup.sh"
  command -v node >/dev/null || die "node not found"
}

crate_version() {
  cargo metadata --no-deps --format-version 1 --manifest-path "$ROOT/Cargo.toml" |
    node -e 'let s = ""; process.stdin.on("data", d => s += d).on("end", () =>
      console.log(JSON.parse(s).packages.find(p => p.name === "rgeofield").version))'
}

build_wasm() {
  echo "build.sh: cargo build --release --target wasm32-unknown-unknown"
  cargo build --release --target wasm32-unknown-unknown --lib --manifest-path "$ROOT/Cargo.toml"
}

run_bindgen() {
  local wasm="$ROOT/target/wasm32-unknown-unknown/release/rgeofield.wasm"
  [[ -f "$wasm" ]] || die "cargo produced no $wasm"
  rm -rf "$STAGE"
  wasm-bindgen --target web --out-dir "$STAGE/web" "$wasm"
  wasm-bindgen --target experimental-nodejs-module --out-dir "$STAGE/node" "$wasm"
  # Both builds share one wasm file; that holds only while wasm-bindgen emits the same module.
  cmp -s "$STAGE/web/rgeofield_bg.wasm" "$STAGE/node/rgeofield_bg.wasm" ||
    die "wasm-bindgen emitted different wasm for web and node; pkg/ needs two wasm files then"
}

# --low-memory-unused: the first KB of memory is never accessed (Rust's data starts at 1 MiB and
# its stack grows down from there), so constant offsets fold into loads and stores: 1.5 KB
# gzipped less. -ocimfs=0 (--one-caller-inline-max-function-size): a function with one caller
# is inlined into it only when small anyway (LLVM has inlined what the hot paths need): 1.9 KB
# gzipped less, and fewer instructions run (BENCHMARKS.md, "Package size"). The producers and
# target-features sections are for tools, not for browsers.
optimise_wasm() {
  echo "build.sh: wasm-opt -O3 -ocimfs=0 --low-memory-unused"
  "$WASM_OPT" -O3 -ocimfs=0 --low-memory-unused --strip-producers --strip-target-features "${WASM_FEATURES[@]}" \
    "$STAGE/web/rgeofield_bg.wasm" -o "$STAGE/rgeofield_bg.opt.wasm" ||
    die "wasm-opt failed (a new wasm feature? compare with 'wasm-opt --print-features')"
}

# wasm-bindgen copies each export's doc comment, with its JSDoc type tags, into the JS glue as
# well as into the .d.ts. Editors read docs and types from the .d.ts; in the glue they are some
# 2.8 KB gzipped of the budget that no program reads. strip_docs FILE removes the /** … */
# blocks (each on lines of their own, every inner line starting with " *", as wasm-bindgen
# writes them) and fails on anything else that looks like one, so that a new glue layout cannot
# be mangled silently.
strip_docs() {
  node -e '
    const fs = require("fs"), file = process.argv[1];
    const lines = fs.readFileSync(file, "utf8").split("\n"), out = [];
    for (let i = 0; i < lines.length; i++) {
      if (!/^\s*\/\*\*$/.test(lines[i])) { out.push(lines[i]); continue; }
      let j = i + 1;
      while (j < lines.length && /^\s*\*( |$)/.test(lines[j]) && !/^\s*\*\/$/.test(lines[j])) j++;
      if (j === lines.length || !/^\s*\*\/$/.test(lines[j])) {
        console.error(`${file}:${i + 1}: a doc comment not in the form wasm-bindgen writes`);
        process.exit(1);
      }
      i = j;
    }
    const text = out.join("\n");
    if (text.includes("/**")) { console.error(`${file}: a doc comment is left`); process.exit(1); }
    fs.writeFileSync(file, text);' "$1" || die "cannot strip the doc comments of $1 (see above)"
  node --check "$1" || die "$1 is no longer valid JavaScript after strip_docs"
}

# The Node glue loads 'rgeofield_bg.wasm' next to itself; in pkg/ the wasm is one folder up.
node_glue() {
  local from="new URL('rgeofield_bg.wasm', import.meta.url)"
  local to="new URL('../rgeofield_bg.wasm', import.meta.url)"
  grep -qF "$from" "$STAGE/node/rgeofield.js" ||
    die "the Node glue of this wasm-bindgen no longer loads the wasm with \"$from\"; update node_glue in build.sh"
  sed "s|$from|$to|" "$STAGE/node/rgeofield.js" >"$PKG/node/rgeofield.js"
  strip_docs "$PKG/node/rgeofield.js"
  cp "$STAGE/node/rgeofield.d.ts" "$PKG/node/rgeofield.d.ts"
}

# The types are the .d.ts files' (src/wasm/types.rs). The raw wasm exports of InitOutput take
# `unknown`, not `any` (the public .d.ts has no `any`: tests/types/no-any.test.mjs).
glue_types() {
  grep -q '^export interface InitOutput {' "$PKG/rgeofield.d.ts" ||
    die "the web .d.ts of this wasm-bindgen has no InitOutput; update glue_types in build.sh"
  sed -i -E '/^export interface InitOutput \{/,/^\}/ s/: any\b/: unknown/g' "$PKG/rgeofield.d.ts"
}

assemble_pkg() {
  local version
  version="$(crate_version)"
  [[ -n "$version" ]] || die "cannot read the crate version from Cargo.toml"
  rm -rf "$PKG"
  mkdir -p "$PKG/node"
  cp -r "$TEMPLATE/." "$PKG/"
  VERSION="$version" node -e '
    const fs = require("fs"), file = process.argv[1];
    const pkg = JSON.parse(fs.readFileSync(file, "utf8"));
    pkg.version = process.env.VERSION;
    fs.writeFileSync(file, JSON.stringify(pkg, null, 2) + "\n");' "$PKG/package.json"
  cp "$STAGE/web/rgeofield.js" "$STAGE/web/rgeofield.d.ts" "$PKG/"
  strip_docs "$PKG/rgeofield.js"
  cp "$STAGE/rgeofield_bg.opt.wasm" "$PKG/rgeofield_bg.wasm"
  node_glue
  glue_types
  check_files
  echo "build.sh: assembled pkg/ (rgeofield $version)"
}

# Every entry of package.json "files" and every exports target must exist in pkg/.
check_files() {
  (cd "$PKG" && node -e '
    const fs = require("fs"), pkg = JSON.parse(fs.readFileSync("package.json", "utf8"));
    const targets = (v) => typeof v === "string" ? [v] : Object.values(v).flatMap(targets);
    const missing = [...pkg.files, ...targets(pkg.exports)].filter((f) => !fs.existsSync(f));
    if (missing.length) { console.error("build.sh: pkg/ lacks " + missing.join(", ")); process.exit(1); }') ||
    die "pkg/package.json names files that were not assembled"
}

# size_line FILE: "FILE  raw bytes  gzip -9 bytes"
size_line() {
  local f="$1"
  printf '  %-24s %9d B raw %9d B gzip\n' "${f#"$PKG"/}" "$(stat -c %s "$f")" "$(gzip -9c "$f" | wc -c)"
}

# The budget: the wasm and the web glue, gzipped, at most 256 KiB (docs/decisions.md).
BUDGET=$((256 * 1024))

print_sizes() {
  echo "build.sh: sizes (wasm before wasm-opt: $(stat -c %s "$STAGE/web/rgeofield_bg.wasm") B)"
  local f
  size_line "$PKG/rgeofield_bg.wasm"
  size_line "$PKG/rgeofield.js"
  size_line "$PKG/node/rgeofield.js"
  for f in "$PKG"/*.js; do
    [[ "$f" == "$PKG/rgeofield.js" ]] || size_line "$f"
  done
  local total
  total=$(($(gzip -9c "$PKG/rgeofield_bg.wasm" | wc -c) + $(gzip -9c "$PKG/rgeofield.js" | wc -c)))
  echo "build.sh: wasm + web glue ${total} B gzip (budget ${BUDGET} B)"
  ((total <= BUDGET)) ||
    die "OVER BUDGET: wasm + web glue is ${total} B gzipped, $((total - BUDGET)) B over the ${BUDGET} B budget (BENCHMARKS.md, \"Package size\": measure with twiggy)"
}

main() {
  check_tools
  build_wasm
  run_bindgen
  optimise_wasm
  assemble_pkg
  print_sizes
}

main "$@"
