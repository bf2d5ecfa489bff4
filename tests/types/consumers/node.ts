// A consumer of "rgeofield" in Node (the Node build: no init), type-checked with tsc --strict: options,
// results and errors are typed; each @ts-expect-error line is a misuse the types must refuse.
import {
  Field,
  earthRadius,
  touchedTiles,
  validateOptions,
  type AltitudeLayer,
  type CheckReport,
  type Conflict,
  type ErrorKind,
  type FieldError,
  type Issue,
  type LoadOptions,
  type Plan,
} from "rgeofield";

function isFieldError(e: unknown): e is FieldError {
  return e instanceof Error && typeof (e as { kind?: unknown }).kind === "string";
}

/** Every kind has a reading: a kind added to ErrorKind without one fails to compile here. */
function explain(kind: ErrorKind): string {
  switch (kind) {
    case "json":
    case "not-rgeojson":
      return "the file is not a document";
    case "nothing-loaded":
      return "every feature was rejected";
    case "option":
    case "limit":
    case "input":
      return "the call was given something it does not take";
    case "no-route":
    case "not-compliant":
      return "no compliant route";
    case "cancelled":
      return "cancelled";
    case "internal":
      return "a bug";
    default: {
      const never: never = kind;
      return never;
    }
  }
}

const options: LoadOptions = { combine: "max", cutoff: 1e-9, collections: ["HOSPITALS"], zoneTypes: ["PROHIBITED"] };
// @ts-expect-error: combine is "max" or "union"
const wrongRule: LoadOptions = { combine: "sum" };
// @ts-expect-error: unknown options are refused by the types too
const misspelt: LoadOptions = { cutof: 0.1 };
void wrongRule;
void misspelt;

/** The document's text, as a program reads it from a file or a request. */
declare const documentText: string;

let field: Field;
try {
  field = Field.fromRGeoJSON(documentText, options);
} catch (e) {
  if (isFieldError(e) && e.kind === "nothing-loaded") console.error(explain(e.kind), e.message);
  throw e;
}

const errors: Issue[] = field.issues.filter((i) => i.severity === "error");
for (const issue of errors) console.log(`${issue.path}: ${issue.message}`);
// @ts-expect-error: severity is "error" or "warning"
field.issues.filter((i) => i.severity === "fatal");

for (const unit of field.units) {
  if (unit === null) continue; // a removed temporary unit
  const collection: string | null = unit.collection;
  console.log(unit.path, unit.kind, collection, unit.id);
}
const counts = field.collections.map((c) => `${c.name ?? "(none)"}: ${c.loaded + c.rejected + c.excluded}`);
const mode: "lonlat" | "planar" = field.coordinates;
const [dx, dy]: [number, number] = field.gradientAt(-86.9, 40.4);
const nearest = field.unitsAt(-86.9, 40.4).map(({ unit, value }) => [unit, value]);
console.log(counts, mode, dx + dy, nearest, field.excluded.map((z) => z.reason));

const route = { type: "LineString" as const, coordinates: [[-86.95, 40.4], [-86.88, 40.43]] as [number, number][] };
const report: CheckReport = field.checkRoute(route, { limit: 0.9, profile: 16, departure: Date.now(), speed: 15 });
const worst = report.violations.reduce((m, v) => Math.max(m, v.peak), 0);
const profile: Float64Array | undefined = report.profile?.value;
console.log(report.compliant ? "compliant" : `not compliant (peak ${worst})`, profile?.length);
// @ts-expect-error: profile is a number of samples
field.checkRoute(route, { profile: true });
// @ts-expect-error: a report has no "ok"
console.log(report.ok);

let plan: Plan | null = null;
try {
  plan = field.planRoute([-86.95, 40.4], [-86.88, 40.43], { resolution: 50, onProgress: (f) => f < 1 });
} catch (e) {
  if (!isFieldError(e)) throw e;
  if (e.kind === "no-route" || e.kind === "not-compliant") console.log("no route:", e.message);
}
if (plan) {
  const { length, cells, compliant } = plan.properties;
  const ends = plan.geometry.coordinates;
  console.log(length, cells, compliant, ends.length, plan.geometry.type === "LineString");
}

// Across altitude layers: positions [x, y, altitude], the metres climbed, a 3-D check.
const layers: AltitudeLayer[] = [{ lower: 0, upper: 50 }, { lower: 50, upper: 150 }];
try {
  const high: Plan = field.planRoute([-86.95, 40.4, 25], [-86.88, 40.43], { layers, climb: { rate: 3, cost: 0.5 } });
  const climbed: number | undefined = high.properties.climbed;
  const flown: CheckReport = field.checkRoute(high, { departure: Date.now(), speed: 15, climb: { rate: 3 } });
  console.log(climbed, flown.compliant, high.geometry.coordinates[0]?.[2]);
} catch (e) {
  if (!isFieldError(e)) throw e;
}
// @ts-expect-error: a layer is { lower, upper }
field.planRoute([-86.95, 40.4], [-86.88, 40.43], { layers: [[0, 50]] });
// @ts-expect-error: checkRoute's climb has no cost
field.checkRoute(route, { climb: { cost: 1 } });

const touched = field.upsert("drone-1", { type: "Feature", geometry: { type: "Point", coordinates: [-86.9, 40.4] } }, { expires: "2030-01-01T00:00:00Z" });
const [west, south, east, north] = touched.bounds[0] ?? [0, 0, 0, 0];
const tiles: Uint32Array | undefined = touchedTiles(touched.bounds, 14);
const expired = field.expire(Date.now());
const removed = field.remove("drone-1");
const switched = field.switchedBetween("2030-01-01T00:00:00Z", Date.now());
console.log(west + south + east + north, tiles?.length, expired.ids, removed?.bounds.length, switched.all);
// @ts-expect-error: an instant is ms or RFC 3339 text
field.expire(new Date());

if (plan) field.fileFlight("flight-1", plan, { departure: Date.now(), speed: 12, repulsion: [[900, 0], [0, 900]] });
const refiled = field.fileFlight("flight-2", [[-86.9, 40.4], [-86.8, 40.5]], { departure: "2030-01-01T00:00:00Z", speed: 12 });
const conflicts: Conflict[] = field.conflicts({ limit: 0.5 });
for (const c of conflicts) {
  const [[ax, ay], [bx, by]] = c.positions;
  console.log(c.a, c.b, c.aInB, c.bInA, c.maxValue, c.time, ax + ay + bx + by, c.end - c.start, refiled.bounds.length);
}
// @ts-expect-error: a filed flight needs its departure and speed
field.fileFlight("flight-3", [[0, 0], [1, 1]], { speed: 12 });

const rgba: Uint8ClampedArray = field.renderTile(12, 1058, 1539, { size: 512, ramp: "heat" });
const area = field.renderArea(-87, 40.3, -86.8, 40.5, 64, 64, { ramp: [[0, [0, 0, 0, 0]], [1, [255, 0, 0, 255]]] });
// @ts-expect-error: no such ramp
field.renderTile(1, 0, 0, { ramp: "rainbow" });
console.log(rgba.length, area.length, earthRadius());

const later = field.at({ time: Date.now(), altitude: 120 });
later.setTimeZones({ "America/Indiana/Indianapolis": [[0, 1e13, -300]] });
console.log(later.unresolvedTimeZones(Date.now()), field.timeSpan?.[0]);
validateOptions("check", { limit: 2 });
// @ts-expect-error: validateOptions knows five calls
validateOptions("draw", {});
later.free();
field.free();
