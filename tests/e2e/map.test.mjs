// The demo page end to end in headless Chromium, against the dev server on a free loopback port,
// base map off (`?tiles=none`) unless a test says otherwise. Pixels are read back from the
// overlay's tile canvases. Saves a screenshot to tests/artifacts/map.png (and to docs/screenshot.png
// with RGEOFIELD_SCREENSHOT=1),
// and prints the page's own timings (Performance API marks and measures).
import assert from "node:assert/strict";
import { copyFile, mkdir, writeFile } from "node:fs/promises";
import { join } from "node:path";
import { after, before, describe, test } from "node:test";
import { ARTIFACTS, launchBrowser, ROOT, startDevServer } from "./browser.mjs";

/** Points of the bundled dataset (www/data/lafayette.rgeojson) and one far from everything. */
const HOSPITAL = [40.4272, -86.8807]; // Franciscan Health Lafayette Central, HOSPITALS, 400 m kernel
const RUNWAY = [40.41185, -86.94]; // KLAF runway 10/28, AVIATIONFACILITIES
const FAR = [40.47, -86.975]; // farmland north-west of West Lafayette
const HOSPITAL_COUNT = 6;

let dev;
let chrome;

before(async () => {
  dev = await startDevServer({ faults: true });
  chrome = await launchBrowser();
});
after(async () => {
  await chrome?.close();
  await dev?.close();
});

async function fault(mode, extra = "") {
  const response = await fetch(`${dev.url}__fault?mode=${mode}${extra}`, { method: "POST" });
  assert.equal(response.status, 200);
}

/**
 * Opens the page with `query` in a new browser context; collects console errors, page errors
 * and the URLs requested.
 */
async function openPage(query, { deviceScaleFactor = 1, route } = {}) {
  const context = await chrome.browser.newContext({ viewport: { width: 1280, height: 800 }, deviceScaleFactor });
  const page = await context.newPage();
  const problems = [];
  const requests = [];
  page.on("console", (m) => m.type() === "error" && problems.push(`console: ${m.text()} (${m.location().url})`));
  page.on("pageerror", (e) => problems.push(`page error: ${e.message}`));
  page.on("request", (r) => requests.push(r.url()));
  if (route) await page.route(...route);
  await page.goto(`${dev.url}${query}`);
  await settled(page);
  return { page, problems, requests, close: () => context.close() };
}

/** Waits until nothing is loading and every tile on screen is drawn. */
async function settled(page, timeout = 20000) {
  await page.waitForFunction(
    () => {
      const d = window.rgeofieldDemo;
      return d && d.layer.getField() && !d.loader.busy && !d.layer.isLoading() && !d.layer.isDrawing() &&
        document.getElementById("status").dataset.state !== "loading";
    },
    null,
    { timeout, polling: 50 },
  );
}

/** [r, g, b, a] of the overlay at [lat, lon], read from the tile canvas under it (device pixels). */
function pixelAt(page, latlon) {
  return page.evaluate(([lat, lon]) => {
    const { map } = window.rgeofieldDemo;
    const p = map.latLngToContainerPoint([lat, lon]);
    const box = map.getContainer().getBoundingClientRect();
    const [x, y] = [box.left + p.x, box.top + p.y];
    for (const canvas of document.querySelectorAll(".rgeofield-layer canvas")) {
      const r = canvas.getBoundingClientRect();
      if (x >= r.left && x < r.right && y >= r.top && y < r.bottom) {
        const px = Math.floor(((x - r.left) * canvas.width) / r.width);
        const py = Math.floor(((y - r.top) * canvas.height) / r.height);
        return [...canvas.getContext("2d").getImageData(px, py, 1, 1).data];
      }
    }
    return null;
  }, latlon);
}

/** The page's tile measures (rgeofield:tile): count, size, median, p90 and max ms. */
async function tileStats(page) {
  const tiles = await page.evaluate(() => performance.getEntriesByName("rgeofield:tile").map((m) => ({ ms: m.duration, size: m.detail.size })));
  const ms = tiles.map((x) => x.ms).sort((a, b) => a - b);
  const q = (f) => ms[Math.min(ms.length - 1, Math.floor(f * ms.length))];
  return { count: ms.length, size: tiles[0]?.size, medianMs: q(0.5), p90Ms: q(0.9), maxMs: ms.at(-1), totalMs: ms.reduce((a, b) => a + b, 0) };
}

const describeTiles = (t) =>
  `${t.count} tiles of ${t.size} px, median ${t.medianMs.toFixed(1)} ms, p90 ${t.p90Ms.toFixed(1)} ms, max ${t.maxMs.toFixed(1)} ms`;

/** The viewport position of [lat, lon] (for the mouse). */
function screenPoint(page, latlon) {
  return page.evaluate(([lat, lon]) => {
    const { map } = window.rgeofieldDemo;
    const p = map.latLngToContainerPoint([lat, lon]);
    const box = map.getContainer().getBoundingClientRect();
    return { x: box.left + p.x, y: box.top + p.y };
  }, latlon);
}

const reddish = ([r, g, , a]) => r >= 200 && g <= 60 && a >= 200;
const greenish = ([r, g, , a]) => g >= 200 && r <= 40 && a >= 140 && a <= 160;

async function assertRed(page, latlon, what) {
  const px = await pixelAt(page, latlon);
  assert.ok(px && reddish(px), `${what}: expected red-ish, found ${JSON.stringify(px)}`);
}

async function assertGreen(page, latlon, what) {
  const px = await pixelAt(page, latlon);
  assert.ok(px && greenish(px), `${what}: expected green-ish, found ${JSON.stringify(px)}`);
}

