// The page with the keyboard only (keyboard.press is its only input; the file chooser's answer
// stands for the system's dialog), at 1366 × 768: the tab order (skip link, the map one stop, the
// search box early), a search, a collection switched off and on, a route planned from typed
// positions and one from points picked at the map's crosshair, the result read on the Ω chart,
// Escape leaving pick mode, a route file loaded, and a route drawn at the crosshair. Screenshots
// in tests/artifacts/keyboard-*.png.
import assert from "node:assert/strict";
import { mkdir } from "node:fs/promises";
import { join } from "node:path";
import { describe, test } from "node:test";
import { ARTIFACTS } from "./browser.mjs";
import { FREE_GOAL, FREE_START, pressKeys, routeDone, settled, sharedPage, tabTo } from "./page.mjs";

const s = sharedPage("?tiles=none", { context: { viewport: { width: 1366, height: 768 } } });

const focused = (page) => page.evaluate(() => document.activeElement.id || document.activeElement.className);
const shoot = async (page, name) => {
  await mkdir(ARTIFACTS, { recursive: true });
  await page.screenshot({ path: join(ARTIFACTS, `keyboard-${name}.png`) });
};
/** The route panel's numbers as shown (key → text). */
const results = (page) => page.evaluate(() => Object.fromEntries([...document.querySelectorAll("#route-results b")].map((b) => [b.dataset.key, b.textContent])));

