// The three map layers of the package — rgeofield/leaflet, rgeofield/maplibre (MapLibre GL JS on
// software WebGL) and rgeofield/openlayers — through one suite, in headless Chromium with the
// real libraries from www/node_modules, served by the dev server: the pixels each map shows for a
// tile are Field.renderTile's for that tile (±1 per channel), at device pixel ratios 1 and 2; an
// upsert re-draws only the tile it touches; setRamp and setCollections re-draw every tile held;
// a tile touched while off screen (in the library's cache) shows the change once back in view;
// setAt draws the field at that time; a source that fails is a "dataerror"; the package's legend
// and value controls on each map. The page is adapters-page.js, served at the dev server's
// origin. Then the demo page on ?map=maplibre and ?map=openlayers (the Leaflet page has its own
// tests): the bundled data drawn under the page's Content-Security-Policy, the legend and probe.
import assert from "node:assert/strict";
import { after, before, describe, test } from "node:test";
import { launchBrowser, startDevServer } from "./browser.mjs";
import { gotoHarness, openHarness } from "./harness.mjs";
import { HOSPITAL, recordViolations } from "./page.mjs";

const LIBRARIES = ["leaflet", "maplibre", "openlayers"];
/** Opaque everywhere, so that WebGL's premultiplied alpha cannot round a pixel. */
const RAMP = [[0, [0, 96, 0, 255]], [1, [220, 0, 0, 255]]];
const KERNEL = [[40000, 0], [0, 40000]]; // 200 m
const Z = 14;

/** Tile x, y at zoom z of [lon, lat] (Web Mercator). */
function tileOf(z, [lon, lat]) {
  const n = 2 ** z;
  const s = Math.sin((lat * Math.PI) / 180);
  return { x: Math.floor(((lon + 180) / 360) * n), y: Math.floor((0.5 - Math.log((1 + s) / (1 - s)) / (4 * Math.PI)) * n) };
}

/** [lon, lat] at fractions (fx, fy) across tile z/x/y. */
function inTile(z, x, y, fx, fy) {
  const n = 2 ** z;
  return [((x + fx) / n) * 360 - 180, (Math.atan(Math.sinh(Math.PI * (1 - (2 * (y + fy)) / n))) * 180) / Math.PI];
}

// The map is centred on the north-west corner of tile (X + 1, Y + 1): tile X/Y fills pixels
// 128–383 of the 768-pixel map both ways, tile X + 1/Y the next 256 to the east.
const { x: X, y: Y } = tileOf(Z, [-86.91, 40.42]);
const point = (lonLat, name) => ({ type: "Feature", properties: { name }, geometry: { type: "Point", coordinates: lonLat, repulsion: KERNEL } });
const DATA = { type: "FeatureCollection", features: [point(inTile(Z, X, Y, 0.3, 0.4), "a"), point(inTile(Z, X, Y, 0.8, 0.9), "b"), point(inTile(Z, X - 1, Y + 1, 0.5, 0.5), "c")] };
const OPTIONS = { ramp: RAMP, opacity: 1, liveInterval: 0 };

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

/** A page of the harness showing `lib`'s map of tile Z/X + 1/Y + 1's corner, device pixel ratio `ratio`. */
async function open(t, lib, { ratio = 1, data = DATA, options = OPTIONS } = {}) {
  const context = await browser.browser.newContext({ viewport: { width: 768, height: 768 }, deviceScaleFactor: ratio });
  t.after(() => context.close());
  const page = await openHarness(context, server);
  const problems = [];
  page.on("pageerror", (e) => problems.push(e.message));
  await gotoHarness(page, server);
  await page.evaluate(([l, args]) => window.start(l, args), [lib, { z: Z, x: X + 1, y: Y + 1, data, options }]);
  return { page, problems };
}

const compare = (page, x, y) => page.evaluate(([z, tx, ty, ramp]) => window.compareTile(z, tx, ty, ramp), [Z, x, y, RAMP]);

