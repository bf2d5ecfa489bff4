// The wasm counterpart of benches/profile_tile.rs: renders the benchmark tile RUNS times through
// the npm package in Node, for a profiler. Instructions per tile, with V8's optimising compiler
// only (no Liftoff, no tier-up, so that the compiled code is the same in every run):
//
//   bash scripts/build.sh
//   valgrind --tool=callgrind node --no-liftoff --no-wasm-tier-up benches/profile_tile.mjs KIND N RUNS
//
// (instructions with RUNS = 12 − with RUNS = 2) / 10 per tile; KIND one of benches/scenes.mjs's
// kinds (Points, Lines, …).
import { Field } from "../pkg/node/index.js";
import { scene, TILE } from "./scenes.mjs";

const [kind = "Points", n = "10000", runs = "10"] = process.argv.slice(2);
const field = Field.fromRGeoJSON(scene(kind, Number(n)));
let sum = 0;
for (let r = 0; r < Number(runs); r++) {
  sum += field.renderTile(TILE.z, TILE.x, TILE.y, { size: 256 })[0];
}
console.log(`${kind} N=${n}: ${runs} tiles rendered (checksum ${sum})`);
