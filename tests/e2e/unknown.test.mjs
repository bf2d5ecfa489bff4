// Unknown is never free, end to end in headless Chromium: with the LAR backend down at start-up
// only the plain file loads, and every area whose restrictions did not arrive is drawn hatched
// grey — no restricted area of the bundled data (nor anything else there) looks green on screen;
// the legend says what the hatch means, the status and the banner name the source that failed,
// and the banner does not claim a last field that never was. Data not arrived yet (a pan to a new
// area while the backend is slow) is hatched too, until it arrives.
import assert from "node:assert/strict";
import { describe, test } from "node:test";
import { HOSPITAL, looksGreen, openPage, planFreeRoute, screenPoint, serverAndBrowser, setFault, settled, shownPixels } from "./page.mjs";

const env = serverAndBrowser({ server: { faults: true } });

/**
 * Points every 16 px over the visible map (not under the banner, the panel, a control or the
 * value readout on the map), each with its viewport position and Ω there in the field the page holds.
 */
const mapPoints = (page) =>
  page.evaluate(() => {
    const { map, layer } = window.rgeofieldDemo;
    const box = map.getContainer().getBoundingClientRect();
    const probe = document.getElementById("probe").getBoundingClientRect(); // (pointer-events: none, so not elementFromPoint's)
    const underProbe = (x, y) => x >= probe.left && x <= probe.right && y >= probe.top && y <= probe.bottom;
    const out = [];
    for (let y = box.top + 8; y < box.bottom; y += 16) {
      for (let x = box.left + 8; x < box.right; x += 16) {
        const el = document.elementFromPoint(x, y);
        if (!el?.closest("#map") || el.closest(".leaflet-control-container") || underProbe(x, y)) continue;
        const at = map.containerPointToLatLng([x - box.left, y - box.top]);
        out.push({ x, y, lat: at.lat, lon: at.lng, value: layer.valueAt(at) });
      }
    }
    return out;
  });

/**
 * Those of `points` nothing covers now: the readout on the map (it grows with what it says) and a
 * zone's tooltip (both out of elementFromPoint's reach: pointer-events none).
 */
const uncovered = (page, points) =>
  page.evaluate((points) => {
    const boxes = [...document.querySelectorAll("#probe, .leaflet-tooltip")].map((el) => el.getBoundingClientRect());
    const covered = (x, y) => boxes.some((b) => x >= b.left && x <= b.right && y >= b.top && y <= b.bottom);
    return points.filter(({ x, y }) => {
      const el = document.elementFromPoint(x, y);
      return el?.closest("#map") && !el.closest(".leaflet-control-container") && !covered(x, y);
    });
  }, points);

const texts = (page) =>
  page.evaluate(() => ({
    banner: document.getElementById("banner").hidden ? null : document.getElementById("banner-text").textContent,
    status: document.getElementById("status").textContent,
    state: document.getElementById("status").dataset.state,
    legend: document.getElementById("legend").textContent.replace(/\s+/g, " "),
  }));

const SERVER = /the restrictions server \(127\.0\.0\.1:\d+\)/;

