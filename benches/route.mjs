// Route benchmark in wasm (Node): planRoute on 10 km × 10 km near 40° N with 2 000 units
// (points and short lines, default 250 m kernel) at 10 m resolution (10⁶ cells), and checkRoute
// of a 1 000-vertex route against 10 000 units. The same scenes as benches/route.rs (same
// generator), so native and wasm times compare directly. Each call is timed after untimed
// ones (five; one of the 10⁷-cell plan): V8 runs a wasm function in its baseline compiler until
// it is hot (benches/timing.mjs), and a plan's first calls in a process took 2–4× the later ones.
// Usage: node benches/route.mjs [--quick]   (build first: bash scripts/build.sh)

import { Field } from "../pkg/node/index.js";
import { lonlatField, routeAcross } from "./scenes.mjs";
import { time } from "./timing.mjs";

const quick = process.argv.includes("--quick");
const RUNS = quick ? 3 : 7;

const rows = [];
{
  const { field, a, b } = lonlatField(Field, 2000, 10, 7);
  for (const cells of quick ? [1e4, 1e6] : [1e4, 1e5, 1e6, 1e7]) {
    const resolution = (10000 * 0.98) / Math.sqrt(cells);
    const { ms, out: plan } = time(cells > 5e6 ? 3 : RUNS, () => field.planRoute(a, b, { resolution, margin: 0, maxCells: 2e7 }), cells > 5e6 ? 1 : 5);
    rows.push(`| planRoute, 2 000 units | ${plan.properties.cells} cells (${resolution.toFixed(1)} m) | ${ms.toFixed(1)} ms | cost ${plan.properties.cost.toFixed(1)} m, ${plan.geometry.coordinates.length} waypoints |`);
  }
  field.free();
}
{
  const { field, a, b } = lonlatField(Field, 10000, 10, 11);
  const line = routeAcross(a, b, 1000, 5);
  const { ms, out: rep } = time(RUNS * 3, () => field.checkRoute(line), 5);
  rows.push(`| checkRoute, 10 000 units | 1 000 vertices | ${ms.toFixed(2)} ms | length ${rep.length.toFixed(0)} m, max ${rep.maxValue.toFixed(4)}, ${rep.violations.length} violations |`);
  field.free();
}
console.log(`### Routes in wasm (Node ${process.version}, median of ${RUNS} after untimed calls)\n`);
console.log("| call | size | time | result |\n|---|---|---:|---|");
console.log(rows.join("\n"));
