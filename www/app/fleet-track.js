// A filed flight as the page draws it (?demo=fleet): its predicted track, a LineString with
// `properties.times` (format §8.2) that the layer holds as a temporary field, cut like a filed
// flight (format §8.4: vertices no farther apart than the kernel width, times from the core's
// lengths at the flight's speed, hovers held in place), and where the drone is at an instant.

/**
 * The track of a flight: `legs` as legsOf (app/fleet-sim.js) gives them, `speed` (m/s),
 * `spacing` (m), `lengthOf(positions)` the core's length of a route. Returns `{ positions, times }`
 * (times in ms, strictly increasing).
 */
export function trackOf(legs, speed, spacing, lengthOf) {
  const positions = [];
  const times = [];
  const push = (p, t) => {
    if (times.length && t <= times[times.length - 1]) return;
    positions.push(p);
    times.push(t);
  };
  legs.forEach((leg, k) => {
    let t = leg.departure;
    // A hover (the gap since the last leg's landing) is held at its point, a vertex per spacing.
    if (k > 0) {
      const from = times[times.length - 1];
      const step = (spacing / speed) * 1000;
      for (let h = from + step; h < t; h += step) push(positions[positions.length - 1], h);
    }
    push(leg.positions[0], t);
    for (let i = 1; i < leg.positions.length; i++) {
      const [a, b] = [leg.positions[i - 1], leg.positions[i]];
      const length = lengthOf([a, b]);
      const pieces = Math.max(1, Math.ceil(length / spacing));
      for (let j = 1; j <= pieces; j++) {
        const f = j / pieces;
        push([a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])], t + ((f * length) / speed) * 1000);
      }
      t += (length / speed) * 1000;
    }
  });
  return { positions, times };
}

/** The track as a temporary feature of the layer (lon/lat, kernel in metres). */
export function trackFeature(track, { name, kernel }) {
  return {
    type: "Feature",
    properties: { name, times: track.times.map((t) => new Date(t).toISOString()) },
    geometry: { type: "LineString", coordinates: track.positions, repulsion: [[kernel ** 2, 0], [0, kernel ** 2]] },
  };
}

/** Where the drone of `track` is at `time` (ms): [lon, lat], or null before it leaves and once it has landed. */
export function positionAt(track, time) {
  const { positions, times } = track;
  if (!times.length || time < times[0] || time >= times[times.length - 1]) return null;
  let lo = 0;
  let hi = times.length - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (times[mid] <= time) lo = mid;
    else hi = mid;
  }
  const span = times[hi] - times[lo];
  const f = span > 0 ? (time - times[lo]) / span : 0;
  const [a, b] = [positions[lo], positions[hi]];
  return [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])];
}
