// Temporary units at scale (wasm in Node): 1 000 agents report a 10-vertex predicted track once
// a second (Field.upsert) over a 10 000-unit static field ("Mixed" scene of benches/scenes.mjs,
// 3×3 z14 tiles around Lafayette). Measures the upsert cost per agent, the tiles the updates
// touch per second (what a map redraws), expiry, and — as the baseline, in the same process —
// re-loading the whole document, which is what a client without upsert would do per update.
// The upsert time includes the binding's JSON.stringify of the feature object and the
// returned bounds; not building the object.
// Usage: node benches/live.mjs [--quick]   (build first: bash scripts/build.sh)

import { Field, memoryBytes } from "../pkg/node/index.js";
import { median } from "./timing.mjs";
import { R, TILE, mulberry32, mercatorY, position, scene } from "./scenes.mjs";

const quick = process.argv.includes("--quick");
const [AGENTS, SECONDS, STATIC] = quick ? [200, 3, 2000] : [1000, 10, 10000];
const VERTICES = 10;
const STEP_S = 10; // seconds between predicted positions
const SPEED = 12; // m/s
const T0 = Date.parse("2026-06-01T14:00:00Z");
const M = (R * Math.PI) / 180; // metres per degree of latitude

const doc = scene("Mixed", STATIC);
const field = Field.fromRGeoJSON(doc);
const rng = mulberry32(2026);
const agents = Array.from({ length: AGENTS }, (_, i) => {
  const [lon, lat] = position(rng);
  return { id: `agent-${i}`, lon, lat, heading: 2 * Math.PI * rng() };
});

const iso = (ms) => new Date(ms).toISOString();
function track(a, now) {
  const coordinates = [];
  const times = [];
  const k = M * Math.cos((a.lat * Math.PI) / 180);
  for (let v = 0; v < VERTICES; v++) {
    const d = SPEED * STEP_S * v;
    coordinates.push([a.lon + (d * Math.sin(a.heading)) / k, a.lat + (d * Math.cos(a.heading)) / M]);
    times.push(iso(now + STEP_S * 1000 * v));
  }
  return {
    type: "Feature",
    properties: { agent: a.id, times },
    geometry: { type: "LineString", coordinates, repulsion: [[14400, 0], [0, 14400]] },
  };
}

function tilesOf(bounds, z) {
  const n = 2 ** z;
  const tiles = new Set();
  const tx = (lon) => Math.min(n - 1, Math.max(0, Math.floor(((lon + 180) / 360) * n)));
  const ty = (lat) => Math.min(n - 1, Math.max(0, Math.floor(mercatorY(lat) * n)));
  for (const [w, s, e, nn] of bounds) {
    for (let y = ty(nn); y <= ty(s); y++) for (let x = tx(w); x <= tx(e); x++) tiles.add(y * n + x);
  }
  return tiles.size;
}

const memoryAtStart = memoryBytes();
const perAgent = [];
const perSecond = [];
const tiles = { 14: [], 16: [] };
const expiry = [];
for (let s = 0; s < SECONDS; s++) {
  const now = T0 + 1000 * s;
  const bounds = [];
  const start = process.hrtime.bigint();
  for (const a of agents) {
    const k = M * Math.cos((a.lat * Math.PI) / 180);
    a.lon += (SPEED * Math.sin(a.heading)) / k;
    a.lat += (SPEED * Math.cos(a.heading)) / M;
    a.heading += 0.05 * (rng() - 0.5);
    const feature = track(a, now); // what the agent sends, built outside the timing
    const t = process.hrtime.bigint();
    const touched = field.upsert(a.id, feature, { expires: now + STEP_S * 1000 * VERTICES });
    perAgent.push(Number(process.hrtime.bigint() - t) / 1e3);
    bounds.push(...touched.bounds);
  }
  perSecond.push(Number(process.hrtime.bigint() - start) / 1e6);
  for (const z of [14, 16]) tiles[z].push(tilesOf(bounds, z));
  const t = process.hrtime.bigint();
  field.expire(now);
  expiry.push(Number(process.hrtime.bigint() - t) / 1e6);
}
// A longer run for memory: as many simulated seconds again, without timing (an hour's worth of
// updates in the full run would take minutes): the instance's memory must not keep growing.
const memoryAfterFirst = memoryBytes();
for (let s = SECONDS; s < 2 * SECONDS + (quick ? 0 : 50); s++) {
  const now = T0 + 1000 * s;
  for (const a of agents) field.upsert(a.id, track(a, now), { expires: now + STEP_S * 1000 * VERTICES });
  field.expire(now);
}
const memoryAtEnd = memoryBytes();
if (field.liveIds.length !== AGENTS || field.unitCount !== STATIC + AGENTS * VERTICES) {
  throw new Error(`expected ${AGENTS} agents and ${STATIC + AGENTS * VERTICES} units, found ${field.liveIds.length} and ${field.unitCount}`);
}

