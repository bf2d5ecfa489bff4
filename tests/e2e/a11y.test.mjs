// The page's accessibility in headless Chromium, against the dev server (faults switchable), base
// map off: axe-core (WCAG 2.0–2.2, levels A and AA) finds no serious or critical violation in the
// page's main states — at start, after a failed search, with a route planned, with the fault
// banner, in the agents demo, at a phone's width with touch — each state's screenshot saved as
// tests/artifacts/a11y-STATE.png. Also: targets of 24 × 24 CSS px, the value under the cursor in
// sight at 1366 × 768, a click beside a restriction's dot, the time slider's spoken value, the Ω
// chart's axes and its readout marked on the map. Keyboard-only use: keyboard.test.mjs.
import assert from "node:assert/strict";
import { mkdir } from "node:fs/promises";
import { join } from "node:path";
import { after, before, describe, test } from "node:test";
import { ARTIFACTS } from "./browser.mjs";
import { axeViolations, HOSPITAL, openPage, planFreeRoute, screenPoint, serverAndBrowser, setFault, settled } from "./page.mjs";

const DESKTOP = { viewport: { width: 1366, height: 768 }, bypassCSP: true };
const PHONE = { viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true, bypassCSP: true };
/** Requests that fail on purpose in these tests (the search, the injected fault). */
const EXPECTED = /^console: Failed to load resource: the server responded with a status of (404|500)/;

const env = serverAndBrowser({ server: { faults: true }, start: () => mkdir(ARTIFACTS, { recursive: true }) });

const shoot = (page, state) => page.screenshot({ path: join(ARTIFACTS, `a11y-${state}.png`) });

/** Asserts axe-core's verdict on the page as it is now, then saves its screenshot. */
async function assertAccessible(page, state) {
  await shoot(page, state);
  assert.deepEqual(await axeViolations(page), [], `${state}: serious or critical violations`);
}

/**
 * Controls shown that are smaller than 24 × 24 CSS px (WCAG 2.2, 2.5.8), as "tag#id w×h". A
 * visually hidden input counts as its label (what is pressed); the attribution's links are text
 * in a line (2.5.8's inline exception).
 */
const smallTargets = (page) =>
  page.evaluate(() => {
    const controls = document.querySelectorAll("button, input, select, summary, a[href], [role=slider], [tabindex='0']");
    return [...controls].flatMap((el) => {
      if (el.closest(".leaflet-control-attribution") || el.closest("[hidden]")) return [];
      const target = el.classList.contains("visually-hidden") ? el.closest("label") : el;
      const r = target.getBoundingClientRect();
      if (r.width === 0 && r.height === 0) return []; // not shown
      return r.width < 24 || r.height < 24 ? [`${el.tagName.toLowerCase()}#${el.id || el.className} ${r.width.toFixed(1)}×${r.height.toFixed(1)}`] : [];
    });
  });

/** How far (screen px) the route panel's start is from the viewport `point` and from `latlon`. */
const startFrom = (page, point, latlon) =>
  page.evaluate(({ x, y, latlon }) => {
    const { map } = window.rgeofieldDemo;
    const box = map.getContainer().getBoundingClientRect();
    const start = map.latLngToContainerPoint(document.getElementById("route-start").value.split(",").map(Number));
    return { fromPoint: start.distanceTo([x - box.left, y - box.top]), fromPlace: start.distanceTo(map.latLngToContainerPoint(latlon)) };
  }, { ...point, latlon });

