// planRoute in space and time (format §5.5): a flight planned against where an agent is when
// the drone gets there, through the installed npm package.
import assert from "node:assert/strict";
import { after, before, describe, test } from "node:test";
import { installPackage } from "./helpers.mjs";

let project;
let rg;

before(async () => {
  project = await installPackage();
  rg = await project.importConsumer();
});
after(() => project?.cleanup());

const T = Date.parse("2026-06-01T14:00:00Z");
const iso = (ms) => new Date(ms).toISOString();

// A static wall along x = 500 up to y = 300; an agent leaves its end at second 40 and flies
// north at 10 m/s, one vertex a second, across the drone's line y = 500 at second 60.
function scene() {
  const wall = { type: "LineString", coordinates: [[500, -3000], [500, 300]], repulsion: [[900, 0], [0, 900]] };
  const field = rg.Field.fromRGeoJSON(wall, { coordinates: "planar" });
  const n = 121;
  field.upsert("agent", {
    type: "Feature",
    properties: { times: Array.from({ length: n }, (_, k) => iso(T + 1000 * (40 + k))) },
    geometry: { type: "LineString", coordinates: Array.from({ length: n }, (_, k) => [500, 300 + 10 * k]), repulsion: [[900, 0], [0, 900]] },
  });
  return field;
}

const from = [0, 500];
const to = [1000, 500];
const base = { limit: 0.5, lambda: 0.2, margin: 1000, speed: 10 };

describe("planRoute spaceTime", () => {
  test("leaving at second 20 the drone passes behind the agent, straight, compliant flown", () => {
    const field = scene();
    const flight = { ...base, departure: T + 20000 };
    const plan = field.planRoute(from, to, { ...flight, spaceTime: true });
    assert.ok(plan.properties.length < 1001, `length ${plan.properties.length}`);
    assert.equal(plan.properties.compliant, true);
    assert.equal(plan.properties.waits, undefined, "no hovers");
    const flown = field.checkRoute(plan, { limit: 0.5, lambda: 0.2, departure: flight.departure, speed: 10 });
    assert.equal(flown.compliant, true);
    assert.ok(Math.abs(flown.cost - plan.properties.cost) <= 1e-9 * flown.cost);
    // The agent crossed the line at second 60; the drone gets there at second 70.
    const conservative = field.planRoute(from, to, flight);
    assert.ok(conservative.properties.length > plan.properties.length + 1,
      `conservative ${conservative.properties.length}, space-time ${plan.properties.length}`);
    field.free();
  });

  test("wait and spaceTime need a flight; wait and repulsion need spaceTime", () => {
    const field = scene();
    assert.throws(() => field.planRoute(from, to, { spaceTime: true }), /spaceTime and wait need departure and speed/);
    assert.throws(() => field.planRoute(from, to, { ...base, departure: T, spaceTime: false, wait: { max: 5 } }), /wait and repulsion need spaceTime/);
    assert.throws(() => field.planRoute(from, to, { ...base, departure: T, wait: { max: -1 } }), /wait\.max must be a finite number/);
    const repulsion = [[100, 0], [0, 100]];
    assert.throws(() => field.planRoute(from, to, { ...base, departure: T, repulsion }), /wait and repulsion need spaceTime/);
    assert.throws(() => field.planRoute(from, to, { ...base, departure: T, spaceTime: true, repulsion: [[1, 0], [0, -1]] }),
      (e) => e.kind === "option" && /repulsion/.test(e.message));
    assert.throws(() => rg.validateOptions("plan", { ...base, departure: T, spaceTime: true, repulsion: "wide" }),
      (e) => e.kind === "option" && /repulsion/.test(e.message));
    field.free();
  });
});

// Two crossing flights planned and filed in order (format §8.4): "a" west to east along y = 0,
// "b" south to north along x = 0, at the crossing when "a" is there unless it gives way.
describe("planRoute spaceTime among filed flights", () => {
  const REPULSION = [[100, 0], [0, 100]];
  const flight = (departure) => ({ limit: 0.5, lambda: 0.2, resolution: 2, margin: 80, departure, speed: 10 });
  // In space and time, planned for the repulsion it is filed with.
  const spaceTime = (departure) => ({ ...flight(departure), spaceTime: true, repulsion: REPULSION });
  const filed = (departure) => ({ departure, speed: 10, repulsion: REPULSION });
  const twoFlights = () => {
    const field = rg.Field.fromRGeoJSON({ type: "Point", coordinates: [-5000, -5000] }, { coordinates: "planar" });
    const a = field.planRoute([-40, 0], [40, 0], spaceTime(T));
    field.fileFlight("a", a, filed(T));
    return field;
  };
  const [from, to, departure] = [[0, -100], [0, 100], T - 6000];

  test("the second passes behind the first, shorter than the conservative plan, and files without conflict", () => {
    const field = twoFlights();
    const plan = field.planRoute(from, to, spaceTime(departure));
    const conservative = field.planRoute(from, to, flight(departure));
    assert.equal(plan.properties.compliant, true);
    assert.ok(plan.properties.length < conservative.properties.length - 10,
      `space-time ${plan.properties.length}, conservative ${conservative.properties.length}`);
    field.fileFlight("b", plan, filed(departure));
    assert.deepEqual(field.conflicts({ limit: 0.5 }), []);
    assert.deepEqual(field.conflicts(), []);
    // The conservative plan keeps clear too; the straight line does not.
    field.fileFlight("b", conservative, filed(departure));
    assert.deepEqual(field.conflicts({ limit: 0.5 }), []);
    field.fileFlight("b", [from, to], filed(departure));
    assert.equal(field.conflicts({ limit: 0.5 }).length, 1);
    field.free();
  });

  test("a plan that hovers is filed with its hovers", () => {
    const field = twoFlights();
    const plan = field.planRoute(from, to, { ...spaceTime(departure), wait: { max: 30 } });
    assert.ok(plan.properties.waits?.length > 0, "it waits for the first flight to pass");
    assert.ok(plan.properties.length < 201, `length ${plan.properties.length}`);
    field.fileFlight("b", plan, filed(departure));
    assert.deepEqual(field.conflicts({ limit: 0.5 }), []);
    // Its positions alone, without the hovers, are at the crossing with "a".
    field.fileFlight("b", plan.geometry, filed(departure));
    assert.equal(field.conflicts({ limit: 0.5 }).length, 1);
    const bad = { ...plan, properties: { ...plan.properties, waits: [{ vertex: plan.geometry.coordinates.length - 1, seconds: 1 }] } };
    assert.throws(() => field.fileFlight("b", bad, filed(departure)), /a hover must be at a vertex before the last/);
    field.free();
  });

  test("just behind the first, the second keeps clear both ways: neither in the other's field filed", () => {
    // Leaving 5.75 s before "a", "b" would pass so close behind it that "a", flying on, met a
    // vertex the field holds "b" at (format §8.4); planned for its repulsion, it keeps wider.
    const field = twoFlights();
    const late = T - 5750;
    const plan = field.planRoute(from, to, spaceTime(late));
    assert.ok(plan.properties.length < 205, `length ${plan.properties.length}`);
    field.fileFlight("b", plan, filed(late));
    assert.deepEqual(field.conflicts({ limit: 0.5 }), []);
    assert.ok(field.conflicts({ limit: 1e-6 })[0]?.maxValue > 0.3, "the two come close");
    field.free();
  });
});
