// rgeofield/timezones through the installed package: UTC offsets read from Intl around the
// daylight-saving changes of 2026 (compared with the known EDT/EST and CEST/CET offsets), and
// fields given those tables, active and inactive on both sides of a change — the README's
// stadium example among them, at exactly the instants the README names.
import assert from "node:assert/strict";
import { readFile, writeFile } from "node:fs/promises";
import { join } from "node:path";
import { pathToFileURL } from "node:url";
import { after, before, describe, test } from "node:test";
import { installPackage, ROOT } from "./helpers.mjs";

let project;
let rg; // "rgeofield"
let tz; // "rgeofield/timezones", as the consumer project resolves it

before(async () => {
  project = await installPackage();
  rg = await project.importConsumer();
  await writeFile(join(project.dir, "timezones.mjs"), 'export * from "rgeofield/timezones";\n');
  tz = await import(pathToFileURL(join(project.dir, "timezones.mjs")).href);
});
after(() => project?.cleanup());

const INDY = "America/Indiana/Indianapolis";
const ZURICH = "Europe/Zurich";
const ms = (s) => Date.parse(s);
const HOUR = 3_600_000;
const DAY = 24 * HOUR;

/** The offset (minutes) a table gives at `t`. */
function offsetIn(rows, t) {
  const row = rows.find(([from, to]) => from <= t && t < to);
  assert.ok(row, `the table covers ${new Date(t).toISOString()}`);
  return row[2];
}

describe("zoneTable", () => {
  test("Indianapolis: EDT (−4 h) until 1 November 2026 06:00 UTC, EST (−5 h) from then", () => {
    const rows = tz.zoneTable(INDY, ms("2026-10-01T00:00:00Z"), ms("2026-12-01T00:00:00Z"));
    assert.deepEqual(rows, [
      [ms("2026-10-01T00:00:00Z"), ms("2026-11-01T06:00:00Z"), -240],
      [ms("2026-11-01T06:00:00Z"), ms("2026-12-01T00:00:00Z"), -300],
    ]);
    assert.equal(offsetIn(rows, ms("2026-11-01T05:59:59.999Z")), -4 * 60);
    assert.equal(offsetIn(rows, ms("2026-11-01T06:00:00Z")), -5 * 60);
  });

  test("Zurich: CET (+1 h), CEST (+2 h) from 29 March 01:00 UTC, CET from 25 October 01:00 UTC", () => {
    const rows = tz.zoneTable(ZURICH, ms("2026-01-01T00:00:00Z"), ms("2027-01-01T00:00:00Z"));
    assert.deepEqual(rows, [
      [ms("2026-01-01T00:00:00Z"), ms("2026-03-29T01:00:00Z"), 60],
      [ms("2026-03-29T01:00:00Z"), ms("2026-10-25T01:00:00Z"), 120],
      [ms("2026-10-25T01:00:00Z"), ms("2027-01-01T00:00:00Z"), 60],
    ]);
  });

  test("a zone without changes is one row; half-hour offsets are kept; bad input throws RangeError", () => {
    assert.deepEqual(tz.zoneTable("Asia/Kolkata", 0, DAY), [[0, DAY, 330]]);
    assert.equal(tz.utcOffset("America/St_Johns", ms("2026-07-01T12:00:00Z")), -150);
    assert.throws(() => tz.zoneTable("Mars/Olympus_Mons", 0, DAY), RangeError);
    assert.throws(() => tz.zoneTable(ZURICH, DAY, 0), RangeError);
    assert.throws(() => tz.zoneTable(ZURICH, 0, NaN), RangeError);
  });
});

/** The stadium example of README.md ("Time windows and altitude", its first JSON block). */
async function readmeStadium() {
  const readme = await readFile(join(ROOT, "README.md"), "utf8");
  const section = readme.split("### Time windows and altitude")[1];
  return JSON.parse(section.split("```json")[1].split("```")[0]);
}

/** The README's claims, as tests/native/time_zone.rs checks them with hand-written tables. */
const README_CLAIMS = [
  ["2026-10-31T13:59:59Z", false],
  ["2026-10-31T14:00:00Z", true],
  ["2026-11-01T06:59:59Z", true],
  ["2026-11-01T07:00:00Z", false],
  ["2026-11-07T14:59:59Z", false],
  ["2026-11-07T15:00:00Z", true],
  ["2026-11-08T06:59:59Z", true],
  ["2026-11-08T07:00:00Z", false],
];

function active(field, time) {
  const at = field.at({ time });
  try {
    return at.unitCount === 1;
  } finally {
    at.free();
  }
}

