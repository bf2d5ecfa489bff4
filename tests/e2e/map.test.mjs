// The demo page end to end in headless Chromium, against the dev server on a free loopback port,
// base map off (`?tiles=none`) unless a test says otherwise. Pixels are read back from the
// overlay's tile canvases. Saves a screenshot at 1366 × 768 to tests/artifacts/map.png (and to
// docs/screenshot.png with RGEOFIELD_SCREENSHOT=1),
// and prints the page's own timings (Performance API marks and measures). Backend failures are
// in faults.test.mjs, the Content-Security-Policy in csp.test.mjs, long sessions in
// session.test.mjs, the Route panel in route.test.mjs.
import assert from "node:assert/strict";
import { copyFile, mkdir, writeFile } from "node:fs/promises";
import { join } from "node:path";
import { after, before, describe, test } from "node:test";
import { ARTIFACTS, ROOT, startDevServer } from "./browser.mjs";
import {
  accounting,
  assertGreen,
  assertNothingLost,
  assertRed,
  FAR,
  HOSPITAL,
  HOSPITAL_COUNT,
  openPage as open,
  pixelAt,
  routeDone,
  routeRequest,
  RUNWAY,
  screenPoint,
  serverAndBrowser,
  settled,
  unitSummary,
} from "./page.mjs";

const env = serverAndBrowser();

const openPage = (query, options) => open(env.chrome, env.dev, query, options);

/** The page's tile measures (rgeofield:tile): count, size, median, p90 and max ms. */
async function tileStats(page) {
  const tiles = await page.evaluate(() => performance.getEntriesByName("rgeofield:tile").map((m) => ({ ms: m.duration, size: m.detail.size })));
  const ms = tiles.map((x) => x.ms).sort((a, b) => a - b);
  const q = (f) => ms[Math.min(ms.length - 1, Math.floor(f * ms.length))];
  return { count: ms.length, size: tiles[0]?.size, medianMs: q(0.5), p90Ms: q(0.9), maxMs: ms.at(-1), totalMs: ms.reduce((a, b) => a + b, 0) };
}

const describeTiles = (t) =>
  `${t.count} tiles of ${t.size} px, median ${t.medianMs.toFixed(1)} ms, p90 ${t.p90Ms.toFixed(1)} ms, max ${t.maxMs.toFixed(1)} ms`;

/** Centre of the lat/lon/radius of a /locs/ request URL. */
function locsCentre(url) {
  const m = /\/locs\/([-\d.]+),([-\d.]+),(\d+)\//.exec(url);
  return m && { lat: Number(m[1]), lon: Number(m[2]), radius: Number(m[3]) };
}

