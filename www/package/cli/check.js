// `rgeofield check ROUTE FILE`: the compliance report of a route (Field.checkRoute, format §5) as
// text or JSON; exit status 1 when the route is not compliant.
import { number, parseCommand, UsageError } from "./args.js";
import { InputError, loadField, readText } from "./load.js";

export const summary = "check a route against restrictions (exit 1 when not compliant)";

export const help = `Usage: rgeofield check ROUTE FILE [options]

Checks the route in ROUTE (a GeoJSON LineString, a Feature holding one, or an array of
positions) against the restrictions of FILE (RGeoJSON, ED-318 or ED-269) and prints the report:
length, energy, risk, cost, the largest value Ω reached and every violation.

Options:
  --json             the report as JSON (checkRoute's result)
  --limit X          Ω must stay below X, in (0, 1] (default 1)
  --lambda X         λ of cost = ∫(1 + λ·T(Ω)) ds (default 1)
  --time T           the field at one instant (RFC 3339 or ms since 1970)
  --departure T      a flight leaving at T (with --speed)
  --speed M          metres per second over the ground (with --departure)
  --altitude M       metres above ground
  -h, --help         this help

Exit status: 0 compliant, 1 not compliant (or a file could not be loaded), 2 bad arguments.`;

/** The route-check options common to check and plan, read from parsed values. */
export const FLIGHT_OPTIONS = {
  limit: { type: "string" },
  lambda: { type: "string" },
  time: { type: "string" },
  departure: { type: "string" },
  speed: { type: "string" },
  altitude: { type: "string" },
};

/** The options object of checkRoute/planRoute from the command line's values. */
export function flightOptions(values) {
  const out = {};
  for (const key of ["limit", "lambda", "speed", "altitude"]) {
    if (values[key] !== undefined) out[key] = number(values[key], `--${key}`);
  }
  for (const key of ["time", "departure"]) {
    if (values[key] !== undefined) out[key] = /^-?\d+(\.\d+)?$/.test(values[key]) ? Number(values[key]) : values[key];
  }
  return out;
}

/** Runs `call`, turning a rejected option (kind "option") into a usage error. */
export function withOptions(call) {
  try {
    return call();
  } catch (e) {
    if (e.kind === "option") throw new UsageError(e.message);
    throw e;
  }
}

export async function run(argv, io) {
  const parsed = parseCommand(argv, { options: { ...FLIGHT_OPTIONS, json: { type: "boolean" } }, positionals: ["ROUTE", "FILE"] });
  if (!parsed) return io.out(help);
  const [routeFile, file] = parsed.positionals;
  const options = flightOptions(parsed.values);
  const route = await readText(routeFile);
  const field = await loadField(file);
  let report;
  try {
    report = withOptions(() => field.checkRoute(route, options));
  } catch (e) {
    if (e instanceof UsageError) throw e;
    throw new InputError(routeFile, e.message, e.kind);
  }
  const units = field.units;
  field.free();
  if (parsed.values.json) io.out(JSON.stringify(report, null, 2));
  else io.out(describe(report, units));
  return report.compliant ? 0 : 1;
}

/** The report for people: numbers rounded for reading, one line per violation. */
function describe(r, units) {
  const lines = [
    `${r.compliant ? "compliant" : "NOT COMPLIANT"}: largest value ${r.maxValue.toFixed(4)}`,
    `length  ${round(r.length)} m`,
    `energy  ${round(r.energy)}`,
    `risk    ${Number.isFinite(r.risk) ? round(r.risk) : "infinite"}`,
    `cost    ${Number.isFinite(r.cost) ? round(r.cost) : "infinite"}`,
  ];
  if (r.violations.length) lines.push(`violations (${r.violations.length}):`);
  for (const v of r.violations) {
    const unit = units[v.unit];
    const where = unit ? `${unit.path}${unit.collection ? ` (${unit.collection})` : ""}` : `unit ${v.unit}`;
    lines.push(`  segment ${v.segment}: ${where} from ${round(v.enter)} m to ${round(v.exit)} m, peak ${v.peak.toFixed(4)}`);
  }
  return lines.join("\n");
}

const round = (x) => (Math.abs(x) >= 100 ? Math.round(x).toString() : x.toPrecision(3));
