// Web Mercator tiles of a box (format §4.2: tiles numbered as in OpenStreetMap, y southwards).

/** The tile column of longitude `lon` at zoom `z` (clamped to the world). */
export function tileX(lon, z) {
  const n = 2 ** z;
  return Math.min(n - 1, Math.max(0, Math.floor(((lon + 180) / 360) * n)));
}

/** The tile row of latitude `lat` at zoom `z` (clamped to the world). */
export function tileY(lat, z) {
  const n = 2 ** z;
  const phi = (lat * Math.PI) / 180;
  const v = 0.5 - Math.log((1 + Math.sin(phi)) / (1 - Math.sin(phi))) / (4 * Math.PI);
  return Math.min(n - 1, Math.max(0, Math.floor(v * n)));
}

/** Every tile [z, x, y] meeting the box [west, south, east, north] at zooms lo…hi, zoom by zoom, row by row. */
export function tilesOf([west, south, east, north], [lo, hi]) {
  const out = [];
  for (let z = lo; z <= hi; z++) {
    for (let y = tileY(north, z); y <= tileY(south, z); y++) {
      for (let x = tileX(west, z); x <= tileX(east, z); x++) out.push([z, x, y]);
    }
  }
  return out;
}
