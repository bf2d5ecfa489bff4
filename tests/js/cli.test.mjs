// The rgeofield CLI (pkg/cli/, the package's bin) run as a child process: validate, check, plan
// and render against the Node build's own results, --help, and the errors of bad arguments.
import assert from "node:assert/strict";
import { readFile, writeFile } from "node:fs/promises";
import { join } from "node:path";
import { after, before, test } from "node:test";
import { cli, decodePng, DEMO, LAFAYETTE, rgeofield, tempDir } from "./cli-helpers.mjs";

let tmp;
let Field;
let lafayette;
const CROSSING = { type: "LineString", coordinates: [[-86.95, 40.4], [-86.88, 40.43]] };
const FREE = { type: "LineString", coordinates: [[-86.6, 40.7], [-86.59, 40.71]] };

before(async () => {
  tmp = await tempDir();
  ({ Field } = await rgeofield());
  lafayette = await readFile(LAFAYETTE, "utf8");
  await writeFile(join(tmp.dir, "crossing.json"), JSON.stringify(CROSSING));
  await writeFile(join(tmp.dir, "free.json"), JSON.stringify(FREE));
  const repeated = '{"type":"Feature","properties":{"name":"a","name":"b"},"geometry":{"type":"Point","coordinates":[-86.9,40.4]}}';
  await writeFile(join(tmp.dir, "warning.rgeojson"), repeated);
  await writeFile(join(tmp.dir, "broken.rgeojson"), '{"type": "FeatureCollection", "features": [');
});
after(() => tmp?.cleanup());

const issueLines = (file, issues) => issues.map((i) => `${file}:${i.path}: ${i.severity}: ${i.message}`);

test("validate: a clean document passes (exit 0) with its unit count", async () => {
  const field = Field.fromRGeoJSON(lafayette);
  const { code, stdout } = await cli(["validate", LAFAYETTE]);
  assert.equal(code, 0);
  assert.equal(stdout.trim(), `${LAFAYETTE}: ${field.unitCount} units loaded, 0 errors, 0 warnings`);
  field.free();
});

test("validate: rejected features are listed with their paths and severities, exit 1", async () => {
  const field = Field.fromRGeoJSON(await readFile(DEMO, "utf8"));
  const errors = field.issues.filter((i) => i.severity === "error");
  assert.ok(errors.length > 0, "demo.rgeojson holds rejected features");
  const { code, stdout } = await cli(["validate", DEMO]);
  assert.equal(code, 1);
  const lines = stdout.trim().split("\n");
  assert.deepEqual(lines.slice(0, -1), issueLines(DEMO, field.issues));
  assert.match(lines.at(-1), new RegExp(`${errors.length} errors`));
  field.free();
});

test("validate: warnings alone pass (exit 0); several files, --json one object each", async () => {
  const warned = join(tmp.dir, "warning.rgeojson");
  const field = Field.fromRGeoJSON(await readFile(warned, "utf8"));
  assert.deepEqual(field.issues.map((i) => i.severity), ["warning"]);
  const text = await cli(["validate", warned]);
  assert.equal(text.code, 0);
  assert.equal(text.stdout.split("\n")[0], issueLines(warned, field.issues)[0]);
  const json = await cli(["validate", "--json", warned, DEMO]);
  assert.equal(json.code, 1, "an error in any file fails the run");
  const [first, second] = json.stdout.trim().split("\n").map((l) => JSON.parse(l));
  assert.deepEqual(first, { file: warned, units: 1, issues: field.issues });
  assert.equal(second.file, DEMO);
  assert.ok(second.issues.some((i) => i.severity === "error"));
  field.free();
});

test("validate -: the document on standard input", async () => {
  const { code, stdout } = await cli(["validate", "-"], { input: '{"type": "Point", "coordinates": [-86.9, 40.4]}' });
  assert.equal(code, 0);
  assert.equal(stdout.trim(), "-: 1 unit loaded, 0 errors, 0 warnings");
});