describe("the backend down at start-up", () => {
  let restricted; // the points where the bundled data restricts (Ω ≥ 0.5 with the backend up)
  let free;

  test("with the backend up, the same view has restricted (not green) and free (green) points", async () => {
    const s = await openPage(env.chrome, env.dev, "?tiles=none");
    try {
      const points = await mapPoints(s.page);
      restricted = points.filter((p) => p.value >= 0.5);
      free = points.filter((p) => p.value < 0.01);
      assert.ok(restricted.length >= 20 && free.length >= 100, `${restricted.length} restricted, ${free.length} free points`);
      // The check below can tell: free airspace is green on screen, restricted is not.
      const shownFree = await shownPixels(s.page, free);
      assert.ok(shownFree.every(looksGreen), "free points are green with the backend up");
      const shownRestricted = await shownPixels(s.page, restricted);
      assert.ok(shownRestricted.filter(looksGreen).length === 0, "restricted points are not green");
      assert.equal(await s.page.evaluate(() => window.rgeofieldDemo.unknown.unknownCells), 0, "nothing unknown");
    } finally {
      await s.close();
    }
  });

  test("no restricted area is drawn green; the whole view is hatched unknown; the page says so", async () => {
    await setFault(env.dev, "drop");
    const s = await openPage(env.chrome, env.dev, "?tiles=none");
    try {
      const { page } = s;
      const said = await texts(page);
      // Only the plain file loaded: the hospitals are not in the field …
      assert.ok(await page.evaluate(() => window.rgeofieldDemo.layer.getField().units.every((u) => u.collection === "TEMPORARY")));
      // … and not one of their pixels (nor of anything else on the map) looks green.
      const shown = await shownPixels(page, restricted);
      const green = restricted.filter((_, i) => looksGreen(shown[i]));
      assert.deepEqual(green.slice(0, 5), [], `${green.length} of ${restricted.length} restricted points drawn green`);
      const shownFree = await shownPixels(page, free);
      assert.equal(shownFree.filter(looksGreen).length, 0, "nothing where the data is missing looks free");
      // The hatch: neutral grey (no ramp's colour).
      const grey = shownFree.filter(([r, g, b]) => Math.max(r, g, b) - Math.min(r, g, b) <= 40);
      assert.ok(grey.length >= 0.9 * shownFree.length, `${grey.length} of ${shownFree.length} grey`);
      assert.ok((await page.evaluate(() => window.rgeofieldDemo.unknown.unknownCells)) > 0);

      assert.match(said.legend, /Hatched grey: restrictions unknown \(their data failed to load or has not arrived yet\), never free/);
      assert.doesNotMatch(said.legend, /0 free/);
      assert.equal(said.state, "error");
      assert.match(said.status, new RegExp(`^Restrictions from ${SERVER.source} could not be loaded: the hatched grey areas are unknown, not free`));
      assert.match(said.banner, new RegExp(`^Loading restrictions from ${SERVER.source} failed: the server cannot be reached`));
      assert.match(said.banner, new RegExp(`Nothing has arrived from ${SERVER.source}: where its restrictions are missing the map is hatched grey \\(unknown\\), not free\\.`));
      assert.doesNotMatch(said.banner, /keeps the last field/, "there never was one");
      assert.match(await page.textContent("#data-missing"), new RegExp(`^Not loaded here: ${SERVER.source}\\. Its restrictions are unknown \\(hatched on the map\\), not absent\\.$`));

      // Under the cursor: what is unknown there, and why.
      const at = await screenPoint(page, HOSPITAL);
      await page.mouse.move(at.x, at.y);
      await page.waitForFunction(() => document.querySelector("#probe-units li.rgeofield-readout-unknown"));
      assert.match(await page.textContent("#probe-value"), /^Ω = [\d.]+ from the restrictions loaded; the others are unknown here at /);
      assert.match(await page.textContent("#probe-units li.rgeofield-readout-unknown"), new RegExp(`^Restrictions unknown here: nothing from ${SERVER.source} \\(.*cannot reach the server`));

      // A plan there is compliant only for what is known: the verdict says so.
      const planned = await planFreeRoute(page);
      assert.equal(planned.state, "ready", planned.message);
      assert.match(planned.results.compliant, new RegExp(`^yes for the restrictions loaded, but unknown where the route crosses hatched areas \\(nothing from ${SERVER.source}\\)$`));
      const panes = await page.evaluate(() => {
        const z = (el) => Number(getComputedStyle(el.closest(".leaflet-pane")).zIndex);
        return { route: z(document.querySelector("path.route-plan")), hatch: z(document.querySelector("canvas.rgeofield-unknown")), field: z(document.querySelector(".rgeofield-layer")) };
      });
      assert.ok(panes.field < panes.hatch && panes.hatch < panes.route, `the hatch over the field, the route over the hatch: ${JSON.stringify(panes)}`);
      await page.click("#route-clear"); // (its line would cover points below)

      // The backend comes back: Retry loads it, the hatch goes, the hospital is drawn (in the
      // first view: the plan may have brought the map to the route).
      await page.evaluate(() => window.rgeofieldDemo.map.setView([40.43, -86.9], 13, { animate: false }));
      await settled(page);
      await setFault(env.dev, "none");
      // (Retry, unless a load of the map's own got there first.)
      await page.evaluate(() => document.getElementById("banner").hidden || document.getElementById("banner-retry").click());
      await page.waitForFunction(() => window.rgeofieldDemo.layer.getField().units.some((u) => u.collection === "HOSPITALS"), null, { timeout: 15000 });
      await settled(page);
      assert.equal(await page.evaluate(() => window.rgeofieldDemo.unknown.unknownCells), 0);
      const freeNow = await uncovered(page, free);
      assert.ok(freeNow.length >= 0.8 * free.length, `${freeNow.length} of ${free.length} free points in sight`);
      const shownNow = await shownPixels(page, freeNow);
      const notGreen = freeNow.map((p, i) => ({ x: p.x, y: p.y, rgb: shownNow[i].slice(0, 3) })).filter((p) => !looksGreen(p.rgb));
      assert.deepEqual(notGreen.slice(0, 5), [], `free again once known: ${notGreen.length} of ${freeNow.length} not green`);
      assert.equal((await texts(page)).banner, null);
      assert.equal(await page.isVisible("#data-missing"), false);
      assert.equal((await planFreeRoute(page)).results.compliant, "yes", "known: a plain yes");
      assert.deepEqual(s.problems.filter((p) => !/^console: Failed to load resource: net::ERR_EMPTY_RESPONSE/.test(p)), []);
    } finally {
      await s.close();
    }
  });
});