describe("the page at 1366 × 768", () => {
  let s;
  before(async () => {
    s = await openPage(env.chrome, env.dev, "?tiles=none", { context: DESKTOP });
  });
  after(() => s?.close());

  test("at start: no serious or critical violation, every control 24 × 24 px or more", async () => {
    await assertAccessible(s.page, "start");
    assert.deepEqual(await smallTargets(s.page), []);
  });

  test("the value under the cursor is on the map, in sight, and not read out at each move", async () => {
    const { page } = s;
    const { x, y } = await screenPoint(page, HOSPITAL);
    await page.mouse.move(x, y);
    await page.waitForFunction(() => /^Ω = /.test(document.getElementById("probe-value").textContent));
    const shown = await page.evaluate(() => {
      const value = document.getElementById("probe-value");
      const r = value.getBoundingClientRect();
      const map = document.getElementById("map").getBoundingClientRect();
      const live = value.closest("[aria-live], [role=status], [role=alert]");
      return { inMap: r.top >= map.top && r.bottom <= map.bottom && r.left >= map.left && r.right <= map.right, live: live?.getAttribute("aria-live") ?? null };
    });
    assert.deepEqual(shown, { inMap: true, live: null });
    assert.match(await page.textContent("#probe-units"), /Franciscan Health Lafayette Central \(Hospitals\)/);
  });

  test("the outlines are named and no tab stops; the zones are listed in the panel, each for its details and its place", async () => {
    const { page } = s;
    const outlines = await page.evaluate(() =>
      [...document.querySelectorAll(".leaflet-rgeofield-outlines-pane path")].map((p) => [p.getAttribute("tabindex"), p.getAttribute("aria-label")]),
    );
    assert.ok(outlines.length > 20, `${outlines.length} outlines`);
    assert.ok(outlines.every(([tab, name]) => tab === "-1" && name?.length > 0), JSON.stringify(outlines.slice(0, 5)));
    assert.ok(outlines.some(([, name]) => name === "Franciscan Health Lafayette Central · Hospitals"));
    const home = await page.evaluate(() => [window.rgeofieldDemo.map.getCenter(), window.rgeofieldDemo.map.getZoom()]);
    await page.click("#restrictions summary");
    const button = page.locator("#restriction-list button", { hasText: "Franciscan Health Lafayette Central · Hospitals" });
    await button.click();
    await page.waitForFunction(() => !document.getElementById("zone-details").hidden);
    assert.equal(await page.evaluate(() => document.activeElement.id), "zone-title");
    assert.match(await page.textContent("#zone-list"), /Franciscan Health Lafayette Central/);
    await page.waitForFunction((at) => window.rgeofieldDemo.map.getCenter().distanceTo(at) < 50, HOSPITAL, { timeout: 5000 });
    await settled(page);
    await page.keyboard.press("Escape");
    assert.equal(await page.evaluate(() => document.activeElement.textContent), "Franciscan Health Lafayette Central · Hospitals", "the focus is back on the list");
    await page.click("#restrictions summary");
    await page.evaluate(([centre, zoom]) => window.rgeofieldDemo.map.setView(centre, zoom, { animate: false }), home);
    await settled(page);
  });

  test("a click 2 px from a hospital's dot sets the start where it was, and says it is inside a restriction", async () => {
    const { page } = s;
    await page.fill("#route-limit", "0.5");
    await page.click("#route-pick");
    const dot = await screenPoint(page, HOSPITAL);
    const click = { x: dot.x + 2, y: dot.y };
    assert.equal(await page.evaluate(({ x, y }) => document.elementFromPoint(x, y).tagName, click), "path", "the click lands on the dot");
    await page.mouse.click(click.x, click.y);
    const { fromPoint, fromPlace } = await startFrom(page, click, HOSPITAL);
    assert.ok(fromPoint < 1, `the start is where the pointer was: ${fromPoint} px from it`);
    assert.ok(fromPlace > 1.5, `not on the hospital: ${fromPlace} px from it`);
    assert.match(await page.textContent("#route-hint"), /^The start is inside a restriction \(Ω 0\.9\d\d there; the limit is 0\.5\): a route cannot start there\. /);
    const marker = await page.evaluate(() => document.querySelector("path.route-start").getBoundingClientRect().width);
    assert.ok(marker >= 24, `the start's marker is ${marker} px across`);
    await page.keyboard.press("Escape");
    assert.equal(await page.getAttribute("#route-pick", "aria-pressed"), "false", "Escape leaves pick mode");
    await page.fill("#route-limit", "1");
    await page.fill("#route-start", "");
  });

  test("the time slider says a time, not its step", async () => {
    const { page } = s;
    assert.equal(await page.getAttribute("#time-slider", "aria-valuetext"), "any time");
    await page.click("#time-now");
    await settled(page);
    const [spoken, label] = [await page.getAttribute("#time-slider", "aria-valuetext"), await page.textContent("#time-label")];
    assert.match(spoken, /^\d{4}-\d\d-\d\d \d\d:\d\d:\d\d UTC \(\d\d:\d\d:\d\d local\)/);
    assert.equal(spoken, label);
    await page.click("#time-any");
    await settled(page);
  });

  test("after a failed search: no serious or critical violation", async () => {
    const { page } = s;
    await page.fill("#search-text", "Atlantis");
    await page.press("#search-text", "Enter");
    await page.waitForFunction(() => !document.getElementById("banner").hidden);
    await assertAccessible(page, "search-error");
    await page.click("#banner-close");
  });

  test("a route planned: no serious or critical violation; the chart has axes and its readout marks the place on the map", async () => {
    const { page } = s;
    const done = await planFreeRoute(page);
    assert.equal(done.state, "ready", done.message);
    const box = await page.locator("#route-chart").boundingBox();
    // The Ω axis: a grey line 30 px in, from top to bottom of the plot.
    const axis = await page.evaluate(() => {
      const c = document.getElementById("route-chart");
      const k = c.width / c.getBoundingClientRect().width;
      return [...c.getContext("2d").getImageData(Math.floor(29 * k), Math.floor(50 * k), 1, 1).data];
    });
    assert.ok(axis[3] > 200 && axis[0] < 140 && Math.abs(axis[0] - axis[2]) < 10, `the axis at x = 29 px: ${axis}`);
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    assert.match(await page.textContent("#route-readout"), /^\d+ m from the start: Ω \d\.\d{3}$/);
    const mark = await page.evaluate(() => {
      const { route } = window.rgeofieldDemo.route.shown;
      const marker = window.rgeofieldDemo.route.sampleMarker.getLatLng();
      const lons = route.map((p) => p[0]);
      const lats = route.map((p) => p[1]);
      return { onScreen: !!document.querySelector("path.route-sample"), inside: marker.lng >= Math.min(...lons) && marker.lng <= Math.max(...lons) && marker.lat >= Math.min(...lats) && marker.lat <= Math.max(...lats) };
    });
    assert.deepEqual(mark, { onScreen: true, inside: true });
    await assertAccessible(page, "route");
    assert.deepEqual(await smallTargets(page), [], "with the Download button shown");
    await page.mouse.move(box.x + box.width / 2, box.y - 40);
    assert.equal(await page.locator("path.route-sample").count(), 0, "the mark goes with the pointer");
    // Results for another altitude: marked out of date, in words that pass too.
    await page.selectOption("#altitude", { index: 1 });
    await page.waitForSelector("#route-results li.route-stale");
    await assertAccessible(page, "route-stale");
  });

  test("no console errors but the failed search", () => {
    assert.deepEqual(s.problems.filter((p) => !EXPECTED.test(p)), []);
  });
});

