// Temporary ("live") units on the map, end to end in headless Chromium under the dev server's
// Content-Security-Policy: the demo page (`?demo=agents&tiles=none`: simulated agents reporting
// predicted tracks through layer.upsert; their clock stands still until Play, so each step here is
// made by hand) shows the agents; an update draws an agent at its new position and clears the
// old one; an upsert re-draws only the tiles it touches, many upserts at once are drawn in one
// batch, world copies included; remove and expire clear the unit; a bad feature throws and
// changes nothing; the route panel plans and checks in the live field. No assertion on time.
import assert from "node:assert/strict";
import { describe, test } from "node:test";
import { assertGreen, assertRed, pixelAt, recordViolations, routeDone, settled, sharedPage } from "./page.mjs";

const T0 = Date.parse("2026-06-01T14:00:00Z"); // the demo's first instant
const KERNEL = [[14400, 0], [0, 14400]]; // 120 m, as the agents'

const session = sharedPage("?tiles=none&demo=agents", { init: recordViolations });

/** The centre [lat, lon] of the Web Mercator tile at zoom z holding [lat, lon], and its x, y. */
function tileCentre(z, [lat, lon]) {
  const n = 2 ** z;
  const x = Math.floor(((lon + 180) / 360) * n);
  const s = Math.sin((lat * Math.PI) / 180);
  const y = Math.floor((0.5 - Math.log((1 + s) / (1 - s)) / (4 * Math.PI)) * n);
  const latOf = (v) => (Math.atan(Math.sinh(Math.PI * (1 - 2 * v))) * 180) / Math.PI;
  return { x, y, centre: [latOf((y + 0.5) / n), ((x + 0.5) / n) * 360 - 180] };
}

const point = ([lat, lon], name = "test point") => ({
  type: "Feature",
  properties: { name },
  geometry: { type: "Point", coordinates: [lon, lat], repulsion: KERNEL },
});

/** The agent's [lat, lon] at `ms`, from the page's own simulation. */
const agentAt = (page, index, ms) =>
  page.evaluate(([i, t]) => {
    const { sim } = window.rgeofieldDemo;
    const [lon, lat] = window.__positionAt(sim.agents[i], t);
    return [lat, lon];
  }, [index, ms]);

/** Runs `fn(layer, arg)` in the page and waits until the layer is settled; returns the redraw events. */
async function change(page, fn, arg) {
  await page.evaluate(() => {
    window.__redraws = [];
    window.__record ??= (e) => window.__redraws.push({ tiles: e.tiles, boxes: e.bounds.length });
    window.rgeofieldDemo.layer.off("redraw", window.__record).on("redraw", window.__record);
  });
  const result = await page.evaluate(`(${fn})(window.rgeofieldDemo.layer, ${JSON.stringify(arg ?? null)})`);
  await settled(page);
  return { result, redraws: await page.evaluate(() => window.__redraws) };
}

