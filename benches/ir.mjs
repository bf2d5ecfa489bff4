// One case of the package, RUNS times after a set-up and one warm-up run, for instruction counts:
//
//   valgrind --tool=callgrind node --no-liftoff --single-threaded benches/ir.mjs PKG CASE RUNS
//
// one run = (instructions with RUNS = 2 − with RUNS = 0) / 2 (repeats: with 1 − with 0). PKG: a
// pkg/ folder built by scripts/build.sh (e.g. of an older commit in a git worktree). CASE:
// viewport-opts, check, plan (10⁴ cells; plan-1e5 and plan-1e6 the larger grids of
// benches/route.mjs), units, repeats (BENCHMARKS.md, "Package size"), load (10 000 points
// of the pool's benchmark scene read from JSON text: BENCHMARKS.md, "Loading"), pool-view (the
// 45 tiles of the pool benchmark's 1920×1080 view of that scene, as its workers draw them).
import path from "node:path";
import { pathToFileURL } from "node:url";
const [pkg, kase, runsArg] = process.argv.slice(2);
const runs = Number(runsArg);
const { Field } = await import(pathToFileURL(path.resolve(pkg, "node/index.js")).href);
const S = await import(new URL("./scenes.mjs", import.meta.url).href);
let work;
if (kase === "viewport-opts") {
  const field = Field.fromRGeoJSON(S.scene("Points", 10000));
  const tiles = S.viewportTiles();
  work = () => tiles.map(([z, x, y]) => field.renderTile(z, x, y, { size: 256 }));
} else if (kase === "check") {
  const s = S.lonlatField(Field, 10000, 10, 11);
  const line = S.routeAcross(s.a, s.b, 1000, 5);
  work = () => s.field.checkRoute(line, { limit: 0.9, lambda: 1 });
} else if (kase === "plan" || kase === "plan-1e5" || kase === "plan-1e6") {
  const cells = kase === "plan" ? 1e4 : Number(kase.slice(5));
  const s = S.lonlatField(Field, 2000, 10, 7);
  const resolution = (10000 * 0.98) / Math.sqrt(cells);
  work = () => s.field.planRoute(s.a, s.b, { resolution, margin: 0, maxCells: 2e7 });
} else if (kase === "units") {
  const field = Field.fromRGeoJSON(S.scene("Mixed", 10000));
  work = () => field.units;
} else if (kase === "repeats") {
  const feats = [];
  for (let i = 0; i < 1000; i++) {
    feats.push(`{"type":"Feature","id":${i},"properties":{"name":"a","name":"b"},"geometry":{"type":"Point","coordinates":[${i % 100},${Math.floor(i / 100)}],"repulsion":[[1,0],[0,1]]}}`);
  }
  const text = `{"type":"FeatureCollection","features":[${feats.join(",")}]}`;
  work = () => Field.fromRGeoJSON(text, { coordinates: "planar" }).free();
} else if (kase === "load") {
  const text = JSON.stringify(S.viewportScene(10000));
  work = () => Field.fromRGeoJSON(text).free();
} else if (kase === "pool-view") {
  const field = Field.fromRGeoJSON(JSON.stringify(S.viewportScene(10000)));
  const tiles = S.viewportTiles();
  work = () => tiles.map(([z, x, y]) => field.renderTile(z, x, y, { size: 256 }));
} else throw new Error("case?");
work(); // warm-up, same in both counts
for (let i = 0; i < runs; i++) work();
