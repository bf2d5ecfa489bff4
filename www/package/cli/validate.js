// `rgeofield validate FILE…`: loads each document and lists its issues (format §1.7) with their
// paths and severities; exit status 1 when a feature was rejected or a file could not be loaded.
import { parseCommand } from "./args.js";
import { InputError, loadField } from "./load.js";

export const summary = "list the issues of restriction documents (exit 1 on errors)";

export const help = `Usage: rgeofield validate FILE… [--json]

Loads each RGeoJSON, ED-318 or ED-269 document (FILE "-": standard input) and prints one line
per issue: FILE:PATH: error|warning: message. An error rejected its feature; a warning says what
was repaired or ignored. Ends with a count per file.

Options:
  --json      one JSON object per file: { file, units, issues: [{ path, message, severity }] }
              (or { file, error, kind } for a file that could not be loaded)
  -h, --help  this help

Exit status: 0 when no feature was rejected, 1 when one was (or a file could not be loaded),
2 for bad arguments.`;

export async function run(argv, io) {
  const parsed = parseCommand(argv, { options: { json: { type: "boolean" } }, positionals: ["FILE…"] });
  if (!parsed) return io.out(help);
  let failed = false;
  for (const file of parsed.positionals) {
    const report = await validateFile(file);
    failed ||= report.error !== undefined || report.issues.some((i) => i.severity === "error");
    if (parsed.values.json) io.out(JSON.stringify(report));
    else io.out(describe(report));
  }
  return failed ? 1 : 0;
}

/** { file, units, issues } of a document that loaded, { file, error, kind } of one that did not. */
async function validateFile(file) {
  let field;
  try {
    field = await loadField(file);
  } catch (e) {
    if (!(e instanceof InputError)) throw e;
    return { file, error: e.message.slice(file.length + 2), kind: e.kind };
  }
  try {
    return { file, units: field.unitCount, issues: field.issues };
  } finally {
    field.free();
  }
}

function describe(report) {
  if (report.error !== undefined) return `${report.file}: error: ${report.error}`;
  const lines = report.issues.map((i) => `${report.file}:${i.path}: ${i.severity}: ${i.message}`);
  const errors = report.issues.filter((i) => i.severity === "error").length;
  const warnings = report.issues.length - errors;
  lines.push(`${report.file}: ${report.units} unit${report.units === 1 ? "" : "s"} loaded, ${plural(errors, "error")}, ${plural(warnings, "warning")}`);
  return lines.join("\n");
}

const plural = (n, word) => `${n} ${word}${n === 1 ? "" : "s"}`;
