// The installed npm package, used from plain Node ESM: `import { Field } from "rgeofield"`.
import assert from "node:assert/strict";
import { describe, test } from "node:test";
import { withInstalledPackage } from "./helpers.mjs";

let rg; // the module namespace of "rgeofield", as the consumer project resolves it
withInstalledPackage((module) => (rg = module));

const PLANAR = { coordinates: "planar" };
const POINT_25 = { type: "Point", coordinates: [100, 0], repulsion: [[25, 0], [0, 25]] };

describe("Field.fromRGeoJSON", () => {
  test("a point is 1 at its centre and e^-1 five units away (A = 25·I, planar)", () => {
    const field = rg.Field.fromRGeoJSON(POINT_25, PLANAR);
    assert.equal(field.unitCount, 1);
    assert.equal(field.coordinates, "planar");
    assert.equal(field.valueAt(100, 0), 1);
    assert.ok(Math.abs(field.valueAt(105, 0) - Math.exp(-1)) < 1e-12);
    assert.ok(Math.abs(field.valueAt(100, -5) - Math.exp(-1)) < 1e-12);
    field.free();
  });

  test("accepts JSON text as well as an object", () => {
    const field = rg.Field.fromRGeoJSON(JSON.stringify(POINT_25), PLANAR);
    assert.equal(field.valueAt(100, 0), 1);
    field.free();
  });

  test("lonlat is the default mode", () => {
    const field = rg.Field.fromRGeoJSON({ type: "Point", coordinates: [-86.92, 40.42] });
    assert.equal(field.coordinates, "lonlat");
    assert.equal(field.valueAt(-86.92, 40.42), 1);
    assert.ok(field.valueAt(-86.92, 40.43) < 0.01); // 1.1 km north, 250 m kernel
    field.free();
  });

  test("issues list each rejected feature with its path and reason; the rest loads", () => {
    const doc = {
      type: "FeatureCollection",
      features: [
        { type: "Feature", properties: {}, geometry: { type: "Point", coordinates: [0, 0] } },
        { type: "Feature", properties: {}, geometry: { type: "Rectangle", coordinates: [[0, 0]] } },
        { type: "Feature", properties: {}, geometry: { type: "Circle", coordinates: [1, 1] } },
      ],
    };
    const field = rg.Field.fromRGeoJSON(doc, PLANAR);
    const issues = field.issues;
    assert.equal(field.unitCount, 1);
    assert.equal(field.unitCount + issues.length, doc.features.length);
    assert.equal(issues.length, 2);
    for (const issue of issues) {
      assert.deepEqual(Object.keys(issue).sort(), ["message", "path", "severity"]);
      assert.equal(issue.severity, "error");
      assert.equal(typeof issue.message, "string");
      assert.ok(issue.message.length > 0);
    }
    assert.match(issues[0].path, /^features\[1\]/);
    assert.match(issues[1].path, /^features\[2\]/);
    assert.match(issues[1].message, /Circle/);
    field.free();
  });
});

describe("errors", () => {
  const throwsError = (fn, pattern) =>
    assert.throws(fn, (e) => {
      assert.ok(e instanceof Error, `expected an Error, got ${Object.prototype.toString.call(e)}`);
      assert.match(e.message, pattern);
      return true;
    });

  test("text that is not JSON", () => throwsError(() => rg.Field.fromRGeoJSON("{nope"), /JSON/));
  test("JSON that is not RGeoJSON", () => throwsError(() => rg.Field.fromRGeoJSON(42), /RGeoJSON/));
  test("no input", () => throwsError(() => rg.Field.fromRGeoJSON(undefined), /nothing/));
  test("an unknown coordinate mode", () =>
    throwsError(() => rg.Field.fromRGeoJSON(POINT_25, { coordinates: "utm" }), /coordinates.*utm/));
  test("nothing loadable: the message carries the reason", () =>
    throwsError(
      () => rg.Field.fromRGeoJSON({ type: "Point", coordinates: [0, 200] }),
      /latitude 200.*planar/,
    ));
  test("an odd number of sample coordinates", () => {
    const field = rg.Field.fromRGeoJSON(POINT_25, PLANAR);
    throwsError(() => field.sample(new Float64Array(3)), /even/);
    field.free();
  });
});

