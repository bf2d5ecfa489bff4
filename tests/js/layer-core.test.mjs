// The map layers' shared core (layer-core.js, tile-scheduler.js, renderer.js of pkg/, from
// scripts/build.sh) in Node, without a map library: the adapter's part is played by a host
// holding tile records as an adapter does (which tiles it holds, which are on screen). Tiles are
// drawn with renderTile's pixels in a later task; a tile let go of is never drawn and its render
// is cancelled; after an upsert only the tiles the change touches are drawn again, those off
// screen once they come into view; a library that reloads tiles itself is asked for exactly those;
// a renderer keeping its own copy of the field (what a worker pool does) gets all it needs; a
// temporary unit later data rejects is a "dataerror". With the field on the main thread (no
// worker pool in Node) the async answers — probe, describe, upsertAsync, removeUnitAsync,
// expireAsync — are the synchronous ones; PendingOps hands the changes of one task over in one
// batch, in the order made.
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { before, describe, test } from "node:test";
import { PKG } from "./helpers.mjs";

let core;
let LayerCore;
let TileScheduler;
let PendingOps;

before(async () => {
  core = await import(join(PKG, "rgeofield.js"));
  core.initSync({ module: readFileSync(join(PKG, "rgeofield_bg.wasm")) });
  ({ LayerCore } = await import(join(PKG, "layer-core.js")));
  ({ TileScheduler } = await import(join(PKG, "tile-scheduler.js")));
  ({ PendingOps } = await import(join(PKG, "layer-core-ops.js")));
});

const Z = 14;
const tick = (ms = 0) => new Promise((done) => setTimeout(done, ms));
const KERNEL = [[40000, 0], [0, 40000]];
const point = ([lon, lat]) => ({ type: "Feature", properties: {}, geometry: { type: "Point", coordinates: [lon, lat], repulsion: KERNEL } });

/** [lon, lat] at fractions across tile z/x/y. */
function inTile(z, x, y, fx, fy) {
  const n = 2 ** z;
  return [((x + fx) / n) * 360 - 180, (Math.atan(Math.sinh(Math.PI * (1 - (2 * (y + fy)) / n))) * 180) / Math.PI];
}

const X = 4237;
const Y = 6150;

/** A host as an adapter is one: 3 × 3 tiles held around X, Y, all on screen unless `off` says. */
function makeHost({ refresh = false } = {}) {
  const host = {
    events: [],
    records: [],
    off: new Set(), // "x/y" of the tiles held but off screen
    refreshed: [],
    emit: (type, detail) => host.events.push({ type, ...detail }),
    tiles: () => host.records,
    inView: (r) => !host.off.has(`${r.coords.x}/${r.coords.y}`),
    attached: () => true,
    viewBounds: () => [-86.95, 40.4, -86.9, 40.45],
  };
  if (refresh) host.refresh = (records) => host.refreshed.push(records.map((r) => `${r.coords.x}/${r.coords.y}`));
  return host;
}

/** Tile records over the 3 × 3 tiles; `drawn` lists "x/y" per put. */
function addTiles(layer, host) {
  const drawn = [];
  for (let dy = -1; dy <= 1; dy++) {
    for (let dx = -1; dx <= 1; dx++) {
      const record = { coords: { z: Z, x: X + dx, y: Y + dy }, size: 64, tile: {}, pixels: null };
      record.put = (rgba) => {
        record.pixels = rgba;
        drawn.push(`${record.coords.x}/${record.coords.y}`);
      };
      host.records.push(record);
      layer.tiles.add(record);
    }
  }
  return drawn;
}

async function idle(layer) {
  while (layer.isDrawing()) await tick(5);
}

const DATA = { type: "FeatureCollection", features: [point(inTile(Z, X, Y, 0.5, 0.5))] };
const options = (extra) => ({ ramp: "viridis", collections: null, fieldOptions: null, at: null, sources: null, liveInterval: 0, ...extra });

