// Renderer benchmark (Node): the benchmark tile z14/4236/6177 rendered, in one process on the
// same input, by
//   (a) a port of the prototype front end's tile loop (LAR-frontend heatmap.js): for every
//       pixel the max over points of exp(-d²/α²), α = 250 m in pixels measured once at the
//       map centre (here: the tile centre), points pre-filtered to max(256, 3α) px of the tile
//       centre; R=255i, G=255(1−i), B=0, A=255i+150(1−i);
//   (b) the best plain-JS version of rgeofield's output: a per-point splat over its cut-off
//       disc with a separable Gaussian, kernels true in metres at every pixel;
//   (c) rgeofield's wasm `renderTile`.
// Usage: node benches/render.mjs [--quick]   (build first: bash scripts/build.sh)

import { Field } from "../pkg/node/index.js";
import { KINDS, R, STREETS_ZOOM, TILE, mercatorLat, mercatorY, scene, streets, viewportScene, viewportTiles } from "./scenes.mjs";
import { time } from "./timing.mjs";

const quick = process.argv.includes("--quick");
const RUNS = quick ? 3 : 11;
// Untimed renders before each timing: the first calls of a process run Liftoff code and
// compile (the 10-point tile took 30 ms, then ≈ 1 ms, for some ten calls before TurboFan's
// code, ≈ 0.2–0.3 ms: BENCHMARKS.md, "The fixed cost per tile").
const WARM = 20;
const S = 256;
const Q_CUT = Math.log(512);

function maxDiff(a, b) {
  let d = 0;
  for (let k = 0; k < a.length; k++) d = Math.max(d, Math.abs(a[k] - b[k]));
  return d;
}
const pointsOf = (fc) => fc.features.map((f) => f.geometry.coordinates);

// (a) The prototype's loop.
function prototypeTile(points, { z, x, y }) {
  const world = S * 2 ** z;
  const cx = x * S + S / 2;
  const cy = y * S + S / 2;
  const centreLat = mercatorLat(cy / world);
  const metresPerPixel = (2 * Math.PI * R * Math.cos((centreLat * Math.PI) / 180)) / world;
  const alpha = 250 / metresPerPixel;
  const limit = Math.max(256, 3 * alpha);
  const near = [];
  for (const [lon, lat] of points) {
    const px = ((lon + 180) / 360) * world;
    const py = mercatorY(lat) * world;
    if (Math.hypot(px - cx, py - cy) <= limit) near.push([px - x * S, py - y * S]);
  }
  const img = new Uint8ClampedArray(S * S * 4);
  const a2 = alpha * alpha;
  for (let j = 0; j < S; j++) {
    for (let i = 0; i < S; i++) {
      let m = 0;
      for (const [nx, ny] of near) {
        const dx = i + 0.5 - nx;
        const dy = j + 0.5 - ny;
        const v = Math.exp(-(dx * dx + dy * dy) / a2);
        if (v > m) m = v;
      }
      const o = 4 * (j * S + i);
      img[o] = 255 * m;
      img[o + 1] = 255 * (1 - m);
      img[o + 2] = 0;
      img[o + 3] = 255 * m + 150 * (1 - m);
    }
  }
  return img;
}

// (b) Separable splat: σ = exp(−e²/s²)·exp(−n²/s²) in each point's own east–north frame.
function separableTile(points, { z, x, y }, s = 250) {
  const world = S * 2 ** z;
  const dlon = 360 / world;
  const lon0 = -180 + (x * S + 0.5) * dlon;
  const rowLat = new Float64Array(S);
  for (let j = 0; j < S; j++) rowLat[j] = mercatorLat((y * S + j + 0.5) / world);
  const buf = new Float32Array(S * S);
  const fx = new Float64Array(S);
  const reach = s * Math.sqrt(Q_CUT);
  const mdeg = (R * Math.PI) / 180;
  for (const [lon, lat] of points) {
    const kx = mdeg * Math.cos((lat * Math.PI) / 180);
    const i0 = Math.max(0, Math.ceil((lon - reach / kx - lon0) / dlon));
    const i1 = Math.min(S - 1, Math.floor((lon + reach / kx - lon0) / dlon));
    if (i0 > i1) continue;
    for (let i = i0; i <= i1; i++) {
      const e = kx * (lon0 + i * dlon - lon);
      fx[i] = Math.exp(-(e * e) / (s * s));
    }
    for (let j = 0; j < S; j++) {
      const n = mdeg * (rowLat[j] - lat);
      const qn = (n * n) / (s * s);
      if (qn > Q_CUT) continue;
      const fy = Math.exp(-qn);
      const half = Math.sqrt((Q_CUT - qn) * s * s) / kx; // chord of the cut-off disc, degrees
      const a = Math.max(i0, Math.ceil((lon - half - lon0) / dlon));
      const b = Math.min(i1, Math.floor((lon + half - lon0) / dlon));
      const row = j * S;
      for (let i = a; i <= b; i++) {
        const v = fy * fx[i];
        if (v > buf[row + i]) buf[row + i] = v;
      }
    }
  }
  const img = new Uint8ClampedArray(S * S * 4);
  for (let k = 0; k < S * S; k++) {
    const m = buf[k];
    img[4 * k] = 255 * m;
    img[4 * k + 1] = 255 * (1 - m);
    img[4 * k + 3] = 255 * m + 150 * (1 - m);
  }
  return img;
}