describe("queries", () => {
  test("sample takes and returns a Float64Array, one value per position", () => {
    const field = rg.Field.fromRGeoJSON(POINT_25, PLANAR);
    const xy = new Float64Array([100, 0, 105, 0, 90, 3, 0, 0]);
    const values = field.sample(xy);
    assert.ok(values instanceof Float64Array);
    assert.equal(values.length, xy.length / 2);
    for (let i = 0; i < values.length; i++) {
      assert.equal(values[i], field.valueAt(xy[2 * i], xy[2 * i + 1]));
    }
    assert.equal(field.sample(new Float64Array(0)).length, 0);
    field.free();
  });

  test("gradientAt returns two numbers that match finite differences", () => {
    const field = rg.Field.fromRGeoJSON(POINT_25, PLANAR);
    const g = field.gradientAt(103, 2);
    assert.equal(g.length, 2);
    assert.ok(g.every(Number.isFinite));
    const h = 1e-6;
    const dx = (field.valueAt(103 + h, 2) - field.valueAt(103 - h, 2)) / (2 * h);
    const dy = (field.valueAt(103, 2 + h) - field.valueAt(103, 2 - h)) / (2 * h);
    assert.ok(Math.abs(g[0] - dx) < 1e-7, `${g[0]} vs ${dx}`);
    assert.ok(Math.abs(g[1] - dy) < 1e-7, `${g[1]} vs ${dy}`);
    assert.ok(g[0] < 0 && g[1] < 0); // Ω falls away from the point
    field.free();
  });

  test("free() releases the field; using it afterwards throws", () => {
    const field = rg.Field.fromRGeoJSON(POINT_25, PLANAR);
    field.free();
    assert.throws(() => field.valueAt(100, 0));
  });

  test("the Node build needs no init(), and init() is there for shared code", async () => {
    assert.equal(typeof rg.default, "function");
    await rg.default();
    const field = rg.Field.fromRGeoJSON(POINT_25, PLANAR);
    assert.equal(field.valueAt(100, 0), 1);
    field.free();
  });
});

describe("planRoute progress", () => {
  const WALL = {
    type: "FeatureCollection",
    features: [{ type: "Feature", properties: {}, geometry: { type: "LineString", coordinates: [[50, 10], [50, 90]], repulsion: [[4, 0], [0, 4]] } }],
  };

  test("onProgress gets fractions in [0, 1], ending at 1", () => {
    const field = rg.Field.fromRGeoJSON(WALL, PLANAR);
    const seen = [];
    const plan = field.planRoute([10, 50], [90, 50], { resolution: 0.25, margin: 50, onProgress: (f) => { seen.push(f); } });
    assert.equal(plan.type, "Feature");
    assert.ok(seen.length >= 1 && seen.every((f) => f >= 0 && f <= 1), `${seen}`);
    assert.equal(seen.at(-1), 1);
    field.free();
  });

  test("returning false cancels; a throw cancels and is reported; a non-function is refused", () => {
    const field = rg.Field.fromRGeoJSON(WALL, PLANAR);
    assert.throws(() => field.planRoute([10, 50], [90, 50], { margin: 50, onProgress: () => false }), /cancelled/);
    assert.throws(
      () => field.planRoute([10, 50], [90, 50], { margin: 50, onProgress: () => { throw new Error("stop here"); } }),
      /onProgress threw: stop here/,
    );
    assert.throws(() => field.planRoute([10, 50], [90, 50], { onProgress: 3 }), /onProgress: expected a function/);
    assert.throws(() => field.planRoute([10, 50], [90, 50], { onProgres: () => true }), /unknown planRoute option "onProgres"/);
    // The field still plans afterwards.
    assert.equal(field.planRoute([10, 50], [90, 50], { margin: 50 }).type, "Feature");
    field.free();
  });
});

