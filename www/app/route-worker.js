// The route worker: plans and checks routes off the page's thread (planning takes a good part of
// a second). A module worker; import maps do not reach workers, so the package is imported by URL.
//
//   → { type: "data", doc }                               the field's RGeoJSON (replaces the last;
//                                                          the temporary units held are kept)
//   → { type: "live", upserts: [[id, feature, options]], removes: [id] }   temporary units
//   → { type: "plan", id, from, to, options }             planRoute, then the check and the profile
//   → { type: "check", id, route, options }               checkRoute and the profile
//   ← { id, ok: true, route, report, profile, ms }  |  { id, ok: false, error }
//   ← { id, progress }  (planning under way)  |  { violation }  (a CSP violation in the worker)
//
// `route` is [[lon, lat], …]; `report` is checkRoute's answer (each violation with the unit's
// `name`); `profile` is { d, omega }: Ω at
// PROFILE_POINTS positions evenly spaced along the route (d in metres from the start).
import init, { Field } from "/pkg/rgeofield.js";

const PROFILE_POINTS = 200;
const EARTH_RADIUS = 6371008.8;

let field = null;
/** The temporary units: id → [feature, options], applied again to each new field. */
const live = new Map();

/** Metres between two [lon, lat] positions (east–north frame at their middle). */
function distance([x0, y0], [x1, y1]) {
  const k = Math.PI / 180;
  const dx = (x1 - x0) * k * Math.cos(((y0 + y1) / 2) * k);
  return EARTH_RADIUS * Math.hypot(dx, (y1 - y0) * k);
}

/**
 * Ω at PROFILE_POINTS positions evenly spaced along `coords`: in the field at `altitude`, at the
 * moment each is flown (`departure` + distance / `speed`), or at `time`.
 */
function profileOf(coords, { time, altitude, departure, speed } = {}) {
  const cumulative = [0];
  for (let i = 1; i < coords.length; i++) cumulative.push(cumulative[i - 1] + distance(coords[i - 1], coords[i]));
  const total = cumulative.at(-1);
  const n = total > 0 ? PROFILE_POINTS : 1;
  const d = new Float64Array(n);
  const xy = new Float64Array(2 * n);
  let seg = 1;
  for (let i = 0; i < n; i++) {
    const s = n === 1 ? 0 : (total * i) / (n - 1);
    while (seg < coords.length - 1 && cumulative[seg] < s) seg++;
    const [a, b] = [coords[seg - 1] ?? coords[0], coords[seg] ?? coords[0]];
    const len = cumulative[seg] - cumulative[seg - 1] || 1;
    const t = Math.min(1, Math.max(0, (s - cumulative[seg - 1]) / len));
    d[i] = s;
    xy[2 * i] = a[0] + t * (b[0] - a[0]);
    xy[2 * i + 1] = a[1] + t * (b[1] - a[1]);
  }
  if (departure != null && speed > 0) {
    const omega = new Float64Array(n);
    const t0 = typeof departure === "number" ? departure : Date.parse(departure);
    for (let i = 0; i < n; i++) {
      const at = field.at(altitude == null ? { time: t0 + (1000 * d[i]) / speed } : { time: t0 + (1000 * d[i]) / speed, altitude });
      omega[i] = at.valueAt(xy[2 * i], xy[2 * i + 1]);
      at.free();
    }
    return { d, omega };
  }
  if (time != null || altitude != null) {
    const at = field.at(time == null ? { altitude } : altitude == null ? { time } : { time, altitude });
    const omega = at.sample(xy);
    at.free();
    return { d, omega };
  }
  return { d, omega: field.sample(xy) };
}

/** Field.upsert; the layer took the feature, so a refusal here is only logged (the unit is left out). */
function upsert(f, id, feature, options) {
  try {
    f.upsert(id, feature, options ?? undefined);
  } catch (e) {
    console.warn(`route worker: temporary unit ${id} left out: ${e.message}`);
  }
}

/** The options of `options` named in `keys` that are set. */
const pick = (options, keys) => Object.fromEntries(keys.filter((k) => options[k] != null).map((k) => [k, options[k]]));

function answer(id, route, options, start) {
  // With a departure and speed, each stretch is checked at the moment it is flown.
  const check = pick(options, options.departure != null ? ["limit", "lambda", "altitude", "departure", "speed"] : ["limit", "lambda", "altitude", "time"]);
  const report = field.checkRoute(route, check);
  if (report.violations.length) {
    const units = field.units;
    for (const v of report.violations) {
      const name = units[v.unit]?.properties?.name;
      v.name = typeof name === "string" ? name : (units[v.unit]?.path ?? `unit ${v.unit}`);
    }
  }
  return { id, ok: true, route, report, profile: profileOf(route, check), ms: performance.now() - start };
}

async function handle(message) {
  await init();
  const start = performance.now();
  if (message.type === "data") {
    const next = Field.fromRGeoJSON(message.doc); // a document that fails keeps the last field
    for (const [id, [feature, options]] of live) upsert(next, id, feature, options);
    field?.free();
    field = next;
    return null;
  }
  if (message.type === "live") {
    for (const id of message.removes) {
      live.delete(id);
      field?.remove(id);
    }
    for (const [id, feature, options] of message.upserts) {
      live.set(id, [feature, options]);
      if (field) upsert(field, id, feature, options);
    }
    return null;
  }
  if (!field) throw new Error("no restrictions are loaded yet");
  if (message.type === "plan") {
    const onProgress = (fraction) => { self.postMessage({ id: message.id, progress: fraction }); };
    // A departure and speed: planned in the field of the moment each stretch is flown.
    const plan = pick(message.options, message.options.departure != null ? ["limit", "lambda", "departure", "speed", "altitude"] : ["limit", "lambda", "time", "altitude"]);
    const feature = field.planRoute(message.from, message.to, { ...plan, onProgress });
    return answer(message.id, feature.geometry.coordinates, message.options, start);
  }
  if (message.type === "check") return answer(message.id, message.route, message.options, start);
  throw new Error(`unknown request ${message.type}`);
}

// A Content-Security-Policy violation in here (say, the wasm refused) is not seen by the page's
// document: it is passed on, and the page logs it.
self.addEventListener("securitypolicyviolation", (e) => {
  self.postMessage({ violation: `${e.effectiveDirective} blocked ${e.blockedURI || "(inline)"}` });
});

// One request at a time, in order (a "data" message is applied before the requests after it).
let queue = Promise.resolve();
self.onmessage = ({ data }) => {
  queue = queue
    .then(() => handle(data))
    .then(
      (reply) => reply && self.postMessage(reply, [reply.profile.d.buffer, reply.profile.omega.buffer]),
      (error) => data.id != null && self.postMessage({ id: data.id, ok: false, error: error?.message ?? String(error) }),
    );
};
