// The package's tile pool (rgeofield/pool: module workers, each holding a copy of the field), on
// the three map layers in headless Chromium with the real libraries, served by the dev server
// (the harness page of adapters.test.mjs, adapters-page.js): with `workers: 2` the tiles shown are
// Field.renderTile's and none is drawn on the main thread; tiles the map lets go of before their
// turn are never started; temporary units changed quickly, in order (upserts replacing upserts,
// a removal, an expiry) reach the workers' copies in that order; a worker whose script crashes or
// whose wasm cannot load is a "dataerror", its tiles left empty, never drawn free; `workers: 0`
// draws on the main thread. Then the bundled data loaded from the dev server's LAR backend and
// panned, every tile drawn in workers; the main thread's long tasks (> 50 ms, PerformanceObserver
// "longtask") and the frames with over 50 ms of the package's scripts are printed, not asserted
// (times follow the machine's load; benches/pool.mjs and pan_fps.mjs measure them).
import assert from "node:assert/strict";
import { after, before, describe, test } from "node:test";
import { launchBrowser, startDevServer } from "./browser.mjs";
import { gotoHarness, openHarness } from "./harness.mjs";

const LIBRARIES = ["leaflet", "maplibre", "openlayers"];
/** A worker script that throws as it starts. */
const CRASHING = 'throw new Error("this worker crashes");';

/** Opaque everywhere; free is this green. */
const GREEN = [0, 96, 0, 255];
const RAMP = [[0, GREEN], [1, [220, 0, 0, 255]]];
const KERNEL = [[40000, 0], [0, 40000]]; // 200 m
const Z = 14;

function tileOf(z, [lon, lat]) {
  const n = 2 ** z;
  const s = Math.sin((lat * Math.PI) / 180);
  return { x: Math.floor(((lon + 180) / 360) * n), y: Math.floor((0.5 - Math.log((1 + s) / (1 - s)) / (4 * Math.PI)) * n) };
}

function inTile(z, x, y, fx, fy) {
  const n = 2 ** z;
  return [((x + fx) / n) * 360 - 180, (Math.atan(Math.sinh(Math.PI * (1 - (2 * (y + fy)) / n))) * 180) / Math.PI];
}

// The map is centred on the north-west corner of tile (X + 1, Y + 1): tiles X/Y and X + 1/Y are
// on screen whole.
const { x: X, y: Y } = tileOf(Z, [-86.91, 40.42]);
const point = (lonLat, name, repulsion = KERNEL) => ({ type: "Feature", properties: { name }, geometry: { type: "Point", coordinates: lonLat, repulsion } });
const DATA = { type: "FeatureCollection", features: [point(inTile(Z, X, Y, 0.3, 0.4), "a"), point(inTile(Z, X, Y, 0.8, 0.9), "b")] };
const OPTIONS = { ramp: RAMP, opacity: 1, liveInterval: 0 };
/** 1000 units of some 30 km each, along the views the cancelling test passes: every tile meets them all (slow tiles). */
const BUSY = {
  type: "FeatureCollection",
  features: Array.from({ length: 3000 }, (_, i) => point(inTile(Z, X + (i % 125), Y + ((i * 7) % 5) - 2, 0.5, 0.5), `u${i}`, [[1e9, 0], [0, 1e9]])),
};

let server;
let browser;

before(async () => {
  server = await startDevServer({ tiles: "none" });
  browser = await launchBrowser({ webgl: true });
});

after(async () => {
  await browser?.close();
  await server?.close();
});

async function open(t, lib, options, data = DATA) {
  const context = await browser.browser.newContext({ viewport: { width: 768, height: 768 } });
  t.after(() => context.close());
  const page = await openHarness(context, server, { routes: [["/__adapters/crashing-worker.js", CRASHING]] });
  const problems = [];
  page.on("pageerror", (e) => problems.push(e.message));
  await gotoHarness(page, server);
  await page.evaluate(([l, args]) => window.start(l, args), [lib, { z: Z, x: X + 1, y: Y + 1, data, options: { ...OPTIONS, ...options } }]);
  return { page, problems };
}