for (const lib of LIBRARIES) {
  describe(`rgeofield/${lib}`, () => {
    for (const ratio of [1, 2]) {
      test(`the tiles shown are renderTile's, ±1 per channel (device pixel ratio ${ratio})`, async (t) => {
        const { page, problems } = await open(t, lib, { ratio });
        for (const [x, y] of [[X, Y], [X + 1, Y]]) {
          const r = await compare(page, x, y);
          assert.equal(r.size, 256 * ratio);
          assert.equal(r.length, 4 * r.size * r.size, "a tile of 256 CSS pixels in device pixels");
          assert.equal(r.differing, 0, `tile ${Z}/${x}/${y}: ${r.differing} channels differ by more than 1 (largest ${r.max})`);
        }
        assert.deepEqual(problems, []);
      });
    }

    test("an upsert re-draws only the tile it touches", async (t) => {
      const { page } = await open(t, lib);
      const where = inTile(Z, X + 1, Y, 0.5, 0.5);
      const before = await compare(page, X + 1, Y);
      const bounds = await page.evaluate((lonLat) => {
        window.harness.drawn.length = 0;
        window.harness.redraws.length = 0;
        const feature = { type: "Feature", geometry: { type: "Point", coordinates: lonLat, repulsion: [[400, 0], [0, 400]] } };
        return window.harness.layer.upsert("probe", feature).bounds;
      }, where);
      assert.equal(bounds.length, 1);
      await page.evaluate(() => window.idle());
      const { drawn, redraws } = await page.evaluate(() => ({ drawn: window.harness.drawn, redraws: window.harness.redraws }));
      assert.deepEqual(drawn, [`${Z}/${X + 1}/${Y}`], "only the touched tile was drawn");
      assert.deepEqual(redraws, [1]);
      const afterwards = await compare(page, X + 1, Y);
      assert.equal(afterwards.differing, 0, `the re-drawn tile: largest difference ${afterwards.max}`);
      assert.ok(afterwards.centre[0] > before.centre[0] + 100, `red at the new unit: ${before.centre} → ${afterwards.centre}`);
      assert.equal((await compare(page, X, Y)).differing, 0, "the tile beside it, not re-drawn, still right");
    });

    test("setRamp and setCollections re-draw the tiles held with the new ramp and field", async (t) => {
      const documents = [
        { text: JSON.stringify({ type: "FeatureCollection", features: [DATA.features[0]] }), collection: "A" },
        { text: JSON.stringify({ type: "FeatureCollection", features: [DATA.features[1]] }), collection: "B" },
      ];
      const { page } = await open(t, lib, { data: documents });
      const other = [[0, [0, 0, 160, 255]], [1, [255, 255, 0, 255]]];
      await page.evaluate((ramp) => window.harness.layer.setRamp(ramp), other);
      await page.evaluate(() => window.idle());
      const recoloured = await page.evaluate(([z, x, y, ramp]) => window.compareTile(z, x, y, ramp), [Z, X, Y, other]);
      assert.equal(recoloured.differing, 0, `the new ramp: largest difference ${recoloured.max}`);
      const beside = await page.evaluate(([z, x, y, ramp]) => window.compareTile(z, x, y, ramp), [Z, X + 1, Y, other]);
      assert.equal(beside.differing, 0, "every tile held");
      const units = () => page.evaluate(() => window.harness.layer.getField().unitCount);
      assert.equal(await units(), 2);
      await page.evaluate(() => window.harness.layer.setCollections(["A"]));
      await page.evaluate(() => window.idle());
      assert.equal(await units(), 1, "collection B left out");
      const only = await page.evaluate(([z, x, y, ramp]) => window.compareTile(z, x, y, ramp), [Z, X, Y, other]);
      assert.equal(only.differing, 0, `collection A alone: largest difference ${only.max}`);
    });

    test("a tile touched while off screen shows the change when it comes back into view", async (t) => {
      const { page } = await open(t, lib);
      const before = await compare(page, X + 1, Y);
      await page.evaluate(([z, x, y]) => window.moveTo(z, x, y), [Z, X + 7, Y + 1]); // 6 tiles east: X + 1 is off screen
      await page.evaluate((lonLat) => {
        window.harness.drawn.length = 0;
        const feature = { type: "Feature", geometry: { type: "Point", coordinates: lonLat, repulsion: [[400, 0], [0, 400]] } };
        window.harness.layer.upsert("away", feature);
      }, inTile(Z, X + 1, Y, 0.5, 0.5));
      await page.evaluate(() => window.idle());
      assert.ok(!(await page.evaluate(() => window.harness.drawn)).includes(`${Z}/${X + 1}/${Y}`), "not drawn while off screen");
      await page.evaluate(([z, x, y]) => window.moveTo(z, x, y), [Z, X + 1, Y + 1]);
      const back = await compare(page, X + 1, Y);
      assert.equal(back.differing, 0, `back in view: largest difference ${back.max}`);
      assert.ok(back.centre[0] > before.centre[0] + 100, `the unit added meanwhile is shown: ${before.centre} → ${back.centre}`);
    });

    test("setAt draws the field at that time: a unit expired then is gone", async (t) => {
      const { page } = await open(t, lib);
      const T0 = Date.parse("2026-06-01T14:00:00Z");
      const where = inTile(Z, X + 1, Y, 0.5, 0.5);
      await page.evaluate(([lonLat, t0]) => {
        const feature = { type: "Feature", geometry: { type: "Point", coordinates: lonLat, repulsion: [[400, 0], [0, 400]] } };
        window.harness.layer.setAt({ time: t0 });
        window.harness.layer.upsert("short", feature, { expires: t0 + 10000 });
      }, [where, T0]);
      await page.evaluate(() => window.idle());
      const live = await compare(page, X + 1, Y);
      assert.equal(live.differing, 0);
      assert.deepEqual(await page.evaluate(() => window.harness.layer.getAt()), { time: T0 });
      await page.evaluate((t1) => window.harness.layer.setAt({ time: t1 }), T0 + 20000);
      await page.evaluate(() => window.idle());
      const gone = await compare(page, X + 1, Y);
      assert.equal(gone.differing, 0, `at the later time: largest difference ${gone.max}`);
      assert.ok(gone.centre[0] < live.centre[0] - 100, `the expired unit is not drawn: ${live.centre} → ${gone.centre}`);
    });

    test("the legend and the value under the cursor, as controls of the map", async (t) => {
      const { page, problems } = await open(t, lib);
      await page.evaluate(() => window.addControls());
      assert.deepEqual(await page.locator(".rgeofield-legend-ticks span").allTextContents(), ["0", "0.25", "0.5", "0.75", "1"]);
      const ends = await page.evaluate(() => {
        const bar = document.querySelector(".rgeofield-legend-bar");
        const data = bar.getContext("2d").getImageData(0, 0, bar.width, 1).data;
        return [[...data.slice(0, 4)], [...data.slice(-4)]];
      });
      assert.deepEqual(ends, [RAMP[0][1], RAMP[1][1]], "the bar runs from the ramp's Ω = 0 colour to its Ω = 1 colour");
      const legend = await page.evaluate(() => {
        const key = document.querySelector(".rgeofield-legend-unknown");
        const swatch = key?.querySelector("canvas");
        const [r, g, b, a] = swatch ? swatch.getContext("2d").getImageData(1, swatch.height - 2, 1, 1).data : [];
        return { caption: document.querySelector(".rgeofield-legend figcaption")?.textContent, key: key?.textContent, grey: Math.max(r, g, b) - Math.min(r, g, b) <= 40 && a > 150 };
      });
      assert.deepEqual(legend, {
        caption: "Ω, the potential field of the restrictions loaded: 0 none of them near, 1 restricted",
        key: " Hatched grey: restrictions unknown (their data failed to load or has not arrived yet), never free",
        grey: true,
      });
      // The centre of tile X/Y is at pixel (256, 256) of the map.
      await page.mouse.move(250, 250);
      await page.mouse.move(256, 256);
      await page.waitForFunction(() => /^Ω = /.test(document.querySelector(".rgeofield-readout-value")?.textContent ?? ""));
      const text = await page.textContent(".rgeofield-readout-value");
      const [, value, lat, ns, lon, ew] = /^Ω = (\d\.\d{4}) at (\d+\.\d{5})° ([NS]), (\d+\.\d{5})° ([EW])$/.exec(text) ?? [];
      assert.ok(value, text);
      const [wantLon, wantLat] = inTile(Z, X, Y, 0.5, 0.5);
      const shown = [(ew === "W" ? -1 : 1) * Number(lon), (ns === "S" ? -1 : 1) * Number(lat)];
      const pixel = 360 / 2 ** Z / 256; // degrees of longitude per pixel
      assert.ok(Math.abs(shown[0] - wantLon) <= pixel && Math.abs(shown[1] - wantLat) <= pixel, `${text}: the pointer is at ${wantLon}, ${wantLat}`);
      const exact = await page.evaluate((p) => window.harness.layer.getShownField().valueAt(p[0], p[1]), shown);
      assert.equal(value, exact.toFixed(4), "Ω of the field drawn, rounded for reading");
      assert.match(await page.textContent(".rgeofield-readout-units"), /\ba\b/, "unit a reaches here");
      assert.deepEqual(problems, []);
    });

    test('a source that fails is a "dataerror"; the layer draws what it has', async (t) => {
      const { page } = await open(t, lib, { options: { ...OPTIONS, sources: "missing" } });
      await page.waitForFunction(() => window.harness.errors.length > 0);
      const errors = await page.evaluate(() => window.harness.errors);
      assert.match(errors[0][0], /404|not found/i);
      assert.equal((await compare(page, X, Y)).differing, 0, "the data given is drawn");
    });
  });
}

