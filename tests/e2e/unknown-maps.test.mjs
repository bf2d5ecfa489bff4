// Unknown is never free on the demo's other maps too (?map=maplibre, ?map=openlayers; the Leaflet
// page is unknown.test.mjs): with the LAR backend down at start-up the view is hatched grey, not
// one point of it green, the legend keys the hatch and the probe says what is unknown; a pan to a new area while the backend is
// slow is hatched until its answer arrives, then green where nothing restricts. Headless
// Chromium with software WebGL (MapLibre), the real libraries, pixels read off screenshots.
import assert from "node:assert/strict";
import { describe, test } from "node:test";
import { looksGreen, serverAndBrowser, setFault, shownPixels } from "./page.mjs";

const env = serverAndBrowser({ server: { faults: true }, browser: { webgl: true } });

/** Points every 24 px over the map that nothing covers (controls, the readout, the banner). */
const mapPoints = (page) =>
  page.evaluate(() => {
    const map = document.getElementById("map");
    const box = map.getBoundingClientRect();
    const covers = [...document.querySelectorAll("#probe, #banner:not([hidden])")].map((el) => el.getBoundingClientRect());
    const covered = (x, y) => covers.some((b) => x >= b.left - 2 && x <= b.right + 2 && y >= b.top - 2 && y <= b.bottom + 2);
    const out = [];
    for (let y = box.top + 12; y < box.bottom; y += 24) {
      for (let x = box.left + 12; x < box.right; x += 24) {
        const el = document.elementFromPoint(x, y);
        if (el?.tagName === "CANVAS" && el.closest("#map") && !el.closest(".maplibregl-ctrl, .ol-control") && !covered(x, y)) out.push({ x, y });
      }
    }
    return out;
  });

/**
 * Resolves once the layer has no tile waiting to be drawn (in the workers or on the main thread)
 * and the map has then drawn everything it has (MapLibre: idle; OpenLayers: rendercomplete).
 */
const drawn = async (page) => {
  await page.waitForFunction(() => !window.rgeofieldDemo.layer.isDrawing(), null, { timeout: 30000, polling: 50 });
  await page.evaluate(async () => {
    const { kind, map } = window.rgeofieldDemo;
    await new Promise((resolve) => {
      if (kind === "maplibre") map.once("idle", resolve);
      else map.once("rendercomplete", resolve);
      if (kind === "maplibre") map.triggerRepaint();
      else map.render();
    });
  });
};

/** Opens the demo on `lib`, waiting for a status other than loading. */
async function open(lib) {
  const context = await env.chrome.browser.newContext({ viewport: { width: 1024, height: 768 } });
  const page = await context.newPage();
  const problems = [];
  page.on("pageerror", (e) => problems.push(e.message));
  await page.goto(`${env.dev.url}?tiles=none&map=${lib}`);
  await page.waitForFunction(() => window.rgeofieldDemo && ["ready", "error"].includes(document.getElementById("status").dataset.state), null, { timeout: 30000, polling: 50 });
  await drawn(page);
  return { page, problems, close: () => context.close() };
}

const grey = ([r, g, b]) => Math.max(r, g, b) - Math.min(r, g, b) <= 40;

/**
 * What the page holds, for a failure's message: the status, the banner, the layer's tiles (drawn,
 * held, zero-sized canvases), the unknown areas drawn and the colours read (the commonest five).
 */
async function stateOf(page, pixels) {
  const held = await page.evaluate(() => {
    const { kind, map, layer } = window.rgeofieldDemo;
    const records = kind === "openlayers" ? [...layer._records] : [];
    const unknownAreas =
      kind === "openlayers"
        ? map.getLayers().item(map.getLayers().getLength() - 1).getSource().getFeatures().length
        : map.querySourceFeatures("unknown").length;
    return {
      status: [document.getElementById("status").dataset.state, document.getElementById("status").textContent],
      banner: document.getElementById("banner").hidden ? null : document.getElementById("banner-text").textContent,
      drawing: layer.isDrawing(),
      drawnTiles: layer.drawnTiles,
      redrawnTiles: layer.redrawnTiles,
      records: records.length,
      zeroSized: records.filter((r) => r.tile.width === 0).length,
      unknownAreas,
    };
  });
  const counts = new Map();
  for (const p of pixels) counts.set(p.join(","), (counts.get(p.join(",")) ?? 0) + 1);
  const colours = [...counts].sort((a, b) => b[1] - a[1]).slice(0, 5);
  return JSON.stringify({ ...held, colours });
}