/** Tiles X/Y and X + 1/Y against renderTile; the main thread's renderTile calls of the layer (compareTile's own left out). */
async function compareShown(page) {
  return page.evaluate(([z, tiles, ramp]) => {
    const before = window.mainThreadRenders;
    const results = tiles.map(([x, y]) => ({ tile: `${z}/${x}/${y}`, ...window.compareTile(z, x, y, ramp) }));
    window.mainThreadRenders = before;
    return results;
  }, [Z, [[X, Y], [X + 1, Y]], RAMP]);
}

function assertSame(results) {
  for (const r of results) assert.equal(r.differing, 0, `tile ${r.tile}: ${r.differing} channels differ by more than 1 (largest ${r.max})`);
}

/** How many pixels of tile X/Y, as the map shows it, are the free green (±2). */
const greenPixels = (page) =>
  page.evaluate(([z, x, y, g]) => {
    const data = window.harness.read(z, x, y);
    let n = 0;
    for (let i = 0; i < data.length; i += 4) if ([0, 1, 2, 3].every((c) => Math.abs(data[i + c] - g[c]) <= 2)) n++;
    return n;
  }, [Z, X, Y, GREEN]);

describe("tile-image.js: a drawn tile onto its canvas", () => {
  test("bitmaps handed over, pixels put in; a canvas keeps its kind and shows the last image given", async (t) => {
    const context = await browser.browser.newContext({ viewport: { width: 300, height: 300 } });
    t.after(() => context.close());
    const page = await openHarness(context, server);
    await gotoHarness(page, server);
    const r = await page.evaluate(async () => {
      const { showTileImage } = await import("/pkg/tile-image.js");
      const size = 8;
      const fill = (rgba) => new Uint8ClampedArray(size * size * 4).map((_, i) => rgba[i % 4]);
      const bitmap = (rgba) => createImageBitmap(new ImageData(fill(rgba), size, size));
      const canvas = () => Object.assign(document.createElement("canvas"), { width: size, height: size });
      const read = (c) => {
        const copy = Object.assign(document.createElement("canvas"), { width: size, height: size }).getContext("2d");
        copy.drawImage(c, 0, 0);
        return [...copy.getImageData(3, 5, 1, 1).data];
      };
      const kind = (c) => (c.getContext("2d") === null ? "bitmaprenderer" : "2d");
      const [red, green, blue] = [[200, 0, 0, 255], [0, 150, 0, 255], [0, 0, 220, 255]];
      const out = {};
      // Bitmaps first: handed over (and closed); pixels later become a bitmap; null clears.
      const a = canvas();
      showTileImage(a, null); // a new canvas: nothing to do, no context taken yet
      const b1 = await bitmap(red);
      showTileImage(a, b1);
      out.bitmapShown = [read(a), kind(a), b1.width]; // a closed bitmap's width is 0
      await showTileImage(a, fill(green));
      out.pixelsOnBitmapCanvas = read(a);
      // Pixels given, then a bitmap before the pixels' bitmap is ready: the bitmap, the last, stays.
      const late = showTileImage(a, fill(red));
      showTileImage(a, await bitmap(blue));
      await late;
      out.lastGivenWins = read(a);
      showTileImage(a, null);
      out.cleared = read(a);
      // Pixels first: a "2d" canvas, which draws later bitmaps into itself.
      const c = canvas();
      showTileImage(c, fill(green));
      out.pixelsShown = [read(c), kind(c)];
      showTileImage(c, await bitmap(blue));
      out.bitmapOn2d = [read(c), kind(c)];
      showTileImage(c, null);
      out.cleared2d = read(c);
      return out;
    });
    assert.deepEqual(r.bitmapShown, [[200, 0, 0, 255], "bitmaprenderer", 0]);
    assert.deepEqual(r.pixelsOnBitmapCanvas, [0, 150, 0, 255]);
    assert.deepEqual(r.lastGivenWins, [0, 0, 220, 255]);
    assert.deepEqual(r.cleared, [0, 0, 0, 0]);
    assert.deepEqual(r.pixelsShown, [[0, 150, 0, 255], "2d"]);
    assert.deepEqual(r.bitmapOn2d, [[0, 0, 220, 255], "2d"]);
    assert.deepEqual(r.cleared2d, [0, 0, 0, 0]);
  });
});

