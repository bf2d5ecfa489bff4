// Weekly schedules in a named time zone on the page, in headless Chromium (its own Intl): the
// Leaflet layer takes the zone's offsets for a month around the time shown (a "timezones"
// event) and draws the README's stadium only on Saturdays 10:00–02:00 Lafayette time, after the
// fall-back of 1 November 2026 too; it resolves again when the time shown leaves that month; the
// route worker resolves for the time it checks at.
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { describe, test } from "node:test";
import { ROOT } from "./browser.mjs";
import { recordViolations, settled, sharedPage } from "./page.mjs";

const session = sharedPage("?tiles=none", { init: recordViolations });

/** The stadium example of README.md ("Time windows and altitude", its first JSON block). */
function readmeStadium() {
  const section = readFileSync(join(ROOT, "README.md"), "utf8").split("### Time windows and altitude")[1];
  return JSON.parse(section.split("```json")[1].split("```")[0]);
}
const STADIUM = readmeStadium();
const INSIDE = { lat: 40.4355, lng: -86.915 };
const INDY = "America/Indiana/Indianapolis";

describe("time zones on the page", () => {
  test("the layer resolves around the time shown: the stadium is drawn exactly on the README's Saturdays", async () => {
    const { page } = session;
    const seen = await page.evaluate(
      async ({ doc, inside }) => {
        const { layer } = window.rgeofieldDemo;
        const events = [];
        layer.on("timezones", (e) => events.push({ resolved: e.resolved, unknown: e.unknown, from: e.from, to: e.to }));
        layer.setData(doc);
        const at = (iso) => {
          layer.setAt({ time: Date.parse(iso) });
          return { count: layer.getShownField().unitCount, omega: layer.valueAt({ ...inside, wrap: () => inside }), events: events.length };
        };
        return {
          zones: layer.getField().timeZones,
          before: at("2026-11-07T14:59:59Z"), // 09:59:59 EST
          during: at("2026-11-07T15:00:00Z"), // 10:00 EST
          night: at("2026-11-01T06:59:59Z"), // 01:59:59 EST, after the clocks went back
          after: at("2026-11-01T07:00:00Z"),
          later: at("2026-12-26T16:00:00Z"), // a Saturday, 11:00 EST, outside the first month
          events,
        };
      },
      { doc: STADIUM, inside: INSIDE },
    );
    assert.deepEqual(seen.zones, [INDY]);
    assert.deepEqual([seen.before.count, seen.during.count, seen.night.count, seen.after.count, seen.later.count], [0, 1, 1, 0, 1]);
    assert.equal(seen.during.omega, 1);
    assert.equal(seen.before.omega, 0);
    assert.equal(seen.before.events, 1, "resolved once, at the first time shown");
    assert.equal(seen.after.events, 1, "a week earlier: still inside what was resolved");
    assert.equal(seen.events.length, 2, "resolved again for December");
    assert.deepEqual(seen.events[0].resolved, [INDY]);
    assert.ok(seen.events[0].from <= Date.parse("2026-10-24T00:00:00Z") && seen.events[0].to >= Date.parse("2026-12-01T00:00:00Z"));
    await settled(page);
  });

  test("the route worker checks in the zone's local time", async () => {
    const { page } = session;
    const reports = await page.evaluate(async (doc) => {
      const worker = new Worker("/app/route-worker.js", { type: "module" });
      const replies = new Map();
      worker.onmessage = ({ data }) => data.id != null && data.progress === undefined && replies.get(data.id)?.(data);
      const ask = (message) => new Promise((done) => { replies.set(message.id, done); worker.postMessage(message); });
      worker.postMessage({ type: "data", doc });
      const route = [[-86.925, 40.4355], [-86.905, 40.4355]];
      const check = async (id, iso) => (await ask({ type: "check", id, route, options: { time: Date.parse(iso) } })).report.compliant;
      const out = { before: await check(1, "2026-11-07T14:30:00Z"), during: await check(2, "2026-11-07T15:30:00Z") };
      worker.terminate();
      return out;
    }, STADIUM);
    assert.deepEqual(reports, { before: true, during: false });
  });

  test("no console error and no Content-Security-Policy violation", async () => {
    assert.deepEqual(session.problems, []);
    assert.deepEqual(await session.page.evaluate(() => window.__violations), []);
  });
});