test("validate: a file that is missing or not JSON is an error naming it (exit 1)", async () => {
  const missing = await cli(["validate", join(tmp.dir, "nope.rgeojson")]);
  assert.equal(missing.code, 1);
  assert.match(missing.stdout, /nope\.rgeojson: error: no such file/);
  const broken = await cli(["validate", "--json", join(tmp.dir, "broken.rgeojson")]);
  assert.equal(broken.code, 1);
  assert.equal(JSON.parse(broken.stdout).kind, "json");
});

test("check --json prints checkRoute's report; exit 1 for a route that is not compliant", async () => {
  const field = Field.fromRGeoJSON(lafayette);
  const expected = JSON.parse(JSON.stringify(field.checkRoute(CROSSING, { lambda: 2 })));
  assert.equal(expected.compliant, false);
  const { code, stdout } = await cli(["check", join(tmp.dir, "crossing.json"), LAFAYETTE, "--json", "--lambda", "2"]);
  assert.equal(code, 1);
  assert.deepEqual(JSON.parse(stdout), expected);
  field.free();
});

test("check as text: the verdict, the numbers and one line per violation naming the unit", async () => {
  const field = Field.fromRGeoJSON(lafayette);
  const report = field.checkRoute(CROSSING);
  const { code, stdout } = await cli(["check", join(tmp.dir, "crossing.json"), LAFAYETTE]);
  assert.equal(code, 1);
  assert.match(stdout, /^NOT COMPLIANT: largest value 1\.0000\n/);
  assert.match(stdout, new RegExp(`length  ${Math.round(report.length)} m`));
  const violations = stdout.split("\n").filter((l) => l.startsWith("  segment "));
  assert.equal(violations.length, report.violations.length);
  assert.ok(violations[0].includes(field.units[report.violations[0].unit].path));
  const free = await cli(["check", join(tmp.dir, "free.json"), LAFAYETTE]);
  assert.equal(free.code, 0);
  assert.match(free.stdout, /^compliant: /);
  field.free();
});

test("plan prints planRoute's Feature (negative longitudes as positionals), or writes it with --out", async () => {
  const field = Field.fromRGeoJSON(lafayette);
  const [from, to] = [[-86.95, 40.4], [-86.88, 40.43]];
  const expected = JSON.parse(JSON.stringify(field.planRoute(from, to, { resolution: 40 })));
  const { code, stdout } = await cli(["plan", "-86.95,40.4", "-86.88,40.43", LAFAYETTE, "--resolution", "40"]);
  assert.equal(code, 0);
  const plan = JSON.parse(stdout);
  assert.deepEqual(plan, expected);
  assert.equal(plan.type, "Feature");
  assert.equal(plan.properties.compliant, true);
  const out = join(tmp.dir, "plan.geojson");
  assert.equal((await cli(["plan", "-86.95,40.4", "-86.88,40.43", LAFAYETTE, "--resolution", "40", "--out", out])).code, 0);
  assert.deepEqual(JSON.parse(await readFile(out, "utf8")), expected);
  field.free();
});

test("plan: no route from inside a restriction is exit 1 with the core's reason", async () => {
  const field = Field.fromRGeoJSON(lafayette);
  const at = JSON.parse(field.toGeoJSON()).features.find((f) => f.geometry.type === "Point").geometry.coordinates;
  assert.equal(field.valueAt(at[0], at[1]), 1, "a point unit restricts its own position fully");
  const { code, stderr } = await cli(["plan", `${at[0]},${at[1]}`, "-86.6,40.7", LAFAYETTE]);
  assert.equal(code, 1);
  assert.match(stderr, /^rgeofield plan: .*start/m);
  field.free();
});

