// What the Leaflet layer asks the core, through the installed package: units switching between
// two instants, touched tiles, route profiles, option validation and the Earth's radius.
import assert from "node:assert/strict";
import { describe, test } from "node:test";
import { withInstalledPackage } from "./helpers.mjs";

let rg;
withInstalledPackage((module) => (rg = module));

const PLANAR = { coordinates: "planar" };
const A = [[25, 0], [0, 25]];
const OPEN = "2026-12-14T09:00:00Z";
const CLOSE = "2026-12-14T10:00:00Z";
const doc = {
  type: "FeatureCollection",
  features: [
    { type: "Feature", properties: { time: { start: OPEN, end: CLOSE } }, geometry: { type: "Point", coordinates: [0, 0], repulsion: A } },
    { type: "Feature", properties: {}, geometry: { type: "Point", coordinates: [50, 0], repulsion: A } },
  ],
};

describe("switchedBetween", () => {
  test("boxes of the units whose activity differs, as upsert reports them", () => {
    const field = rg.Field.fromRGeoJSON(doc, PLANAR);
    const s = field.switchedBetween(Date.parse(OPEN) - 1000, "2026-12-14T09:30:00Z");
    assert.equal(s.all, false);
    assert.equal(s.bounds.length, 1);
    const [w, south, e, n] = s.bounds[0];
    assert.ok(w < 0 && e > 0 && south < 0 && n > 0, "the box holds the windowed point");
    assert.ok(e < 50, "not the always-on point");
    // upsert's bounds of the same geometry are the same box.
    const copy = rg.Field.fromRGeoJSON({ type: "Point", coordinates: [1000, 1000] }, PLANAR);
    const up = copy.upsert("p", { type: "Feature", properties: {}, geometry: doc.features[0].geometry });
    assert.deepEqual(up.bounds, s.bounds);
    assert.deepEqual(field.switchedBetween("2026-12-14T09:10:00Z", "2026-12-14T09:20:00Z"), { bounds: [], all: false });
    assert.throws(() => field.switchedBetween("noon", 0), /invalid option t0/);
    field.free();
    copy.free();
  });

  test("more than 256 boxes: all", () => {
    const features = Array.from({ length: 300 }, (_, k) => ({
      type: "Feature", properties: { time: { start: OPEN } }, geometry: { type: "Point", coordinates: [10 * k, 0], repulsion: A },
    }));
    const field = rg.Field.fromRGeoJSON({ type: "FeatureCollection", features }, PLANAR);
    assert.deepEqual(field.switchedBetween(0, OPEN), { bounds: [], all: true });
    field.free();
  });
});

describe("timeSpan", () => {
  test("the first and last edge of the loaded units' windows, in ms; temporary units left out", () => {
    const field = rg.Field.fromRGeoJSON(doc, PLANAR);
    assert.deepEqual([...field.timeSpan], [Date.parse(OPEN), Date.parse(CLOSE)]);
    field.upsert("later", { type: "Feature", properties: { time: { end: "2027-01-01T00:00:00Z" } }, geometry: { type: "Point", coordinates: [90, 0] } });
    assert.deepEqual([...field.timeSpan], [Date.parse(OPEN), Date.parse(CLOSE)]);
    field.free();
    const plain = rg.Field.fromRGeoJSON({ type: "Point", coordinates: [0, 0] }, PLANAR);
    assert.equal(plain.timeSpan, undefined);
    plain.free();
  });
});

describe("touchedTiles", () => {
  test("the tiles boxes meet, flat, each once, in row order", () => {
    const boxes = [[-0.11, 0.09, -0.09, 0.11], [0.09, -0.11, 0.11, -0.09], [0.1, -0.1, 0.1, -0.1]];
    const z1 = rg.touchedTiles(boxes, 1);
    assert.ok(z1 instanceof Uint32Array);
    assert.deepEqual([...z1], [0, 0, 1, 1]);
    assert.deepEqual([...rg.touchedTiles(boxes, 10)], [511, 511, 512, 512]);
    assert.deepEqual([...rg.touchedTiles([], 5)], []);
  });

  test("at most 4096 tiles, else undefined (every tile); a bad box list throws", () => {
    assert.equal(rg.touchedTiles([[-180, -85, 180, 85]], 2).length, 2 * 16);
    assert.equal(rg.touchedTiles([[-180, -85, 180, 85]], 6).length, 2 * 4096);
    assert.equal(rg.touchedTiles([[-180, -85, 180, 85]], 7), undefined);
    assert.equal(rg.touchedTiles([[-180, -85, 180, 85]], 20), undefined);
    assert.throws(() => rg.touchedTiles([[0, 0, 1]], 3), /touchedTiles takes a list of \[west, south, east, north\] boxes/);
  });
});

