// Faults at the edge, end to end in headless Chromium: the dev server's fault switch makes the LAR
// backend go down, hang, answer slower than the client waits, fail with HTTP 500, cut its JSON
// short, mix bad features into a good answer, or send a very large one. For each, the page stays
// usable (zoom, pan, collection toggles, the route panel), the banner says what happened in
// words, the last good field stays drawn, and the banner's Retry asks again and recovers once the
// fault is cleared. Throughout, the Data section accounts for every feature received.
import assert from "node:assert/strict";
import { describe, test } from "node:test";
import { HUGE_FEATURES, PARTIAL_FAULTS } from "../../www/server/faults.mjs";
import {
  accounting,
  assertNothingLost,
  assertRed,
  HOSPITAL,
  HOSPITAL_COUNT,
  openPage,
  planFreeRoute,
  RUNWAY,
  serverAndBrowser,
  setFault,
  settled,
  unitSummary,
} from "./page.mjs";

let s;
let normal; // the field and the accounting of the page before any fault

const TIMEOUT_MS = 1000;
// The page's size limit in this session (the sources' default is 32 MiB): a `huge` answer is
// read only up to it, and reading 32 MiB does not fit in the 1 s timeout on a loaded machine.
// The default limit's own case is "huge but under maxBytes" below, on a page of its own.
const MAX_BYTES = 1024 * 1024;

const env = serverAndBrowser({
  server: { faults: true },
  start: async ({ chrome, dev }) => {
    s = await openPage(chrome, dev, `?tiles=none&timeout=${TIMEOUT_MS}&maxbytes=${MAX_BYTES}`);
    normal = { units: await unitSummary(s.page), accounting: await accounting(s.page) };
  },
  stop: () => s?.close(),
});

const banner = (page) =>
  page.evaluate(() => ({
    shown: !document.getElementById("banner").hidden,
    kind: document.getElementById("banner").dataset.kind,
    text: document.getElementById("banner-text").textContent,
    retry: !document.getElementById("banner-retry").hidden,
  }));

const backendRequests = () => s.requests.filter((u) => u.includes("/locs/")).length;

/** The view now, to come back to it (the recovered field is then the one of the first load). */
const view = (page) => page.evaluate(() => {
  const { map } = window.rgeofieldDemo;
  return { center: map.getCenter(), zoom: map.getZoom() };
});

async function restore(page, { center, zoom }) {
  await page.evaluate(([c, z]) => {
    window.rgeofieldDemo.map.setView(c, z, { animate: false }); // (returning the map would serialise it all)
  }, [center, zoom]);
}

/** The backend forgets nothing, the page does: its cache is cleared and the map moved (and back). */
async function refetch(page) {
  await page.evaluate(() => {
    const d = window.rgeofieldDemo;
    d.loader.sources[0].clear();
    d.map.panBy([40, 0], { animate: false });
    d.map.panBy([-40, 0], { animate: false });
  });
}

/** Waits for a load to end with the banner shown (after a fault) and returns the banner. */
async function bannerShown(page) {
  await page.waitForFunction(() => !document.getElementById("banner").hidden, null, { timeout: 15000 });
  await settled(page);
  return banner(page);
}

/**
 * The page responds while the fault lasts: the zoom control zooms in and out, a drag pans, a
 * collection switches off and on, and the route panel plans a route in its worker.
 */
async function assertUsable(page) {
  const { zoom } = await view(page);
  for (const [control, expected] of [["in", zoom + 1], ["out", zoom]]) {
    const ended = page.evaluate(() => new Promise((done) => window.rgeofieldDemo.map.once("zoomend", () => done(window.rgeofieldDemo.map.getZoom()))));
    await page.click(`.leaflet-control-zoom-${control}`);
    assert.equal(await ended, expected, `zoom ${control}`);
  }

  const before = await view(page);
  const box = await page.locator("#map").boundingBox();
  const [x, y] = [box.x + box.width / 2, box.y + box.height / 2];
  await page.mouse.move(x, y);
  await page.mouse.down();
  await page.mouse.move(x - 60, y - 30, { steps: 5 });
  await page.mouse.up();
  const after = await view(page);
  assert.ok(after.center.lng > before.center.lng && after.center.lat < before.center.lat, `a drag pans: ${JSON.stringify([before, after])}`);

  await settled(page);
  const units = await unitSummary(page);
  await page.click('input[data-collection="HOSPITALS"]');
  await settled(page);
  const without = await unitSummary(page);
  assert.equal(without.count, units.count - HOSPITAL_COUNT, "the hospitals are switched off");
  assert.ok(!without.collections.includes("HOSPITALS"));
  await page.click('input[data-collection="HOSPITALS"]');
  await settled(page);
  assert.equal((await unitSummary(page)).count, units.count, "and on again");

  const route = await planFreeRoute(page);
  assert.equal(route.state, "ready", `the route panel plans: ${route.message}`);
  assert.equal(route.planned, 1);
}