test("render writes renderTile's pixels as PNG, at --size and with --ramp", async () => {
  const field = Field.fromRGeoJSON(lafayette);
  for (const [size, ramp] of [[256, "prototype"], [512, "heat"]]) {
    const out = join(tmp.dir, `tile-${size}.png`);
    const args = ["render", LAFAYETTE, "14/4236/6177", out, "--ramp", ramp];
    if (size !== 256) args.push("--size", String(size));
    assert.equal((await cli(args)).code, 0);
    const png = decodePng(await readFile(out));
    assert.equal(png.width, size);
    assert.equal(png.height, size);
    assert.deepEqual(png.rgba, new Uint8Array(field.renderTile(14, 4236, 6177, { size, ramp }).buffer));
  }
  field.free();
});

test("--help on each command: its usage on standard output, exit 0", async () => {
  for (const name of ["validate", "check", "plan", "render", "tiles"]) {
    const { code, stdout } = await cli([name, "--help"]);
    assert.equal(code, 0, name);
    assert.match(stdout, new RegExp(`^Usage: rgeofield ${name} `), name);
  }
  const top = await cli(["--help"]);
  assert.equal(top.code, 0);
  assert.match(top.stdout, /Commands:\n {2}validate .*\n {2}check .*\n {2}plan .*\n {2}render .*\n {2}tiles /);
});

test("bad arguments: a message saying what was expected and the usage line, exit 2", async () => {
  const cases = [
    [["nope"], /unknown command "nope"/],
    [[], /^Usage: rgeofield COMMAND/m],
    [["validate"], /expected FILE…, found 0 arguments/],
    [["check", "a.json"], /expected ROUTE FILE, found 1 argument/],
    [["check", "a.json", LAFAYETTE, "--limt", "0.5"], /Unknown option '--limt'/],
    [["check", join(tmp.dir, "free.json"), LAFAYETTE, "--limit", "2"], /limit must be in \(0, 1\]/],
    [["plan", "-86.9", "-86.8,40.4", LAFAYETTE], /the start must be LON,LAT/],
    [["plan", "-86.9,95", "-86.8,40.4", LAFAYETTE], /latitude in \[-90, 90\]/],
    [["render", LAFAYETTE, "12/1058", "x.png"], /the tile must be Z\/X\/Y/],
    [["render", LAFAYETTE, "3/8/0", "x.png"], /the tile's x must be an integer from 0 to 7/],
    [["render", LAFAYETTE, "3/1/1", "x.png", "--ramp", "nope"], /unknown ramp "nope"/],
    [["tiles", LAFAYETTE, "--zooms", "8-9", "--out", "x"], /--bbox is required/],
    [["tiles", LAFAYETTE, "--bbox", "-86,40,-87,41", "--zooms", "8", "--out", "x"], /west < east/],
    [["tiles", LAFAYETTE, "--bbox", "-87,40,-86,41", "--zooms", "14-8", "--out", "x"], /first zoom must not pass the last/],
    [["tiles", LAFAYETTE, "--bbox", "-87,40,-86,41", "--zooms", "8", "--out", "x", "--workers", "0"], /--workers must be an integer from 1 to 64/],
  ];
  for (const [args, message] of cases) {
    const { code, stderr, stdout } = await cli(args);
    assert.equal(code, 2, args.join(" "));
    assert.match(stderr + stdout, message, args.join(" "));
  }
});

test("a document that cannot be loaded, or an output that cannot be written, is exit 1 with the reason", async () => {
  const { code, stderr } = await cli(["render", join(tmp.dir, "broken.rgeojson"), "1/0/0", join(tmp.dir, "x.png")]);
  assert.equal(code, 1);
  assert.match(stderr, /^rgeofield render: .*broken\.rgeojson: .*JSON/);
  const unwritable = await cli(["render", LAFAYETTE, "1/0/0", join(tmp.dir, "no-such-folder", "x.png")]);
  assert.equal(unwritable.code, 1);
  assert.match(unwritable.stderr, /^rgeofield render: ENOENT: no such file or directory, open '.*no-such-folder\/x\.png'\n$/);
});