function renderTile(field, { z, x, y }) {
  return field.renderTile(z, x, y, { size: S });
}

const lines = [];
const say = (l) => {
  lines.push(l);
  console.log(l);
};

say(`Node ${process.version}; median of ${RUNS} runs; tile ${TILE.z}/${TILE.x}/${TILE.y}, 256×256`);
say("");
say("| N points | (a) prototype ms | (b) separable JS ms | (c) rgeofield ms | (a)/(c) | (b)/(c) | max diff (c) vs (a) | max diff (c) vs (b) |");
say("|---|---|---|---|---|---|---|---|");
const pointsMs = {};
for (const n of [10, 100, 1000, 10000]) {
  const fc = scene("Points", n);
  const pts = pointsOf(fc);
  const field = Field.fromRGeoJSON(fc);
  const c = time(RUNS * 3, () => renderTile(field, TILE), WARM);
  const b = time(RUNS, () => separableTile(pts, TILE));
  const a = time(quick && n >= 1000 ? 1 : RUNS, () => prototypeTile(pts, TILE));
  pointsMs[n] = c.ms;
  say(`| ${n} | ${a.ms.toFixed(1)} | ${b.ms.toFixed(2)} | ${c.ms.toFixed(3)} | ${(a.ms / c.ms).toFixed(0)}× | ${(b.ms / c.ms).toFixed(1)}× | ${maxDiff(c.out, a.out)} | ${maxDiff(c.out, b.out)} |`);
  field.free();
}

say("");
say("| scene (rgeofield only) | N | ms | × points case |");
say("|---|---|---|---|");
for (const kind of KINDS.slice(1)) {
  for (const n of [1000, 10000]) {
    const field = Field.fromRGeoJSON(scene(kind, n));
    const c = time(RUNS * 3, () => renderTile(field, TILE), WARM);
    say(`| ${kind} | ${n} | ${c.ms.toFixed(3)} | ${(c.ms / pointsMs[n]).toFixed(2)} |`);
    field.free();
  }
}

say("");
say("| 1920×1080 viewport (z14, tiles of 256; units over the 3×3 benchmark tiles unless spread) | N | tiles | total ms |");
say("|---|---|---|---|");
const tiles = viewportTiles();
for (const kind of ["Points", "Mixed", "Points spread over the viewport"]) {
  const field = Field.fromRGeoJSON(kind.startsWith("Points spread") ? viewportScene(10000) : scene(kind, 10000));
  const v = time(RUNS, () => {
    for (const [z, x, y] of tiles) field.renderTile(z, x, y);
  }, 1);
  say(`| ${kind} | 10000 | ${tiles.length} | ${v.ms.toFixed(2)} |`);
  field.free();
}

// A city's road network: 1 500 street segments and 100 facilities, its z15 viewport.
say("");
say("| street scene (1 500 segments + 100 facilities), 1920×1080 at z15 | tiles | total ms | ms per tile | × points case (10 000, one tile) |");
say("|---|---|---|---|---|");
{
  const field = Field.fromRGeoJSON(streets());
  const zTiles = viewportTiles(STREETS_ZOOM);
  const v = time(RUNS, () => {
    for (const [z, x, y] of zTiles) field.renderTile(z, x, y);
  }, 1);
  const per = v.ms / zTiles.length;
  say(`| Streets | ${zTiles.length} | ${v.ms.toFixed(2)} | ${per.toFixed(3)} | ${(per / pointsMs[10000]).toFixed(2)} |`);
  field.free();
}