const unitSummary = (page) =>
  page.evaluate(() => {
    const field = window.rgeofieldDemo.layer.getField();
    return { count: field.unitCount, collections: [...new Set(field.units.map((u) => u.collection))] };
  });

/** Centre of the lat/lon/radius of a /locs/ request URL. */
function locsCentre(url) {
  const m = /\/locs\/([-\d.]+),([-\d.]+),(\d+)\//.exec(url);
  return m && { lat: Number(m[1]), lon: Number(m[2]), radius: Number(m[3]) };
}

describe("a normal session", () => {
  let s;
  before(async () => {
    s = await openPage("?tiles=none");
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
    assert.match(await page.textContent("#counts"), /^\d+ units loaded, 2 rejected$/);
    assert.equal(await page.locator("#issues li").count(), 2);
    assert.match(await page.textContent("#issues"), /Rectangle needs at least 2 positions/);
    assert.deepEqual(await page.locator("#legend-ticks span").allTextContents(), ["0", "0.25", "0.5", "0.75", "1"]);

    // The screenshot with the pointer on a hospital: its tooltip and the probe show.
    const hover = await screenPoint(page, HOSPITAL);
    await page.mouse.move(hover.x, hover.y);
    await page.waitForFunction(() => document.getElementById("probe-units").childElementCount > 0 && document.querySelector(".leaflet-tooltip"));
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

describe("backend failures", () => {
  let s;
  before(async () => {
    s = await openPage("?tiles=none&timeout=1500");
  });
  after(async () => {
    await fault("none");
    await s?.close();
  });

  /** Forgets the backend's cache and pans a little: the page must ask the backend again. */
  async function refetch(page, dx = 40) {
    await page.evaluate((x) => {
      const d = window.rgeofieldDemo;
      d.loader.sources[0].clear();
      d.map.panBy([x, 0], { animate: false });
    }, dx);
  }

  const cases = [
    ["500", /HTTP 500 Internal Server Error: injected fault/],
    ["invalid-json", /the answer is not valid JSON/],
    ["timeout", /no answer within 1\.5 s/],
  ];
  for (const [mode, message] of cases) {
    test(`a backend answering ${mode} shows the banner and keeps the previous overlay`, async () => {
      const { page } = s;
      const before = await unitSummary(page);
      await assertRed(page, HOSPITAL, "before");
      await fault(mode);
      await refetch(page);
      await page.waitForFunction(() => !document.getElementById("banner").hidden, null, { timeout: 10000 });
      await settled(page);
      assert.match(await page.textContent("#banner-text"), message);
      assert.match(await page.textContent("#banner-text"), /keeps the last field/);
      assert.equal(await page.getAttribute("#status", "data-state"), "error");
      assert.deepEqual(await unitSummary(page), before);
      await assertRed(page, HOSPITAL, "the last field is still drawn");

      await fault("none");
      await refetch(page, -40);
      await page.waitForFunction(() => document.getElementById("banner").hidden, null, { timeout: 10000 });
      await settled(page);
      assert.equal(await page.getAttribute("#status", "data-state"), "ready");
    });
  }

  test("a slow backend shows the loading state", async () => {
    const { page } = s;
    await fault("slow", "&delay=1000&count=1");
    await refetch(page);
    await page.waitForFunction(
      () => document.getElementById("status").dataset.state === "loading" && document.getElementById("map").classList.contains("is-loading"),
      null,
      { timeout: 5000, polling: 20 },
    );
    await assertRed(page, HOSPITAL, "the last field while loading");
    await settled(page);
    assert.equal(await page.evaluate(() => document.getElementById("map").classList.contains("is-loading")), false);
  });

  test("an address the backend cannot geocode shows its message", async () => {
    const { page } = s;
    await page.fill("#search-text", "Atlantis");
    await page.press("#search-text", "Enter");
    await page.waitForFunction(() => !document.getElementById("banner").hidden);
    assert.match(await page.textContent("#banner-text"), /Search failed: .*HTTP 404.*cannot geocode "Atlantis"/);
  });

  test("the only console errors are the failed requests themselves", () => {
    const other = s.problems.filter((p) => !/^console: Failed to load resource: the server responded with a status of (500|404)/.test(p));
    assert.deepEqual(other, []);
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

  test("feature names and reasons are shown as text, never as HTML", async () => {
    const evil = '<img src=x onerror="window.__pwned = 1">';
    const body = JSON.stringify({
      type: "FeatureCollection",
      features: [
        { type: "Feature", properties: { name: evil }, geometry: { type: "Point", coordinates: [-86.95, 40.46] } },
        { type: "Feature", properties: { name: evil }, geometry: { type: "Rectangle", coordinates: [[-86.9, 40.4]] } },
      ],
    });
    const s = await openPage("?tiles=none&data=evil.rgeojson", {
      route: ["**/evil.rgeojson", (r) => r.fulfill({ body, contentType: "application/geo+json" })],
    });
    try {
      assert.equal(await s.page.textContent("#issues li"), `dbs.TEMPORARY[1].geometry.coordinates (${evil}): a Rectangle needs at least 2 positions, found 1`);
      const p = await screenPoint(s.page, [40.46, -86.95]);
      await s.page.mouse.move(p.x, p.y);
      await s.page.waitForFunction(() => document.getElementById("probe-units").textContent.includes("<img"));
      assert.equal(await s.page.evaluate(() => document.querySelectorAll("#panel img").length), 0);
      assert.equal(await s.page.evaluate(() => window.__pwned), undefined);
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