// The same updates as JSON text (what a WebSocket message already is): no stringify in the binding.
const asText = [];
for (let r = 0; r < 3; r++) {
  const now = T0 + 1000 * (2 * SECONDS + 60 + r);
  const texts = agents.map((a) => JSON.stringify(track(a, now)));
  const t = process.hrtime.bigint();
  agents.forEach((a, k) => field.upsert(a.id, texts[k], { expires: now + STEP_S * 1000 * VERTICES }));
  asText.push(Number(process.hrtime.bigint() - t) / 1e6);
}

// Baseline: the whole document (static units and every agent's track, as timed points) loaded
// again, once per update without upsert.
const now = T0 + 1000 * SECONDS;
const whole = { type: "FeatureCollection", features: [...doc.features] };
for (const a of agents) {
  const f = track(a, now);
  f.geometry.coordinates.forEach((c, v) => {
    const t = now + STEP_S * 1000 * v;
    whole.features.push({
      type: "Feature",
      properties: { time: { start: iso(t - (STEP_S * 500)), end: iso(t + STEP_S * 500) } },
      geometry: { type: "Point", coordinates: c, repulsion: [[14400, 0], [0, 14400]] },
    });
  });
}
const text = JSON.stringify(whole);
const reloads = [];
for (let k = 0; k < (quick ? 2 : 5); k++) {
  const t = process.hrtime.bigint();
  Field.fromRGeoJSON(text).free();
  reloads.push(Number(process.hrtime.bigint() - t) / 1e6);
}

// Drawing with the agents held: tiles at z16 over the middle of the area, with and without.
const rendered = (f) => {
  const t = process.hrtime.bigint();
  for (let dx = 0; dx < 4; dx++) for (let dy = 0; dy < 4; dy++) f.renderTile(16, 4 * TILE.x + dx, 4 * TILE.y + dy, {});
  return Number(process.hrtime.bigint() - t) / 1e6 / 16;
};
const staticOnly = Field.fromRGeoJSON(doc);
rendered(field);
const tileLive = median([0, 1, 2].map(() => rendered(field)));
const tileStatic = median([0, 1, 2].map(() => rendered(staticOnly)));

const mib = (b) => `${(b / 2 ** 20).toFixed(2)} MiB`;
const p95 = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(0.95 * (xs.length - 1))];
const f1 = (x) => x.toFixed(1);
console.log(`${AGENTS} agents × ${VERTICES}-vertex tracks at 1 Hz over ${STATIC} static units, ${SECONDS} s simulated`);
console.log("| measure | value |");
console.log("|---|---:|");
console.log(`| upsert per agent, median | ${f1(median(perAgent))} µs |`);
console.log(`| upsert per agent, p95 | ${f1(p95(perAgent))} µs |`);
console.log(`| all ${AGENTS} upserts of one second, median | ${f1(median(perSecond))} ms |`);
console.log(`| all ${AGENTS} upserts given as JSON text, median of 3 | ${f1(median(asText))} ms |`);
console.log(`| expire per second, median | ${median(expiry).toFixed(2)} ms |`);
console.log(`| tiles invalidated per second, z14 (area: 9 tiles) | ${median(tiles[14])} |`);
console.log(`| tiles invalidated per second, z16 (area: 144 tiles) | ${median(tiles[16])} |`);
console.log(`| baseline: re-load the whole document (${whole.features.length} features), median | ${f1(median(reloads))} ms |`);
console.log(`| re-load / upsert of one agent | ${f1(median(reloads) / (median(perAgent) / 1e3))}× |`);
console.log(`| wasm memory: at start / after ${SECONDS} s / after ${2 * SECONDS + (quick ? 0 : 50)} s of updates | ${mib(memoryAtStart)} / ${mib(memoryAfterFirst)} / ${mib(memoryAtEnd)} |`);
console.log(`| z16 tile with the agents held / static field only | ${tileLive.toFixed(2)} / ${tileStatic.toFixed(2)} ms |`);
