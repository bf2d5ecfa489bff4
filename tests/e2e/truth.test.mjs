// What the Route panel and the search say must not mislead, end to end in headless Chromium: a
// failed re-plan leaves no old result looking current; numbers are rounded for reading without
// ever contradicting the verdict, distances in m and km, an infinite risk in words; the planner's
// and the search's failures in plain words, Retry only where it can help. And the small things:
// Clear removes the start and goal too, a plan brings the route into view, the time slider says
// when the data has no time windows, a route downloads as GeoJSON.
import assert from "node:assert/strict";
import { readFile } from "node:fs/promises";
import { describe, test } from "node:test";
import {
  FREE_GOAL,
  FREE_START,
  openPage,
  planFreeRoute,
  readNumber,
  recordViolations,
  routeDone,
  routeRequest,
  serverAndBrowser,
  setFault,
} from "./page.mjs";

/** 240 m north of a hospital (400 m kernel): Ω ≈ 0.7 there, so a plan works at limit 1, not at 0.5. */
const NEAR_HOSPITAL = "40.42935,-86.8807";
const EAST_OF_IT = "40.4293,-86.868";
/** Either side of the KLAF runway, north of the Wabash: at λ = 0 the plan skims the runway (max Ω just below 1). */
const WEST_OF_RUNWAY = "40.4118,-86.965";
const EAST_OF_RUNWAY = "40.4118,-86.919";
/** Either side of the Wabash (a restricted line: a wall at any limit): no route. */
const ACROSS_RIVER = ["40.4237,-86.925", "40.4237,-86.88"];
/** A line straight across runway 10/28, [lon, lat]: Ω reaches 1 on it. */
const ACROSS_RUNWAY = [[-86.935, 40.417], [-86.935, 40.4085]];

let s;

const env = serverAndBrowser({
  server: { faults: true },
  start: async ({ chrome, dev }) => (s = await openPage(chrome, dev, "?tiles=none", { init: recordViolations })),
  stop: () => s?.close(),
});

/** Sets λ and the limit, waits out the re-plan they start (if any), then plans start → goal. */
async function plan(page, start, goal, { lambda = 1, limit = 1 } = {}) {
  await page.fill("#route-start", start);
  await page.fill("#route-goal", goal);
  await page.fill("#route-lambda", String(lambda));
  await page.fill("#route-limit", String(limit));
  await page.waitForTimeout(400); // the options' debounce (300 ms): its re-plan, if any, is replaced below
  await page.click("#route-plan");
  return routeDone(page);
}

const shown = (page) => page.evaluate(() => window.rgeofieldDemo.route.shown && { ...window.rgeofieldDemo.route.shown, report: { ...window.rgeofieldDemo.route.shown.report, profile: null } });

/** No raw developer numbers: no "Infinity", no number with four or more decimals. */
function assertReadable(text) {
  assert.doesNotMatch(text, /Infinity|NaN/, text);
  assert.doesNotMatch(text, /\d\.\d{4,}/, text);
}

describe("a failed re-plan leaves nothing stale", () => {
  test("the limit lowered to 0.5 makes the plan fail: the old route, verdict and chart are gone, the reason in words", async () => {
    const { page } = s;
    const first = await plan(page, NEAR_HOSPITAL, EAST_OF_IT);
    assert.equal(first.state, "ready", first.message);
    assert.equal(first.results.compliant, "yes");
    assert.ok(first.chart && first.planned === 1);
    await page.fill("#route-limit", "0.5"); // re-plans by itself (and fails at once: no busy state to wait for)
    await page.waitForFunction(() => document.getElementById("route-status").dataset.state === "error", null, { timeout: 5000, polling: 10 });
    const failed = await routeDone(page);
    assert.equal(failed.state, "error");
    assert.match(failed.message, /^Planning failed: The start is inside a restricted area \(Ω there is 0\.\d{3}, not below the limit 0\.5\): move the start, or raise the limit\. The previous results were removed: they do not answer the settings now in the panel\.$/);
    assert.deepEqual(failed.results, {}, "no verdict left");
    assert.equal(failed.planned, 0, "no route left on the map");
    assert.equal(failed.chart, false, "no chart left");
    assert.equal(await page.isVisible("#route-download"), false);
    assert.equal(await shown(page), null);
    // The limit back at 1: planned again, a current result.
    await page.fill("#route-limit", "1");
    await page.waitForFunction(() => document.getElementById("route-status").dataset.state === "ready", null, { timeout: 10000, polling: 10 });
    const again = await routeDone(page);
    assert.equal(again.results.compliant, "yes");
    assert.equal(again.stale, null);
  });

  test("a cancelled re-plan leaves the old results marked out of date, in words", async () => {
    const { page } = s;
    const done = await plan(page, FREE_START, FREE_GOAL);
    assert.equal(done.state, "ready", done.message);
    assert.equal(done.stale, null);
    await page.evaluate(() => {
      document.getElementById("route-plan").click();
      document.getElementById("route-cancel").click();
    });
    const cancelled = await routeDone(page);
    assert.equal(cancelled.state, "cancelled");
    assert.equal(cancelled.stale, "Out of date: the new request was cancelled; these results are for the settings before it.");
    assert.equal(await page.getAttribute("#route-results", "data-stale"), "true");
    const plannedAgain = await planFreeRoute(page);
    assert.equal(plannedAgain.stale, null, "a new result is current");
    assert.equal(await page.getAttribute("#route-results", "data-stale"), null);
  });

  test("results made for another time or altitude are marked out of date", async () => {
    const { page } = s;
    assert.equal((await planFreeRoute(page)).stale, null);
    await page.click("#time-now");
    assert.equal((await routeDone(page)).stale, "Out of date: the time or the altitude changed since; Plan or Check again.");
    const again = await planFreeRoute(page);
    assert.equal(again.stale, null, "planned for the time now chosen");
    await page.selectOption("#altitude", "120");
    assert.match((await routeDone(page)).stale ?? "", /^Out of date: the time or the altitude changed since/);
    await page.click("#time-any");
    await page.selectOption("#altitude", "");
    assert.equal((await planFreeRoute(page)).stale, null);
  });
});