for (const lib of LIBRARIES) {
  describe(`rgeofield/${lib} with the tile pool`, () => {
    test("workers: 2 — the tiles shown are renderTile's, none drawn on the main thread", async (t) => {
      const { page, problems } = await open(t, lib, { workers: 2 });
      assertSame(await compareShown(page));
      assert.equal(await page.evaluate(() => window.mainThreadRenders), 0, "no tile of the layer drawn on the main thread");
      assert.ok((await page.evaluate(() => window.harness.drawn.length)) >= 4, "tiles were drawn");
      if (lib !== "maplibre") {
        // The workers' bitmaps handed to the tile canvases as they are, no pixels put in here.
        const kinds = await page.evaluate(() => window.tileContexts());
        assert.ok(kinds.bitmaprenderer >= 4, `tiles showing bitmaps: ${JSON.stringify(kinds)}`);
        assert.equal(kinds["2d"], 0, `tiles given pixels: ${JSON.stringify(kinds)}`);
      }
      assert.deepEqual(problems, []);
    });

    test("workers: 0 — the main-thread renderer, the same pixels", async (t) => {
      const { page, problems } = await open(t, lib, { workers: 0 });
      assertSame(await compareShown(page));
      assert.ok((await page.evaluate(() => window.mainThreadRenders)) >= 4, "the tiles were drawn on the main thread");
      if (lib !== "maplibre") {
        const kinds = await page.evaluate(() => window.tileContexts());
        assert.ok(kinds["2d"] >= 4 && kinds.bitmaprenderer === 0, `the main thread's pixels put in: ${JSON.stringify(kinds)}`);
      }
      assert.deepEqual(problems, []);
    });

    test("tiles the map lets go of before their turn are never started", async (t) => {
      const { page } = await open(t, lib, { pool: { workers: 1 } }, BUSY);
      // A view's tiles queued in the pool while its one worker is busy (slow tiles), then the map
      // moved far away: Leaflet and MapLibre let go of them (OpenLayers keeps the tiles it started
      // loading in its cache). Then a view's tiles queued, and the layer removed from the map.
      const views = [40, 80, 120].map((dx) => inTile(Z, X + 1 + dx, Y + 1, 0, 0));
      const { moving, removed } = await page.evaluate(async ([lonLats, library]) => {
        const { pool, map, layer } = window.harness;
        const since = (before) => Object.fromEntries(Object.keys(pool.stats).map((k) => [k, pool.stats[k] - before[k]]));
        // Until some tile waits in the pool (asked for, neither started nor cancelled), 2 s at most.
        const queued = async () => {
          for (let i = 0; i < 400 && pool.stats.requested - pool.stats.started - pool.stats.cancelled === 0; i++) {
            await new Promise((resolve) => setTimeout(resolve, 5));
          }
        };
        const before = { ...pool.stats };
        window.harness.moveTo(lonLats[0]);
        await queued();
        window.harness.moveTo(lonLats[1]);
        await window.idle();
        const moving = since(before);
        const again = { ...pool.stats };
        window.harness.moveTo(lonLats[2]);
        await queued();
        if (library === "openlayers") map.removeLayer(layer);
        else layer.remove();
        await new Promise((resolve) => setTimeout(resolve, 500));
        return { moving, removed: since(again) };
      }, [views, lib]);
      const say = JSON.stringify({ moving, removed });
      if (lib !== "openlayers") assert.ok(moving.cancelled > 0, `tiles the map pruned left the queue unstarted: ${say}`);
      assert.equal(moving.started + moving.cancelled, moving.requested, `every tile asked for was started or cancelled: ${say}`);
      assert.equal(moving.failed, 0);
      assert.ok(removed.cancelled > 0, `the tiles of a layer removed while loading left the queue unstarted: ${say}`);
      assert.equal(removed.started + removed.cancelled, removed.requested, say);
      t.diagnostic(say);
    });

    test("temporary units changed in quick succession reach the workers in order", async (t) => {
      const { page, problems } = await open(t, lib, { pool: { workers: 2 } });
      const wheres = [0.2, 0.4, 0.6, 0.8].map((f) => inTile(Z, X + 1, Y, f, f));
      await page.evaluate(async ([spots, kernel, past]) => {
        const { layer } = window.harness;
        const unit = (lonLat) => ({ type: "Feature", geometry: { type: "Point", coordinates: lonLat, repulsion: kernel } });
        for (const [i, spot] of spots.entries()) {
          layer.upsert("mover", unit(spot)); // each replaces the one before
          layer.upsert(`trail-${i}`, unit(spot));
          if (i > 0) layer.removeUnit(`trail-${i - 1}`);
          await new Promise((resolve) => setTimeout(resolve, i * 5));
        }
        layer.upsert("gone", unit(spots[0]), { expires: past });
        layer.expire(Date.now());
      }, [wheres, KERNEL, Date.now() - 1000]);
      await page.evaluate(() => window.idle());
      const live = await page.evaluate(() => [...window.harness.layer.getLive().keys()].sort());
      assert.deepEqual(live, ["mover", "trail-3"]);
      assertSame(await compareShown(page));
      assert.equal(await page.evaluate(() => window.harness.pool.stats.failed), 0);
      assert.deepEqual(problems, []);
    });

    test("the data is parsed in the workers only, and the async answers are those of workers: 0", async (t) => {
      const run = async (options) => {
        const { page, problems } = await open(t, lib, options);
        const answers = await page.evaluate(async ([spot, kernel, at]) => {
          const { layer } = window.harness;
          const unit = (lonLat) => ({ type: "Feature", properties: { name: "live" }, geometry: { type: "Point", coordinates: lonLat, repulsion: kernel } });
          const upserted = await layer.upsertAsync("live", unit(spot));
          await layer.upsertAsync("gone", unit(at), { expires: Date.now() - 1000 });
          const expired = await layer.expireAsync(Date.now());
          const removed = await layer.removeUnitAsync("nobody");
          let refused = null;
          await layer.upsertAsync("bad", { type: "Feature", geometry: { type: "Point", coordinates: "here" } }).catch((e) => (refused = e.message));
          await window.idle();
          return {
            upserted,
            expired,
            removed,
            refused: refused !== null,
            live: [...layer.getLive().keys()].sort(),
            probe: await layer.probe(at),
            described: await layer.describe({ units: true }),
            shown: await layer.describe({ shown: true, units: true }),
            loaded: await layer.describe({ units: "loaded" }),
            summary: layer.getSummary(),
            loads: window.mainThreadLoads,
            renders: window.mainThreadRenders,
          };
        }, [inTile(Z, X + 1, Y, 0.5, 0.5), KERNEL, inTile(Z, X, Y, 0.3, 0.4)]);
        return { page, problems, answers };
      };
      const pooled = await run({ workers: 2 });
      assert.equal(pooled.answers.loads, 0, "no Field built on the main thread");
      assert.equal(pooled.answers.renders, 0, "no tile drawn on the main thread");
      assert.ok(pooled.answers.probe.units.length > 0, "units reach the position probed");
      assert.ok(pooled.answers.loaded.units.length < pooled.answers.described.units.length, "describe({ units: \"loaded\" }) leaves the temporary units out");
      assertSame(await compareShown(pooled.page)); // the temporary unit drawn where it was put
      const main = await run({ workers: 0 });
      assert.ok(main.answers.loads > 0, "workers: 0 builds its Field on the main thread");
      for (const key of ["upserted", "expired", "removed", "refused", "live", "probe", "described", "shown", "loaded", "summary"]) {
        assert.deepEqual(pooled.answers[key], main.answers[key], `${key}: the workers' answer is the main thread's`);
      }
      assert.deepEqual([...pooled.problems, ...main.problems], []);
    });

    test("a synchronous answer builds a Field on the main thread once, kept in step with later changes", async (t) => {
      const { page, problems } = await open(t, lib, { workers: 2 });
      const got = await page.evaluate(async ([[lon, lat], spot, kernel]) => {
        const { layer } = window.harness;
        const before = window.mainThreadLoads;
        const probed = await layer.probe([lon, lat]);
        const value = layer.getShownField().valueAt(lon, lat);
        const loads = window.mainThreadLoads - before;
        layer.upsert("near", { type: "Feature", geometry: { type: "Point", coordinates: spot, repulsion: kernel } });
        const after = await layer.probe([lon, lat]);
        return { before, probed: probed.value, value, loads, afterProbe: after.value, afterValue: layer.getField().valueAt(lon, lat), total: window.mainThreadLoads - before };
      }, [inTile(Z, X, Y, 0.35, 0.4), inTile(Z, X, Y, 0.35, 0.4), KERNEL]);
      assert.equal(got.before, 0, "none before a synchronous call");
      assert.equal(got.loads, 1, "one Field built on the first synchronous call");
      assert.equal(got.total, 1, "and not again");
      // The same Ω to 1e-9: a Field that has drawn tiles (the worker's) and a fresh one (built
      // here) can differ in the last digits.
      assert.ok(Math.abs(got.value - got.probed) < 1e-9, `the worker's ${got.probed}, the main thread's ${got.value}`);
      assert.ok(got.afterValue > got.value, "the upsert reached the main thread's Field");
      assert.equal(got.afterProbe, got.afterValue, "probe answers from the main thread's Field once there is one");
      assert.deepEqual(problems, []);
    });

    test("data the workers cannot load is one dataerror; the field before stays drawn", async (t) => {
      const { page, problems } = await open(t, lib, { workers: 2 });
      await page.evaluate(async () => {
        const { layer } = window.harness;
        layer.setData('{ "type": "FeatureCollection", "features": [');
        for (let i = 0; i < 400 && window.harness.errors.length === 0; i++) await new Promise((resolve) => setTimeout(resolve, 10));
        await window.idle();
      });
      const errors = await page.evaluate(() => window.harness.errors.flat());
      assert.equal(errors.length, 1, `one dataerror: ${errors.join("; ")}`);
      assert.match(errors[0], /could not load the data or draw/);
      assert.equal(await page.evaluate(() => window.mainThreadLoads), 0, "the bad text was parsed in the workers only");
      assertSame(await compareShown(page)); // getField(): the data before, drawn still
      assert.deepEqual(problems, []);
    });

    test("the loader's events keep their order while the workers load: as with workers: 0", async (t) => {
      const order = async (workers) => {
        const { page, problems } = await open(t, lib, { workers, sources: "backend and missing" }, null);
        await page.waitForFunction(() => window.harness.loads.includes("dataidle") && window.harness.loads.includes("dataload"));
        await page.evaluate(() => window.idle());
        const loads = await page.evaluate(() => window.harness.loads);
        return { loads, problems, counted: await page.evaluate(() => window.harness.layer.getSummary()?.unitCount ?? 0) };
      };
      const pooled = await order(2);
      const main = await order(0);
      assert.ok(pooled.loads.includes("dataerror"), `the missing file is a dataerror: ${pooled.loads}`);
      assert.deepEqual(pooled.loads, main.loads, "the same events in the same order");
      assert.ok(pooled.counted > 0 && pooled.counted === main.counted, "the same units loaded");
      assert.deepEqual([...pooled.problems, ...main.problems], []);
    });

    for (const [what, pool, pattern] of [
      ["a worker that crashes", { workers: 2, workerUrl: "/__adapters/crashing-worker.js" }, /tile worker failed/],
      ["a wasm that cannot load", { workers: 2, wasmUrl: "/no-such-file.wasm" }, /could not load the data or draw/],
    ]) {
      test(`${what} is a dataerror, its tiles empty, never drawn free`, async (t) => {
        const { page } = await open(t, lib, { pool });
        await page.waitForFunction(() => window.harness.errors.length > 0);
        await page.evaluate(() => window.idle());
        const errors = await page.evaluate(() => window.harness.errors.flat());
        assert.match(errors[0], pattern);
        assert.equal(errors.length, 1, `one dataerror for the tiles of one failure: ${errors.join("; ")}`);
        assert.equal(await greenPixels(page), 0, "no pixel of the tile is the free colour");
        assert.equal(await page.evaluate(() => window.harness.drawn.length), 0, "no tile was drawn");
      });
    }
  });
}