for (const lib of ["maplibre", "openlayers"]) {
  test(`the demo page on ?map=${lib}: the bundled data drawn, the legend and the probe, no CSP violation`, async (t) => {
    const context = await browser.browser.newContext({ viewport: { width: 1024, height: 768 } });
    t.after(() => context.close());
    const page = await context.newPage();
    const problems = [];
    page.on("pageerror", (e) => problems.push(e.message));
    page.on("console", (m) => m.type() === "error" && problems.push(m.text()));
    await page.addInitScript(recordViolations);
    await page.goto(`${server.url}?tiles=none&map=${lib}`);
    await page.waitForFunction(
      () => {
        const d = window.rgeofieldDemo;
        return d?.layer.getField() && !d.loader.busy && !d.layer.isDrawing() && document.getElementById("status").dataset.state === "ready";
      },
      null,
      { timeout: 30000, polling: 50 },
    );
    const hospital = await page.evaluate(([lat, lon]) => window.rgeofieldDemo.layer.valueAt([lon, lat]), HOSPITAL);
    assert.ok(hospital > 0.9, `Ω at the hospital: ${hospital}`);
    assert.match(await page.textContent("#basemap"), lib === "maplibre" ? /MapLibre GL JS/ : /OpenLayers/);
    assert.deepEqual(await page.locator("#legend-ticks span").allTextContents(), ["0", "0.25", "0.5", "0.75", "1"]);
    const box = await page.locator("#map").boundingBox();
    await page.mouse.move(box.x + box.width / 2 - 5, box.y + box.height / 2);
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.waitForFunction(() => /^Ω = \d\.\d{4} at /.test(document.getElementById("probe-value").textContent));
    assert.equal(await page.evaluate(() => document.getElementById("route").hidden), true, "the route panel is the Leaflet page's");
    assert.deepEqual(problems, []);
    assert.deepEqual(await page.evaluate(() => window.__violations), []);
  });
}