describe("LayerCore and TileScheduler", () => {
  test("tiles are drawn in a later task with renderTile's pixels", async () => {
    const host = makeHost();
    const layer = new LayerCore(DATA, options(), host);
    const drawn = addTiles(layer, host);
    assert.deepEqual(drawn, [], "nothing within add");
    await idle(layer);
    assert.equal(drawn.length, 9);
    const centre = host.records[4];
    assert.deepEqual(centre.pixels, layer.getField().renderTile(Z, X, Y, { size: 64, ramp: "viridis" }));
    assert.equal(layer.tiles.drawnTiles, 9);
    assert.equal(host.events.filter((e) => e.type === "tiledraw").length, 9);
    layer.dispose();
  });

  test("a tile let go of is not drawn; a render under way is cancelled", async () => {
    const host = makeHost();
    const signals = [];
    // A renderer that answers later (as one in workers does): the core must not wait on it.
    const renderer = {
      render: (z, x, y, size, { signal }) => {
        signals.push(signal);
        return new Promise((resolve, reject) => signal.addEventListener("abort", () => reject(signal.reason)));
      },
    };
    const layer = new LayerCore(DATA, options({ renderer }), host);
    const drawn = addTiles(layer, host);
    layer.tiles.remove(host.records[0]); // before its turn
    // Every job left the queue for the renderer (whatever the machine's speed), the dropped one never queued.
    while (layer.tiles.queue.size > 0) await tick(5);
    assert.equal(signals.length, 8, "the dropped tile never reached the renderer");
    for (const record of host.records.slice(1)) layer.tiles.remove(record);
    assert.ok(signals.every((s) => s.aborted), "every render under way was cancelled");
    await tick();
    assert.deepEqual(drawn, []);
    assert.equal(layer.isDrawing(), false);
  });

  test("a renderer keeping its own copy of the field (as workers do), rebuilt from `made`, draws the same pixels", async () => {
    const host = makeHost();
    // The copy: a Field of made.data and made.load, the temporary units upserted, Field.at of
    // made.at; rebuilt whenever `version` changes. Only what `made` says reaches it.
    const copy = { version: -1, field: null, builds: 0 };
    const renderer = {
      render: async (z, x, y, size, { version, ramp, made }) => {
        if (copy.version !== version) {
          copy.field?.free();
          const base = core.Field.fromRGeoJSON(made.data, made.load);
          for (const [id, { feature, options }] of made.live) base.upsert(id, feature, options ?? undefined);
          copy.field = made.at ? base.at(made.at) : base;
          if (made.at) base.free();
          copy.version = version;
          copy.builds++;
        }
        return copy.field.renderTile(z, x, y, { size, ramp });
      },
    };
    const t0 = Date.parse("2026-06-01T14:00:00Z");
    const layer = new LayerCore(DATA, options({ renderer, at: { time: t0 } }), host);
    addTiles(layer, host);
    await idle(layer);
    layer.upsert("short", point(inTile(Z, X + 1, Y, 0.5, 0.5)), { expires: t0 + 1000 });
    await idle(layer);
    const mine = (r) => layer.getShownField().renderTile(Z, r.coords.x, r.coords.y, { size: 64, ramp: "viridis" });
    for (const record of host.records) assert.deepEqual(record.pixels, mine(record), `tile ${record.coords.x}/${record.coords.y}`);
    const later = layer.getField().at({ time: t0 + 2000 }); // the unit expired
    const without = later.renderTile(Z, X + 1, Y, { size: 64, ramp: "viridis" });
    later.free();
    assert.ok(host.records[5].pixels.some((v, i) => v !== without[i]), "the temporary unit is in the copy");
    assert.equal(copy.builds, 2, "one copy per change");
    copy.field.free();
    layer.dispose();
  });

  test("an upsert re-draws only the tiles it touches; a touched tile off screen once it comes into view", async () => {
    const host = makeHost();
    const layer = new LayerCore(DATA, options(), host);
    const drawn = addTiles(layer, host);
    await idle(layer);
    drawn.length = 0;
    host.off.add(`${X + 1}/${Y}`);
    // A small unit on the border of X/Y and X+1/Y: it touches both.
    const { bounds } = layer.upsert("probe", { ...point(inTile(Z, X + 1, Y, 0, 0.5)), geometry: { type: "Point", coordinates: inTile(Z, X + 1, Y, 0, 0.5), repulsion: [[100, 0], [0, 100]] } });
    assert.equal(bounds.length, 1);
    await idle(layer);
    assert.deepEqual(drawn, [`${X}/${Y}`], "the touched tile on screen, nothing else");
    const redraw = host.events.filter((e) => e.type === "redraw");
    assert.equal(redraw.at(-1).tiles, 1);
    host.off.clear();
    layer.tiles.viewChanged();
    await idle(layer);
    assert.deepEqual(drawn, [`${X}/${Y}`, `${X + 1}/${Y}`], "the other touched tile, once in view");
    assert.deepEqual(host.records[5].pixels, layer.getField().renderTile(Z, X + 1, Y, { size: 64, ramp: "viridis" }));
    layer.dispose();
  });

  test("a library that reloads tiles itself is asked for the touched ones", async () => {
    const host = makeHost({ refresh: true });
    const layer = new LayerCore(DATA, options(), host);
    addTiles(layer, host);
    await idle(layer);
    layer.upsert("probe", point(inTile(Z, X - 1, Y - 1, 0.5, 0.5)));
    await idle(layer);
    assert.equal(host.refreshed.length, 1);
    assert.ok(host.refreshed[0].includes(`${X - 1}/${Y - 1}`));
    assert.ok(!host.refreshed[0].includes(`${X + 1}/${Y + 1}`), "not a tile the unit cannot reach");
    layer.dispose();
  });

  test("setAt: the snapshot drawn; a temporary unit later data rejects is a dataerror", async () => {
    const host = makeHost();
    const t0 = Date.parse("2026-06-01T14:00:00Z");
    const layer = new LayerCore(DATA, options(), host);
    const where = inTile(Z, X + 1, Y + 1, 0.5, 0.5);
    layer.setAt({ time: t0 });
    layer.upsert("short", point(where), { expires: t0 + 1000 });
    assert.ok(layer.valueAt(...where) > 0.99, "active at t0");
    layer.setAt({ time: t0 + 2000 });
    assert.ok(layer.valueAt(...where) < 1e-3, "expired later");
    assert.deepEqual(layer.getShownField().liveIds, [], "the snapshot leaves it out");
    layer.setAt(null);
    // The feature held changes behind the layer's back (a caller kept and edited its object):
    // the next field rejects it, and the layer says so.
    layer.upsert("bad", { type: "Feature", properties: {}, geometry: { type: "Point", coordinates: [0, 0], repulsion: KERNEL } });
    layer.getLive().get("bad").feature = { type: "Feature", geometry: { type: "Point", coordinates: [0] } };
    layer.setData(DATA);
    const error = host.events.find((e) => e.type === "dataerror");
    assert.match(error?.error.message ?? "", /^temporary unit "bad" dropped: /);
    layer.dispose();
  });

  test("with the field on the main thread the async answers are the synchronous ones", async () => {
    const host = makeHost();
    const layer = new LayerCore(DATA, options(), host);
    const where = inTile(Z, X, Y, 0.45, 0.5);
    const change = await layer.upsertAsync("near", point(inTile(Z, X, Y, 0.4, 0.5)));
    assert.ok(change.bounds.length > 0);
    const probed = await layer.probe(...where);
    assert.equal(probed.value, layer.valueAt(...where));
    assert.deepEqual(probed.units.map(({ unit, value }) => ({ unit, value })), layer.unitsAt(...where));
    assert.deepEqual(probed.units.map((u) => u.info), probed.units.map((u) => layer.getField().units[u.unit]));
    const described = await layer.describe({ units: true });
    assert.equal(described.unitCount, layer.getField().unitCount);
    assert.deepEqual(described.units, layer.getField().units);
    const loaded = await layer.describe({ units: "loaded" });
    assert.deepEqual(loaded.units, layer.getField().loadedUnits);
    assert.equal(loaded.units.length, described.units.length - 1, "the temporary unit left out");
    assert.deepEqual(layer.getSummary().collections, layer.getField().collections);
    assert.equal(host.events.find((e) => e.type === "fieldchange")?.summary.unitCount, 1, "fieldchange carries the summary");
    assert.notEqual(await layer.removeUnitAsync("near"), null);
    assert.equal(await layer.removeUnitAsync("near"), null, "not held any more");
    await assert.rejects(layer.upsertAsync("bad", { type: "Feature", geometry: { type: "Point", coordinates: [0] } }), /./);
    assert.deepEqual((await layer.expireAsync(Date.now())).ids, []);
    await assert.rejects(layer.upsertAsync(7, point(where)), TypeError);
    layer.dispose();
  });

  test("PendingOps: the changes of one task in one batch, in the order made, each answered", async () => {
    const batches = [];
    const ops = new PendingOps(async (batch) => {
      batches.push(batch);
      return batch.map(([kind, id]) => (id === "refused" ? { error: "no" } : { result: `${kind} ${id}` }));
    });
    const answers = Promise.all([ops.push(["upsert", "a"]), ops.push(["remove", "b"]), ops.push(["upsert", "refused"])]);
    assert.deepEqual(batches, [], "sent after the task");
    ops.flush(); // before another message to the workers: sent now
    assert.deepEqual(await answers, [{ result: "upsert a" }, { result: "remove b" }, { error: "no" }]);
    const later = ops.push(["expire", 5]);
    await tick();
    assert.deepEqual(await later, { result: "expire 5" });
    assert.deepEqual(batches, [[["upsert", "a"], ["remove", "b"], ["upsert", "refused"]], [["expire", 5]]]);
  });
});
