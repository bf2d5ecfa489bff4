// The page's fleet mode (?demo=fleet: app/fleet-page.js) end to end in headless Chromium under the
// dev server's Content-Security-Policy: it runs a small fleet over the bundled city, says in words
// how many flights it filed and that none conflicts, and the time slider (moved with the keyboard)
// changes what is drawn: the drones marked and the field under a flight's position.
import assert from "node:assert/strict";
import { after, before, describe, test } from "node:test";
import { launchBrowser, startDevServer } from "./browser.mjs";
import { axeViolations, openPage, pixelAt, recordViolations } from "./page.mjs";

const FLIGHTS = 12;
const QUERY = `?tiles=none&demo=fleet&flights=${FLIGHTS}&minutes=3`;
const session = {};
let dev;
let chrome;
before(async () => {
  dev = await startDevServer();
  chrome = await launchBrowser();
  Object.assign(session, await openPage(chrome, dev, QUERY, { settle: false, init: recordViolations }));
});
after(async () => {
  await session.close?.();
  await chrome?.close();
  await dev?.close();
});

const done = (page) => page.waitForFunction(() => window.rgeofieldDemo?.fleet?.done === true, null, { timeout: 300000, polling: 250 });

/** Waits until the layer draws the field at `time` and every tile is drawn. */
async function drawnAt(page, time) {
  await page.waitForFunction((t) => {
    const { layer } = window.rgeofieldDemo;
    return layer.getAt()?.time === t && !layer.isDrawing();
  }, time, { timeout: 20000, polling: 50 });
}

const clockTime = (page) => page.evaluate(() => window.rgeofieldDemo.clock.time);

describe("fleet mode", () => {
  test("runs the fleet and says what it filed: every flight, no conflict, every flown check compliant", async () => {
    const { page, problems } = session;
    await done(page);
    const status = await page.textContent("#status");
    const [, filed] = status.match(/Done: (\d+) flights filed, 0 conflicts\./) ?? [];
    assert.ok(Number(filed) >= FLIGHTS / 2, status);
    const results = await page.$$eval("#fleet-results li", (items) => items.map((li) => li.textContent));
    assert.ok(results.includes("Conflicts between filed flights: 0."), results.join("\n"));
    assert.ok(results.includes(`Flown checks compliant: ${filed} of ${filed}.`), results.join("\n"));
    assert.match(results.join("\n"), /Planned without regard for each other, the same flights would have \d+ conflicts?\./);
    assert.match(await page.textContent("#fleet-planner"), /^Planner: (space-time|conservative \(space-time planning is not in this build)/);
    const { summary } = await page.evaluate(() => window.rgeofieldDemo.fleet);
    assert.equal(summary.conflicts, 0);
    assert.equal(summary.flights, Number(filed));
    assert.deepEqual(await page.evaluate(() => window.__violations), []);
    assert.deepEqual(problems, []);
  });

  test("the slider, moved with the keyboard, changes what is drawn", async () => {
    const { page } = session;
    // A flight and an instant of its flight on the slider's steps; where its drone is then.
    const probe = await page.evaluate(() => {
      const { drawing, clock } = window.rgeofieldDemo;
      const [, track] = [...drawing.tracks][0];
      const step = 10000;
      const mid = clock.start + Math.round((track.times[0] + track.times[track.times.length - 1]) / 2 / step - clock.start / step) * step;
      return { mid, steps: Math.round((mid - clock.start) / step), end: clock.end };
    });
    await page.focus("#fleet-time");
    await page.keyboard.press("Home");
    for (let i = 0; i < probe.steps; i++) await page.keyboard.press("ArrowRight");
    assert.equal(await clockTime(page), probe.mid);
    await drawnAt(page, probe.mid);
    const inFlight = await page.textContent("#fleet-now");
    const [, flying] = inFlight.match(/: (\d+) drones? in the air/) ?? [];
    assert.ok(Number(flying) >= 1, inFlight);
    const where = await page.evaluate((t) => {
      const { drawing } = window.rgeofieldDemo;
      const [, track] = [...drawing.tracks][0];
      const i = track.times.findIndex((x) => x >= t);
      const [lon, lat] = track.positions[i];
      return [lat, lon];
    }, probe.mid);
    const during = await pixelAt(page, where);
    await page.keyboard.press("End");
    const end = await clockTime(page);
    assert.ok(end > probe.mid);
    await drawnAt(page, end);
    assert.match(await page.textContent("#fleet-now"), /: 0 drones in the air/);
    const after = await pixelAt(page, where);
    assert.notDeepEqual(during, after, `the field under the flight at ${where} is drawn differently once it has landed`);
  });

  test("the fleet panel passes axe-core's WCAG A and AA rules (a page of its own: axe needs an inline script)", async () => {
    const own = await openPage(chrome, dev, "?tiles=none&demo=fleet&flights=3&minutes=1", { settle: false, context: { bypassCSP: true } });
    try {
      await done(own.page);
      assert.deepEqual(await axeViolations(own.page), []);
    } finally {
      await own.close();
    }
  });
});
