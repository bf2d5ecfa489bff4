// Errors reach JavaScript as Error objects with a stable `kind` (the list is in src/error.rs):
// one case or more for every kind a call can throw.
import assert from "node:assert/strict";
import { describe, test } from "node:test";
import { withInstalledPackage } from "./helpers.mjs";

let rg;
withInstalledPackage((module) => (rg = module));

const PLANAR = { coordinates: "planar" };
const A = [[4, 0], [0, 4]];
const WALL = {
  type: "FeatureCollection",
  features: [{ type: "Feature", properties: {}, geometry: { type: "LineString", coordinates: [[50, 10], [50, 90]], repulsion: A } }],
};
const planar = () => rg.Field.fromRGeoJSON(WALL, PLANAR);
const lonlat = () => rg.Field.fromRGeoJSON({ type: "Point", coordinates: [0, 0] });

/** `fn` throws an Error of `kind` whose message matches `pattern`. */
function throwsKind(fn, kind, pattern) {
  assert.throws(fn, (e) => {
    assert.ok(e instanceof Error, `expected an Error, got ${Object.prototype.toString.call(e)}`);
    assert.equal(e.kind, kind, `kind of "${e.message}"`);
    assert.match(e.message, pattern);
    return true;
  });
}

const cases = {
  json: [
    ["a document that is not JSON", () => rg.Field.fromRGeoJSON("{nope"), /input is not valid JSON/],
    ["a route that is not JSON", () => planar().checkRoute("[[0, 0],", undefined), /a route is not JSON/],
    ["a goal that is not JSON", () => planar().planRoute([0, 0], "[1", undefined), /a goal position is not JSON/],
    ["an object JSON cannot write", () => rg.Field.fromRGeoJSON({ n: 1n }), /the input object cannot be read as JSON/],
  ],
  "not-rgeojson": [["a number", () => rg.Field.fromRGeoJSON(42), /input is not RGeoJSON/]],
  "nothing-loaded": [
    ["every feature rejected", () => rg.Field.fromRGeoJSON({ type: "FeatureCollection", features: [{ type: "Feature", properties: {}, geometry: { type: "Circle", coordinates: [0, 0] } }] }), /no feature could be loaded/],
  ],
  option: [
    ["an unknown load option", () => rg.Field.fromRGeoJSON(WALL, { coordinate: "planar" }), /unknown load option "coordinate"/],
    ["a load option of the wrong type", () => rg.Field.fromRGeoJSON(WALL, { maxBytes: -1 }), /invalid load options/],
    ["an unknown coordinate mode", () => rg.Field.fromRGeoJSON(WALL, { coordinates: "flat" }), /invalid option coordinates: "flat"/],
    ["an unknown combination rule", () => rg.Field.fromRGeoJSON(WALL, { combine: "min" }), /invalid option combine: "min"; expected "max" or "union"/],
    ["a cutoff out of range", () => rg.Field.fromRGeoJSON(WALL, { ...PLANAR, cutoff: 1 }), /cutoff must be in \[0, 1\)/],
    ["a bad collectionRepulsion", () => rg.Field.fromRGeoJSON(WALL, { collectionRepulsion: 3 }), /invalid option collectionRepulsion: expected an object/],
    ["an unknown ramp", () => lonlat().renderTile(0, 0, 0, { ramp: "hot" }), /unknown ramp "hot"/],
    ["bad colour stops", () => lonlat().renderTile(0, 0, 0, { ramp: [[0, [0, 0, 0, 0]]] }), /invalid ramp: a ramp needs at least 2 colour stops/],
    ["a tile size of 0", () => lonlat().renderTile(0, 0, 0, { size: 0 }), /image size 0×0 is outside/],
    ["a size for an area", () => planar().renderArea(0, 0, 1, 1, 4, 4, { size: 4 }), /renderArea takes width and height/],
    ["a limit above 1", () => planar().checkRoute([[0, 0], [1, 1]], { limit: 2 }), /invalid route option: limit must be in \(0, 1\]/],
    ["departure without speed", () => planar().checkRoute([[0, 0], [1, 1]], { departure: 0 }), /checkRoute: departure needs speed/],
    ["time and a flight", () => planar().planRoute([0, 0], [1, 1], { time: 0, departure: 0, speed: 1 }), /planRoute: give time/],
    ["a time that is none", () => planar().at({ time: "noon" }), /invalid option time/],
    ["a profile of 1 sample", () => planar().checkRoute([[0, 0], [1, 1]], { profile: 1 }), /profile must be an integer/],
    ["maxCells not an integer", () => planar().planRoute([0, 0], [1, 1], { maxCells: 0.5 }), /maxCells: expected a positive integer/],
    ["onProgress not a function", () => planar().planRoute([0, 0], [1, 1], { onProgress: 3 }), /onProgress: expected a function/],
    ["an expiry that is no time", () => planar().upsert("a", WALL.features[0], { expires: NaN }), /invalid option expires/],
    ["validateOptions", () => rg.validateOptions("check", { lambda: -1 }), /lambda must be a finite number/],
  ],
  limit: [
    ["maxBytes", () => rg.Field.fromRGeoJSON(WALL, { ...PLANAR, maxBytes: 10 }), /more than maxBytes = 10/],
    ["maxFeatures", () => rg.Field.fromRGeoJSON(WALL, { ...PLANAR, maxFeatures: 0 }), /more than maxFeatures = 0/],
    ["maxCells", () => planar().planRoute([10, 50], [90, 50], { resolution: 0.01, maxCells: 1000 }), /more than maxCells = 1000/],
  ],
  input: [
    ["no route", () => planar().checkRoute(undefined), /expected a route, found nothing/],
    ["one position", () => planar().checkRoute([[0, 0]]), /a route needs at least 2 positions, found 1/],
    ["not a route", () => planar().checkRoute({ type: "Point", coordinates: [0, 0] }), /expected a GeoJSON LineString/],
    ["a latitude out of range", () => lonlat().checkRoute([[0, 0], [0, 100]]), /position 1 \[0, 100\] is not a longitude/],
    ["a start that is no position", () => planar().planRoute([0], [1, 1]), /the start is not a position/],
    ["a tile that does not exist", () => lonlat().renderTile(1, 2, 0), /tile 1\/2\/0 does not exist/],
    ["a zoom too deep", () => lonlat().renderTile(31, 0, 0), /zoom 31 is above 30/],
    ["a tile of a planar field", () => planar().renderTile(0, 0, 0), /renderTile needs a lonlat field/],
    ["an empty area", () => planar().renderArea(0, 0, 0, 1, 4, 4), /must have a finite, positive width and height/],
    ["an odd sample", () => planar().sample(new Float64Array(3)), /an even number of coordinates, found 3/],
    ["a feature that cannot be loaded", () => planar().upsert("a", { type: "Feature", properties: {}, geometry: { type: "Point", coordinates: [1] } }), /upsert\["a"\]\.geometry\.coordinates/],
    ["a feature that is not JSON", () => planar().upsert("a", "{"), /the feature is not JSON/],
    ["expire without a time", () => planar().expire({}), /expire takes a time/],
    ["expire at a time that is none", () => planar().expire("noon"), /invalid option time/],
    ["switchedBetween without a time", () => planar().switchedBetween(0, {}), /t1 must be a time/],
    ["touchedTiles without boxes", () => rg.touchedTiles(3, 1), /touchedTiles takes a list/],
    ["validateOptions of an unknown call", () => rg.validateOptions("draw", {}), /unknown kind "draw"/],
  ],
  "no-route": [
    ["a start inside a restriction", () => planar().planRoute([50, 50], [90, 50]), /no route: the start is inside a restriction/],
    ["a goal inside a restriction", () => planar().planRoute([10, 50], [50, 50]), /no route: the goal is inside a restriction/],
  ],
  cancelled: [
    ["onProgress returns false", () => planar().planRoute([10, 50], [90, 50], { margin: 50, onProgress: () => false }), /route planning was cancelled/],
    [
      "onProgress throws",
      () => planar().planRoute([10, 50], [90, 50], { margin: 50, onProgress: () => { throw new Error("stop here"); } }),
      /planRoute: onProgress threw: stop here/,
    ],
  ],
};

for (const [kind, list] of Object.entries(cases)) {
  describe(`kind "${kind}"`, () => {
    for (const [name, fn, pattern] of list) test(name, () => throwsKind(fn, kind, pattern));
  });
}

test("validateOptions throws the real call's Error, kind included", () => {
  const real = (() => {
    try {
      planar().checkRoute([[0, 0], [1, 1]], { speed: 1 });
    } catch (e) {
      return e;
    }
  })();
  throwsKind(() => rg.validateOptions("check", { speed: 1 }), real.kind, new RegExp(real.message));
});