describe("resolveTimeZones", () => {
  test("the README's stadium: unresolved, every instant counts; resolved, exactly the README's instants", async () => {
    const field = rg.Field.fromRGeoJSON(await readmeStadium());
    assert.deepEqual(field.timeZones, [INDY]);
    assert.deepEqual(field.unresolvedTimeZones(ms("2026-11-03T17:00:00Z")), [INDY]);
    assert.equal(active(field, "2026-11-03T17:00:00Z"), true, "a Tuesday, but unknown is never free");
    assert.deepEqual(
      field.issues.map((i) => [i.path, i.severity]),
      [["properties.time.weekly.timeZone", "warning"]],
      "the load warns that the zone has no table",
    );
    const done = tz.resolveTimeZones(field, ms("2026-10-01T00:00:00Z"), ms("2026-12-31T00:00:00Z"));
    assert.deepEqual(done.resolved, [INDY]);
    assert.deepEqual(done.unknown, []);
    assert.equal(done.from, ms("2026-10-01T00:00:00Z") - tz.TABLE_MARGIN);
    assert.deepEqual(field.unresolvedTimeZones(ms("2026-10-01T00:00:00Z"), ms("2026-12-31T00:00:00Z")), []);
    for (const [time, expected] of README_CLAIMS) assert.equal(active(field, time), expected, time);
    assert.equal(active(field, "2026-11-03T17:00:00Z"), false);
    assert.deepEqual(tz.resolveTimeZones(field, ms("2026-11-01T00:00:00Z")).resolved, [], "nothing left to do");
    field.free();
  });

  test("Zurich: a Saturday night is five hours long in March and seven in October", () => {
    const night = {
      type: "Feature",
      properties: { time: { weekly: { days: "Sat", start: "22:00", end: "04:00", timeZone: ZURICH } } },
      geometry: { type: "Point", coordinates: [8.54, 47.37] },
    };
    const field = rg.Field.fromRGeoJSON(night);
    tz.resolveTimeZones(field, ms("2026-03-01T00:00:00Z"), ms("2026-11-01T00:00:00Z"));
    for (const [time, expected] of [
      ["2026-03-28T20:59:59Z", false],
      ["2026-03-28T21:00:00Z", true], // 22:00 CET
      ["2026-03-29T01:59:59Z", true], // 03:59:59 CEST
      ["2026-03-29T02:00:00Z", false],
      ["2026-10-24T19:59:59Z", false],
      ["2026-10-24T20:00:00Z", true], // 22:00 CEST
      ["2026-10-25T02:59:59Z", true], // 03:59:59 CET
      ["2026-10-25T03:00:00Z", false],
    ]) {
      assert.equal(active(field, time), expected, time);
    }
    field.free();
  });

  test("resolveAround: a month around an instant, once; an unknown zone stays unresolved (active)", () => {
    const doc = {
      type: "FeatureCollection",
      features: [INDY, "Mars/Olympus_Mons"].map((timeZone, k) => ({
        type: "Feature",
        properties: { time: { weekly: { days: "Sat", start: "10:00", end: "02:00", timeZone } } },
        geometry: { type: "Point", coordinates: [k, 0] },
      })),
    };
    const field = rg.Field.fromRGeoJSON(doc);
    const t = ms("2026-11-07T14:30:00Z");
    const done = tz.resolveAround(field, t);
    assert.deepEqual(done.resolved, [INDY]);
    assert.deepEqual(done.unknown, ["Mars/Olympus_Mons"]);
    assert.equal(done.from, t - tz.AROUND_BEFORE - tz.TABLE_MARGIN);
    assert.equal(done.to, t + tz.AROUND_AFTER + tz.TABLE_MARGIN);
    assert.deepEqual(field.unresolvedTimeZones(t), ["Mars/Olympus_Mons"]);
    const at = field.at({ time: t });
    assert.equal(at.unitCount, 1, "only the unknown zone's unit counts at 09:30 EST");
    assert.equal(at.valueAt(1, 0), 1);
    at.free();
    assert.equal(tz.resolveAround(field, null), null);
    assert.equal(tz.resolveAround(field, "2026-11-10T00:00:00Z"), null, "Indianapolis is resolved there; Mars is not to be");
    assert.equal(tz.isKnownZone("Mars/Olympus_Mons"), false);
    assert.equal(tz.resolveAround(field, "2027-03-01T00:00:00Z").resolved[0], INDY, "a time further on: resolved again");
    field.free();
  });

  test("the load option timeZones takes the same tables; bad tables are errors with kinds", () => {
    const rows = tz.zoneTable(INDY, ms("2026-10-01T00:00:00Z"), ms("2026-12-01T00:00:00Z"));
    const doc = {
      type: "Feature",
      properties: { time: { weekly: { days: "Sat", start: "10:00", end: "02:00", timeZone: INDY } } },
      geometry: { type: "Point", coordinates: [0, 0] },
    };
    const field = rg.Field.fromRGeoJSON(doc, { timeZones: { [INDY]: rows } });
    assert.equal(active(field, "2026-11-07T14:59:59Z"), false);
    assert.equal(active(field, "2026-11-07T15:00:00Z"), true);
    assert.throws(() => field.setTimeZones({ [INDY]: [[0, 1, 0], [2, 3, 0]] }), { kind: "input", message: /must follow each other/ });
    assert.throws(() => field.setTimeZones(5), { kind: "input" });
    assert.throws(() => rg.Field.fromRGeoJSON(doc, { timeZones: { [INDY]: [[1, 0, 0]] } }), { kind: "option", message: /^invalid option timeZones: America\/Indiana\/Indianapolis: interval 0: expected finite times/ });
    assert.throws(() => field.unresolvedTimeZones("noon"), { kind: "input" });
    assert.equal(active(field, "2026-11-07T15:00:00Z"), true, "a refused table changed nothing");
    field.free();
  });
});
