// Filed flights through the installed package: fileFlight (a plan or any route flown from a
// departure at a speed, held as a predicted track), conflicts, re-filing and cancelling, and
// the errors of bad options.
import assert from "node:assert/strict";
import { describe, test } from "node:test";
import { withInstalledPackage } from "./helpers.mjs";

let rg;
withInstalledPackage((module) => (rg = module));

const T = Date.parse("2026-06-01T14:00:00Z");
const REPULSION = [[900, 0], [0, 900]];
const field = () => rg.Field.fromRGeoJSON({ type: "Point", coordinates: [5000, 5000] }, { coordinates: "planar" });
const flown = (departure) => ({ departure, speed: 10, repulsion: REPULSION });
// South to north along x = 500: at y = 500 fifty seconds after it leaves.
const NORTH = [[500, 0], [500, 1000]];

describe("fileFlight and conflicts", () => {
  test("a filed plan and a crossing route conflict where and when they meet", () => {
    const f = field();
    const plan = f.planRoute([0, 500], [1000, 500], { departure: T, speed: 10 });
    const touched = f.fileFlight("A", plan, flown(T));
    assert.ok(touched.bounds.length > 10, "a vertex every 30 units at most");
    f.fileFlight("B", NORTH, flown(T));
    assert.deepEqual(f.liveIds, ["A", "B"]);
    assert.deepEqual(f.conflicts(), [], "at the default limit 1 only a hit is a conflict");
    const found = f.conflicts({ limit: 0.5 });
    assert.equal(found.length, 1);
    const [c] = found;
    assert.equal(c.a, "A");
    assert.equal(c.b, "B");
    assert.ok(c.aInB || c.bInA);
    assert.ok(Math.abs(c.time - (T + 50000)) < 2000, `${c.time - T} ms`);
    for (const [x, y] of c.positions) assert.ok(Math.hypot(x - 500, y - 500) < 30, `${x}, ${y}`);
    assert.ok(c.maxValue >= 0.5 && c.maxValue <= 1);
    const { start, end } = c;
    assert.ok(start <= c.time && c.time <= end && end - start < 10000, `${start - T} … ${end - T}`);
    // The field holds the flights as tracks: A is at its start at T.
    const at = f.at({ time: T });
    assert.equal(at.valueAt(0, 500), 1);
    at.free();
    f.free();
  });

  test("a re-file that delays a flight clears the conflict; cancelling removes the flight", () => {
    const f = field();
    f.fileFlight("A", { type: "LineString", coordinates: [[0, 500], [1000, 500]] }, flown(T));
    f.fileFlight("B", JSON.stringify(NORTH), flown("2026-06-01T14:00:00Z"));
    assert.equal(f.conflicts({ limit: 0.5 }).length, 1);
    const moved = f.fileFlight("B", NORTH, flown(T + 120000));
    assert.ok(moved.bounds.some(([w, s, e, n]) => w < 500 && e > 500 && s < 500 && n > 500));
    assert.deepEqual(f.conflicts({ limit: 0.5 }), []);
    f.fileFlight("B", NORTH, flown(T));
    assert.equal(f.conflicts({ limit: 0.5 }).length, 1);
    assert.ok(f.remove("B"));
    assert.deepEqual(f.liveIds, ["A"]);
    assert.deepEqual(f.conflicts({ limit: 0.5 }), []);
    f.free();
  });

  test("bad options and routes throw, naming what is wrong", () => {
    const f = field();
    const kind = (fn, k, re) =>
      assert.throws(fn, (e) => {
        assert.equal(e.kind, k);
        assert.match(e.message, re);
        return true;
      });
    kind(() => f.fileFlight("A", NORTH, { departure: T }), "option", /speed/);
    kind(() => f.fileFlight("A", NORTH, { speed: 10 }), "option", /departure/);
    kind(() => f.fileFlight("A", NORTH, {}), "option", /departure/);
    kind(() => f.fileFlight("A", NORTH, { departure: T, speed: -1 }), "option", /speed/);
    kind(() => f.fileFlight("A", NORTH, { departure: "soon", speed: 10 }), "option", /departure/);
    kind(() => f.fileFlight("A", NORTH, { ...flown(T), repulsion: [[1, 0], [0, -1]] }), "option", /repulsion/);
    kind(() => f.fileFlight("A", NORTH, { ...flown(T), ttl: 1 }), "option", /unknown fileFlight option "ttl"/);
    kind(() => f.fileFlight("A", [[0, 0]], flown(T)), "input", /at least 2 positions/);
    kind(() => f.conflicts({ limit: 2 }), "option", /limit/);
    kind(() => f.conflicts({ within: 1 }), "option", /unknown conflicts option "within"/);
    assert.deepEqual(f.liveIds, [], "nothing filed");
    f.free();
  });
});
