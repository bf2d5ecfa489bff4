// The fleet simulation (www/app/fleet-sim.js, benches/fleet.mjs) through the installed package:
// collaborative planning files no conflicting flight and every flight's flown check is compliant;
// the independent baseline, on the same requests, does conflict on a scene built for it; no flight
// beats its solo optimum (by more than the planner's 1 %). Space-time planning runs when the
// package has it.
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { describe, test } from "node:test";
import { FLEET_DEFAULTS, FleetRun, hasSpaceTime, legsOf, makeRequests, soloPlans } from "../../www/app/fleet-sim.js";
import { overheads, summarize } from "../../www/app/fleet-stats.js";
import { ROOT, withInstalledPackage } from "./helpers.mjs";

let rg;
let spaceTime;
withInstalledPackage((module) => {
  rg = module;
  spaceTime = hasSpaceTime(rg);
});

/** The collaborative modes this package has. */
const collaborative = () => (spaceTime ? ["conservative", "spaceTime"] : ["conservative"]);

// Two crossing streams over a tower at the origin (planar, 150-unit kernel): depots west and
// south, destinations east and north, 30 departures within one minute, so that flights planned
// without regard for each other meet near the middle.
const TOWER = JSON.stringify({ type: "Point", coordinates: [0, 0], repulsion: [[22500, 0], [0, 22500]] });
const SIDE = [-400, 0, 400];
const CROSSING = {
  depots: [...SIDE.map((y) => ({ name: `west ${y}`, at: [-2000, y] })), ...SIDE.map((x) => ({ name: `south ${x}`, at: [x, -2000] }))],
  destinations: [...SIDE.map((y) => ({ name: `east ${y}`, at: [2000, y] })), ...SIDE.map((x) => ({ name: `north ${x}`, at: [x, 2000] }))],
};

/** Runs `mode` over the requests: its summary and each flight's overhead against its solo optimum. */
function fly(text, mode, requests, solo, options) {
  const run = new FleetRun(rg, text, mode, requests, solo, options).runAll();
  const conflicts = run.conflicts();
  const summary = summarize(run, conflicts);
  const over = overheads(run);
  run.free();
  return { summary, conflicts, over };
}

/**
 * The solo optimum is the static planner's plan, itself within 1 % of the best route (the
 * planner's quality bar, BENCHMARKS.md "Routes"): a plan made another way (space-time) may come
 * out that much cheaper, and no more.
 */
const SOLO_TOLERANCE = 0.01;

function assertCollaborative({ summary, conflicts, over }, mode) {
  // Not vacuous: a third of the requests at least are flown (the others wait on the ground, then give up).
  assert.ok(summary.flights >= summary.requests / 3, `${mode}: ${summary.flights} of ${summary.requests} flown`);
  assert.deepEqual(conflicts, [], `${mode}: no two filed flights in each other's field at the limit`);
  assert.equal(summary.compliant, summary.flights, `${mode}: every flown check compliant`);
  for (const o of over) assert.ok(o.cost >= -SOLO_TOLERANCE, `${mode} ${o.id}: cost ${o.cost} below its solo optimum`);
}

describe("fleet simulation", () => {
  test("a flight's legs split at its hovers, and its arrival counts them", () => {
    const plan = { geometry: { coordinates: [[0, 0], [100, 0], [100, 50], [200, 50]] }, properties: { waits: [{ vertex: 2, seconds: 7 }] } };
    const length = (p) => p.slice(1).reduce((s, q, i) => s + Math.hypot(q[0] - p[i][0], q[1] - p[i][1]), 0);
    const { legs, arrival } = legsOf(plan, 1000, 10, length);
    assert.deepEqual(legs, [
      { positions: [[0, 0], [100, 0], [100, 50]], departure: 1000 },
      { positions: [[100, 50], [200, 50]], departure: 1000 + 15000 + 7000 },
    ]);
    assert.equal(arrival, 1000 + 15000 + 7000 + 10000);
  });

  test("crossing streams: collaborative plans do not conflict; the independent baseline does", () => {
    const options = { load: { coordinates: "planar" }, span: 60000, maxDelays: 6 };
    const requests = makeRequests(CROSSING, { count: 30, seed: 1, span: options.span });
    const solo = soloPlans(rg, TOWER, requests, options);
    assert.ok(solo.every((s) => s.plan), "every request has a solo optimum");
    const independent = fly(TOWER, "independent", requests, solo, options);
    assert.equal(independent.summary.flights, 30);
    assert.ok(independent.conflicts.length > 0, "flights planned alone meet each other");
    assert.ok(independent.summary.compliant < 30, "some flown checks among the others' flights fail");
    for (const o of independent.over) assert.ok(Math.abs(o.cost) < 1e-9, "independent plans are the solo optima");
    for (const mode of collaborative()) assertCollaborative(fly(TOWER, mode, requests, solo, options), mode);
  });

  test("space-time planning runs when the package has it, and says so when it does not", (t) => {
    const field = rg.Field.fromRGeoJSON(TOWER, { coordinates: "planar" });
    const ask = () => field.planRoute([-2000, 0], [2000, 0], { departure: FLEET_DEFAULTS.start, speed: 15, spaceTime: true });
    if (spaceTime) assert.equal(ask().properties.compliant, true);
    else {
      assert.throws(ask, (e) => e.kind === "option" && /spaceTime/.test(e.message));
      t.diagnostic("space-time planning is absent from this package: only the conservative planner is the collaborative mode");
    }
    field.free();
  });

  test("the bundled city: its sites are clear of its restrictions; a small fleet there files no conflict", () => {
    const text = readFileSync(join(ROOT, "www/data/columbus.rgeojson"), "utf8");
    const sites = JSON.parse(readFileSync(join(ROOT, "www/data/columbus-sites.json"), "utf8"));
    const field = rg.Field.fromRGeoJSON(text);
    assert.deepEqual(field.issues, []);
    assert.ok(sites.depots.length >= 3 && sites.destinations.length >= 10);
    for (const s of [...sites.depots, ...sites.destinations]) {
      assert.ok(field.valueAt(s.at[0], s.at[1]) < FLEET_DEFAULTS.limit / 10, `${s.name} is clear`);
    }
    field.free();
    const options = { span: 600000, maxDelays: 6 };
    const requests = makeRequests(sites, { count: 30, seed: 3, span: options.span });
    const solo = soloPlans(rg, text, requests, options);
    for (const mode of collaborative()) assertCollaborative(fly(text, mode, requests, solo, options), mode);
  });
});
