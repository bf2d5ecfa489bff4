// The page's Route panel end to end in headless Chromium (dev server, `?tiles=none`): plan between
// typed positions in the worker, check a hand-drawn and a loaded route across the KLAF runway,
// re-plan when λ and the limit change, cancel, and the page keeps drawing frames while planning.
import assert from "node:assert/strict";
import { describe, test } from "node:test";
import { readNumber, routeRequest, screenPoint, serverAndBrowser } from "./page.mjs";

/** Both north of the Wabash (a restricted line: a wall at any limit), either side of the runway. */
const START = "40.4118,-86.965";
const GOAL = "40.4118,-86.919";
/** A straight north–south line across KLAF runway 10/28 (a Rectangle of AVIATIONFACILITIES). */
const ACROSS_RUNWAY = [
  [40.417, -86.935],
  [40.4085, -86.935],
];

let session;

const env = serverAndBrowser({ start: openSession, stop: () => session?.close() });

/** The page of every test in this file, ready: { page, problems, close() }. */
async function openSession({ chrome, dev }) {
  const context = await chrome.browser.newContext({ viewport: { width: 1280, height: 800 } });
  const page = await context.newPage();
  const problems = [];
  page.on("console", (m) => m.type() === "error" && problems.push(`console: ${m.text()} (${m.location().url})`));
  page.on("pageerror", (e) => problems.push(`page error: ${e.message}`));
  await page.goto(`${dev.url}?tiles=none`);
  await page.waitForFunction(
    () => {
      const d = window.rgeofieldDemo;
      return d?.layer.getField() && !d.loader.busy && !d.layer.isLoading() && document.getElementById("status").dataset.state === "ready";
    },
    null,
    { timeout: 20000, polling: 50 },
  );
  session = { page, problems, close: () => context.close() };
}

/** Waits for the route panel to finish (ready, error or cancelled; not busy or idle) and returns it. */
async function routeDone(page) {
  await page.waitForFunction(() => ["ready", "error", "cancelled"].includes(document.getElementById("route-status").dataset.state), null, {
    timeout: 30000,
    polling: 20,
  });
  return page.evaluate(() => {
    const status = document.getElementById("route-status");
    const results = Object.fromEntries([...document.querySelectorAll("#route-results b")].map((b) => [b.dataset.key, b.textContent]));
    return {
      state: status.dataset.state,
      message: status.textContent,
      results,
      violations: [...document.querySelectorAll("#route-violations li")].map((li) => li.textContent),
      planned: document.querySelectorAll("path.route-plan").length,
      own: document.querySelectorAll("path.route-own").length,
      red: document.querySelectorAll("path.route-violation").length,
      chart: !document.getElementById("route-chart").hidden,
      ms: window.rgeofieldDemo.route.shown?.ms,
      points: window.rgeofieldDemo.route.shown?.route.length,
      redLats: window.rgeofieldDemo.route.routeGroup
        .getLayers()
        .filter((l) => l.options.className === "route-violation")
        .map((l) => l.getLatLngs().map((p) => p.lat)),
    };
  });
}

const number = readNumber;

