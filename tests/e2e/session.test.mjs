// A long session on the demo page in headless Chromium: 60 moves (pans and zooms, most without
// waiting for the tiles), and the overlay's canvases stay bounded. Every tile canvas Leaflet
// prunes is shrunk to 0×0 at once (its pixels are freed, not left for the garbage collector), the
// layer's draw queue never holds one, and the canvases that still have pixels are never more than
// the tiles of the view plus Leaflet's keepBuffer around them.
import assert from "node:assert/strict";
import { test } from "node:test";
import { openPage, serverAndBrowser, settled } from "./page.mjs";

let s;

const env = serverAndBrowser({ start: openSession, stop: () => s?.close() });

async function openSession({ chrome, dev }) {
  s = await openPage(chrome, dev, "?tiles=none");
  // Every canvas the layer makes, and every one Leaflet unloads (the test keeps them to look at).
  await s.page.evaluate(() => {
    const { layer } = window.rgeofieldDemo;
    const seen = { all: new Set(document.querySelectorAll(".rgeofield-layer canvas")), unloaded: [] };
    layer.on("tileloadstart", (e) => seen.all.add(e.tile));
    layer.on("tileunload", (e) => seen.unloaded.push(e.tile));
    window.__canvases = seen;
  });
}

/** Views over Lafayette, zoom 11–16, from a fixed pseudo-random sequence (the same every run). */
function moves(n) {
  let x = 12345;
  const next = () => (x = (x * 1103515245 + 12345) % 2147483648) / 2147483648;
  return Array.from({ length: n }, () => ({ lat: 40.37 + 0.12 * next(), lon: -87.0 + 0.18 * next(), zoom: 11 + Math.floor(6 * next()) }));
}

/**
 * The canvases now: how many exist, how many still have pixels, the view's tiles plus keepBuffer
 * (the most Leaflet keeps once it has pruned), and every canvas that breaks a rule.
 */
const census = (page) =>
  page.evaluate(() => {
    const { map, layer } = window.rgeofieldDemo;
    const { all, unloaded } = window.__canvases;
    const held = new Set(Object.values(layer._tiles).map((t) => t.el));
    const bounds = map.getPixelBounds();
    const size = layer.getTileSize().x;
    const cols = Math.floor((bounds.max.x - 1) / size) - Math.floor(bounds.min.x / size) + 1;
    const rows = Math.floor((bounds.max.y - 1) / size) - Math.floor(bounds.min.y / size) + 1;
    const k = layer.options.keepBuffer;
    const live = [...all].filter((c) => c.width > 0 || c.height > 0);
    return {
      created: all.size,
      unloaded: unloaded.length,
      live: live.length,
      visible: cols * rows,
      bound: (cols + 2 * k) * (rows + 2 * k),
      unloadedWithPixels: unloaded.filter((c) => c.width !== 0 || c.height !== 0).length,
      liveNotHeld: live.filter((c) => !held.has(c)).length,
      queuedUnloaded: [...layer._drawQueue.tiles()].filter((tile) => tile.width === 0 || !tile.isConnected).length,
    };
  });

test("60 moves: pruned tile canvases are 0×0 at once, the live ones stay within the view plus keepBuffer", async (t) => {
  const { page } = s;
  const list = moves(60);
  for (let i = 0; i < list.length; i++) {
    const { lat, lon, zoom } = list[i];
    await page.evaluate(([la, lo, z]) => {
      window.rgeofieldDemo.map.setView([la, lo], z, { animate: false });
    }, [lat, lon, zoom]);
    // Right after any move, before anything is drawn: no unloaded canvas keeps pixels or a place
    // in the draw queue.
    const now = await census(page);
    assert.equal(now.unloadedWithPixels, 0, `move ${i + 1}: every unloaded canvas is 0×0`);
    assert.equal(now.queuedUnloaded, 0, `move ${i + 1}: the draw queue holds no unloaded canvas`);
    assert.equal(now.liveNotHeld, 0, `move ${i + 1}: every canvas with pixels is one Leaflet holds`);

    if ((i + 1) % 10 === 0) {
      // A checkpoint: let everything load and draw, then pan far enough for new tiles to fade in
      // (Leaflet prunes when they are opaque); then only the view and its keepBuffer remain.
      await settled(page);
      await page.evaluate(() => {
        window.rgeofieldDemo.map.panBy([300, 200], { animate: false });
      });
      await settled(page);
      await page
        .waitForFunction(
          () => {
            const { map, layer } = window.rgeofieldDemo;
            const b = map.getPixelBounds();
            const n = (lo, hi) => Math.floor((hi - 1) / 256) - Math.floor(lo / 256) + 1 + 2 * layer.options.keepBuffer;
            return [...window.__canvases.all].filter((c) => c.width > 0).length <= n(b.min.x, b.max.x) * n(b.min.y, b.max.y);
          },
          null,
          { timeout: 10000, polling: 100 },
        )
        .catch(() => {});
      const c = await census(page);
      t.diagnostic(`after ${i + 1} moves: ${c.created} canvases made, ${c.unloaded} unloaded (all 0×0), ${c.live} with pixels; view ${c.visible} tiles, bound ${c.bound}`);
      assert.ok(c.live <= c.bound, `after ${i + 1} moves: ${c.live} canvases with pixels, more than the ${c.bound} of the view plus keepBuffer`);
      assert.ok(c.live >= c.visible, "the view is covered");
      assert.equal(c.unloadedWithPixels, 0);
      assert.equal(c.liveNotHeld, 0);
    }
  }
  const end = await census(page);
  assert.ok(end.created > 5 * end.bound, `the session went through many tiles: ${end.created}`);
  assert.equal(end.unloaded + end.live, end.created, "every canvas is either unloaded (0×0) or one Leaflet holds");
  assert.deepEqual(s.problems, []);
});
