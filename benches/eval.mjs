// Evaluation throughput in wasm (Node): field.sample over 100 000 random positions for fields
// of 1 000 and 100 000 units at constant density, against a plain-JS brute-force maximum over
// all points in the same process (points scenes; it also checks the values).
// Usage: node benches/eval.mjs   (build first: bash scripts/build.sh)

import { Field } from "../pkg/node/index.js";
import { spreadQueries, spreadScene } from "./scenes.mjs";
import { time } from "./timing.mjs";

const R = 6378137;
const M = (R * Math.PI) / 180;

// Plain JS: Ω = max over points of exp(−|local g|²/250²), in each point's own frame.
function bruteForce(points, xy) {
  const out = new Float64Array(xy.length / 2);
  for (let k = 0; k < out.length; k++) {
    const [x, y] = [xy[2 * k], xy[2 * k + 1]];
    let qmin = Infinity;
    for (const [lon, lat] of points) {
      const e = M * Math.cos((lat * Math.PI) / 180) * (x - lon);
      const n = M * (y - lat);
      const q = (e * e + n * n) / 62500;
      if (q < qmin) qmin = q;
    }
    out[k] = qmin <= 27.631021115928547 ? Math.exp(-qmin) : 0;
  }
  return out;
}

console.log(`Node ${process.version}; 100 000 queries, median of 5 runs`);
console.log("");
console.log("| units | kind | sample ms | Mpoints/s | plain-JS brute force Mpoints/s | speed-up | max |Δ| |");
console.log("|---|---|---|---|---|---|---|");
for (const n of [1000, 100000]) {
  for (const kind of ["Points", "Mixed"]) {
    const fc = spreadScene(kind, n);
    const field = Field.fromRGeoJSON(fc);
    const q = spreadQueries(n, 100000);
    const s = time(5, () => field.sample(q));
    let base = "–", ratio = "–", diff = "–";
    if (kind === "Points") {
      const sub = q.subarray(0, Math.min(q.length, (2 * 2e8) / n / 10));
      const b = time(1, () => bruteForce(fc.features.map((f) => f.geometry.coordinates), sub));
      const fast = field.sample(sub);
      diff = Math.max(...b.out.map((v, i) => Math.abs(v - fast[i]))).toExponential(1);
      const rate = sub.length / 2 / b.ms / 1e3;
      base = rate.toFixed(4);
      ratio = `${(1e5 / s.ms / 1e3 / rate).toFixed(0)}×`;
    }
    console.log(`| ${n} | ${kind} | ${s.ms.toFixed(1)} | ${(1e5 / s.ms / 1e3).toFixed(2)} | ${base} | ${ratio} | ${diff} |`);
    field.free();
  }
}