for (const lib of ["maplibre", "openlayers"]) {
  describe(`?map=${lib}`, () => {
    test("the backend down at start-up: the view is hatched grey, nothing green; the legend keys the hatch", async () => {
      await setFault(env.dev, "drop");
      const s = await open(lib);
      try {
        const { page } = s;
        assert.equal(await page.getAttribute("#status", "data-state"), "error");
        const points = await mapPoints(page);
        assert.ok(points.length >= 300, `${points.length} points`);
        const shown = await shownPixels(page, points);
        assert.equal(shown.filter(looksGreen).length, 0, "nothing looks free where the restrictions are unknown");
        assert.ok(shown.filter(grey).length >= 0.9 * shown.length, `${shown.filter(grey).length} of ${shown.length} grey`);
        const legend = (await page.textContent("#legend")).replace(/\s+/g, " ");
        assert.match(legend, /Hatched grey: restrictions unknown \(their data failed to load or has not arrived yet\), never free/);
        assert.match(legend, /0 none of them near, 1 restricted/);
        // Under the pointer: what is unknown there.
        const box = await page.locator("#map").boundingBox();
        await page.mouse.move(box.x + box.width / 2 - 5, box.y + box.height / 2);
        await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
        await page.waitForSelector("#probe-units li.rgeofield-readout-unknown");
        assert.match(await page.textContent("#probe-value"), /^Ω = [\d.]+ from the restrictions loaded; the others are unknown here at /);
        assert.match(await page.textContent("#probe-units li.rgeofield-readout-unknown"), /^Restrictions unknown here: nothing from the restrictions server \(127\.0\.0\.1:\d+\) \(its load failed\)$/);
        assert.deepEqual(s.problems, []);
      } finally {
        await setFault(env.dev, "none");
        await s.close();
      }
    });

    test("a place the search does not know: said in words as on the Leaflet page, no Retry", async () => {
      const s = await open(lib);
      try {
        const { page } = s;
        await page.fill("#search-text", "Atlantis");
        await page.press("#search-text", "Enter");
        await page.waitForFunction(() => !document.getElementById("banner").hidden);
        assert.equal(await page.textContent("#banner-text"), 'No place called "Atlantis" was found. Try another address, or type lat,lon,radius (degrees, metres).');
        assert.equal(await page.isVisible("#banner-retry"), false, "asking again cannot find it");
        assert.equal(await page.textContent("#status"), "Nothing found (see the banner).");
        assert.deepEqual(s.problems, []);
      } finally {
        await s.close();
      }
    });

    test("a pan to a new area while the backend is slow: hatched until its answer arrives", async () => {
      const s = await open(lib);
      try {
        const { page } = s;
        assert.equal(await page.getAttribute("#status", "data-state"), "ready");
        await setFault(env.dev, "slow", "&delay=6000&count=1"); // (within the page's 10 s timeout)
        // Far north of everything cached: the old field (nothing there) would draw it all green.
        await page.evaluate(() => {
          const { kind, map } = window.rgeofieldDemo;
          const [lon, lat] = [-86.9, 41.2];
          if (kind === "maplibre") return map.jumpTo({ center: [lon, lat] });
          const r = 6378137; // EPSG:3857
          map.getView().setCenter([(r * lon * Math.PI) / 180, r * Math.log(Math.tan(Math.PI / 4 + (lat * Math.PI) / 360))]);
        });
        await page.waitForFunction(() => document.getElementById("status").dataset.state === "loading", null, { timeout: 5000, polling: 20 });
        await drawn(page);
        const points = await mapPoints(page);
        const waiting = await shownPixels(page, points);
        assert.equal(await page.getAttribute("#status", "data-state"), "loading", "(the screen was read while loading)");
        assert.equal(waiting.filter(looksGreen).length, 0, "nothing looks free while its data is on the way");
        await page.waitForFunction(() => document.getElementById("status").dataset.state === "ready", null, { timeout: 15000, polling: 50 });
        // Once known, the area is drawn: its tiles may still be on their way from the workers
        // when the status turns, so the screen is read until it is green or 20 s have passed.
        const until = Date.now() + 20000;
        let arrived;
        do {
          await drawn(page);
          arrived = await shownPixels(page, await mapPoints(page));
        } while (arrived.filter(looksGreen).length < 0.9 * arrived.length && Date.now() < until);
        const greys = arrived.filter(grey).length;
        const green = arrived.filter(looksGreen).length;
        const state = green >= 0.9 * arrived.length ? "" : await stateOf(page, arrived);
        assert.ok(green >= 0.9 * arrived.length, `the free farmland is green once known: ${green} of ${arrived.length} points green, ${greys} grey; ${state}`);
        assert.deepEqual(s.problems, []);
      } finally {
        await setFault(env.dev, "none");
        await s.close();
      }
    });
  });
}