describe("a normal session", () => {
  let s;
  before(async () => {
    s = await openPage("?tiles=none", { context: { viewport: { width: 1366, height: 768 } } });
  });
  after(() => s?.close());

  test("the overlay of the bundled dataset: red over restrictions, green far from all", async (t) => {
    const { page } = s;
    await assertRed(page, HOSPITAL, "over a hospital");
    await assertRed(page, RUNWAY, "over KLAF's runway 10/28");
    const far = await page.evaluate(([lat, lon]) => window.rgeofieldDemo.layer.getField().valueAt(lon, lat), FAR);
    assert.ok(far < 1e-3, `Ω far away is ${far}`);
    await assertGreen(page, FAR, "far from all restrictions");
    const tile = await page.evaluate(() => {
      const c = document.querySelector(".rgeofield-layer canvas");
      return { width: c.width, css: c.getBoundingClientRect().width, opacity: getComputedStyle(c.closest(".rgeofield-layer")).opacity };
    });
    assert.deepEqual(tile, { width: 256, css: 256, opacity: "0.5" });
    assert.match(await page.textContent("#counts"), /^\d+ units loaded, 2 rejected, of \d+ features received$/);
    assert.equal(await page.locator("#issues li").count(), 2);
    assert.match(await page.textContent("#issues"), /Rectangle needs at least 2 positions/);
    // Nothing lost: per collection, units loaded + features rejected = features received.
    const acc = await accounting(page);
    assertNothingLost(acc);
    assert.deepEqual(acc.rows.map((r) => r.name), ["AVIATIONFACILITIES", "FIRESTATIONS", "HOSPITALS", "LOCALLAWENFORCEMENT", "PUBLICSCHOOLS", "MAJORROADS", "WATERWAYS", "EVENTVENUES", "CAMPUSBUILDINGS", "TEMPORARY"]);
    const temporary = acc.rows.find((r) => r.name === "TEMPORARY");
    assert.deepEqual([temporary.label, temporary.received, temporary.loaded, temporary.rejected], ["Temporary restrictions", 6, 4, 2]);
    const demoFile = await page.evaluate(() => window.rgeofieldDemo.layer.getData().findIndex((d) => d.collection === "TEMPORARY"));
    assert.ok(acc.issues.every((text) => text.startsWith(`documents[${demoFile}].features[`)), "the two rejected are the demo file's");
    assert.deepEqual(await page.locator("#legend-ticks span").allTextContents(), ["0", "0.25", "0.5", "0.75", "1"]);

    // The screenshot with the pointer on a hospital: its tooltip and the probe show.
    const hover = await screenPoint(page, HOSPITAL);
    await page.mouse.move(hover.x, hover.y);
    await page.waitForFunction(() => document.getElementById("probe-units").childElementCount > 0 && document.querySelector(".leaflet-tooltip"));
    await page.mouse.move(hover.x + 1, hover.y + 1); // a second move: the zone tooltip's turn
    await page.waitForTimeout(200);
    assert.equal(await page.locator(".leaflet-tooltip").count(), 1, "one tooltip names the hospital, not the outline's and the zone's");
    await mkdir(ARTIFACTS, { recursive: true });
    const shot = join(ARTIFACTS, "map.png");
    await page.screenshot({ path: shot });
    // docs/screenshot.png is refreshed on request only, so that test runs leave the tree clean.
    if (process.env.RGEOFIELD_SCREENSHOT === "1") {
      await mkdir(join(ROOT, "docs"), { recursive: true });
      await copyFile(shot, join(ROOT, "docs", "screenshot.png"));
    }
    t.diagnostic(`screenshot: ${shot}`);

    const perf = await page.evaluate(() => {
      const at = (name) => performance.getEntriesByName(name)[0]?.startTime ?? null;
      return { wasmReady: at("rgeofield:wasm-ready"), firstData: at("rgeofield:first-data"), firstTile: at("rgeofield:first-overlay-tile") };
    });
    const tiles = await tileStats(page);
    const report = {
      navigationToWasmReadyMs: perf.wasmReady,
      navigationToFirstDataMs: perf.firstData,
      navigationToFirstOverlayTileMs: perf.firstTile,
      tiles,
    };
    await writeFile(join(ARTIFACTS, "performance.json"), `${JSON.stringify(report, null, 2)}\n`);
    t.diagnostic(`page load → first overlay tile: ${perf.firstTile.toFixed(0)} ms (wasm ready ${perf.wasmReady.toFixed(0)} ms, first data ${perf.firstData.toFixed(0)} ms)`);
    t.diagnostic(`tile render (renderTile + putImageData): ${describeTiles(tiles)}`);
    assert.ok(tiles.count > 0);
  });

  test("toggling a collection removes its units from the field; one collection stays on", async () => {
    const { page } = s;
    const before = await unitSummary(page);
    assert.ok(before.collections.includes("HOSPITALS"));
    await page.click('input[data-collection="HOSPITALS"]');
    await settled(page);
    const without = await unitSummary(page);
    assert.equal(without.count, before.count - HOSPITAL_COUNT);
    assert.ok(!without.collections.includes("HOSPITALS"));
    const off = await accounting(page);
    assertNothingLost(off);
    assert.equal(off.rows.find((r) => r.name === "HOSPITALS").state, "off");
    assert.match(off.counts, new RegExp(`\\(${HOSPITAL_COUNT} in collections switched off\\)$`));
    await assertGreen(page, HOSPITAL, "the hospital's collection is off");
    await assertRed(page, RUNWAY, "other collections stay");
    await page.click('input[data-collection="HOSPITALS"]');
    await settled(page);
    assert.equal((await unitSummary(page)).count, before.count);
    await assertRed(page, HOSPITAL, "on again");

    // Switch every collection off but one: the last one cannot be switched off.
    const boxes = page.locator("#collection-list input");
    const n = await boxes.count();
    for (let i = 1; i < n; i++) await boxes.nth(i).click();
    await settled(page);
    assert.equal(await boxes.nth(0).isDisabled(), true);
    assert.equal(await boxes.nth(0).isChecked(), true);
    assert.deepEqual((await unitSummary(page)).collections, ["AVIATIONFACILITIES"]);
    for (let i = 1; i < n; i++) await boxes.nth(i).click();
    await settled(page);
    assert.equal(await boxes.nth(0).isDisabled(), false);
    assert.equal((await unitSummary(page)).count, before.count);
  });

  test("overlay on/off, outlines, opacity, colours, and the value under the cursor", async () => {
    const { page } = s;
    const outlines = page.locator(".leaflet-rgeofield-outlines-pane path");
    assert.ok((await outlines.count()) > 30, "an outline per restriction part");
    assert.equal(await page.locator('.leaflet-rgeofield-outlines-pane path[stroke-dasharray="4 3"]').count(), 1, "the rejected point, dashed (the one-corner rectangle cannot be drawn)");
    await page.uncheck("#outlines");
    assert.equal(await outlines.count(), 0);
    await page.check("#outlines");
    await page.uncheck("#overlay");
    assert.equal(await page.locator(".rgeofield-layer").count(), 0);
    await page.check("#overlay");
    await settled(page);
    await assertRed(page, HOSPITAL, "the overlay is back");
    await page.fill("#opacity", "0.8");
    assert.equal(await page.evaluate(() => getComputedStyle(document.querySelector(".rgeofield-layer")).opacity), "0.8");
    assert.equal(await page.textContent("#opacity-value"), "0.80");
    await page.selectOption("#ramp", "viridis");
    await settled(page);
    const viridis = await pixelAt(page, HOSPITAL);
    assert.ok(viridis[1] > 200 && viridis[0] > 150 && viridis[2] < 100, `viridis at Ω = 1 is yellow, found ${viridis}`);
    await page.selectOption("#ramp", "prototype");
    await page.fill("#opacity", "0.5");
    await settled(page);

    const point = await screenPoint(page, HOSPITAL);
    await page.mouse.move(point.x, point.y);
    await page.waitForFunction(() => /Ω = /.test(document.getElementById("probe-value").textContent));
    assert.match(await page.textContent("#probe-value"), /Ω = (1\.0000|0\.9\d{3}) at 40\.427\d\d° N, 86\.880\d\d° W/);
    assert.match(await page.textContent("#probe-units"), /Franciscan Health Lafayette Central \(Hospitals\)/);
  });

  test("the search box moves the map and refetches", async () => {
    const { page, requests } = s;
    const before = requests.length;
    await page.fill("#search-text", "40.60,-86.70,2000");
    await page.press("#search-text", "Enter");
    await page.waitForFunction(() => {
      const c = window.rgeofieldDemo.map.getCenter();
      return Math.abs(c.lat - 40.6) < 0.01 && Math.abs(c.lng + 86.7) < 0.01;
    });
    await settled(page);
    const fetched = requests.slice(before).map(locsCentre).filter(Boolean);
    assert.ok(fetched.some((c) => Math.abs(c.lat - 40.6) < 0.01 && Math.abs(c.lon + 86.7) < 0.01), `requests: ${requests.slice(before)}`);

    const beforeAddress = requests.length;
    await page.fill("#search-text", "Purdue University");
    await page.click("#search button");
    await page.waitForFunction(() => {
      const c = window.rgeofieldDemo.map.getCenter();
      return Math.abs(c.lat - 40.4237) < 0.01 && Math.abs(c.lng + 86.9212) < 0.01;
    });
    await settled(page);
    assert.ok(requests.slice(beforeAddress).some((u) => u.includes("/adds/Purdue%20University/0,1,2,3,4,5,6,7,8")));
    assert.match(await page.textContent("#status"), /Up to date|Showing 40\.42370, -86\.92120/);
    await assertRed(page, RUNWAY, "KLAF after the search");
  });

  test("no console errors in the whole session", () => {
    assert.deepEqual(s.problems, []);
  });
});

