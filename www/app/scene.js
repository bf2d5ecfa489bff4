// ?static=N: N synthetic static units (the benchmark's large field), generated in the page: points
// and ellipses, seeded, uniform over a box around the first view, in the collection SYNTHETIC. A
// source for AreaLoader (rgeofield/sources' Source: has, load, documents, clear) that holds them
// all from the first load on, so panning never fetches again.
import { mulberry32 } from "./random.js";

export const SYNTHETIC = "SYNTHETIC";

/** N features around `view` ({ lat, lon }) within ±dLon, ±dLat degrees; kernels of 60–160 m. */
export function syntheticFeatures(n, view, { dLon = 0.08, dLat = 0.05, seed = 7 } = {}) {
  const rng = mulberry32(seed);
  const features = [];
  for (let i = 0; i < n; i++) {
    const lon = view.lon + dLon * (2 * rng() - 1);
    const lat = view.lat + dLat * (2 * rng() - 1);
    const k = 60 + 100 * rng();
    const repulsion = [[k * k, 0], [0, k * k]];
    let geometry;
    if (i % 2) {
      geometry = { type: "Point", coordinates: [lon, lat], repulsion };
    } else {
      const [a, b, th] = [30 + 120 * rng(), 30 + 120 * rng(), Math.PI * rng()];
      const [s, c] = [Math.sin(th), Math.cos(th)];
      geometry = { type: "Ellipse", coordinates: [lon, lat], shape: [[a * c, -b * s], [a * s, b * c]], repulsion };
    }
    features.push({ type: "Feature", properties: { name: `synthetic ${i + 1}` }, geometry });
  }
  return features;
}

/** The Source of ?static=N: one document, written once. */
export function syntheticSource(n, view) {
  let text = null;
  return {
    label: `the ${n} synthetic units (?static=${n})`,
    has: () => text !== null,
    meets: () => text !== null,
    load: async () => {
      if (text) return false;
      text = JSON.stringify({ type: "FeatureCollection", features: syntheticFeatures(n, view) });
      return true;
    },
    documents: () => (text ? [{ text, collection: SYNTHETIC }] : []),
    clear: () => {
      text = null;
    },
  };
}