for (const lib of LIBRARIES) {
  test(`rgeofield/${lib}: the bundled data loads (LAR backend) and pans with every tile drawn in workers (the main thread's long tasks reported)`, async (t) => {
    const { page, problems } = await open(t, lib, { opacity: 0.5, sources: "backend" }, null);
    const { loading, panning, units } = await page.evaluate(async ([lon, lat]) => {
      // Long tasks, and the long animation frames' scripts of the package (/pkg/) with their time.
      const tasks = [];
      const ours = [];
      new PerformanceObserver((list) => tasks.push(...list.getEntries().map((e) => e.duration))).observe({ type: "longtask" });
      new PerformanceObserver((list) => {
        for (const frame of list.getEntries()) {
          const scripts = frame.scripts.filter((s) => s.sourceURL.includes("/pkg/"));
          const time = scripts.reduce((sum, s) => sum + s.duration, 0);
          if (time > 50) ours.push(scripts.map((s) => `${s.sourceURL.split("/").pop()} ${s.sourceFunctionName} (${s.invoker}) ${s.duration.toFixed(0)} ms`).join(", "));
        }
      }).observe({ type: "long-animation-frame" });
      const phase = () => ({ tasks: tasks.splice(0), ours: ours.splice(0) });
      const { layer, moveTo } = window.harness;
      // The sources asked again: the bundled data fetched, loaded and every tile drawn anew.
      const loaded = new Promise((resolve) => layer.once("dataload", resolve));
      layer.reload();
      await loaded;
      await window.idle();
      const loading = phase();
      for (let i = 0; i < 60; i++) {
        moveTo([lon + 0.01 * Math.sin(i / 10), lat + 0.005 * (1 - Math.cos(i / 10))]);
        await new Promise(requestAnimationFrame);
      }
      await window.idle();
      return { loading, panning: phase(), units: layer.getSummary()?.unitCount ?? 0 };
    }, inTile(Z, X + 1, Y + 1, 0, 0));
    const longest = (d) => Math.max(0, ...d).toFixed(0);
    t.diagnostic(`${lib}: ${units} units; longest main-thread task over 50 ms: loading ${longest(loading.tasks)} ms (${loading.tasks.length}), panning ${longest(panning.tasks)} ms (${panning.tasks.length})`);
    assert.ok(units > 0, "the bundled data was loaded");
    assert.equal(await page.evaluate(() => window.mainThreadRenders), 0, "no tile drawn on the main thread");
    assert.equal(await page.evaluate(() => window.mainThreadLoads), 0, "no Field built on the main thread: the documents were parsed in the workers");
    // Times are reported, not asserted: they follow the machine's load (benches/pool.mjs and
    // benches/pan_fps.mjs measure them). What is asserted is where the tiles were drawn.
    t.diagnostic(`${lib}: frames with over 50 ms of the package's scripts: loading ${JSON.stringify(loading.ours)}, panning ${JSON.stringify(panning.ours)}`);
    assert.deepEqual(problems, []);
  });
}