test("with the fault banner: no serious or critical violation", async () => {
  await setFault(env.dev, "500");
  const s = await openPage(env.chrome, env.dev, "?tiles=none", { context: DESKTOP });
  try {
    await s.page.waitForFunction(() => !document.getElementById("banner").hidden);
    // The readout on the map says what is unknown under the pointer (the backend's data is missing).
    const { x, y } = await screenPoint(s.page, HOSPITAL);
    await s.page.mouse.move(x, y);
    await s.page.waitForSelector("#probe-units li.rgeofield-readout-unknown");
    assert.ok(await s.page.isVisible("#data-missing"));
    await assertAccessible(s.page, "fault");
    assert.deepEqual(s.problems.filter((p) => !EXPECTED.test(p)), []);
  } finally {
    await setFault(env.dev, "none");
    await s.close();
  }
});

test("the agents demo: no serious or critical violation", async () => {
  const s = await openPage(env.chrome, env.dev, "?demo=agents&tiles=none", { context: DESKTOP });
  try {
    await s.page.waitForFunction(() => /simulated agents, \d+ reporting/.test(document.getElementById("agents-note").textContent));
    await assertAccessible(s.page, "agents");
    assert.deepEqual(s.problems, []);
  } finally {
    await s.close();
  }
});

test("at a phone's width with touch: no serious or critical violation, 24 px targets, a tap sets the start where it was", async () => {
  const s = await openPage(env.chrome, env.dev, "?tiles=none", { context: PHONE });
  try {
    const { page } = s;
    await assertAccessible(page, "phone");
    assert.deepEqual(await smallTargets(page), []);
    await page.evaluate((at) => window.rgeofieldDemo.map.setView(at, 15, { animate: false }), HOSPITAL);
    await settled(page);
    await page.tap("#route-pick");
    const dot = await screenPoint(page, HOSPITAL);
    const tap = { x: dot.x + 2, y: dot.y + 1 };
    await page.touchscreen.tap(tap.x, tap.y);
    await page.waitForFunction(() => document.getElementById("route-start").value !== "");
    const { fromPoint, fromPlace } = await startFrom(page, tap, HOSPITAL);
    assert.ok(fromPoint < 1.5, `the start is where the finger was: ${fromPoint} px from it`);
    assert.ok(fromPlace > 1.5, `not on the hospital: ${fromPlace} px from it`);
    assert.deepEqual(s.problems, []);
  } finally {
    await s.close();
  }
});
