// The route worker: plans and checks routes off the page's thread (planning takes a good part of
// a second). A module worker; import maps do not reach workers, so the package is imported by URL.
//
//   → { type: "data", doc }                               the field's RGeoJSON (replaces the last;
//                                                          the temporary units held are kept)
//   → { type: "live", upserts: [[id, feature, options]], removes: [id] }   temporary units
//   → { type: "plan", id, from, to, options }             planRoute, then checkRoute
//   → { type: "check", id, route, options }               checkRoute
//   ← { id, ok: true, route, report, ms }  |  { id, ok: false, error }
//   ← { id, progress }  (planning under way)  |  { violation }  (a CSP violation in the worker)
//
// `route` is [[lon, lat], …]; `report` is checkRoute's answer (each violation with the unit's
// `name`), its `profile` { distance, value } Ω at PROFILE_POINTS positions evenly spaced along
// the route (distance in metres from the start), in the field of the check: at `time`, or at
// the moment each is flown (`departure` + distance / `speed`), at `altitude`.
//
// The page's import map does not reach workers: the package's web build ("rgeofield" in the
// page, the "." export of pkg/package.json) is imported by its URL under the dev server's /pkg/.
import init, { Field } from "/pkg/rgeofield.js";
import { resolveAround } from "/pkg/timezones.js";

const PROFILE_POINTS = 200;

let field = null;
/** The temporary units: id → [feature, options], applied again to each new field. */
const live = new Map();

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
  const report = field.checkRoute(route, { ...check, profile: PROFILE_POINTS });
  if (report.violations.length) {
    const units = field.units;
    for (const v of report.violations) {
      const name = units[v.unit]?.properties?.name;
      v.name = typeof name === "string" ? name : (units[v.unit]?.path ?? `unit ${v.unit}`);
    }
  }
  return { id, ok: true, route, report, ms: performance.now() - start };
}

async function handle(message) {
  await init();
  const start = performance.now();
  if (message.type === "data") {
    // Documents (texts, as the sources received them) or one document; one that fails keeps the last field.
    const options = message.collections ? { collections: message.collections } : undefined;
    const next = Array.isArray(message.doc) ? Field.fromDocuments(message.doc, options) : Field.fromRGeoJSON(message.doc, options);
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
  // Weekly schedules in a named time zone: their offsets from Intl for a month around the time.
  resolveAround(field, message.options?.departure ?? message.options?.time);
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
      (reply) => reply && self.postMessage(reply, [reply.report.profile.distance.buffer, reply.report.profile.value.buffer]),
      (error) => data.id != null && self.postMessage({ id: data.id, ok: false, error: error?.message ?? String(error) }),
    );
};