describe("the route panel", () => {
  let first;

  test("plans between typed positions, in a worker, without blocking the page", async () => {
    const { page } = session;
    await page.fill("#route-start", START);
    await page.fill("#route-goal", GOAL);
    // Frames drawn while the worker plans: the page's thread stays free (the click is in the same
    // task as the first look, so planning cannot end unseen).
    const during = await page.evaluate(async () => {
      const frames = [];
      let planning = true;
      const tick = (t) => {
        frames.push(t);
        if (planning) requestAnimationFrame(tick);
      };
      requestAnimationFrame(tick);
      await new Promise((r) => requestAnimationFrame(r));
      const busy = () => document.getElementById("route-status").dataset.state === "busy";
      const began = performance.now();
      document.getElementById("route-plan").click();
      // The next task of the page's thread runs while the plan is still under way: planning
      // on this thread would have ended inside the click's task.
      const busyInNextTask = await new Promise((r) => setTimeout(() => r(busy()), 0));
      const start = frames.length;
      while (busy() && performance.now() - began < 30000) await new Promise((r) => setTimeout(r, 5));
      planning = false;
      const seen = frames.slice(start - 1);
      const gaps = seen.slice(1).map((t, i) => t - seen[i]);
      return { busyInNextTask, frames: frames.length - start, ms: performance.now() - began, maxGap: Math.max(0, ...gaps) };
    });
    first = await routeDone(page);
    assert.equal(first.state, "ready", first.message);
    const what = `${during.frames} frames (longest gap ${during.maxGap.toFixed(0)} ms) during ${during.ms.toFixed(0)} ms of planning`;
    console.log(`# plan: ${first.ms.toFixed(0)} ms in the worker; ${what}`);
    // Frames and their gaps are reported, not asserted (they are times, and follow the
    // machine's load); that the page's thread is free while the worker plans is asserted.
    assert.ok(during.busyInNextTask, `the plan was still under way in the page's next task (${what})`);
    assert.equal(first.planned, 1, "the planned route is on the map");
    assert.equal(first.results.compliant, "yes");
    for (const key of ["length", "energy", "risk", "cost", "maxValue"]) assert.ok(number(first.results[key]) > 0, `${key}: ${first.results[key]}`);
    assert.ok(number(first.results.cost) >= number(first.results.length));
    assert.equal(first.red, 0);
    assert.ok(first.chart, "the Ω chart is shown");
  });

  test("the chart is checkRoute's profile: its distances run to the route's length, on the core's sphere", async () => {
    const { page } = session;
    const shown = await page.evaluate(() => {
      const { route, report } = window.rgeofieldDemo.route.shown;
      const { distance, value } = report.profile;
      return {
        route,
        length: report.length,
        maxValue: report.maxValue,
        distance: [...distance],
        value: [...value],
        label: document.getElementById("route-chart").getAttribute("aria-label"),
      };
    });
    assert.equal(shown.distance.length, 200);
    assert.equal(shown.value.length, 200);
    assert.equal(shown.distance[0], 0);
    const step = shown.length / 199;
    assert.ok(shown.distance.every((d, i) => Math.abs(d - i * step) <= 1e-6 * shown.length), "evenly spaced along the route");
    assert.ok(Math.abs(shown.distance.at(-1) - shown.length) <= 1e-9 * shown.length, `${shown.distance.at(-1)} m against checkRoute's ${shown.length} m`);
    assert.ok(shown.value.every((v) => v >= 0 && v <= shown.maxValue + 1e-9), "Ω along the route stays within checkRoute's max Ω");
    assert.match(shown.label, new RegExp(`^Ω along the route: 200 samples over ${Math.round(shown.length)} m, highest `));
    // The length measured here, segment by segment in the east–north frame at each middle, on the
    // WGS 84 sphere (6 378 137 m; a mean radius of 6 371 008.8 m would be 0.1 % short).
    const k = Math.PI / 180;
    let length = 0;
    for (let i = 1; i < shown.route.length; i++) {
      const [[x0, y0], [x1, y1]] = [shown.route[i - 1], shown.route[i]];
      length += 6378137 * Math.hypot((x1 - x0) * k * Math.cos(((y0 + y1) / 2) * k), (y1 - y0) * k);
    }
    assert.ok(Math.abs(length - shown.length) <= 1e-9 * length, `${length} m here, ${shown.length} m by checkRoute`);
  });

  test("changing the limit and λ re-plans", async () => {
    const { page } = session;
    // The re-plan is the request after the change, however quickly it ends (a poll for "busy"
    // can miss a plan shorter than the poll).
    await routeRequest(page, async () => {
      await page.fill("#route-limit", "0.5");
      await page.fill("#route-lambda", "5");
    });
    const second = await routeDone(page);
    assert.equal(second.state, "ready", second.message);
    assert.equal(second.results.compliant, "yes");
    assert.ok(number(second.results.maxValue) < 0.5, `max Ω ${second.results.maxValue}`);
    assert.ok(
      second.results.length !== first.results.length || second.results.cost !== first.results.cost,
      `the plan changed: ${JSON.stringify([first.results, second.results])}`,
    );
  });

  test("Cancel stops a plan and the next one works", async () => {
    const { page } = session;
    await page.evaluate(() => {
      document.getElementById("route-plan").click();
      document.getElementById("route-cancel").click();
    });
    const cancelled = await routeDone(page);
    assert.equal(cancelled.state, "cancelled");
    await page.click("#route-plan");
    assert.equal((await routeDone(page)).state, "ready");
  });

  test("a hand-drawn route across the runway is not compliant, its violation in red", async () => {
    const { page } = session;
    await page.click("#route-draw");
    for (const at of ACROSS_RUNWAY) {
      const { x, y } = await screenPoint(page, at);
      await page.mouse.click(x, y);
    }
    await page.click("#route-finish");
    const drawn = await routeDone(page);
    assert.equal(drawn.state, "ready", drawn.message);
    assert.equal(drawn.points, 2);
    assert.equal(drawn.own, 1, "the drawn route is on the map");
    assert.equal(drawn.planned, 0);
    assert.equal(drawn.results.compliant, "no");
    assert.ok(number(drawn.results.violations) >= 1);
    assert.ok(drawn.red >= 1, "a red stretch on the map");
    const RUNWAY_LAT = 40.41185;
    assert.ok(
      drawn.redLats.some(([a, b]) => Math.min(a, b) <= RUNWAY_LAT && RUNWAY_LAT <= Math.max(a, b)),
      `a red stretch across the runway: ${JSON.stringify(drawn.redLats)}`,
    );
    assert.ok(drawn.violations.some((v) => /runway 10\/28 \(Aviation facilities\)/.test(v)), drawn.violations.join("\n"));
  });

  test("a loaded GeoJSON route is checked", async () => {
    const { page } = session;
    await page.click("#route-clear");
    const feature = { type: "Feature", properties: {}, geometry: { type: "LineString", coordinates: ACROSS_RUNWAY.map(([lat, lon]) => [lon, lat]) } };
    await routeRequest(page, () => page.setInputFiles("#route-file", { name: "route.geojson", mimeType: "application/geo+json", buffer: Buffer.from(JSON.stringify(feature)) }));
    const loaded = await routeDone(page);
    assert.equal(loaded.state, "ready", loaded.message);
    assert.equal(loaded.results.compliant, "no");
    assert.ok(loaded.red >= 1);
    await page.setInputFiles("#route-file", { name: "bad.geojson", mimeType: "application/geo+json", buffer: Buffer.from('{"type":"Point","coordinates":[0,0]}') });
    await page.waitForFunction(() => document.getElementById("route-status").dataset.state === "error", null, { timeout: 5000 });
  });

  test("no console errors", () => {
    assert.deepEqual(session.problems, []);
  });
});
