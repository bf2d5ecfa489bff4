// Benchmark scenes (same generator and shapes as benches/scenes.rs): N units uniform over the
// 3×3 tiles around z14 tile 4236/6177 (Lafayette, Indiana).
import { mulberry32 } from "../www/app/random.js";

export { mulberry32 };

export const TILE = { z: 14, x: 4236, y: 6177 };
export const R = 6378137;
const M = (R * Math.PI) / 180;

export const mercatorLat = (v) => (Math.atan(Math.sinh(Math.PI * (1 - 2 * v))) * 180) / Math.PI;
export const mercatorY = (lat) => {
  const s = Math.sin((lat * Math.PI) / 180);
  return 0.5 - Math.log((1 + s) / (1 - s)) / (4 * Math.PI);
};

export function position(rng) {
  const n = 2 ** TILE.z;
  const u = (TILE.x - 1 + 3 * rng()) / n;
  const v = (TILE.y - 1 + 3 * rng()) / n;
  return [u * 360 - 180, mercatorLat(v)];
}

const offset = (lon, lat, de, dn) => [lon + de / (M * Math.cos((lat * Math.PI) / 180)), lat + dn / M];
function rotated(a, b, th) {
  const [s, c] = [Math.sin(th), Math.cos(th)];
  const xy = (a * a - b * b) * c * s;
  return [[a * a * c * c + b * b * s * s, xy], [xy, a * a * s * s + b * b * c * c]];
}

export const KINDS = ["Points", "Anisotropic", "Lines", "Rectangles", "Ellipses", "Polygons", "Mixed", "Footprints"];
const K100 = [[10000, 0], [0, 10000]];

function geometry(kind, i, rng) {
  const [lon, lat] = position(rng);
  switch (kind) {
    case "Points":
      return { type: "Point", coordinates: [lon, lat], repulsion: [[62500, 0], [0, 62500]] };
    case "Anisotropic":
      return { type: "Point", coordinates: [lon, lat], repulsion: rotated(100 + 300 * rng(), 100 + 300 * rng(), Math.PI * rng()) };
    case "Lines": {
      const [len, th] = [100 + 500 * rng(), 2 * Math.PI * rng()];
      return { type: "LineString", coordinates: [[lon, lat], offset(lon, lat, len * Math.cos(th), len * Math.sin(th))], repulsion: K100 };
    }
    case "Rectangles":
      return { type: "Rectangle", coordinates: [[lon, lat], offset(lon, lat, 50 + 250 * rng(), 50 + 250 * rng())], repulsion: K100 };
    case "Ellipses": {
      const [a, b, th] = [50 + 200 * rng(), 50 + 200 * rng(), Math.PI * rng()];
      const [s, c] = [Math.sin(th), Math.cos(th)];
      return { type: "Ellipse", coordinates: [lon, lat], shape: [[a * c, -b * s], [a * s, b * c]], repulsion: K100 };
    }
    case "Polygons": {
      const r = 50 + 200 * rng();
      const ring = [0, 1, 2, 3, 4, 5].map((k) => {
        const th = (2 * Math.PI * (k % 5)) / 5;
        return offset(lon, lat, r * Math.cos(th), r * Math.sin(th));
      });
      return { type: "Polygon", coordinates: [ring], repulsion: K100 };
    }
    case "Mixed":
      return geometry(KINDS[i % 6], i, rng);
    case "Footprints":
      return footprint(lon, lat, rng);
    default:
      throw new Error(`unknown scene kind ${kind}`);
  }
}

/** A building-sized quadrilateral: a rotated rectangle of sides 60–140 m, corners moved by ≤ 10 m. */
function footprint(lon, lat, rng) {
  const [a, b, th] = [60 + 80 * rng(), 60 + 80 * rng(), Math.PI * rng()];
  const [s, c] = [Math.sin(th), Math.cos(th)];
  const ring = [[0, 0], [a, 0], [a, b], [0, b]].map(([u0, v0]) => {
    const [u, v] = [u0 + 20 * rng() - 10, v0 + 20 * rng() - 10];
    return offset(lon, lat, u * c - v * s, u * s + v * c);
  });
  ring.push(ring[0]);
  return { type: "Polygon", coordinates: [ring], repulsion: K100 };
}

/** The street scene's viewport zoom (1920×1080, centred on the benchmark tile's centre). */
export const STREETS_ZOOM = 15;

/**
 * A city's road network and facilities (as benches/scenes/mod.rs): 1 500 street segments (a
 * 28 × 28 grid of crossings 120 m apart, each moved by up to 15 m; its first 1 500 edges, 50 m
 * kernels) and 100 facilities (points, 250 m kernels, uniform over the grid).
 */
export function streets() {
  const rng = mulberry32(1500);
  const n = 2 ** TILE.z;
  const lon = ((TILE.x + 0.5) / n) * 360 - 180;
  const lat = mercatorLat((TILE.y + 0.5) / n);
  const side = 27 * 120;
  const nodes = [];
  for (let k = 0; k < 28 * 28; k++) {
    const [i, j] = [k % 28, Math.floor(k / 28)];
    const [de, dn] = [30 * rng() - 15, 30 * rng() - 15];
    nodes.push(offset(lon, lat, i * 120 - side / 2 + de, j * 120 - side / 2 + dn));
  }
  const geometries = [];
  for (let k = 0; k < 28 * 28; k++) {
    if (k % 28 < 27) geometries.push([k, k + 1]);
    if (Math.floor(k / 28) < 27) geometries.push([k, k + 28]);
  }
  const lines = geometries.slice(0, 1500).map(([a, b]) => ({
    type: "LineString", coordinates: [nodes[a], nodes[b]], repulsion: [[2500, 0], [0, 2500]] }));
  const points = [];
  for (let k = 0; k < 100; k++) {
    const [de, dn] = [side * (rng() - 0.5), side * (rng() - 0.5)];
    points.push({ type: "Point", coordinates: offset(lon, lat, de, dn), repulsion: [[62500, 0], [0, 62500]] });
  }
  const features = [...lines, ...points].map((geometry) => ({ type: "Feature", properties: {}, geometry }));
  return { type: "FeatureCollection", features };
}

