// Nothing lost on real files, and RGeoJSON that standard servers can hold (format §1.7, §1.8,
// §1.10, §6.3), through the installed npm package: issue severities, repeated keys decided per
// feature, the collections load option, and field.toGeoJSON in both encodings.
import assert from "node:assert/strict";
import { describe, test } from "node:test";
import { withInstalledPackage } from "./helpers.mjs";

let rg;
withInstalledPackage((module) => (rg = module));

const PLANAR = { coordinates: "planar" };
const feature = (geometry, properties = {}) => ({ type: "Feature", properties, geometry });

describe("issues have a severity", () => {
  test("a collapsed ring is a warning and its feature loads; a bad feature is an error", () => {
    const doc = {
      type: "FeatureCollection",
      features: [
        feature({ type: "MultiPolygon", coordinates: [[[[0, 0], [4, 0], [0, 4], [0, 0]]], [[[8, 8], [9, 9], [8, 8]]]] }),
        feature({ type: "Circle", coordinates: [0, 0] }),
      ],
    };
    const field = rg.Field.fromRGeoJSON(doc, PLANAR);
    assert.equal(field.unitCount, 1);
    const bySeverity = Object.fromEntries(field.issues.map((i) => [i.severity, i.path]));
    assert.deepEqual(bySeverity, {
      warning: "features[0].geometry.coordinates[1][0]",
      error: "features[1].geometry.type",
    });
    const [c] = field.collections;
    assert.equal(c.loaded + c.rejected, doc.features.length, "received = loaded + rejected (errors only)");
    assert.equal(field.valueAt(8.5, 8.5), 1, "the collapsed ring restricts along its segment");
    field.free();
  });

  test("a repeated property is a warning (the last value kept), a repeated coordinates an error", () => {
    const text = `{"type": "FeatureCollection", "features": [
      {"type": "Feature", "properties": {"name": "a", "name": "b"}, "geometry": {"type": "Point", "coordinates": [0, 0]}},
      {"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [1, 1], "coordinates": [2, 2]}}]}`;
    const field = rg.Field.fromRGeoJSON(text, PLANAR);
    assert.equal(field.unitCount, 1);
    assert.equal(field.units[0].properties.name, "b");
    assert.deepEqual(
      field.issues.map(({ path, severity }) => [path, severity]),
      [
        ["features[0].properties.name", "warning"],
        ["features[1].geometry.coordinates", "error"],
      ],
    );
    field.free();
  });
});

test("the collections option loads only the collections named; the others are excluded", () => {
  const doc = {
    dbs: {
      HOSPITALS: [{ geometry: { type: "Point", coordinates: [-86.9, 40.4] } }],
      SCHOOLS: [{ geometry: { type: "Point", coordinates: [-86.8, 40.4] } }, { geometry: null }],
    },
  };
  const field = rg.Field.fromRGeoJSON(doc, { collections: ["HOSPITALS"] });
  assert.equal(field.unitCount, 1);
  assert.equal(field.issues.length, 0);
  assert.deepEqual(field.collections, [
    { name: "HOSPITALS", loaded: 1, rejected: 0, excluded: 0 },
    { name: "SCHOOLS", loaded: 0, rejected: 0, excluded: 2 },
  ]);
  assert.throws(() => rg.Field.fromRGeoJSON(doc, { collections: "HOSPITALS" }), (e) => e.kind === "option");
  field.free();
});

describe("field.toGeoJSON", () => {
  const doc = {
    type: "FeatureCollection",
    features: [
      { ...feature({ type: "Rectangle", coordinates: [[0, 0], [2, 1]], repulsion: [[2, 0], [0, 1]] }, { name: "r" }), id: "r1" },
      feature({ type: "Ellipse", coordinates: [5, 5], shape: [[2, 0.5], [0.5, 1]] }, null),
      feature({ type: "GeometryCollection", geometries: [{ type: "MultiEllipse", coordinates: [[9, 0], [9, 3]], shape: [[1, 0], [0, 1]] }] }),
    ],
  };
  const grid = [];
  for (let x = -2; x <= 11; x += 0.5) for (let y = -2; y <= 8; y += 0.5) grid.push([x, y]);

  for (const encoding of ["rgeojson", "standard"]) {
    test(`${encoding}: the export loads back as the same field`, () => {
      const field = rg.Field.fromRGeoJSON(doc, PLANAR);
      const text = field.toGeoJSON({ encoding });
      assert.equal(typeof text, "string");
      const back = rg.Field.fromRGeoJSON(text, PLANAR);
      assert.equal(back.issues.length, 0);
      assert.equal(back.unitCount, field.unitCount);
      assert.deepEqual(back.units.map((u) => u.kind), ["Rectangle", "Ellipse", "GeometryCollection"]);
      for (const [x, y] of grid) assert.ok(Math.abs(field.valueAt(x, y) - back.valueAt(x, y)) <= 1e-12, `${x},${y}`);
      const types = JSON.parse(text).features.map((f) => f.geometry.type);
      assert.deepEqual(types, encoding === "standard" ? ["Polygon", "Point", "GeometryCollection"] : ["Rectangle", "Ellipse", "GeometryCollection"]);
      field.free();
      back.free();
    });
  }

  test("rgeojson is the default; an unknown encoding is an option error", () => {
    const field = rg.Field.fromRGeoJSON(doc, PLANAR);
    assert.equal(field.toGeoJSON(), field.toGeoJSON({ encoding: "rgeojson" }));
    assert.throws(() => field.toGeoJSON({ encoding: "wkt" }), (e) => e.kind === "option" && /wkt/.test(e.message));
    assert.throws(() => field.toGeoJSON({ encodng: "standard" }), (e) => e.kind === "option");
    field.free();
  });
});
