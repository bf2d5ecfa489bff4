// ED-318 and ED-269 zones through the npm package (format §9): the load options and `ground`
// reach the core, and what a zone document loads is visible from JavaScript.
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { describe, test } from "node:test";
import { withInstalledPackage } from "./helpers.mjs";

let rg;
withInstalledPackage((module) => (rg = module));

const fixture = (name) => readFileSync(new URL(`../fixtures/geozones/${name}`, import.meta.url), "utf8");
const ED318 = fixture("ed318.json");
const ED269 = fixture("ed269.json");

describe("zone formats", () => {
  test("an ED-318 document is detected: a unit per layer, the NO_RESTRICTION zone excluded", () => {
    const field = rg.Field.fromRGeoJSON(ED318);
    assert.equal(field.unitCount, 4);
    assert.deepEqual(field.collections, [{ name: null, loaded: 3, rejected: 0, excluded: 1 }]);
    assert.deepEqual(field.excluded, [
      { path: "features[3]", identifier: "TST-OPEN", reason: "type NO_RESTRICTION is not in zoneTypes" },
    ]);
    const unit = field.units[0];
    assert.equal(unit.id, "TST-PROHIBITED");
    assert.equal(unit.properties.name[0].text, "Test square");
    field.free();
  });

  test("format, zoneTypes, authorizations and zoneRepulsion are load options", () => {
    const plain = rg.Field.fromRGeoJSON(ED318, { format: "rgeojson" });
    assert.equal(plain.units[2].kind, "Point");
    plain.free();
    const some = rg.Field.fromRGeoJSON(ED269, { zoneTypes: ["PROHIBITED"], authorizations: ["TST269-CIRCLE"] });
    assert.equal(some.unitCount, 0);
    assert.deepEqual(some.excluded.map((e) => e.identifier), ["TST269-CIRCLE", "TST269-WEEKEND", "TST269-FREE"]);
    some.free();
    // CONDITIONAL felt 400 m out instead of 100 m: σ = e⁻¹ 400 m beyond the 1000 m disc.
    const metresPerDegree = (6378137 * Math.PI) / 180;
    const field = rg.Field.fromRGeoJSON(ED318, { zoneRepulsion: { CONDITIONAL: [[160000, 0], [0, 160000]] } });
    assert.ok(Math.abs(field.valueAt(6.8, 46.5 + 1400 / metresPerDegree) - Math.exp(-1)) < 1e-6);
    field.free();
    assert.throws(() => rg.Field.fromRGeoJSON(ED318, { format: "kml" }), (e) => e.kind === "option" && /format/.test(e.message));
    assert.throws(() => rg.Field.fromRGeoJSON(ED318, { zoneTypes: ["FORBIDDEN"] }), (e) => e.kind === "option" && /zoneTypes\[0\]/.test(e.message));
    assert.throws(() => rg.Field.fromRGeoJSON(ED318, { zoneRepulsion: { SOFT: [[1, 0], [0, 1]] } }), (e) => e.kind === "option" && /zoneRepulsion\.SOFT/.test(e.message));
  });

  test("at takes ground for AMSL bands; without it they count at every height", () => {
    const field = rg.Field.fromRGeoJSON(ED318);
    const count = (o) => {
      const at = field.at(o);
      const n = at.unitCount;
      at.free();
      return n;
    };
    assert.equal(count({ altitude: 100 }), 3);
    assert.equal(count({ altitude: 100, ground: 400 }), 2);
    assert.throws(() => field.at({ ground: 400 }), (e) => e.kind === "option" && /needs altitude/.test(e.message));
    // A route check takes ground the same way.
    const route = [[6.795, 46.5], [6.805, 46.5]];
    const high = field.checkRoute(route, { altitude: 100, ground: 400 });
    const low = field.checkRoute(route, { altitude: 100 });
    assert.ok(high.maxValue < low.maxValue, `${high.maxValue} < ${low.maxValue}`);
    field.free();
  });
});
