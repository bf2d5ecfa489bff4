// The page's "Time and altitude" section in demo mode (`?demo=agents&tiles=none`: three simulated
// drones, www/data/agents.rgeojson, a Point every 30 s active ±20 s around its time), end to end in
// headless Chromium under the dev server's Content-Security-Policy: the slider changes which
// agent units are drawn (Ω under a track point goes from ≈0 to high and back, read through the
// layer and from the tile pixels), the altitude selector removes band-limited units, Play advances
// the time, and a route checked with a departure that meets a drone is non-compliant while one
// departing later is compliant. No assertion is on elapsed time.
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { describe, test } from "node:test";
import { ROOT } from "./browser.mjs";
import { assertGreen, assertRed, recordViolations, routeDone, settled, sharedPage } from "./page.mjs";

const AGENTS = JSON.parse(readFileSync(join(ROOT, "www", "data", "agents.rgeojson"), "utf8"));
/** The agent feature named `name`: its [lat, lon], its time (ms, the middle of its window), its band. */
function agent(name) {
  const f = AGENTS.features.find((x) => x.properties.name === name);
  assert.ok(f, name);
  const { start, end } = f.properties.time;
  const [lon, lat] = f.geometry.coordinates;
  return { name, lat, lon, at: (Date.parse(start) + Date.parse(end)) / 2, altitude: f.properties.altitude ?? null };
}
const ALPHA = agent("Drone Alpha at 14:04:00Z"); // no altitude band: every height
const BRAVO = agent("Drone Bravo at 14:02:30Z"); // 50–150 m
const CHARLIE = agent("Drone Charlie at 14:03:00Z"); // 0–60 m

const session = sharedPage("?tiles=none&demo=agents", { init: recordViolations });

/** Moves the slider to the position of `ms` (as a user dragging it: input events), waits until drawn. */
async function slideTo(page, ms) {
  await page.evaluate((t) => {
    const { window: w } = window.rgeofieldDemo.time;
    const slider = document.getElementById("time-slider");
    slider.value = String(Math.round((t - w.start) / w.step));
    slider.dispatchEvent(new Event("input", { bubbles: true }));
  }, ms);
  await page.waitForFunction((t) => window.rgeofieldDemo.layer.getAt()?.time === t, ms, { timeout: 5000, polling: 20 });
  await settled(page);
}

async function chooseAltitude(page, value) {
  await page.selectOption("#altitude", value);
  await settled(page);
}

/** Ω of the field drawn at a track point, and whether the drawn field holds that unit. */
const shownAt = (page, a) =>
  page.evaluate(({ lat, lon, name }) => {
    const { layer } = window.rgeofieldDemo;
    const units = layer.getShownField().units;
    return { omega: layer.valueAt(L_latLng(lat, lon)), has: units.some((u) => u.properties?.name === name), count: units.length };
    function L_latLng(lat, lng) {
      return { lat, lng, wrap: () => ({ lat, lng }) };
    }
  }, a);

/** The lon/lat box [west, south, east, north] of the Web Mercator tile x, y at zoom z. */
function tileBox(x, y, z) {
  const n = 2 ** z;
  const latOf = (v) => (Math.atan(Math.sinh(Math.PI * (1 - 2 * v))) * 180) / Math.PI;
  return [(x / n) * 360 - 180, latOf((y + 1) / n), ((x + 1) / n) * 360 - 180, latOf(y / n)];
}

const overlaps = (a, b) => a[0] <= b[2] && b[0] <= a[2] && a[1] <= b[3] && b[1] <= a[3];

/**
 * Moves the slider to `ms` and waits until drawn: the layer's "redraw" events meanwhile
 * ({ tiles, bounds }), the tiles drawn ("x:y:z") and the tiles on screen before the move.
 */
