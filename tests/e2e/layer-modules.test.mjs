// The modules the Leaflet layer is built on, in Node without Leaflet or a page (pkg/ from
// scripts/build.sh): the draw queue, the live batching with its tile test (the core's
// touchedTiles on boxes cut to the tiles asked about, world copies included) and the record of
// temporary units.
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { before, describe, test } from "node:test";
import { ROOT } from "./browser.mjs";

const PKG = join(ROOT, "pkg");
let core;
let DrawQueue;
let LiveBatch;
let tileTest;
let LiveUnits;

before(async () => {
  core = await import(join(PKG, "rgeofield.js"));
  core.initSync({ module: readFileSync(join(PKG, "rgeofield_bg.wasm")) });
  ({ DrawQueue } = await import(join(PKG, "draw-queue.js")));
  ({ LiveBatch, tileTest } = await import(join(PKG, "live-batch.js")));
  ({ LiveUnits } = await import(join(PKG, "live-units.js")));
});

const tick = (ms = 0) => new Promise((done) => setTimeout(done, ms));
const WORLD = [-180, -85, 180, 85];

/** The tile column and row of [lon, lat] at zoom z (Web Mercator), computed here. */
function tileOf(lon, lat, z) {
  const n = 2 ** z;
  const s = Math.sin((lat * Math.PI) / 180);
  return [Math.floor(((lon + 180) / 360) * n), Math.floor((0.5 - Math.log((1 + s) / (1 - s)) / (4 * Math.PI)) * n)];
}

describe("tileTest", () => {
  test("the tiles a small box meets, and no other", () => {
    const box = [-86.95, 40.42, -86.94, 40.43];
    const has = tileTest([box], 12, WORLD);
    const [x0, y1] = tileOf(box[0], box[1], 12);
    const [x1, y0] = tileOf(box[2], box[3], 12);
    for (let y = y0 - 1; y <= y1 + 1; y++) {
      for (let x = x0 - 1; x <= x1 + 1; x++) {
        assert.equal(has(x, y), x >= x0 && x <= x1 && y >= y0 && y <= y1, `${x}, ${y}`);
      }
    }
  });

  test("a box across the antimeridian meets the tiles either side, in every world copy", () => {
    const has = tileTest([[179.99, -0.01, 180.01, 0.01]], 10, WORLD);
    for (const y of [511, 512]) {
      assert.ok(has(1023, y) && has(0, y), `both sides at row ${y}`);
      assert.ok(has(1024, y) && has(-1, y), `their copies at row ${y}`);
      assert.ok(!has(1, y) && !has(1022, y), `nothing further at row ${y}`);
    }
  });

  test("only the area asked about counts: boxes are cut to it, world copies of the area too", () => {
    const box = [10, 10, 11, 11];
    const [x, y] = tileOf(10.5, 10.5, 8);
    assert.equal(tileTest([box], 8, [20, 0, 30, 20])(x, y), false, "outside the area");
    assert.equal(tileTest([box], 8, [370, 0, 372, 20])(x + 256, y), true, "in the world copy east of 180°, the area given there");
  });

  test("past the core's limit of tiles every tile answers true", () => {
    assert.equal(core.touchedTiles([WORLD], 9), undefined, "the core lists at most 4096 tiles");
    assert.equal(core.touchedTiles([WORLD], 6).length, 2 * 4096, "64 × 64 tiles are listed");
    const has = tileTest([WORLD], 9, WORLD); // 512 × 512 tiles
    assert.equal(has(3, 400), true);
    assert.equal(tileTest([WORLD], 9, [0, 0, 1, 1])(3, 400), false, "cut to a small area first: exact again");
  });
});

test("DrawQueue: drawn in a later task, in order; a dropped tile is never drawn", async () => {
  const drawn = [];
  const queue = new DrawQueue((job) => drawn.push(job.tile));
  queue.push({ tile: "a" });
  queue.push({ tile: "b", redraw: true });
  queue.push({ tile: "c" });
  assert.deepEqual(drawn, [], "nothing within push");
  assert.equal(queue.size, 3);
  assert.deepEqual([...queue.tiles()], ["a", "b", "c"]);
  assert.equal(queue.hasRedraw(), true);
  queue.drop("b");
  assert.equal(queue.hasRedraw(), false);
  await tick();
  assert.deepEqual(drawn, ["a", "c"]);
  assert.equal(queue.size, 0);
  queue.push({ tile: "d" });
  queue.clear();
  await tick();
  assert.deepEqual(drawn, ["a", "c"], "cleared before its turn");
});

test("LiveBatch: changes within the interval are one batch; a batch waits for the re-draws of the last", async () => {
  const runs = [];
  let drawing = false;
  const batch = new LiveBatch((boxes) => runs.push(boxes.length), { interval: () => 40, drawing: () => drawing });
  batch.add([[0, 0, 1, 1]]);
  batch.add([[1, 1, 2, 2], [2, 2, 3, 3]]);
  assert.equal(batch.pending, true);
  await tick(20);
  assert.deepEqual(runs, [3], "the first batch at once, with every box added meanwhile");
  drawing = true;
  batch.add([[0, 0, 1, 1]]);
  await tick(80);
  assert.deepEqual(runs, [3], "not while the last batch's tiles wait");
  drawing = false;
  await tick(40);
  assert.deepEqual(runs, [3, 1]);
  batch.add([[0, 0, 1, 1]]);
  batch.cancel();
  await tick(80);
  assert.deepEqual(runs, [3, 1], "cancelled");
  assert.equal(batch.pending, false);
});

test("LiveUnits: versions grow with each change; a feature a new field rejects is dropped with a reason", () => {
  const units = new LiveUnits();
  const point = (x) => ({ type: "Feature", geometry: { type: "Point", coordinates: [x, 0], repulsion: [[1, 0], [0, 1]] } });
  units.set("a", point(0), null, []);
  units.set("b", point(1), { expires: 1e15 }, []);
  units.set("a", point(2), null, []);
  assert.deepEqual([...units.entries].map(([id, e]) => [id, e.version]), [["a", 3], ["b", 2]]);
  units.set("bad", { type: "Feature", geometry: { type: "Point", coordinates: [0] } }, null, []);
  const field = core.Field.fromRGeoJSON({ type: "FeatureCollection", features: [] }, { coordinates: "planar" });
  try {
    const errors = units.applyTo(field);
    assert.equal(errors.length, 1);
    assert.match(errors[0].message, /^temporary unit "bad" dropped: /);
    assert.deepEqual([...units.entries.keys()], ["a", "b"]);
    assert.deepEqual(field.liveIds, ["a", "b"]);
  } finally {
    field.free();
  }
  units.delete("b");
  assert.deepEqual([...units.entries.keys()], ["a"]);
});