describe("live units", () => {
  test("the demo page shows the simulated agents where they are", async () => {
    const { page } = session;
    // The simulation's positionAt, for the tests (the page's module, imported by URL).
    await page.evaluate(async () => {
      window.__positionAt = (await import("/app/agents.js")).positionAt;
    });
    const state = await page.evaluate(() => {
      const { layer, sim, time } = window.rgeofieldDemo;
      return { agents: sim.agents.length, live: layer.getField().liveIds, held: [...layer.getLive().keys()], running: sim.running, now: sim.now, at: layer.getAt(), instant: time.instant };
    });
    assert.equal(state.agents, 5);
    assert.deepEqual(state.live, ["agent-1", "agent-2", "agent-3", "agent-4", "agent-5"]);
    assert.deepEqual(state.held, state.live);
    assert.equal(state.running, false, "the clock stands still until Play");
    assert.equal(state.now, T0);
    assert.deepEqual(state.at, { time: T0 });
    for (let i = 0; i < state.agents; i++) await assertRed(page, await agentAt(page, i, T0), `agent ${i + 1} at its first position`);
    assert.match(await page.textContent("#agents-note"), /^5 simulated agents, 5 reporting; clock stopped/);
  });

  test("after an update an agent is drawn at its new position and its old one is cleared", async () => {
    const { page } = session;
    const t = T0 + 60000; // 10–15 m/s on loops of 300–500 m: every agent is 600–900 m further on
    const before = await agentAt(page, 0, T0);
    const afterwards = await agentAt(page, 0, t);
    const { redraws } = await change(page, (layer, ms) => {
      window.rgeofieldDemo.time.setInstant(ms);
      window.rgeofieldDemo.sim.advanceTo(ms);
    }, t);
    assert.ok(redraws.some((r) => r.tiles > 0), JSON.stringify(redraws));
    await assertRed(page, afterwards, "agent 1 a minute later");
    await assertGreen(page, before, "where agent 1 was a minute ago");
    // Moved by hand somewhere else (not where its track predicted): drawn there, cleared on its track.
    const elsewhere = [afterwards[0] + 0.006, afterwards[1]];
    await change(page, (layer, [lat, lon]) => layer.upsert("agent-1", { type: "Feature", properties: { name: "Live Alpha" }, geometry: { type: "Point", coordinates: [lon, lat], repulsion: [[14400, 0], [0, 14400]] } }), elsewhere);
    await assertRed(page, elsewhere, "agent 1 moved by hand");
    await assertGreen(page, afterwards, "agent 1's reported position, after the move");
  });

  test("an upsert re-draws only the tiles it touches, not every tile on screen", async () => {
    const { page } = session;
    const zoom = await page.evaluate(() => window.rgeofieldDemo.map.getZoom());
    const tile = tileCentre(zoom, [40.48, -86.96]); // clear of the agents and the filed tracks at 14:01
    await assertGreen(page, tile.centre, "the tile's centre before");
    const onScreen = await page.evaluate(() => Object.keys(window.rgeofieldDemo.layer._tiles).length);
    const drawnBefore = await page.evaluate(() => window.rgeofieldDemo.layer.drawnTiles);
    const { result, redraws } = await change(page, (layer, c) => layer.upsert("probe", { type: "Feature", properties: { name: "probe" }, geometry: { type: "Point", coordinates: [c[1], c[0]], repulsion: [[14400, 0], [0, 14400]] } }), tile.centre);
    assert.equal(result.bounds.length, 1, "one box for one point");
    assert.ok(onScreen >= 12, `${onScreen} tiles on screen`);
    assert.deepEqual(redraws, [{ tiles: 1, boxes: 1 }]);
    assert.equal(await page.evaluate(() => window.rgeofieldDemo.layer.drawnTiles), drawnBefore + 1, "one tile drawn in all");
    await assertRed(page, tile.centre, "the new unit");
  });

  test("many upserts at once: one rebuild of the snapshot, the union of their tiles drawn once", async () => {
    const { page } = session;
    const zoom = await page.evaluate(() => window.rgeofieldDemo.map.getZoom());
    const a = tileCentre(zoom, [40.48, -86.96]);
    const b = tileCentre(zoom, [40.48, -86.98]); // the tile to the west
    const { redraws } = await change(page, (layer, [p, q]) => {
      window.__shown = 0;
      layer.once("shownchange", () => window.__shown++);
      for (let k = 0; k < 20; k++) {
        const [lat, lon] = k % 2 ? p : q;
        layer.upsert(`burst-${k}`, { type: "Feature", geometry: { type: "Point", coordinates: [lon + 0.0005 * (k >> 1), lat], repulsion: [[400, 0], [0, 400]] } });
      }
    }, [a.centre, b.centre]);
    // One batch; its boxes are the upserts' rounded outwards to 1/1024°, each once (live-batch.js):
    // units a few metres apart share theirs.
    assert.equal(redraws.length, 1, `one batch: ${JSON.stringify(redraws)}`);
    assert.equal(redraws[0].tiles, 2);
    assert.ok(redraws[0].boxes >= 2 && redraws[0].boxes <= 20, `${redraws[0].boxes} boxes for 20 upserts over two tiles`);
    assert.equal(await page.evaluate(() => window.__shown), 1, "the snapshot was rebuilt once");
    await assertRed(page, a.centre, "a burst unit");
    await assertRed(page, b.centre, "another burst unit");
  });

  test("remove and expire clear the unit", async () => {
    const { page } = session;
    const zoom = await page.evaluate(() => window.rgeofieldDemo.map.getZoom());
    const { centre } = tileCentre(zoom, [40.48, -86.96]);
    const removed = await change(page, (layer) => {
      const first = layer.removeUnit("probe");
      for (let k = 0; k < 20; k++) layer.removeUnit(`burst-${k}`);
      return { first, again: layer.removeUnit("probe"), ids: layer.getField().liveIds };
    });
    assert.equal(removed.result.first.bounds.length, 1);
    assert.equal(removed.result.again, null, "not held any more");
    assert.ok(!removed.result.ids.includes("probe"));
    assert.equal(removed.redraws.length, 1, JSON.stringify(removed.redraws));
    await assertGreen(page, centre, "after remove");

    const at = await page.evaluate(() => window.rgeofieldDemo.layer.getAt().time);
    await change(page, (layer, [c, ms]) => layer.upsert("short", { type: "Feature", geometry: { type: "Point", coordinates: [c[1], c[0]], repulsion: [[14400, 0], [0, 14400]] } }, { expires: ms + 10000 }), [centre, at]);
    await assertRed(page, centre, "before it expires");
    const expired = await change(page, (layer, ms) => {
      const r = layer.expire(ms);
      return { ids: r.ids, boxes: r.bounds.length, held: layer.getLive().has("short") };
    }, at + 20000);
    assert.deepEqual(expired.result, { ids: ["short"], boxes: 1, held: false });
    await assertGreen(page, centre, "after expire");
  });

  test("a bad feature throws with a clear message and leaves the layer as it was", async () => {
    const { page } = session;
    const t = await page.evaluate(() => window.rgeofieldDemo.layer.getAt().time);
    const agent = await agentAt(page, 1, t);
    const before = await page.evaluate(() => ({ ids: window.rgeofieldDemo.layer.getField().liveIds, units: window.rgeofieldDemo.layer.getField().unitCount }));
    const { result, redraws } = await change(page, (layer) => {
      const attempt = (f) => {
        try {
          f();
          return "no error";
        } catch (e) {
          return `${e instanceof Error}: ${e.message}`;
        }
      };
      return [
        attempt(() => layer.upsert("agent-2", { type: "Feature", geometry: { type: "Point", coordinates: [-86.9] } })),
        attempt(() => layer.upsert("agent-2", "{ not json")),
        attempt(() => layer.upsert("agent-2", { type: "Feature", geometry: { type: "Point", coordinates: [-86.9, 40.4] } }, { expire: 1 })),
        attempt(() => layer.upsert("fresh", { type: "Feature", properties: { times: ["2026-06-01T14:00:00Z"] }, geometry: { type: "LineString", coordinates: [[-86.9, 40.4], [-86.8, 40.4]] } })),
      ];
    });
    assert.match(result[0], /^true: upsert\["agent-2"\]\.geometry\.coordinates: a position has 2 or 3 numbers/);
    assert.match(result[1], /^true: upsert\["agent-2"\]: the feature is not JSON/);
    assert.match(result[2], /^true: unknown upsert option "expire"; expected one of expires$/);
    assert.match(result[3], /^true: upsert\["fresh"\]\.properties\.times: 1 times for 2 vertices/);
    assert.deepEqual(redraws, [], "nothing re-drawn");
    const afterwards = await page.evaluate(() => ({ ids: window.rgeofieldDemo.layer.getField().liveIds, units: window.rgeofieldDemo.layer.getField().unitCount }));
    assert.deepEqual(afterwards, before);
    await assertRed(page, agent, "agent 2 is still where it was");
  });

  test("upserts reach world copies: a unit east of 180° is drawn and cleared there", async () => {
    const { page } = session;
    await page.evaluate(() => window.rgeofieldDemo.map.setView([0, 179.99], 14, { animate: false }));
    await settled(page);
    const copy = [0, 180.004]; // on screen east of the antimeridian: the unit is at -179.996
    await assertGreen(page, copy, "before");
    const { redraws } = await change(page, (layer) => layer.upsert("dateline", { type: "Feature", geometry: { type: "Point", coordinates: [-179.996, 0], repulsion: [[14400, 0], [0, 14400]] } }));
    assert.ok(redraws.length === 1 && redraws[0].tiles >= 1, JSON.stringify(redraws));
    await assertRed(page, copy, "the unit, in the world copy east of 180°");
    await change(page, (layer) => layer.removeUnit("dateline"));
    await assertGreen(page, copy, "after remove");
    await page.evaluate(() => {
      const { lat, lon, zoom } = window.rgeofieldDemo.settings.view;
      window.rgeofieldDemo.map.setView([lat, lon], zoom, { animate: false });
    });
    await settled(page);
    await assertRed(page, await agentAt(page, 1, T0 + 60000), "back home: agent 2, applied again to the fields loaded meanwhile");
  });

  test("moving the time shown re-draws only where a predicted track switches to its next vertex", async () => {
    const { page } = session;
    const t = T0 + 60000; // the agents reported here; the filed tracks next switch at 14:01:10
    assert.equal(await page.evaluate(() => window.rgeofieldDemo.layer.getAt().time), t);
    const onScreen = await page.evaluate(() => Object.keys(window.rgeofieldDemo.layer._tiles).length);
    const { redraws } = await change(page, (layer, ms) => layer.setAt({ time: ms }), t + 8000);
    assert.equal(redraws.length, 1, JSON.stringify(redraws));
    assert.ok(redraws[0].tiles >= 1 && redraws[0].tiles < onScreen, `${redraws[0].tiles} of ${onScreen} tiles re-drawn`);
    for (const i of [1, 2, 3, 4]) await assertRed(page, await agentAt(page, i, t + 10000), `agent ${i + 1} at its next predicted position`);
    await change(page, (layer, ms) => layer.setAt({ time: ms }), t);
  });

  test("the route panel plans and checks in the live field, at the time shown, departing then", async () => {
    const { page } = session;
    const meet = T0 + 60000; // agent 1 (Live Alpha) reported a track from here (advanceTo above)
    await change(page, (layer, ms) => window.rgeofieldDemo.sim.advanceTo(ms), meet);
    const [lat, lon] = await agentAt(page, 0, meet);
    const d = 450 / 111320; // 450 m either side, north–south through the agent
    const route = [[lon, lat - d], [lon, lat + d]];
    // 10 m/s, the default (filling the field would start a re-check 300 ms later, racing the
    // requests below).
    assert.equal(await page.inputValue("#route-speed"), "10");
    await change(page, (layer, ms) => window.rgeofieldDemo.time.setInstant(ms), meet - 45000); // there at `meet`
    await page.evaluate((r) => window.rgeofieldDemo.route.check(r), route);
    const meets = await routeDone(page);
    assert.equal(meets.state, "ready", meets.message);
    assert.equal(await page.textContent('#route-results b[data-key="compliant"]'), "no");
    assert.ok(meets.violations.some((v) => v.includes("Live Alpha")), JSON.stringify(meets.violations));
    assert.match(await page.textContent("#route-when"), /^departing 2026-06-01T14:00:15Z at 10 m\/s, all altitudes$/);

    await page.fill("#route-start", `${route[0][1]},${route[0][0]}`);
    await page.fill("#route-goal", `${route[1][1]},${route[1][0]}`);
    await page.click("#route-plan");
    const plan = await routeDone(page);
    assert.equal(plan.state, "ready", plan.message);
    assert.equal(plan.planned, 1);
    const planned = await page.evaluate(() => window.rgeofieldDemo.route.shown.report);
    assert.equal(planned.compliant, true);
    assert.ok(planned.maxValue < 1, `the planned route's max Ω: ${planned.maxValue}`);

    // The agent gone (removed on the page): the worker hears of it with the next request.
    await change(page, (layer) => layer.removeUnit("agent-1"));
    await page.evaluate((r) => window.rgeofieldDemo.route.check(r), route);
    const gone = await routeDone(page);
    assert.equal(gone.state, "ready", gone.message);
    assert.deepEqual(gone.violations, []);
    assert.equal(await page.textContent('#route-results b[data-key="compliant"]'), "yes");
  });

  test("no console error and no Content-Security-Policy violation", async () => {
    assert.deepEqual(session.problems, []);
    assert.deepEqual(await session.page.evaluate(() => window.__violations), []);
  });
});
