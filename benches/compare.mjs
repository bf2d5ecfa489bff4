// Two builds of the npm package side by side, in one process, on the same inputs: the 1920×1080
// viewport render (45 tiles at z14; points clustered, mixed units, points spread over the
// viewport), field.sample of 100 000 values over 10 000 units of each kind (the scenes of
// benches/eval.mjs), planRoute at 10⁶ cells over 2 000 units, and checkRoute of 1 000 vertices
// against 10 000 units (the scenes of benches/render.mjs and benches/route.mjs). Runs alternate between
// the builds, so a slower machine moment falls on both; each row gives both medians, the ratio
// new / base, and whether the two builds' outputs are identical (tile bytes, plan and check).
//
// Usage: node benches/compare.mjs BASE_PKG [NEW_PKG] [--runs N]
//   BASE_PKG, NEW_PKG: folders built by scripts/build.sh (NEW_PKG defaults to pkg/); e.g. build
//   an older commit in a git worktree and pass its pkg/ folder.

import path from "node:path";
import { pathToFileURL } from "node:url";
import { lonlatField, routeAcross, scene, spreadQueries, spreadScene, viewportScene, viewportTiles } from "./scenes.mjs";
import { median } from "./timing.mjs";

const args = process.argv.slice(2);
const runsAt = args.indexOf("--runs");
const RUNS = runsAt >= 0 ? Number(args.splice(runsAt, 2)[1]) : 11;
if (args.length < 1 || !(RUNS > 0)) {
  console.error("usage: node benches/compare.mjs BASE_PKG [NEW_PKG] [--runs N]");
  process.exit(2);
}
const load = async (dir) => (await import(pathToFileURL(path.resolve(dir, "node/index.js")).href)).Field;
const builds = [
  { name: "base", Field: await load(args[0]) },
  { name: "new", Field: await load(args[1] ?? "pkg") },
];

/** Times `run(state)` RUNS times per build, alternating; `same(outBase, outNew)` compares results. */
function compare(label, setup, run, same) {
  const states = builds.map((b) => setup(b.Field));
  const times = builds.map(() => []);
  const outs = [];
  for (let k = 0; k < RUNS; k++) {
    for (let i = 0; i < builds.length; i++) {
      const s = process.hrtime.bigint();
      outs[i] = run(states[i]);
      times[i].push(Number(process.hrtime.bigint() - s) / 1e6);
    }
  }
  const [a, b] = times.map(median);
  for (const st of states) st.field.free();
  return `| ${label} | ${a.toFixed(2)} | ${b.toFixed(2)} | ${(b / a).toFixed(3)} | ${same(outs[0], outs[1]) ? "yes" : "NO"} |`;
}

const bytesEqual = (x, y) => x.length === y.length && x.every((t, i) => t.length === y[i].length && t.every((v, j) => v === y[i][j]));
const tiles = viewportTiles();
const viewport = (doc) => [
  (Field) => ({ field: Field.fromRGeoJSON(doc) }),
  ({ field }) => tiles.map(([z, x, y]) => field.renderTile(z, x, y)),
  bytesEqual,
];
const same = (keys) => (x, y) => keys.every((k) => Object.is(k(x), k(y)));

const queries = spreadQueries(10000, 100000);
const sample = (kind) => [
  (Field) => ({ field: Field.fromRGeoJSON(spreadScene(kind, 10000)) }),
  ({ field }) => field.sample(queries),
  (x, y) => x.length === y.length && x.every((v, i) => Object.is(v, y[i])),
];

const rows = [
  compare("viewport, 10 000 points", ...viewport(scene("Points", 10000))),
  compare("viewport, 10 000 mixed units", ...viewport(scene("Mixed", 10000))),
  compare("viewport, 10 000 points spread", ...viewport(viewportScene(10000))),
  ...["Points", "Lines", "Polygons", "Ellipses", "Mixed"].map((kind) =>
    compare(`sample, 100 000 values, 10 000 ${kind.toLowerCase()}`, ...sample(kind)),
  ),
  compare(
    "planRoute, 2 000 units, 10⁶ cells",
    (Field) => lonlatField(Field, 2000, 10, 7),
    ({ field, a, b }) => field.planRoute(a, b, { resolution: (10000 * 0.98) / 1000, margin: 0, maxCells: 2e7 }),
    same([(p) => p.properties.cost, (p) => p.properties.cells, (p) => JSON.stringify(p.geometry.coordinates)]),
  ),
  compare(
    "checkRoute, 1 000 vertices × 10 000 units",
    (Field) => {
      const s = lonlatField(Field, 10000, 10, 11);
      return { ...s, line: routeAcross(s.a, s.b, 1000, 5) };
    },
    ({ field, line }) => field.checkRoute(line),
    same([(r) => r.length, (r) => r.energy, (r) => r.risk, (r) => r.maxValue, (r) => JSON.stringify(r.violations)]),
  ),
];
console.log(`### Base and new builds side by side (Node ${process.version}, median of ${RUNS}, alternating)\n`);
console.log(`base: ${args[0]}; new: ${args[1] ?? "pkg"}\n`);
console.log("| case | base ms | new ms | new / base | same output |\n|---|---:|---:|---:|---|");
console.log(rows.join("\n"));
