// Route benchmark in wasm (Node): planRoute on 10 km × 10 km near 40° N with 2 000 units
// (points and short lines, default 250 m kernel) at 10 m resolution (10⁶ cells), and checkRoute
// of a 1 000-vertex route against 10 000 units. The same scenes as benches/route.rs (same
// generator), so native and wasm times compare directly.
// Usage: node benches/route.mjs [--quick]   (build first: bash scripts/build.sh)

import { Field } from "../pkg/node/index.js";
import { time } from "./timing.mjs";

const quick = process.argv.includes("--quick");
const RUNS = quick ? 3 : 7;

// xorshift64 as in benches/route.rs (BigInt for the 64-bit state).
function rng(seed) {
  let s = BigInt.asUintN(64, BigInt(seed) | 1n);
  const next = () => {
    s ^= BigInt.asUintN(64, s << 13n);
    s ^= s >> 7n;
    s ^= BigInt.asUintN(64, s << 17n);
    return Number(s >> 11n) / 2 ** 53;
  };
  return (lo, hi) => lo + (hi - lo) * next();
}


function lonlatField(n, km, seed) {
  const r = rng(seed);
  const [lon0, lat0] = [-86.9, 40.4];
  const dlat = (km * 1000) / 111319.49;
  const dlon = dlat / Math.cos((40.4 * Math.PI) / 180);
  const features = [];
  for (let k = 0; k < n; k++) {
    const x = lon0 + r(0.05, 0.95) * dlon, y = lat0 + r(0.05, 0.95) * dlat;
    const geometry = k % 5 === 0
      ? { type: "LineString", coordinates: [[x, y], [x + r(-0.003, 0.003), y + r(-0.003, 0.003)]] }
      : { type: "Point", coordinates: [x, y] };
    features.push({ type: "Feature", properties: {}, geometry });
  }
  const field = Field.fromRGeoJSON({ type: "FeatureCollection", features });
  let a = [lon0 + 0.01 * dlon, lat0 + 0.01 * dlat];
  let b = [lon0 + 0.99 * dlon, lat0 + 0.99 * dlat];
  while (field.valueAt(...a) > 0.5) a[0] += 0.001 * dlon;
  while (field.valueAt(...b) > 0.5) b[0] -= 0.001 * dlon;
  return { field, a, b };
}

const rows = [];
{
  const { field, a, b } = lonlatField(2000, 10, 7);
  for (const cells of quick ? [1e4, 1e6] : [1e4, 1e5, 1e6, 1e7]) {
    const resolution = (10000 * 0.98) / Math.sqrt(cells);
    const { ms, out: plan } = time(cells > 5e6 ? 3 : RUNS, () => field.planRoute(a, b, { resolution, margin: 0, maxCells: 2e7 }));
    rows.push(`| planRoute, 2 000 units | ${plan.properties.cells} cells (${resolution.toFixed(1)} m) | ${ms.toFixed(1)} ms | cost ${plan.properties.cost.toFixed(1)} m, ${plan.geometry.coordinates.length} waypoints |`);
  }
  field.free();
}
{
  const { field, a, b } = lonlatField(10000, 10, 11);
  const r = rng(5);
  const route = [];
  for (let k = 0; k < 1000; k++) {
    const t = k / 999;
    route.push([a[0] + (b[0] - a[0]) * t + r(-1e-4, 1e-4), a[1] + (b[1] - a[1]) * t + r(-1e-4, 1e-4)]);
  }
  const line = { type: "LineString", coordinates: route };
  const { ms, out: rep } = time(RUNS * 3, () => field.checkRoute(line));
  rows.push(`| checkRoute, 10 000 units | 1 000 vertices | ${ms.toFixed(2)} ms | length ${rep.length.toFixed(0)} m, max ${rep.maxValue.toFixed(4)}, ${rep.violations.length} violations |`);
  field.free();
}
console.log(`### Routes in wasm (Node ${process.version}, median of ${RUNS})\n`);
console.log("| call | size | time | result |\n|---|---|---:|---|");
console.log(rows.join("\n"));