describe("numbers for reading never contradict the verdict", () => {
  test("λ = 0 skims the runway: max Ω just below 1 reads below 1, beside compliant: yes", async () => {
    const { page } = s;
    const done = await plan(page, WEST_OF_RUNWAY, EAST_OF_RUNWAY, { lambda: 0 });
    assert.equal(done.state, "ready", done.message);
    const { report } = await shown(page);
    assert.ok(report.maxValue > 0.999 && report.maxValue < 1 && report.compliant, `the case of the issue: maxValue ${report.maxValue}`);
    assert.equal(done.results.compliant, "yes");
    assert.notEqual(done.results.maxValue, "1.000");
    assert.ok(readNumber(done.results.maxValue) < 1, `max Ω reads ${done.results.maxValue}`);
    assert.ok(readNumber(done.results.maxValue) <= report.maxValue, "cut, not rounded up");
    for (const key of ["length", "energy", "risk", "cost"]) assert.match(done.results[key], /^(less than 0\.1 m|\d[\d,]*(\.\d)? (m|km))$/, `${key}: ${done.results[key]}`);
    const length = readNumber(done.results.length);
    assert.ok(Math.abs(length - report.length) <= 50, `${done.results.length} for ${report.length} m`);
    assertReadable(done.section);
  });

  test("a route through a restriction's centre: the infinite risk said in words, peak Ω not below the limit", async () => {
    const { page } = s;
    const feature = { type: "Feature", properties: {}, geometry: { type: "LineString", coordinates: ACROSS_RUNWAY } };
    await routeRequest(page, () => page.setInputFiles("#route-file", { name: "across.geojson", mimeType: "application/geo+json", buffer: Buffer.from(JSON.stringify(feature)) }));
    const done = await routeDone(page);
    assert.equal(done.state, "ready", done.message);
    const { report } = await shown(page);
    assert.equal(report.risk, Infinity, "the premise: checkRoute says Infinity");
    assert.equal(done.results.risk, "unbounded (the route reaches Ω = 1, the centre of a restriction)");
    assert.equal(done.results.compliant, "no");
    for (const v of done.violations) {
      assert.match(v, /^segment 1, \d[\d,.]* (m|km) to \d[\d,.]* (m|km) along it: .+, peak Ω (\d\.\d{3,})$/);
      assert.ok(readNumber(/peak Ω (\S+)$/.exec(v)[1]) >= 1, v);
    }
    assertReadable(done.section);
  });
});