describe("data not arrived yet", () => {
  test("a pan to a new area while the backend is slow: hatched until its answer arrives", async () => {
    const s = await openPage(env.chrome, env.dev, "?tiles=none");
    try {
      const { page } = s;
      await setFault(env.dev, "slow", "&delay=6000&count=1"); // (within the page's 10 s timeout)
      // Far north of everything cached: the old field (nothing there) would draw it all green.
      await page.evaluate(() => window.rgeofieldDemo.map.setView([41.2, -86.9], 13, { animate: false }));
      await page.waitForFunction(() => document.getElementById("status").dataset.state === "loading", null, { timeout: 5000, polling: 20 });
      assert.ok((await page.evaluate(() => window.rgeofieldDemo.unknown.unknownCells)) > 0);
      const points = await mapPoints(page);
      const waiting = await shownPixels(page, points);
      assert.equal(await page.getAttribute("#status", "data-state"), "loading", "(the screen was read while loading)");
      assert.equal(waiting.filter(looksGreen).length, 0, "nothing looks free while its data is on the way");
      await settled(page);
      assert.equal(await page.evaluate(() => window.rgeofieldDemo.unknown.unknownCells), 0, "known once it arrived");
      const arrived = await shownPixels(page, points.filter((p) => p.value < 0.01));
      assert.ok(arrived.length > 100 && arrived.every(looksGreen), "the free farmland is green once known");
      assert.deepEqual(s.problems, []);
    } finally {
      await s.close();
    }
  });
});

test("paintUnknown's pattern is the hatch of stripes x + y = k·spacing over the grey, clipped to the path, on a clear or a drawn canvas", async () => {
  const s = await openPage(env.chrome, env.dev, "?tiles=none&backend=none&data=none", { settle: false });
  try {
    const result = await s.page.evaluate(async () => {
      const { paintUnknown, UNKNOWN_HATCH } = await import("/pkg/controls.js");
      const [w, h] = [230, 170];
      const { spacing, width } = UNKNOWN_HATCH;
      // Runs of 10-px cells, as app/unknown.js makes them, with a hole.
      const rects = [[0, 0, 230, 40], [20, 40, 60, 90], [140, 40, 90, 130]];
      const area = new Path2D();
      for (const r of rects) area.rect(...r);
      const inArea = (x, y) => rects.some(([x0, y0, rw, rh]) => x >= x0 && x < x0 + rw && y >= y0 && y < y0 + rh);
      /** The hatch the long way: the grey, then every stripe clipped to the path. */
      const reference = (ctx) => {
        ctx.save();
        ctx.fillStyle = UNKNOWN_HATCH.fill;
        ctx.fill(area);
        ctx.clip(area);
        ctx.strokeStyle = UNKNOWN_HATCH.stripe;
        ctx.lineWidth = width;
        ctx.beginPath();
        for (let x = -h; x < w; x += spacing) {
          ctx.moveTo(x, h);
          ctx.lineTo(x + h, 0);
        }
        ctx.stroke();
        ctx.restore();
      };
      const compare = (under) => {
        const pixels = (paint) => {
          const ctx = Object.assign(document.createElement("canvas"), { width: w, height: h }).getContext("2d");
          under(ctx);
          paint(ctx);
          return ctx.getImageData(0, 0, w, h).data;
        };
        const [a, b] = [pixels(reference), pixels((ctx) => paintUnknown(ctx, w, h, area))];
        // Pixels wholly inside a stripe (its centre within width / 2 − √½ of a line x + y = k·spacing)
        // or wholly outside every stripe must match the long way's; anti-aliased ones lie between.
        const kindOf = (x, y) => {
          const v = (x + y + 1) % spacing;
          const d = Math.min(v, spacing - v) / Math.SQRT2;
          return !inArea(x, y) ? "hole" : d <= width / 2 - Math.SQRT1_2 ? "inside" : d >= width / 2 + Math.SQRT1_2 ? "outside" : "edge";
        };
        const at = (data, x, y) => [...data.slice(4 * (y * w + x), 4 * (y * w + x) + 4)];
        // The long way's grey and stripe (pixel 5, 0 lies between two stripes, 4, 5 on one).
        const [grey, stripe] = [at(a, 5, 0), at(a, 4, 5)];
        const count = { inside: 0, outside: 0, edge: 0, hole: 0 };
        const wrong = [];
        for (let y = 0; y < h; y++) {
          for (let x = 0; x < w; x++) {
            const kind = kindOf(x, y);
            count[kind]++;
            const [long, pattern] = [at(a, x, y), at(b, x, y)];
            const ok = kind === "edge"
              ? pattern.every((v, c) => v >= Math.min(grey[c], stripe[c]) - 2 && v <= Math.max(grey[c], stripe[c]) + 2)
              : pattern.every((v, c) => Math.abs(v - long[c]) <= 2);
            if (!ok && wrong.length < 5) wrong.push({ x, y, kind, long, pattern });
          }
        }
        return { count, wrong, grey, stripe };
      };
      return {
        clear: compare(() => {}),
        drawn: compare((ctx) => {
          ctx.fillStyle = "rgb(0, 128, 0)";
          ctx.fillRect(0, 0, w, h);
        }),
      };
    });
    for (const [under, r] of Object.entries(result)) {
      assert.deepEqual(r.wrong, [], `${under} canvas: pixels of the pattern unlike the stripes drawn one by one`);
      assert.ok(r.count.inside > 1000 && r.count.outside > 5000 && r.count.hole > 5000, `${under} canvas: ${JSON.stringify(r.count)}`);
      assert.ok(r.grey.some((v, c) => Math.abs(v - r.stripe[c]) > 40), `${under} canvas: the stripes stand out from the grey (${r.grey}, ${r.stripe})`);
    }
  } finally {
    await s.close();
  }
});