describe("keyboard only", () => {
  test("the tab order: the skip link, the map as one stop, its zoom, then the search box", async () => {
    const { page } = s;
    const order = [];
    for (let i = 0; i < 6; i++) {
      await page.keyboard.press("Tab");
      order.push(await focused(page));
    }
    assert.equal(order[0], "skip-link");
    assert.equal(order[1], "map");
    assert.equal(order.indexOf("search-text"), 5, order.join(" → "));
    // The skip link takes the focus to the panel: the next stop is the search box.
    await tabTo(page, ".skip-link", { back: true });
    await page.keyboard.press("Enter");
    assert.equal(await focused(page), "panel");
    await page.keyboard.press("Tab");
    assert.equal(await focused(page), "search-text");
  });

  test("a search moves the map", async () => {
    const { page } = s;
    await pressKeys(page, "40.471,-86.976,1500");
    await page.keyboard.press("Enter");
    await page.waitForFunction(() => {
      const c = window.rgeofieldDemo.map.getCenter();
      return Math.abs(c.lat - 40.471) < 0.002 && Math.abs(c.lng + 86.976) < 0.002;
    });
    await settled(page);
  });

  test("a collection switched off and on with the space bar", async () => {
    const { page } = s;
    await tabTo(page, "input[data-collection='HOSPITALS']");
    await page.keyboard.press("Space");
    await page.waitForFunction(() => !window.rgeofieldDemo.layer.getField().units.some((u) => u.collection === "HOSPITALS"));
    await settled(page);
    await page.keyboard.press("Space");
    await page.waitForFunction(() => window.rgeofieldDemo.layer.getField().units.some((u) => u.collection === "HOSPITALS"));
    await settled(page);
  });

  test("a route planned from typed positions; its result read on the Ω chart, marked on the map", async () => {
    const { page } = s;
    await tabTo(page, "#route-start");
    await pressKeys(page, FREE_START);
    await page.keyboard.press("Tab");
    assert.equal(await focused(page), "route-goal");
    await pressKeys(page, FREE_GOAL);
    await page.keyboard.press("Enter");
    const done = await routeDone(page);
    assert.equal(done.state, "ready", done.message);
    assert.equal((await results(page)).compliant, "yes");
    await tabTo(page, "#route-chart");
    const read = (key) => page.keyboard.press(key).then(() => page.getAttribute("#route-chart", "aria-valuetext"));
    assert.match(await read("End"), /^1\.\d\d km from the start: Ω 0\.000$/);
    assert.equal(await page.textContent("#route-readout"), await page.getAttribute("#route-chart", "aria-valuetext"));
    const at = (i) =>
      page.evaluate((k) => {
        const { route } = window.rgeofieldDemo.route.shown;
        const m = window.rgeofieldDemo.route.sampleMarker.getLatLng();
        return Math.hypot(m.lng - route.at(k)[0], m.lat - route.at(k)[1]);
      }, i);
    assert.ok((await at(-1)) < 1e-9, "End marks the goal");
    assert.match(await read("Home"), /^0 m from the start: Ω 0\.000$/);
    assert.ok((await at(0)) < 1e-9, "Home marks the start");
    assert.match(await read("ArrowRight"), /^\d+ m from the start: Ω /);
    await shoot(page, "chart");
  });

  test("a route planned from points picked at the crosshair; Escape leaves pick mode", async () => {
    const { page } = s;
    await tabTo(page, "#route-pick", { back: true });
    await page.keyboard.press("Enter");
    assert.equal(await page.getAttribute("#route-pick", "aria-pressed"), "true");
    assert.equal(await focused(page), "map", "the map has the focus");
    const centre = await page.evaluate(() => window.rgeofieldDemo.map.getCenter());
    await page.keyboard.press("Enter");
    assert.equal(await page.inputValue("#route-start"), `${centre.lat.toFixed(5)},${centre.lng.toFixed(5)}`);
    for (let i = 0; i < 3; i++) {
      const moved = page.evaluate(() => new Promise((done) => window.rgeofieldDemo.map.once("moveend", done)));
      await page.keyboard.press("ArrowRight");
      await moved;
    }
    assert.match(await page.textContent("#route-hint"), /^Crosshair at 40\.\d{5}° N, 86\.\d{5}° W: Ω \d\.\d{3}\. Enter sets the goal; Escape leaves\.$/);
    const goal = await page.evaluate(() => window.rgeofieldDemo.map.getCenter());
    assert.ok(goal.lng > centre.lng, "the arrow keys moved the crosshair east");
    await page.keyboard.press("Enter");
    assert.equal(await page.inputValue("#route-goal"), `${goal.lat.toFixed(5)},${goal.lng.toFixed(5)}`);
    const done = await routeDone(page);
    assert.equal(done.state, "ready", done.message);
    assert.equal(done.planned, 1);
    assert.equal(await page.getAttribute("#route-pick", "aria-pressed"), "false", "the mode ends with the goal");
    await shoot(page, "picked");
    // Escape leaves the mode, and Enter on the map shows zone details again.
    await tabTo(page, "#route-pick");
    await page.keyboard.press("Enter");
    await page.keyboard.press("Escape");
    assert.equal(await page.getAttribute("#route-pick", "aria-pressed"), "false");
    assert.equal(await page.evaluate(() => window.rgeofieldDemo.route.mode), null);
    await page.keyboard.press("Enter");
    await page.waitForFunction(() => !document.getElementById("zone-details").hidden);
    await page.keyboard.press("Escape");
    assert.equal(await focused(page), "map");
  });

  test("a route file loaded from its focusable control", async () => {
    const { page } = s;
    // Listen before moving the focus: Playwright turns the chooser's interception on without
    // waiting for it, and a key press sent at once can reach the page before it is on (the
    // dialog then opens unintercepted and no event comes).
    const chooser = page.waitForEvent("filechooser");
    await tabTo(page, "#route-file");
    const line = { type: "LineString", coordinates: [FREE_START, FREE_GOAL].map((p) => p.split(",").map(Number).reverse()) };
    await page.keyboard.press("Space");
    await (await chooser).setFiles({ name: "free.geojson", mimeType: "application/geo+json", buffer: Buffer.from(JSON.stringify(line)) });
    // The file is read before its check starts: until then the panel still shows the last plan.
    await page.waitForFunction(() => window.rgeofieldDemo.route.shown?.kind === "own", null, { timeout: 30000 });
    const done = await routeDone(page);
    assert.equal(done.state, "ready", done.message);
    assert.equal(await page.locator("path.route-own").count(), 1, "the route loaded is on the map");
    assert.equal((await results(page)).kind, "your route");
    await shoot(page, "file");
  });

  test("a route drawn at the crosshair, finished from the panel", async () => {
    const { page } = s;
    await page.evaluate(() => (window.__shownBefore = window.rgeofieldDemo.route.shown));
    await tabTo(page, "#route-draw", { back: true });
    await page.keyboard.press("Enter");
    assert.equal(await focused(page), "map");
    await page.keyboard.press("Enter");
    const moved = page.evaluate(() => new Promise((done) => window.rgeofieldDemo.map.once("moveend", done)));
    await page.keyboard.press("ArrowDown");
    await moved;
    await page.keyboard.press("Enter");
    assert.equal(await page.evaluate(() => window.rgeofieldDemo.route.drawn.length), 2);
    await tabTo(page, "#route-finish");
    await page.keyboard.press("Enter");
    await page.waitForFunction(() => window.rgeofieldDemo.route.shown !== window.__shownBefore, null, { timeout: 30000 });
    const done = await routeDone(page);
    assert.equal(done.state, "ready", done.message);
    assert.equal(await page.evaluate(() => window.rgeofieldDemo.route.shown.route.length), 2);
  });

  test("no console errors", () => {
    assert.deepEqual(s.problems, []);
  });
});
