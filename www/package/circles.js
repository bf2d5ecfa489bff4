// Circles on rgeofield's sphere: distances, the circle around a box and the box around a
// circle, containment. Internal: sources.js re-exports what is public.

/**
 * The radius (m) of the sphere rgeofield measures on: the core's `earthRadius()` (WGS 84's
 * semi-major axis, format §2). Search circles are measured on it. Written out here because this
 * module does not load the wasm; tests/e2e/package.test.mjs checks it against the core's.
 */
export const EARTH_RADIUS_M = 6378137;

/** The mean Earth radius (m) with which the LAR backend's haversine measures its radius filter. */
export const LAR_EARTH_RADIUS_M = 6371008.8;

const RAD = Math.PI / 180;

/**
 * Great-circle distance in metres between two positions given in degrees, on a sphere of
 * `radius` m (default LAR_EARTH_RADIUS_M: as the LAR backend measures).
 */
export function haversine(lat1, lon1, lat2, lon2, radius = LAR_EARTH_RADIUS_M) {
  const s = Math.sin(((lat2 - lat1) * RAD) / 2);
  const t = Math.sin(((lon2 - lon1) * RAD) / 2);
  const h = s * s + Math.cos(lat1 * RAD) * Math.cos(lat2 * RAD) * t * t;
  return 2 * radius * Math.asin(Math.min(1, Math.sqrt(h)));
}

/** Metres between two positions on rgeofield's sphere (EARTH_RADIUS_M). */
export const metres = (a, b) => haversine(a.lat, a.lon, b.lat, b.lon, EARTH_RADIUS_M);

/**
 * The circle `{lat, lon, radius}` (degrees, metres on rgeofield's sphere) around a box: its
 * centre and farthest corner. (The LAR backend's sphere is smaller: the circle it filters with is
 * 0.1 % larger, never smaller, than asked.)
 */
export function circleOfBounds(south, west, north, east) {
  const centre = { lat: (south + north) / 2, lon: (west + east) / 2 };
  const corners = [[south, west], [north, east], [south, east], [north, west]];
  const radius = Math.max(...corners.map(([lat, lon]) => metres(centre, { lat, lon })));
  return { ...centre, radius };
}

/** True when circle `outer` contains circle `inner` (both `{lat, lon, radius}`). */
export function covers(outer, inner) {
  return metres(outer, inner) + inner.radius <= outer.radius;
}

/** True when two circles overlap. */
export function overlaps(a, b) {
  return metres(a, b) < a.radius + b.radius;
}

/** Reads a search circle `{lat, lon, radius}` and throws when it is out of range. */
export function checkCircle({ lat, lon, radius }) {
  if (!Number.isFinite(lat) || Math.abs(lat) > 90) throw new RangeError(`latitude ${lat} is outside -90…90`);
  if (!Number.isFinite(lon) || Math.abs(lon) > 180) throw new RangeError(`longitude ${lon} is outside -180…180`);
  if (!Number.isFinite(radius) || radius <= 0) throw new RangeError(`radius ${radius} must be a positive number of metres`);
  return { lat, lon, radius };
}

/**
 * The box `[west, south, east, north]` (degrees) around a circle: its extent in latitude and, at
 * the latitude farthest from the equator, in longitude (so the box holds the whole circle),
 * rounded outward to 1e-6°. A circle reaching a pole or crossing the antimeridian gets every
 * longitude (-180…180): more than it needs, never less.
 */
export function boxOfCircle({ lat, lon, radius }) {
  const dLat = (radius / EARTH_RADIUS_M) / RAD;
  const south = Math.max(-90, lat - dLat);
  const north = Math.min(90, lat + dLat);
  const far = Math.max(Math.abs(south), Math.abs(north));
  const dLon = far >= 90 ? 360 : dLat / Math.cos(far * RAD);
  let [west, east] = [lon - dLon, lon + dLon];
  if (west < -180 || east > 180) [west, east] = [-180, 180];
  const down = (v) => Math.floor(v * 1e6) / 1e6;
  const up = (v) => Math.ceil(v * 1e6) / 1e6;
  return [Math.max(-180, down(west)), Math.max(-90, down(south)), Math.min(180, up(east)), Math.min(90, up(north))];
}
