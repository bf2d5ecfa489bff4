// Long session in one wasm instance (Node): 10 000 tile renders and 1 000 route plans over the
// bundled Lafayette dataset, plus 1 000 fields loaded and freed and 1 000 left to the garbage
// collector (wasm-bindgen's FinalizationRegistry frees them). Prints the wasm memory before,
// after a warm-up and at the end.
// Usage: node --expose-gc benches/long_session.mjs [--quick]   (build first: bash scripts/build.sh)

import { readFileSync } from "node:fs";
import { Field, memoryBytes } from "../pkg/node/index.js";

const quick = process.argv.includes("--quick");
const [TILES, PLANS, FIELDS] = quick ? [2000, 200, 200] : [10000, 1000, 1000];
const doc = readFileSync(new URL("../www/data/lafayette.rgeojson", import.meta.url), "utf8");
const mib = (b) => `${(b / 2 ** 20).toFixed(2)} MiB`;
const gc = globalThis.gc ?? (() => {});

const before = memoryBytes();
const field = Field.fromRGeoJSON(doc);
// Tiles around West Lafayette at zooms 11–16, 256 and 512 px, two ramps.
const tile = (k) => {
  const z = 11 + (k % 6);
  const n = 2 ** z;
  const x = Math.floor(((-86.92 + 180) / 360) * n) + ((k >> 3) % 5) - 2;
  const lat = (40.43 * Math.PI) / 180;
  const y = Math.floor(((1 - Math.log(Math.tan(lat) + 1 / Math.cos(lat)) / Math.PI) / 2) * n) + ((k >> 5) % 5) - 2;
  return field.renderTile(z, x, y, { size: k % 7 === 0 ? 512 : 256, ramp: k % 2 ? "heat" : "prototype" });
};
const plan = (k) => {
  const t = (k % 50) / 50;
  try {
    return field.planRoute([-86.96 + 0.02 * t, 40.40], [-86.88, 40.44 + 0.02 * t], { resolution: 25 + (k % 4) * 10 });
  } catch (e) {
    return e; // a start inside a restriction is an answer too
  }
};
for (let k = 0; k < 100; k++) tile(k);
for (let k = 0; k < 10; k++) plan(k);
const warm = memoryBytes();
const t0 = performance.now();
for (let k = 0; k < TILES; k++) tile(k);
const afterTiles = memoryBytes();
let planned = 0;
for (let k = 0; k < PLANS; k++) planned += plan(k) instanceof Error ? 0 : 1;
const afterPlans = memoryBytes();
for (let k = 0; k < FIELDS; k++) Field.fromRGeoJSON(doc).free();
const afterFreed = memoryBytes();
for (let k = 0; k < FIELDS; k++) {
  Field.fromRGeoJSON(doc); // never freed by hand
  if (k % 50 === 49) { gc(); await new Promise((r) => setTimeout(r, 0)); }
}
gc();
await new Promise((r) => setTimeout(r, 50));
const afterDropped = memoryBytes();
const seconds = (performance.now() - t0) / 1000;
field.free();
console.log(`### Long session in wasm (Node ${process.version}${globalThis.gc ? ", --expose-gc" : ""})\n`);
console.log("| point | wasm memory |\n|---|---:|");
console.log(`| before loading | ${mib(before)} |`);
console.log(`| after 100 tiles and 10 plans (warm-up) | ${mib(warm)} |`);
console.log(`| after ${TILES} more tiles | ${mib(afterTiles)} |`);
const refused = PLANS - planned ? `, ${PLANS - planned} refused with a reason` : "";
console.log(`| after ${PLANS} plans (${planned} routes${refused}) | ${mib(afterPlans)} |`);
console.log(`| after ${FIELDS} fields loaded and freed | ${mib(afterFreed)} |`);
console.log(`| after ${FIELDS} fields dropped, collected | ${mib(afterDropped)} |`);
console.log(`\n${seconds.toFixed(1)} s in all.`);
