// Altitude layers and 3-D routes (format §5.4, §5.5) through the installed npm package: a plan
// climbs over a low wall when that pays, its [x, y, altitude] positions check compliant, and a
// band crossed mid-segment is counted exactly where the height is in it.
import assert from "node:assert/strict";
import { describe, test } from "node:test";
import { withInstalledPackage } from "./helpers.mjs";

let rg;
withInstalledPackage((module) => (rg = module));

// A wall 0 … 40 m high across the way from (0, 0) to (100, 0); bands 0–50 m and 50–150 m.
function walled() {
  const wall = {
    type: "Feature",
    geometry: { type: "Rectangle", coordinates: [[45, -30], [55, 30]], repulsion: [[4, 0], [0, 4]] },
    properties: { altitude: { lower: 0, upper: 40 } },
  };
  return rg.Field.fromRGeoJSON(wall, { coordinates: "planar" });
}
const layers = [{ lower: 0, upper: 50 }, { lower: 50, upper: 150 }];
const grid = { margin: 60, resolution: 1 };

describe("planRoute layers", () => {
  test("climbs over the wall when climbing is cheap, stays low when it is dear", () => {
    const field = walled();
    const low = field.planRoute([0, 0], [100, 0], { ...grid, altitude: 25 });
    const cheap = field.planRoute([0, 0], [100, 0], { ...grid, layers, climb: { rate: 2, cost: 0.05 } });
    const zs = cheap.geometry.coordinates.map((p) => p[2]);
    assert.equal(zs[0], 25);
    assert.ok(zs.includes(100), `climbed: ${zs}`);
    assert.equal(cheap.properties.climbed, 150);
    assert.ok(cheap.properties.cost + 0.05 * 150 < low.properties.cost, `${cheap.properties.cost} vs ${low.properties.cost}`);
    const again = field.checkRoute(cheap, { climb: { rate: 2 } });
    assert.equal(again.compliant, true);
    assert.equal(again.cost, cheap.properties.cost);
    const flown = field.checkRoute(cheap, { departure: 0, speed: 5, climb: { rate: 2 } });
    assert.equal(flown.compliant, true);
    const dear = field.planRoute([0, 0], [100, 0], { ...grid, layers, climb: { cost: 1 } });
    assert.ok(dear.geometry.coordinates.every((p) => p[2] === 25));
    assert.equal(dear.properties.climbed, 0);
    assert.ok(Math.abs(dear.properties.cost - low.properties.cost) <= 1e-3 * low.properties.cost);
  });

  test("bad layers, climbs and 3-D routes are option or input errors naming where and why", () => {
    const field = walled();
    const cases = [
      [{ layers: [] }, /layers must hold at least one band/],
      [{ layers: [{ lower: 0, upper: 50 }, { lower: 40, upper: 90 }] }, /layers\[1\]: lower must not be below the upper of the band before it \(bands go upwards without overlapping\), found 40 and 50/],
      [{ layers: [{ lower: 60, upper: 50 }] }, /layers\[0\]: lower and upper must be finite metres with lower below upper/],
      [{ layers, climb: { rate: 0 } }, /climb\.rate must be/],
      [{ layers, climb: { cost: -1 } }, /climb\.cost must be a finite number ≥ 0/],
      [{ climb: { cost: 1 } }, /climb needs layers/],
      [{ layers, altitude: 10 }, /give them without altitude/],
    ];
    for (const [options, message] of cases) {
      assert.throws(() => field.planRoute([0, 0], [100, 0], options), (e) => e.kind === "option" && message.test(e.message), JSON.stringify(options));
    }
    assert.throws(() => field.planRoute([0, 0, 300], [100, 0], { layers }), /the start's altitude 300 is in none of the layers/);
    assert.throws(() => field.checkRoute([[0, 0, 1], [1, 1]]), (e) => e.kind === "input" && /position 1 has no altitude and position 0 has one/.test(e.message));
    assert.throws(() => field.checkRoute([[0, 0, 1], [1, 1, 2]], { altitude: 5 }), /give altitude only with \[x, y\] positions/);
    assert.throws(() => field.checkRoute([[0, 0], [1, 1]], { ground: 400 }), /ground needs altitude/);
    assert.throws(() => field.checkRoute([[0, 0, 1], [1, 1, 2]], { climb: { cost: 1 } }), /climb\.cost is planRoute's/);
  });
});

describe("checkRoute with [x, y, altitude]", () => {
  test("a band crossed mid-segment counts where the height is in it, as dense sampling says", () => {
    const unit = {
      type: "Feature",
      geometry: { type: "Point", coordinates: [0, 3], repulsion: [[9, 0], [0, 9]] },
      properties: { altitude: { lower: 40, upper: 60 } },
    };
    const field = rg.Field.fromRGeoJSON(unit, { coordinates: "planar" });
    const r = field.checkRoute([[-10, 0, 0], [10, 0, 100]], { limit: 0.1 });
    assert.equal(r.violations.length, 1);
    assert.ok(Math.abs(r.violations[0].enter - 8) < 1e-9 && Math.abs(r.violations[0].exit - 12) < 1e-9, JSON.stringify(r.violations));
    // Dense sampling: Ω at each point in the field at its height.
    const n = 4000;
    let energy = 0;
    for (let k = 0; k <= n; k++) {
      const f = k / n;
      const at = field.at({ altitude: 100 * f });
      const v = at.valueAt(-10 + 20 * f, 0);
      at.free();
      energy += (k === 0 || k === n ? 0.5 : 1) * v * (20 / n);
    }
    assert.ok(Math.abs(r.energy - energy) <= 1e-3 * energy, `${r.energy} vs ${energy}`);
    assert.ok(field.checkRoute([[-10, 0], [10, 0]], { limit: 0.1 }).violations[0].enter < 7);
  });
});