/** Clicks Retry; resolves once the load it started has ended. */
async function retry(page) {
  const sent = backendRequests();
  await page.click("#banner-retry");
  await page.waitForFunction(() => !window.rgeofieldDemo.loader.busy, null, { timeout: 15000 });
  await settled(page);
  assert.ok(backendRequests() > sent, "Retry asks the backend again");
}

describe("a failing backend: the banner says what happened, the last field stays, Retry recovers", () => {
  const cases = [
    ["drop", "", /the server cannot be reached \(it is down, or it closed the connection without an answer\)/, /cannot reach the server/],
    ["slow", `&delay=${3 * TIMEOUT_MS}`, /the server did not answer in time/, /no answer within 1 s/],
    ["500", "", /the server answered with an error \(HTTP 500\)/, /HTTP 500 Internal Server Error: injected fault/],
    ["invalid-json", "", /the answer was cut off or is not valid JSON/, /the answer is cut off or not valid JSON/],
    ["huge", "", /the answer is too large to load/, /the answer is over the limit of 1 MiB \(maxBytes\): \d+(\.\d)? MiB had arrived when reading stopped; nothing of it was loaded/],
  ];
  for (const [mode, extra, words, detail] of cases) {
    test(`${mode}${extra}`, async () => {
      const { page } = s;
      const home = await view(page);
      await setFault(env.dev, mode, extra);
      await refetch(page);
      const shown = await bannerShown(page);
      assert.equal(shown.kind, "error");
      assert.match(shown.text, /^Loading restrictions from the restrictions server \(127\.0\.0\.1:\d+\) failed: /);
      assert.match(shown.text, words);
      assert.match(shown.text, detail);
      assert.match(shown.text, /The map keeps the last field; where it has no data the map is hatched grey: restrictions unknown\./);
      assert.ok(shown.retry, "the banner has a Retry button");
      assert.equal(await page.getAttribute("#status", "data-state"), "error");
      assert.deepEqual(await unitSummary(page), normal.units, "the last good field stays");
      await assertRed(page, HOSPITAL, "the last field is still drawn");
      assertNothingLost(await accounting(page));

      await assertUsable(page);

      // Retry while the fault lasts: asked again, failed again, said again.
      await retry(page);
      const again = await banner(page);
      assert.ok(again.shown && words.test(again.text), `the banner is back: ${again.text}`);
      assert.deepEqual(await unitSummary(page), normal.units);

      // The fault is cleared: Retry recovers.
      await restore(page, home);
      await settled(page);
      await setFault(env.dev, "none");
      if ((await banner(page)).shown) await retry(page);
      assert.equal((await banner(page)).shown, false, "the banner is gone");
      assert.equal(await page.getAttribute("#status", "data-state"), "ready");
      assert.deepEqual(await unitSummary(page), normal.units);
      await assertRed(page, RUNWAY, "drawn after the recovery");
      assertNothingLost(await accounting(page));
    });
  }

  test("a slow answer within the timeout shows the loading state, then the field", async () => {
    const { page } = s;
    await setFault(env.dev, "slow", `&delay=${TIMEOUT_MS / 2}&count=1`);
    await refetch(page);
    await page.waitForFunction(
      () => document.getElementById("status").dataset.state === "loading" && document.getElementById("map").classList.contains("is-loading"),
      null,
      { timeout: 5000, polling: 20 },
    );
    await assertRed(page, HOSPITAL, "the last field while loading");
    await settled(page);
    assert.equal(await page.evaluate(() => document.getElementById("map").classList.contains("is-loading")), false);
    assert.equal((await banner(page)).shown, false);
  });
});