async function timeMove(page, ms) {
  const onScreen = await page.evaluate(() => {
    const { layer } = window.rgeofieldDemo;
    window.__moved = { redraws: [], drawn: [] };
    window.__onRedraw ??= (e) => window.__moved.redraws.push({ tiles: e.tiles, bounds: e.bounds });
    window.__onTile ??= (e) => window.__moved.drawn.push(`${e.coords.x}:${e.coords.y}:${e.coords.z}`);
    layer.off("redraw", window.__onRedraw).on("redraw", window.__onRedraw);
    layer.off("tiledraw", window.__onTile).on("tiledraw", window.__onTile);
    const view = layer._viewTiles();
    return Object.values(layer._tiles)
      .filter(({ coords }) => coords.z === view.z && view.range.contains(coords))
      .map(({ coords }) => ({ x: coords.x, y: coords.y, z: coords.z }));
  });
  await slideTo(page, ms);
  return { ...(await page.evaluate(() => window.__moved)), onScreen };
}

describe("time and altitude", () => {
  test("demo mode loads the agents, the slider spans their windows and starts at the demo instant", async () => {
    const { page } = session;
    const state = await page.evaluate(() => {
      const { layer, time } = window.rgeofieldDemo;
      return {
        agents: layer.getField().units.filter((u) => u.collection === "AGENTS").length,
        instant: time.instant,
        window: time.window,
        label: document.getElementById("time-label").textContent,
        at: layer.getAt(),
      };
    });
    assert.equal(state.agents, AGENTS.features.length, "every agent feature is a unit of the full field");
    assert.equal(state.instant, Date.parse("2026-06-01T14:00:00Z"));
    assert.deepEqual(state.at, { time: state.instant });
    assert.match(state.label, /^2026-06-01 14:00:00 UTC/);
    assert.ok(state.window.start <= Date.parse("2026-06-01T13:59:40Z") && state.window.end >= Date.parse("2026-06-01T14:10:20Z"), JSON.stringify(state.window));
  });

  test("moving the slider shows an agent's unit only around its time (Ω ≈0 → high → ≈0, pixels too)", async () => {
    const { page } = session;
    await chooseAltitude(page, "");
    await slideTo(page, ALPHA.at - 60000);
    let s = await shownAt(page, ALPHA);
    assert.equal(s.has, false, "before its window");
    assert.ok(s.omega < 0.01, `Ω before: ${s.omega}`);
    await slideTo(page, ALPHA.at);
    s = await shownAt(page, ALPHA);
    assert.equal(s.has, true, "in its window");
    assert.ok(s.omega > 0.99, `Ω at its time: ${s.omega}`);
    await assertRed(page, [ALPHA.lat, ALPHA.lon], "the track point at its time");
    await slideTo(page, ALPHA.at + 60000);
    s = await shownAt(page, ALPHA);
    assert.equal(s.has, false, "after its window");
    assert.ok(s.omega < 0.01, `Ω after: ${s.omega}`);
    await assertGreen(page, [ALPHA.lat, ALPHA.lon], "the track point a minute later");
    assert.match(await page.textContent("#time-label"), /^2026-06-01 14:05:00 UTC/);
  });

  test("moving the time re-draws only the tiles of the units switching on or off, filed tracks too", async () => {
    const { page } = session;
    // Every drone has a track point at 14:04:00 (ALPHA.at), active from 14:03:40 to 14:04:20; the
    // windows of the points before and after begin or end at 14:03:10, 14:03:20 and 14:03:50.
    const T = ALPHA.at;
    const points = AGENTS.features.filter((f) => f.properties.time.start === new Date(T - 20000).toISOString().replace(".000Z", "Z"));
    assert.equal(points.length, 3, "one point of each drone at 14:04:00");
    await slideTo(page, T - 30000);

    const still = await timeMove(page, T - 25000);
    assert.deepEqual(still.redraws, [], "nothing switches from 14:03:30 to 14:03:35: nothing is re-drawn");
    assert.deepEqual(still.drawn, []);

    const moved = await timeMove(page, T - 15000);
    assert.equal(moved.redraws.length, 1, JSON.stringify(moved.redraws));
    const boxes = moved.redraws[0].bounds;
    assert.equal(boxes.length, 3, "the boxes of the three points switching on at 14:03:40");
    for (const f of points) {
      const [lon, lat] = f.geometry.coordinates;
      assert.ok(boxes.some(([w, s, e, n]) => w < lon && lon < e && s < lat && lat < n), `a box holds ${f.properties.name}: ${JSON.stringify(boxes)}`);
    }
    // The tiles drawn are exactly the tiles on screen meeting those boxes, found here.
    const meets = ({ x, y, z }) => boxes.some((b) => overlaps(b, tileBox(x, y, z)));
    const expected = moved.onScreen.filter(meets).map(({ x, y, z }) => `${x}:${y}:${z}`).sort();
    assert.ok(expected.length >= 1 && expected.length < moved.onScreen.length, `${expected.length} of ${moved.onScreen.length} tiles on screen meet the boxes`);
    assert.deepEqual([...moved.drawn].sort(), expected);
    assert.equal(moved.redraws[0].tiles, expected.length);
    await assertRed(page, [ALPHA.lat, ALPHA.lon], "Alpha's point at 14:04:00, switched on");
  });

  test("the altitude selector removes the units of bands it is outside of", async () => {
    const { page } = session;
    await slideTo(page, BRAVO.at);
    assert.deepEqual(BRAVO.altitude, { lower: 50, upper: 150 });
    await chooseAltitude(page, "");
    let s = await shownAt(page, BRAVO);
    assert.ok(s.has && s.omega > 0.99, `all altitudes: ${JSON.stringify(s)}`);
    await chooseAltitude(page, "30");
    s = await shownAt(page, BRAVO);
    assert.ok(!s.has && s.omega < 0.01, `30 m, below Bravo's band: ${JSON.stringify(s)}`);
    assert.deepEqual(await page.evaluate(() => window.rgeofieldDemo.layer.getAt()), { time: BRAVO.at, altitude: 30 });
    await chooseAltitude(page, "60");
    s = await shownAt(page, BRAVO);
    assert.ok(s.has && s.omega > 0.99, `60 m, inside: ${JSON.stringify(s)}`);

    await slideTo(page, CHARLIE.at);
    s = await shownAt(page, CHARLIE);
    assert.ok(s.has && s.omega > 0.99, `Charlie at 60 m (0–60): ${JSON.stringify(s)}`);
    await chooseAltitude(page, "120");
    s = await shownAt(page, CHARLIE);
    assert.ok(!s.has && s.omega < 0.01, `Charlie at 120 m: ${JSON.stringify(s)}`);
    await chooseAltitude(page, "");
    s = await shownAt(page, CHARLIE);
    assert.ok(s.has, "all altitudes again");
  });

  test("Any time shows the whole field; Now picks the present", async () => {
    const { page } = session;
    await page.click("#time-any");
    await settled(page);
    const any = await page.evaluate(() => {
      const { layer } = window.rgeofieldDemo;
      return { at: layer.getAt(), same: layer.getShownField() === layer.getField(), label: document.getElementById("time-label").dataset.state };
    });
    assert.deepEqual(any, { at: null, same: true, label: "any" });
    await page.click("#time-now");
    await settled(page);
    const now = await page.evaluate(() => ({ at: window.rgeofieldDemo.layer.getAt(), state: document.getElementById("time-label").dataset.state }));
    assert.equal(typeof now.at.time, "number");
    assert.ok(["at", "outside"].includes(now.state), now.state);
  });

  test("Play advances the slider step by step; Pause stops it", async () => {
    const { page } = session;
    await slideTo(page, ALPHA.at);
    await page.click("#time-play");
    assert.equal(await page.getAttribute("#time-play", "aria-pressed"), "true");
    const first = await page.evaluate(() => window.rgeofieldDemo.time.instant);
    await page.waitForFunction((t) => window.rgeofieldDemo.time.instant >= t + 3 * window.rgeofieldDemo.time.window.step, first, { timeout: 15000, polling: 50 });
    const slider = await page.evaluate(() => Number(document.getElementById("time-slider").value));
    assert.ok(slider > 0);
    await page.click("#time-play");
    assert.equal(await page.getAttribute("#time-play", "aria-pressed"), "false");
    const stopped = await page.evaluate(() => window.rgeofieldDemo.time.instant);
    await page.evaluate(() => new Promise((done) => setTimeout(done, 600)));
    assert.equal(await page.evaluate(() => window.rgeofieldDemo.time.instant), stopped, "paused");
    assert.equal(await page.evaluate(() => window.rgeofieldDemo.layer.getAt().time), stopped, "the overlay shows the instant reached");
  });

  test("a route meeting a drone is non-compliant; departing two minutes later it is compliant", async () => {
    const { page } = session;
    await chooseAltitude(page, "");
    // 10 m/s, the default (filling the field would start a re-plan 300 ms later, racing the
    // requests below).
    assert.equal(await page.inputValue("#route-speed"), "10");
    const dLat = 450 / 110950; // 450 m either side of the track point, north–south across Alpha's eastbound track
    const route = [
      [ALPHA.lon, ALPHA.lat - dLat],
      [ALPHA.lon, ALPHA.lat + dLat],
    ];
    const crossing = 450 / 10; // s after departure, at 10 m/s
    const check = async () => {
      await page.evaluate((r) => window.rgeofieldDemo.route.check(r), route);
      return { ...(await routeDone(page)), compliant: await page.textContent('#route-results b[data-key="compliant"]') };
    };
    await slideTo(page, ALPHA.at - crossing * 1000);
    const meets = await check();
    assert.equal(meets.state, "ready", meets.message);
    assert.equal(meets.compliant, "no");
    assert.ok(meets.violations.some((v) => v.includes(ALPHA.name)), JSON.stringify(meets.violations));
    assert.match(await page.textContent("#route-when"), /^departing 2026-06-01T14:03:15Z at 10 m\/s, all altitudes$/);
    // The chart's profile is checkRoute's, in the field of the moment each sample is flown: Ω
    // peaks where the route meets Alpha, half-way, when Alpha's point is on.
    const profile = () =>
      page.evaluate(() => {
        const { report } = window.rgeofieldDemo.route.shown;
        const value = [...report.profile.value];
        const peak = value.indexOf(Math.max(...value));
        return { max: value[peak], at: report.profile.distance[peak], length: report.length };
      });
    const met = await profile();
    assert.ok(met.max > 0.99, `Ω along the route meeting Alpha: ${met.max}`);
    assert.ok(Math.abs(met.at - met.length / 2) < 20, `the peak ${met.at} m from the start of ${met.length} m`);

    await slideTo(page, ALPHA.at - crossing * 1000 + 120000);
    const later = await check();
    assert.equal(later.state, "ready", later.message);
    assert.equal(later.compliant, "yes", JSON.stringify(later.violations));
    assert.deepEqual(later.violations, []);
    const missed = await profile();
    assert.ok(missed.max < 0.5, `Ω along the route departing two minutes later: ${missed.max}`);

    // Planned at the instant the drone is there: the plan goes round it.
    await slideTo(page, ALPHA.at);
    await page.fill("#route-start", `${route[0][1]},${route[0][0]}`);
    await page.fill("#route-goal", `${route[1][1]},${route[1][0]}`);
    await page.click("#route-plan");
    const plan = await routeDone(page);
    assert.equal(plan.state, "ready", plan.message);
    assert.equal(plan.planned, 1);
    const planned = await page.evaluate(() => window.rgeofieldDemo.route.shown.report.maxValue);
    assert.ok(planned < 1, `the planned route's max Ω: ${planned}`);
  });

  test("no console error and no Content-Security-Policy violation", async () => {
    assert.deepEqual(session.problems, []);
    assert.deepEqual(await session.page.evaluate(() => window.__violations), []);
  });
});