describe("long sessions", () => {
  test("1 000 tiles, 30 plans and 200 fields loaded and freed leave wasm memory flat after a warm-up", () => {
    const doc = {
      type: "FeatureCollection",
      features: Array.from({ length: 300 }, (_, k) => ({
        type: "Feature",
        properties: { k },
        geometry: k % 3
          ? { type: "Point", coordinates: [-86.95 + (k % 20) * 0.004, 40.40 + Math.floor(k / 20) * 0.003] }
          : { type: "LineString", coordinates: [[-86.95 + (k % 20) * 0.004, 40.40], [-86.94 + (k % 20) * 0.004, 40.44]] },
      })),
    };
    const field = rg.Field.fromRGeoJSON(doc);
    const work = (k) => {
      const z = 12 + (k % 4);
      const n = 2 ** z;
      const x = Math.floor(((-86.92 + 180) / 360) * n) + (k % 3) - 1;
      const lat = (40.42 * Math.PI) / 180;
      const y = Math.floor(((1 - Math.log(Math.tan(lat) + 1 / Math.cos(lat)) / Math.PI) / 2) * n) + ((k >> 2) % 3) - 1;
      return field.renderTile(z, x, y, { size: k % 5 ? 256 : 512 });
    };
    const plan = () => field.planRoute([-86.96, 40.395], [-86.86, 40.45], { resolution: 40, limit: 0.95 });
    for (let k = 0; k < 50; k++) work(k);
    plan();
    rg.Field.fromRGeoJSON(doc).free();
    const warm = rg.memoryBytes();
    assert.ok(warm > 0);
    for (let k = 0; k < 1000; k++) assert.equal(work(k).length % 4, 0);
    for (let k = 0; k < 30; k++) assert.equal(plan().type, "Feature");
    for (let k = 0; k < 200; k++) rg.Field.fromRGeoJSON(doc).free();
    assert.equal(rg.memoryBytes(), warm, "the wasm memory grew during the session");
    field.free();
  });
});

describe("resource limits", () => {
  test("maxBytes, maxFeatures and maxPositions are options with clear errors", () => {
    const doc = { type: "FeatureCollection", features: [POINT_25, POINT_25, { type: "LineString", coordinates: [[0, 0], [1, 1], [2, 0]] }] };
    assert.throws(() => rg.Field.fromRGeoJSON(doc, { ...PLANAR, maxBytes: 50 }), /limit exceeded: the document is \d+ bytes long, more than maxBytes = 50/);
    assert.throws(() => rg.Field.fromRGeoJSON(doc, { ...PLANAR, maxFeatures: 2 }), /3 features, more than maxFeatures = 2/);
    const field = rg.Field.fromRGeoJSON(doc, { ...PLANAR, maxPositions: 3 });
    assert.equal(field.unitCount, 2);
    assert.match(field.issues[0].message, /3 positions would take the document past maxPositions = 3/);
    field.free();
    assert.throws(() => rg.Field.fromRGeoJSON(doc, { ...PLANAR, maxBytes: -1 }), /invalid load options/);
  });
});

describe("time and altitude", () => {
  const doc = {
    type: "FeatureCollection",
    features: [
      { type: "Feature", properties: { time: { start: "2026-12-14T09:00:00Z", end: "2026-12-14T10:00:00Z" }, altitude: { lower: 0, upper: 120 } }, geometry: { type: "Point", coordinates: [0, 0] } },
      { type: "Feature", properties: {}, geometry: { type: "Point", coordinates: [50, 0] } },
    ],
  };

  test("at({ time, altitude }) keeps the units active then and there", () => {
    const field = rg.Field.fromRGeoJSON(doc, PLANAR);
    const open = field.at({ time: "2026-12-14T09:30:00Z" });
    const closed = field.at({ time: Date.parse("2026-12-14T10:00:00Z") });
    const high = field.at({ time: "2026-12-14T09:30:00Z", altitude: 300 });
    assert.deepEqual([open.unitCount, closed.unitCount, high.unitCount], [2, 1, 1]);
    assert.equal(open.valueAt(0, 0), 1);
    assert.equal(closed.valueAt(0, 0), 0);
    assert.equal(closed.valueAt(50, 0), 1);
    assert.throws(() => field.at({ time: "noon" }), /invalid option time/);
    assert.throws(() => field.at({ when: 1 }), /unknown at option "when"/);
    for (const f of [open, closed, high, field]) f.free();
  });

  test("checkRoute with departure and speed measures each stretch when it is flown", () => {
    const field = rg.Field.fromRGeoJSON(doc, PLANAR);
    const route = [[-10, -0.5], [10, -0.5]]; // passes half a unit from the point at x = 0: Ω = e^-0.25
    const t0 = Date.parse("2026-12-14T08:59:50Z");
    // 20 units at 1 unit/s: at the point at 09:00:00, inside its window.
    const inside = field.checkRoute(route, { departure: t0, speed: 1, limit: 0.5 });
    const before = field.checkRoute(route, { departure: t0 - 60000, speed: 1, limit: 0.5 });
    assert.equal(inside.compliant, false);
    assert.equal(before.compliant, true);
    assert.equal(field.checkRoute(route, { time: "2026-12-14T11:00:00Z", limit: 0.5 }).compliant, true);
    assert.throws(() => field.checkRoute(route, { departure: t0 }), /departure needs speed/);
    field.free();
  });
});