/** A FeatureCollection of n units of one kind, seeded like benches/scenes.rs. */
export function scene(kind, n) {
  const rng = mulberry32(n * 7 + KINDS.indexOf(kind));
  const features = [];
  for (let i = 0; i < n; i++) features.push({ type: "Feature", properties: {}, geometry: geometry(kind, i, rng) });
  return { type: "FeatureCollection", features };
}

/** The tiles at zoom z (z14 unless given) covering a 1920×1080 viewport centred on the benchmark tile's centre. */
export function viewportTiles(z = TILE.z) {
  const k = 2 ** (z - TILE.z);
  const cx = (TILE.x + 0.5) * 256 * k;
  const cy = (TILE.y + 0.5) * 256 * k;
  const tiles = [];
  for (let ty = Math.floor((cy - 540) / 256); ty < Math.ceil((cy + 540) / 256); ty++)
    for (let tx = Math.floor((cx - 960) / 256); tx < Math.ceil((cx + 960) / 256); tx++) tiles.push([z, tx, ty]);
  return tiles;
}

/** Shifts every position of a geometry so that its first position lands on (lon, lat). */
function relocate(g, lon, lat) {
  const first = (c) => (typeof c[0] === "number" ? c : first(c[0]));
  const [x, y] = first(g.coordinates);
  const shift = (c) => (typeof c[0] === "number" ? [c[0] + lon - x, c[1] + lat - y] : c.map(shift));
  return { ...g, coordinates: shift(g.coordinates) };
}

/** n units at constant density over a square of side √n·300 m around Lafayette (≈ 11 per km²). */
export function spreadScene(kind, n) {
  const rng = mulberry32(n * 13 + KINDS.indexOf(kind));
  const side = Math.sqrt(n) * 300;
  const features = [];
  for (let i = 0; i < n; i++) {
    const [lon, lat] = offset(-86.92, 40.42, side * (rng() - 0.5), side * (rng() - 0.5));
    features.push({ type: "Feature", properties: {}, geometry: relocate(geometry(kind, i, rng), lon, lat) });
  }
  return { type: "FeatureCollection", features };
}

/** n query positions uniform over the square of spreadScene(·, nUnits), as [x0, y0, x1, y1, …]. */
export function spreadQueries(nUnits, n) {
  const rng = mulberry32(99);
  const side = Math.sqrt(nUnits) * 300;
  const xy = new Float64Array(2 * n);
  for (let i = 0; i < n; i++) {
    const [lon, lat] = offset(-86.92, 40.42, side * (rng() - 0.5), side * (rng() - 0.5));
    xy[2 * i] = lon;
    xy[2 * i + 1] = lat;
  }
  return xy;
}

/** n points uniform over the viewport of viewportTiles() (250 m kernels), seeded. */
export function viewportScene(n) {
  const tiles = viewportTiles();
  const [x0, y0] = [Math.min(...tiles.map((t) => t[1])), Math.min(...tiles.map((t) => t[2]))];
  const [x1, y1] = [Math.max(...tiles.map((t) => t[1])) + 1, Math.max(...tiles.map((t) => t[2])) + 1];
  const rng = mulberry32(n * 31 + 7);
  const m = 2 ** TILE.z;
  const features = [];
  for (let i = 0; i < n; i++) {
    const u = (x0 + (x1 - x0) * rng()) / m;
    const v = (y0 + (y1 - y0) * rng()) / m;
    features.push({ type: "Feature", properties: {},
      geometry: { type: "Point", coordinates: [u * 360 - 180, mercatorLat(v)], repulsion: [[62500, 0], [0, 62500]] } });
  }
  return { type: "FeatureCollection", features };
}

// xorshift64 as in benches/route.rs (BigInt for the 64-bit state).
export function xorshift(seed) {
  let s = BigInt.asUintN(64, BigInt(seed) | 1n);
  const next = () => {
    s ^= BigInt.asUintN(64, s << 13n);
    s ^= s >> 7n;
    s ^= BigInt.asUintN(64, s << 17n);
    return Number(s >> 11n) / 2 ** 53;
  };
  return (lo, hi) => lo + (hi - lo) * next();
}

/**
 * The route benchmarks' scene (as benches/route.rs): n units (4 points to 1 short line) over a
 * km × km square near 40° N, loaded with `Field` (the class of the package measured), and a
 * start and a goal near opposite corners where Ω ≤ 0.5.
 */
export function lonlatField(Field, n, km, seed) {
  const r = xorshift(seed);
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

/** A `vertices`-vertex LineString from a to b, each vertex jittered by up to 1e-4° (seeded). */
export function routeAcross(a, b, vertices, seed) {
  const r = xorshift(seed);
  const route = [];
  for (let k = 0; k < vertices; k++) {
    const t = k / (vertices - 1);
    route.push([a[0] + (b[0] - a[0]) * t + r(-1e-4, 1e-4), a[1] + (b[1] - a[1]) * t + r(-1e-4, 1e-4)]);
  }
  return { type: "LineString", coordinates: route };
}
