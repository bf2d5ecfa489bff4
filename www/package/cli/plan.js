// `rgeofield plan LON,LAT LON,LAT FILE`: a compliant route of low cost (Field.planRoute, format
// §5.5) as a GeoJSON Feature on standard output (or --out).
import { writeFile } from "node:fs/promises";
import { lonLat, number, parseCommand, UsageError } from "./args.js";
import { FLIGHT_OPTIONS, flightOptions, withOptions } from "./check.js";
import { InputError, loadField } from "./load.js";

export const summary = "plan a compliant route between two positions (GeoJSON out)";

export const help = `Usage: rgeofield plan LON,LAT LON,LAT FILE [options]

Plans a route from the first position to the second (degrees) that keeps the value Ω of the
restrictions in FILE below the limit, at low cost, and prints it as a GeoJSON
Feature<LineString> whose properties hold its check (length, energy, risk, cost, maxValue,
compliant, violations) and the planning grid (cells, resolution).

Options:
  --out FILE         write the Feature there instead of standard output
  --resolution M     grid cell size in metres (default: 1/256 of the search box)
  --margin M         metres added around the start–goal box (default: a quarter of the distance)
  --limit, --lambda, --time, --departure, --speed, --altitude   as for check
  -h, --help         this help

Exit status: 0 planned, 1 no route (the reason is printed) or a file that could not be loaded,
2 bad arguments.`;

export async function run(argv, io) {
  const parsed = parseCommand(argv, {
    options: { ...FLIGHT_OPTIONS, out: { type: "string" }, resolution: { type: "string" }, margin: { type: "string" } },
    positionals: ["LON,LAT", "LON,LAT", "FILE"],
  });
  if (!parsed) return io.out(help);
  const [fromText, toText, file] = parsed.positionals;
  const from = lonLat(fromText, "the start");
  const to = lonLat(toText, "the goal");
  const options = flightOptions(parsed.values);
  for (const key of ["resolution", "margin"]) {
    if (parsed.values[key] !== undefined) options[key] = number(parsed.values[key], `--${key}`);
  }
  const field = await loadField(file);
  let plan;
  try {
    plan = withOptions(() => field.planRoute(from, to, options));
  } catch (e) {
    if (e instanceof UsageError) throw e;
    throw new InputError("plan", e.message, e.kind);
  } finally {
    field.free();
  }
  const text = JSON.stringify(plan);
  if (parsed.values.out !== undefined) await writeFile(parsed.values.out, text + "\n");
  else io.out(text);
  return 0;
}