describe("temporary units", () => {
  const T = Date.parse("2026-06-01T14:00:00Z");
  const iso = (ms) => new Date(ms).toISOString();
  // An agent flying north along x = 500 at 10 m/s: a vertex every 100 m, 10 s apart.
  const track = (x) => ({
    type: "Feature",
    properties: { agent: "A", times: Array.from({ length: 11 }, (_, k) => iso(T + 10000 * k)) },
    geometry: { type: "LineString", coordinates: Array.from({ length: 11 }, (_, k) => [x, 100 * k]), repulsion: [[900, 0], [0, 900]] },
  });
  const base = () => rg.Field.fromRGeoJSON({ type: "Point", coordinates: [5000, 5000] }, PLANAR);

  test("upsert adds, moves and reports where the field changed; remove and expire clear", () => {
    const field = base();
    const added = field.upsert("A", track(500), { expires: T + 200000 });
    assert.equal(field.unitCount, 12, "one point unit per vertex");
    assert.deepEqual(field.liveIds, ["A"]);
    assert.equal(added.bounds.length, 11);
    const [w, s, e, n] = added.bounds[5];
    assert.ok(w < 500 && e > 500 && s < 500 && n > 500, JSON.stringify(added.bounds[5]));
    const at = (ms, x, y) => {
      const f = field.at({ time: ms });
      const v = f.valueAt(x, y);
      f.free();
      return v;
    };
    assert.equal(at(T + 50000, 500, 500), 1, "vertex 5 at its time");
    assert.equal(at(T + 50000, 500, 900), 0, "vertex 9 not yet");
    const moved = field.upsert("A", JSON.stringify(track(700)), { expires: "2026-06-01T14:03:20Z" });
    assert.equal(moved.bounds.length, 22, "where it was and where it is");
    assert.equal(at(T + 50000, 500, 500), 0);
    assert.equal(at(T + 50000, 700, 500), 1);
    assert.equal(field.units.filter((u) => u !== null).length, 12);
    assert.deepEqual(field.loadedUnits, field.units.slice(0, 1), "loadedUnits: the loaded unit, without the 11 temporary ones");
    assert.equal(field.loadedUnits[0].kind, "Point");
    assert.equal(field.expire(T + 100000).ids.length, 0);
    assert.deepEqual(field.expire(T + 200000).ids, ["A"]);
    assert.equal(field.unitCount, 1);
    assert.equal(field.remove("A"), null);
    field.free();
  });

  test("a bad feature throws with its path and changes nothing", () => {
    const field = base();
    field.upsert("A", track(500));
    const bad = track(600);
    bad.properties.times[3] = bad.properties.times[2];
    assert.throws(() => field.upsert("A", bad), /upsert\["A"\]\.properties\.times\[3\]: a track's times must increase/);
    assert.throws(() => field.upsert("A", "{"), /not JSON/);
    assert.throws(() => field.upsert("A", track(500), { expires: "soon" }), /invalid option expires/);
    assert.throws(() => field.upsert("A", track(500), { ttl: 1 }), /unknown upsert option "ttl"/);
    assert.equal(field.unitCount, 12);
    assert.equal(field.at({ time: T + 50000 }).valueAt(500, 500), 1, "the track held before stays");
    field.free();
  });

  test("planRoute for a flight goes around an agent it would meet, straight after it passed", () => {
    const field = base();
    field.upsert("A", track(500));
    const options = (departure) => ({ departure, speed: 10, limit: 0.5, lambda: 0 });
    // Leaving at T from (0, 500) the drone reaches x = 500 at T + 50 s, as the agent does.
    const straight = field.checkRoute([[0, 500], [1000, 500]], options(T));
    assert.equal(straight.compliant, false);
    const around = field.planRoute([0, 500], [1000, 500], options(T));
    const after = field.planRoute([0, 500], [1000, 500], options(T + 120000));
    assert.equal(around.properties.compliant, true);
    assert.ok(around.properties.length > 1001, `${around.properties.length}`);
    assert.ok(after.properties.length < 1000.01, `${after.properties.length}`);
    assert.throws(() => field.planRoute([0, 500], [1000, 500], { speed: 10 }), /speed needs departure/);
    field.free();
  });
});

describe("Field.fromDocuments", () => {
  const point = (x, extra = {}) => ({ type: "Feature", ...extra, properties: {}, geometry: { type: "Point", coordinates: [x, 0], repulsion: [[25, 0], [0, 25]] } });
  const fc = (...features) => JSON.stringify({ type: "FeatureCollection", features });

  test("several texts as one field; a feature an earlier document holds loads once; paths name the document", () => {
    const field = rg.Field.fromDocuments([fc(point(0), point(10)), { text: fc(point(10), point(20)), collection: "B" }], PLANAR);
    // point(10) of the second document is in collection B, not in the first's (none): both load.
    assert.deepEqual(field.units.map((u) => [u.path, u.collection]), [
      ["documents[0].features[0]", null],
      ["documents[0].features[1]", null],
      ["documents[1].features[0]", "B"],
      ["documents[1].features[1]", "B"],
    ]);
    const same = rg.Field.fromDocuments([{ text: fc(point(0, { id: 1 })), collection: "A" }, { text: fc(point(5, { id: 1 })), collection: "A" }], PLANAR);
    assert.equal(same.unitCount, 1, "the same id: the first copy");
    assert.equal(same.valueAt(0, 0), 1);
    field.free();
    same.free();
  });

  test("a repeated key is read by the core's JSON reader, not JavaScript's", () => {
    const repeated = '{"type": "Point", "coordinates": [0, 0], "coordinates": [1, 0], "repulsion": [[25, 0], [0, 25]]}';
    // A repeated member that defines the restriction rejects the feature (format §1.7), where JSON.parse would keep the last.
    assert.throws(() => rg.Field.fromDocuments([repeated], PLANAR), (e) => e.kind === "nothing-loaded" && /documents\[0\]\.coordinates/.test(e.message));
    const named = '{"type": "Feature", "properties": {"name": "a", "name": "b"}, "geometry": {"type": "Point", "coordinates": [0, 0], "repulsion": [[25, 0], [0, 25]]}}';
    const field = rg.Field.fromDocuments([named], PLANAR);
    assert.deepEqual(field.issues.map((i) => [i.path, i.severity]), [["documents[0].properties.name", "warning"]]);
    field.free();
  });

  test("takes texts only: an object, or a document whose text is not a string, is refused", () => {
    assert.throws(() => rg.Field.fromDocuments("[]"), (e) => e.kind === "input" && /array of JSON texts/.test(e.message));
    assert.throws(() => rg.Field.fromDocuments([{ text: { type: "Point" } }]), (e) => e.kind === "input" && /documents\[0\] is neither/.test(e.message));
    assert.throws(() => rg.Field.fromDocuments([{ text: "{}", collection: 3 }]), (e) => e.kind === "input" && /documents\[0\]\.collection must be a string/.test(e.message));
    assert.throws(() => rg.Field.fromDocuments(["{}"], { maxByte: 1 }), (e) => e.kind === "option");
  });
});