describe("checkRoute profile", () => {
  const route = [[-100, 0], [0, 0], [100, 0]];

  test("n samples evenly spaced, measured as length, valued in the field of the check", () => {
    const field = rg.Field.fromRGeoJSON(doc, PLANAR);
    const r = field.checkRoute(route, { profile: 5 });
    assert.ok(r.profile.distance instanceof Float64Array && r.profile.value instanceof Float64Array);
    assert.deepEqual([...r.profile.distance], [0, 50, 100, 150, 200]);
    assert.equal(r.profile.distance[4], r.length);
    const xs = [-100, -50, 0, 50, 100];
    assert.deepEqual([...r.profile.value], xs.map((x) => field.valueAt(x, 0)));
    assert.equal(field.checkRoute(route).profile, undefined);
    // At an instant the windowed point is closed: its field.
    const closed = field.at({ time: CLOSE });
    const at = field.checkRoute(route, { profile: 5, time: CLOSE });
    assert.deepEqual([...at.profile.value], xs.map((x) => closed.valueAt(x, 0)));
    assert.equal(at.profile.value[2], 0);
    // Flown at 1 unit/s: at x = 0 after 100 s, inside the window when leaving 50 s before it.
    const t = Date.parse(OPEN) - 50000;
    const flown = field.checkRoute(route, { profile: 5, departure: t, speed: 1 });
    assert.equal(flown.profile.value[2], 1);
    const early = field.checkRoute(route, { profile: 5, departure: t - 3600000, speed: 1 });
    assert.equal(early.profile.value[2], 0);
    for (const f of [field, closed]) f.free();
  });

  test("profile is an integer in [2, 10000]", () => {
    const field = rg.Field.fromRGeoJSON(doc, PLANAR);
    for (const n of [1, 10001, 2.5, -3]) {
      assert.throws(() => field.checkRoute(route, { profile: n }), /profile must be an integer in \[2, 10000\]/);
    }
    assert.equal(field.checkRoute(route, { profile: 10000 }).profile.value.length, 10000);
    field.free();
  });
});

describe("validateOptions", () => {
  // The error of the real call, or undefined.
  const thrown = (fn) => {
    try {
      fn();
      return undefined;
    } catch (e) {
      return e;
    }
  };
  const field = () => rg.Field.fromRGeoJSON({ type: "Point", coordinates: [0, 0] });
  const calls = {
    load: (o) => rg.Field.fromRGeoJSON({ type: "Point", coordinates: [0, 0] }, o).free(),
    render: (o) => field().renderTile(0, 0, 0, o),
    check: (o) => field().checkRoute([[0, 1], [1, 1]], o),
    plan: (o) => field().planRoute([0, 1], [0.01, 1], o),
    at: (o) => field().at(o).free(),
  };
  const cases = {
    load: [{}, { coordinates: "flat" }, { combine: "min" }, { cutof: 1 }, { cutoff: "x" }, { maxDepth: 3 }],
    render: [{}, { ramp: "heat" }, { ramp: "hot" }, { ramp: [[0, [0, 0, 0]]] }, { size: 0 }, { size: 512 }, { sise: 1 }],
    check: [{}, { limit: 2 }, { lambda: -1 }, { tolerance: 0 }, { departure: 0 }, { speed: 3 }, { departure: 0, speed: -1 }, { time: "x" }, { time: 0, departure: 0, speed: 1 }, { profile: 1 }, { altitude: Infinity }, { lim: 1 }],
    plan: [{}, { limit: 0 }, { maxCells: 0.5 }, { onProgress: 3 }, { onProgress: () => true }, { departure: 0 }, { speed: 1 }, { altitude: NaN }, { resolution: "x" }],
    at: [{}, { time: "noon" }, { altitude: Infinity }, { when: 1 }, { time: 0, altitude: 10 }],
  };
  for (const [kind, list] of Object.entries(cases)) {
    test(`${kind}: the error of the real call, or none`, () => {
      let failing = 0;
      for (const o of list) {
        const real = thrown(() => calls[kind](o));
        const checked = thrown(() => rg.validateOptions(kind, o));
        assert.equal(checked?.message, real?.message, `${kind} ${JSON.stringify(o)}`);
        if (real) {
          assert.ok(checked instanceof Error);
          failing++;
        }
      }
      assert.ok(failing > 0 && failing < list.length, "both kinds of case");
    });
  }

  test("an unknown kind throws", () => {
    assert.throws(() => rg.validateOptions("draw", {}), /unknown kind "draw"/);
    assert.equal(rg.validateOptions("check", undefined), undefined);
  });
});

test("earthRadius is the core's sphere", () => {
  assert.equal(rg.earthRadius(), 6378137);
  const field = rg.Field.fromRGeoJSON({ type: "Point", coordinates: [0, 0] });
  // One degree of longitude on the equator, as checkRoute measures it.
  const r = field.checkRoute([[0, 0.5], [1, 0.5]]);
  assert.ok(Math.abs(r.length - (rg.earthRadius() * Math.PI) / 180) < 1e-3 * r.length);
  field.free();
});