describe("messages in plain words", () => {
  test("no route across the river: the planner's numbers rounded, in a sentence", async () => {
    const { page } = s;
    const done = await plan(page, ...ACROSS_RIVER);
    assert.equal(done.state, "error");
    assert.match(done.message, /^Planning failed: No route keeps below the limit within the area searched \(\d{1,3}(,\d{3})* grid cells of about \d+ m\): the goal may be walled off/);
    assertReadable(done.message);
  });

  test("a place the server does not know: said in words, no URL, no HTTP status, no Retry", async () => {
    const { page } = s;
    await page.fill("#search-text", "Atlantis");
    await page.press("#search-text", "Enter");
    await page.waitForFunction(() => !document.getElementById("banner").hidden);
    const text = await page.textContent("#banner-text");
    assert.equal(text, 'No place called "Atlantis" was found. Try another address, or type lat,lon,radius (degrees, metres).');
    assert.doesNotMatch(text, /http|HTTP|404/);
    assert.equal(await page.isVisible("#banner-retry"), false, "asking again cannot find it");
    assert.equal(await page.textContent("#status"), "Nothing found (see the banner).");
    await page.click("#banner-close");
  });

  test("a search the server fails (HTTP 500): said in words, with a Retry that searches again and succeeds", async () => {
    const { page } = s;
    await setFault(env.dev, "500", "&count=1");
    await page.fill("#search-text", "Purdue University");
    await page.press("#search-text", "Enter");
    await page.waitForFunction(() => !document.getElementById("banner").hidden);
    const text = await page.textContent("#banner-text");
    assert.equal(text, 'The search for "Purdue University" failed: the server had a problem. Try again in a moment.');
    assert.ok(await page.isVisible("#banner-retry"));
    await page.click("#banner-retry");
    await page.waitForFunction(() => document.getElementById("status").textContent.startsWith("Showing "), null, { timeout: 10000 });
    assert.equal(await page.isVisible("#banner"), false);
  });
});

describe("the small things", () => {
  test("a plan far from the view brings the route into view", async () => {
    const { page } = s;
    await page.evaluate(() => window.rgeofieldDemo.map.setView([40.3, -86.7], 15, { animate: false }));
    const done = await plan(page, FREE_START, FREE_GOAL);
    assert.equal(done.state, "ready", done.message);
    // (The map flies there: wait for the animation to end.)
    await page.waitForFunction(() => {
      const { map, route } = window.rgeofieldDemo;
      return route.shown.route.every(([lon, lat]) => map.getBounds().contains([lat, lon]));
    }, null, { timeout: 5000 });
    assert.ok((await page.evaluate(() => window.rgeofieldDemo.map.getZoom())) <= 15, "not zoomed in");
  });

  test("a planned route downloads as GeoJSON holding its coordinates", async () => {
    const { page } = s;
    const { route } = await shown(page);
    const [download] = await Promise.all([page.waitForEvent("download"), page.click("#route-download")]);
    assert.equal(download.suggestedFilename(), "planned-route.geojson");
    const json = JSON.parse(await readFile(await download.path(), "utf8"));
    assert.equal(json.type, "FeatureCollection");
    assert.equal(json.features.length, 1);
    const [feature] = json.features;
    assert.equal(feature.type, "Feature");
    assert.equal(feature.geometry.type, "LineString");
    assert.deepEqual(feature.geometry.coordinates, route);
    assert.ok(feature.geometry.coordinates.every((p) => p.length === 2 && p.every(Number.isFinite)));
    assert.equal(feature.properties.compliant, true);
    assert.equal(feature.properties.departure, null, "planned for any time");
  });

  test("Clear removes the route, its results and the start and goal markers", async () => {
    const { page } = s;
    assert.equal(await page.locator("path.route-start").count(), 1);
    assert.equal(await page.locator("path.route-goal").count(), 1);
    await page.click("#route-clear");
    assert.equal(await page.locator("path.route-start, path.route-goal, path.route-plan").count(), 0);
    assert.equal(await page.inputValue("#route-start"), "");
    assert.equal(await page.inputValue("#route-goal"), "");
    assert.equal(await page.locator("#route-results li").count(), 0);
    assert.equal(await page.isVisible("#route-download"), false);
  });

  test("with no time windows in the data, the time slider says so, visibly and as its accessible description", async () => {
    const { page } = s;
    assert.equal(await page.evaluate(() => window.rgeofieldDemo.layer.getField().timeSpan ?? null), null, "the premise: no time windows");
    const note = "The data loaded has no time windows: every restriction applies at all times, so moving the slider changes nothing on the map";
    assert.ok((await page.textContent("#time-window")).startsWith(note));
    assert.ok(await page.isVisible("#time-window"));
    const cdp = await page.context().newCDPSession(page);
    const { root } = await cdp.send("DOM.getDocument");
    const { nodeId } = await cdp.send("DOM.querySelector", { nodeId: root.nodeId, selector: "#time-slider" });
    const { nodes } = await cdp.send("Accessibility.getPartialAXTree", { nodeId, fetchRelatives: false });
    assert.ok(nodes[0].description?.value.startsWith(note), `the slider's description: ${JSON.stringify(nodes[0].description)}`);
  });

  test("no console errors but the failed requests themselves, no policy violation (the download included)", async () => {
    assert.deepEqual(await s.page.evaluate(() => window.__violations), []);
    const other = s.problems.filter((p) => !/^console: Failed to load resource: the server responded with a status of (500|404)/.test(p));
    assert.deepEqual(other, []);
  });
});