test("a source that meets nothing near the view hatches every cell at once, as the test of each cell does", async () => {
  const s = await openPage(env.chrome, env.dev, "?tiles=none&backend=none", { settle: false });
  try {
    await s.page.waitForFunction(() => window.rgeofieldDemo?.map);
    const result = await s.page.evaluate(async () => {
      const { UnknownAreas } = await import("/app/unknown.js");
      const { LarBackend } = await import("/pkg/sources.js");
      const { map } = window.rgeofieldDemo;
      const c = map.getCenter();
      /** The cells an UnknownAreas of `sources` hatches, and its canvas's pixels. */
      const drawn = (sources) => {
        const u = new UnknownAreas(map, sources);
        const { width, height } = u.canvas;
        const pixels = u.canvas.getContext("2d").getImageData(0, 0, width, height).data;
        u.canvas.remove();
        let sum = 0;
        for (let i = 3; i < pixels.length; i += 4) sum += pixels[i];
        return { cells: u.unknownCells, alpha: sum };
      };
      const far = new LarBackend("http://127.0.0.1:1/");
      far._cache.push({ circle: { lat: c.lat + 5, lon: c.lng, radius: 1000 }, text: "{}" });
      const half = new LarBackend("http://127.0.0.1:1/");
      half._cache.push({ circle: { lat: c.lat, lon: c.lng + 0.02, radius: 2000 }, text: "{}" });
      const asked = { each: 0, meets: 0 };
      return {
        eachCell: drawn([{ has: () => (asked.each++, false) }]),
        meetsNothing: drawn([{ has: () => (asked.meets++, false), meets: () => false }]),
        asked,
        far: { meets: far.meets({ lat: c.lat, lon: c.lng, radius: 5000 }), ...drawn([far]) },
        half: { meets: half.meets({ lat: c.lat, lon: c.lng, radius: 5000 }), ...drawn([half]) },
      };
    });
    assert.ok(result.eachCell.cells > 10000, JSON.stringify(result));
    assert.deepEqual(result.meetsNothing, result.eachCell, "the shortcut hatches the cells the test of each cell does");
    assert.equal(result.asked.meets, 1, "meeting nothing, only the whole view is asked about");
    assert.equal(result.asked.each, result.eachCell.cells + 1, "without meets, every cell is asked about");
    assert.equal(result.far.meets, false);
    assert.deepEqual({ cells: result.far.cells, alpha: result.far.alpha }, result.eachCell, "a backend holding only an area far away: every cell unknown");
    assert.equal(result.half.meets, true);
    assert.ok(result.half.cells > 0 && result.half.cells < result.eachCell.cells, `a backend holding part of the view: ${result.half.cells} of ${result.eachCell.cells} cells unknown`);
  } finally {
    await s.close();
  }
});