describe("answers that load, with problems", () => {
  test("partial: the bad features are rejected with their reasons, the good ones load, nothing is lost", async () => {
    const { page } = s;
    const home = await view(page);
    await setFault(env.dev, "partial");
    await refetch(page);
    const shown = await bannerShown(page);
    assert.equal(shown.kind, "warning");
    assert.match(shown.text, new RegExp(`^The server's answer holds ${PARTIAL_FAULTS.length} features that cannot be used; they are not drawn, the rest loaded\\.`));
    assert.ok(shown.retry);
    for (const { reason } of PARTIAL_FAULTS) assert.match(shown.text, reason);

    // Every good feature loaded (the same units as before); the bad ones are counted as rejected.
    assert.deepEqual(await unitSummary(page), normal.units);
    await assertRed(page, HOSPITAL, "the good features are drawn");
    const acc = await accounting(page);
    assertNothingLost(acc);
    assert.equal(acc.issueCount, normal.accounting.issueCount + PARTIAL_FAULTS.length);
    // The i-th bad feature went into the i-th collection of the answer: one rejected in each.
    const names = acc.rows.map((r) => r.name);
    PARTIAL_FAULTS.forEach(({ reason }, i) => {
      const row = acc.rows.find((r) => r.name === names[i]);
      const before = normal.accounting.rows.find((r) => r.name === names[i]);
      assert.equal(row.rejected, 1, `${row.name} has one rejected feature`);
      assert.equal(row.received, before.received + 1);
      assert.equal(row.loaded, before.loaded);
      assert.ok(acc.issues.some((text) => new RegExp(`^documents\\[\\d+\\]\\.dbs\\.${row.name}\\[`).test(text) && /injected fault/.test(text) && reason.test(text)), `the reason is listed: ${reason}`);
    });
    assert.equal(await page.locator('#collection-counts tr[data-state="rejected"]').count(), PARTIAL_FAULTS.length + 1, "and TEMPORARY's two");

    await assertUsable(page);

    await retry(page);
    assert.equal((await banner(page)).kind, "warning", "still partial: the warning is back");
    await restore(page, home);
    await settled(page);
    await setFault(env.dev, "none");
    await retry(page);
    assert.equal((await banner(page)).shown, false);
    const recovered = await accounting(page);
    assertNothingLost(recovered);
    assert.equal(recovered.issueCount, normal.accounting.issueCount);
    assert.deepEqual(await unitSummary(page), normal.units);
  });

  test("huge but under maxBytes: 100 000 extra features load, and the counts add up", async (t) => {
    // A page of its own, with the default timeout (10 s): a field of 100 000 units keeps the
    // page's thread (and its garbage collector) busier than the 1 s the other tests wait.
    const big = await openPage(env.chrome, env.dev, "?tiles=none");
    t.after(() => big.close());
    const { page } = big;
    const home = await view(page);
    const began = Date.now();
    const extra = 100000;
    assert.ok(extra < HUGE_FEATURES);
    await setFault(env.dev, "huge", `&features=${extra}`);
    await refetch(page);
    await page.waitForFunction((n) => window.rgeofieldDemo.layer.getField().unitCount >= n, normal.units.count + extra, { timeout: 30000 });
    await settled(page, 30000);
    assert.equal((await banner(page)).shown, false, "nothing to report");
    const acc = await accounting(page);
    assertNothingLost(acc);
    assert.equal(acc.unitCount, normal.units.count + extra);
    const first = acc.rows[0];
    assert.equal(first.received, normal.accounting.rows[0].received + extra, "the synthetic points are in the first collection");
    assert.match(await page.textContent("#outlines-note"), /not drawn: \d+ features, more than 5000/);
    await assertRed(page, HOSPITAL, "the field is drawn");
    t.diagnostic(`${acc.unitCount} units loaded and drawn ${Date.now() - began} ms after the request`);

    await assertUsable(page);

    // Nothing failed, so there is no Retry button; the layer's reload() is what it would call.
    await restore(page, home);
    await settled(page);
    await setFault(env.dev, "none");
    await page.evaluate(() => {
      window.rgeofieldDemo.layer.reload();
    });
    await page.waitForFunction((n) => window.rgeofieldDemo.layer.getField().unitCount === n, normal.units.count, { timeout: 15000 });
    await settled(page);
    assert.equal(await page.textContent("#outlines-note"), "");
    assertNothingLost(await accounting(page));
    assert.deepEqual(big.problems, []);
  });

  test("the only console errors are the failed requests themselves", () => {
    const other = s.problems.filter((p) => !/^console: Failed to load resource: (the server responded with a status of (500|404)|net::ERR_EMPTY_RESPONSE)/.test(p));
    assert.deepEqual(other, []);
  });
});