describe("the rest of the page", () => {
  test("base-map tiles that fail are reported; the overlay still works", async () => {
    const closed = await startDevServer();
    await closed.close();
    const s = await openPage(`?tiles=${encodeURIComponent(`${closed.url}{z}/{x}/{y}.png`)}`);
    try {
      await s.page.waitForFunction(() => document.getElementById("basemap").dataset.state === "error");
      assert.match(await s.page.textContent("#basemap"), /Base map tiles from 127\.0\.0\.1:\d+ failed to load \(\d+ so far\); the overlay still works/);
      await assertRed(s.page, HOSPITAL, "overlay without a base map");
      assert.deepEqual(s.problems.filter((p) => !/ERR_CONNECTION_REFUSED|Failed to load resource/.test(p)), []);
    } finally {
      await s.close();
    }
  });

  test("names, collection names and reasons are shown as text, never as HTML", async () => {
    const IMG = '<img src=x onerror="window.__xss=1">';
    const SCRIPT = "<script>window.__xss=1</script>";
    // A plain file in the LAR-backend shape, so that it keeps its own collection: named SCRIPT.
    const file = JSON.stringify({
      dbs: {
        [SCRIPT]: [
          { properties: { name: IMG }, geometry: { type: "Point", coordinates: [-86.95, 40.46], repulsion: [[40000, 0], [0, 40000]] } },
          { properties: { name: SCRIPT }, geometry: { type: "Rectangle", coordinates: [[-86.9, 40.4]] } },
          { properties: { name: "a geometry type that is markup" }, geometry: { type: IMG, coordinates: [-86.9, 40.4] } },
          { properties: { name: SCRIPT }, geometry: { type: "Rectangle", coordinates: [[-86.965, 40.455], [-86.96, 40.458]] } },
        ],
      },
    });
    // And the backend's answers get a bad feature whose name and type are markup: the banner
    // quotes it.
    const evilAnswer = async (route) => {
      const response = await route.fetch();
      const body = await response.json();
      body.dbs.HOSPITALS.push({ properties: { name: SCRIPT }, geometry: { type: SCRIPT, coordinates: [-86.9, 40.4] } });
      await route.fulfill({ response, json: body });
    };
    // No Content-Security-Policy here: the page's own text handling must hold without it.
    const s = await openPage("?tiles=none&data=evil.rgeojson", {
      context: { bypassCSP: true },
      routes: [
        ["**/evil.rgeojson", (r) => r.fulfill({ body: file, contentType: "application/geo+json" })],
        ["**/locs/**", evilAnswer],
      ],
    });
    const { page } = s;
    try {
      const visible = (selector, text) => page.locator(selector, { hasText: text }).first().isVisible();
      // The reasons: names and reasons quoting markup, as text.
      const issues = (await page.locator("#issues li").allTextContents()).map((t) => t.replace(/^documents\[\d+\]\./, ""));
      assert.ok(issues.includes(`dbs.${SCRIPT}[1].geometry.coordinates (${SCRIPT}): a Rectangle needs at least 2 positions, found 1`), issues.join("\n"));
      assert.ok(issues.some((t) => t.startsWith(`dbs.${SCRIPT}[2].geometry.type (a geometry type that is markup): unknown geometry type "${IMG}"`)), issues.join("\n"));
      assert.ok(issues.some((t) => /^dbs\.HOSPITALS\[\d+\]\.geometry\.type \(/.test(t) && t.includes(`(${SCRIPT}): unknown geometry type "${SCRIPT}"`)), issues.join("\n"));
      assert.ok(await visible("#issues li", `unknown geometry type "${IMG}"`));
      // The banner quotes the backend's bad feature.
      await page.waitForFunction(() => !document.getElementById("banner").hidden);
      const banner = await page.textContent("#banner-text");
      assert.ok(banner.includes(`(${SCRIPT}): unknown geometry type "${SCRIPT}"`), banner);
      assert.ok(await visible("#banner-text", SCRIPT));
      // The collection's name: its checkbox and its row of the counts.
      assert.ok(await visible("#collection-list label", SCRIPT));
      assert.ok(await visible("#collection-counts th", SCRIPT));
      assertNothingLost(await accounting(page));
      // The probe and the outline's tooltip.
      const p = await screenPoint(page, [40.46, -86.95]);
      await page.mouse.move(p.x, p.y);
      await page.waitForFunction((img) => document.getElementById("probe-units").textContent.includes(img) && document.querySelector(".leaflet-tooltip")?.textContent.includes(img), IMG);
      assert.ok(await visible(".leaflet-tooltip", IMG));
      // The Route panel's violations: a loaded route across the rectangle named SCRIPT.
      const across = { type: "LineString", coordinates: [[-86.9625, 40.45], [-86.9625, 40.463]] };
      await routeRequest(page, () => page.setInputFiles("#route-file", { name: "across.geojson", mimeType: "application/geo+json", buffer: Buffer.from(JSON.stringify(across)) }));
      const checked = await routeDone(page);
      assert.equal(checked.state, "ready", checked.message);
      assert.ok(checked.violations.some((v) => v.includes(`: ${SCRIPT} (${SCRIPT}), peak Ω 1.000`)), checked.violations.join("\n"));
      assert.ok(await visible("#route-violations li", SCRIPT));

      // Nothing of it became markup, nothing ran.
      const injected = await page.evaluate(() => ({
        img: document.querySelectorAll("img").length,
        script: [...document.querySelectorAll("script")].filter((e) => e.textContent.includes("__xss")).length,
        xss: window.__xss,
      }));
      assert.deepEqual(injected, { img: 0, script: 0, xss: undefined });
      assert.deepEqual(s.problems, []);
    } finally {
      await s.close();
    }
  });

  test("devicePixelRatio 2: tiles of 512 pixels shown at 256 CSS pixels", async (t) => {
    const s = await openPage("?tiles=none", { deviceScaleFactor: 2 });
    try {
      const tile = await s.page.evaluate(() => {
        const c = document.querySelector(".rgeofield-layer canvas");
        return { width: c.width, height: c.height, css: c.getBoundingClientRect().width };
      });
      assert.deepEqual(tile, { width: 512, height: 512, css: 256 });
      await assertRed(s.page, HOSPITAL, "at devicePixelRatio 2");
      await assertGreen(s.page, FAR, "at devicePixelRatio 2");
      assert.deepEqual(s.problems, []);
      t.diagnostic(`tile render at devicePixelRatio 2: ${describeTiles(await tileStats(s.page))}`);
    } finally {
      await s.close();
    }
  });
});
