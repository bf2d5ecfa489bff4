// Helpers of the browser tests that drive the demo page (map, faults, CSP, long sessions): open it,
// wait until it is settled, read the overlay's pixels, the field's units, the Data section's
// accounting and the Route panel's state, and set the dev server's fault switch.
import assert from "node:assert/strict";
import { join } from "node:path";
import { after, before } from "node:test";
import { launchBrowser, ROOT, startDevServer } from "./browser.mjs";

/** Points of the bundled dataset (www/data/lafayette.rgeojson) and one far from everything. */
export const HOSPITAL = [40.4272, -86.8807]; // Franciscan Health Lafayette Central, HOSPITALS, 400 m kernel
export const RUNWAY = [40.41185, -86.94]; // KLAF runway 10/28, AVIATIONFACILITIES
export const FAR = [40.47, -86.975]; // farmland north-west of West Lafayette
export const HOSPITAL_COUNT = 6;

/** A short route in the farmland near FAR (nothing restricted there): quick to plan. */
export const FREE_START = "40.468,-86.985";
export const FREE_GOAL = "40.474,-86.968";

/** Sets the dev server's fault switch (`dev` from startDevServer({ faults: true })). */
export async function setFault(dev, mode, extra = "") {
  const response = await fetch(`${dev.url}__fault?mode=${mode}${extra}`, { method: "POST" });
  assert.equal(response.status, 200, await response.text());
}

/**
 * Opens the page at `dev.url + query` in a new browser context; collects console errors, page
 * errors and the URLs requested. Options: deviceScaleFactor, route ([url, handler] for
 * page.route) or routes (a list of them), context (more newContext options), init (a function
 * run before the page's own scripts, as page.addInitScript), settle (default true: wait until
 * settled).
 */
export async function openPage(chrome, dev, query, { deviceScaleFactor = 1, route, routes = [], context: more = {}, init, settle = true } = {}) {
  const context = await chrome.browser.newContext({ viewport: { width: 1280, height: 800 }, deviceScaleFactor, ...more });
  const page = await context.newPage();
  const problems = [];
  const requests = [];
  page.on("console", (m) => m.type() === "error" && problems.push(`console: ${m.text()} (${m.location().url})`));
  page.on("pageerror", (e) => problems.push(`page error: ${e.message}`));
  page.on("request", (r) => requests.push(r.url()));
  if (init) await page.addInitScript(init);
  for (const r of route ? [route, ...routes] : routes) await page.route(...r);
  await page.goto(`${dev.url}${query}`);
  if (settle) await settled(page);
  return { page, problems, requests, close: () => context.close() };
}

/** Waits until nothing is loading, every tile on screen is drawn and the outlines are on the map. */
export async function settled(page, timeout = 20000) {
  await page.waitForFunction(
    () => {
      const d = window.rgeofieldDemo;
      return d && d.layer.getField() && !d.loader.busy && !d.layer.isLoading() && !d.layer.isDrawing() && !d.outlines?.busy &&
        document.getElementById("status").dataset.state !== "loading";
    },
    null,
    { timeout, polling: 50 },
  );
}

/** [r, g, b, a] of the overlay at [lat, lon], read from the tile canvas under it (device pixels). */
export function pixelAt(page, latlon) {
  return page.evaluate(([lat, lon]) => {
    const { map } = window.rgeofieldDemo;
    const p = map.latLngToContainerPoint([lat, lon]);
    const box = map.getContainer().getBoundingClientRect();
    const [x, y] = [box.left + p.x, box.top + p.y];
    for (const canvas of document.querySelectorAll(".rgeofield-layer canvas")) {
      const r = canvas.getBoundingClientRect();
      if (x >= r.left && x < r.right && y >= r.top && y < r.bottom) {
        const px = Math.floor(((x - r.left) * canvas.width) / r.width);
        const py = Math.floor(((y - r.top) * canvas.height) / r.height);
        // Through a copy: a tile showing a worker's bitmap has no "2d" context.
        const copy = Object.assign(document.createElement("canvas"), { width: 1, height: 1 }).getContext("2d");
        copy.drawImage(canvas, px, py, 1, 1, 0, 0, 1, 1);
        return [...copy.getImageData(0, 0, 1, 1).data];
      }
    }
    return null;
  }, latlon);
}

/** The viewport position of [lat, lon] (for the mouse). */
export function screenPoint(page, latlon) {
  return page.evaluate(([lat, lon]) => {
    const { map } = window.rgeofieldDemo;
    const p = map.latLngToContainerPoint([lat, lon]);
    const box = map.getContainer().getBoundingClientRect();
    return { x: box.left + p.x, y: box.top + p.y };
  }, latlon);
}

/**
 * What the user sees at viewport points [{ x, y }]: [r, g, b, a] of a screenshot of the page (every
 * layer composited: the overlay, the unknown areas' hatch, the outlines), read back on a canvas in
 * the page itself.
 */
export async function shownPixels(page, points) {
  const png = (await page.screenshot()).toString("base64");
  return page.evaluate(async ([data, points]) => {
    const image = new Image();
    image.src = `data:image/png;base64,${data}`;
    await image.decode();
    const canvas = document.createElement("canvas");
    Object.assign(canvas, { width: image.width, height: image.height });
    const ctx = canvas.getContext("2d");
    ctx.drawImage(image, 0, 0);
    return points.map(({ x, y }) => [...ctx.getImageData(Math.round(x), Math.round(y), 1, 1).data]);
  }, [png, points]);
}

/** A colour the eye calls green: green well above red and blue (the prototype ramp's Ω = 0). */
export const looksGreen = ([r, g, b]) => g >= r + 40 && g >= b + 40;

const reddish = ([r, g, , a]) => r >= 200 && g <= 60 && a >= 200;
const greenish = ([r, g, , a]) => g >= 200 && r <= 40 && a >= 140 && a <= 160;

export async function assertRed(page, latlon, what) {
  const px = await pixelAt(page, latlon);
  assert.ok(px && reddish(px), `${what}: expected red-ish, found ${JSON.stringify(px)}`);
}

export async function assertGreen(page, latlon, what) {
  const px = await pixelAt(page, latlon);
  assert.ok(px && greenish(px), `${what}: expected green-ish, found ${JSON.stringify(px)}`);
}

/** The field's unit count and its collections. */
export const unitSummary = (page) =>
  page.evaluate(() => {
    const field = window.rgeofieldDemo.layer.getField();
    return { count: field.unitCount, collections: [...new Set(field.units.map((u) => u.collection))] };
  });

/**
 * The Data section as the page shows it (#counts, the per-collection table, the reasons listed),
 * next to what the page really received (the layer's documents, parsed here: each feature once
 * per collection by the identity of format §1.11) and what the field says, per collection.
 */
export const accounting = (page) =>
  page.evaluate(() => {
    const { layer } = window.rgeofieldDemo;
    const documents = layer.getData();
    const field = layer.getField();
    // collection → { count, seen }: features received, those of a later document that an earlier
    // one holds counted once (the feature's id, else its JSON), repeats inside one document all.
    const received = new Map();
    for (const { text, collection } of documents) {
      const value = JSON.parse(text);
      const lists = value.dbs && !value.type ? Object.entries(value.dbs) : [[collection, value.features ?? [value]]];
      const mine = [];
      for (const [name, list] of lists) {
        if (!received.has(name)) received.set(name, { count: 0, seen: new Set() });
        const r = received.get(name);
        for (const f of list) {
          const key = f?.id != null ? `id:${JSON.stringify(f.id)}` : `value:${JSON.stringify(f)}`;
          if (r.seen.has(key)) continue;
          r.count++;
          mine.push([r, key]);
        }
      }
      for (const [r, key] of mine) r.seen.add(key);
    }
    /** The collection of the feature an issue's path points into. */
    const collectionOf = (path) => {
      const m = /^documents\[(\d+)\](?:\.dbs\.([^[]+)\[)?/.exec(path);
      return m ? (m[2] ?? documents[Number(m[1])]?.collection) : undefined;
    };
    const units = field.units; // each call converts them all: once
    const issues = field.issues.filter((i) => i.severity === "error"); // warnings reject nothing
    const cell = (tr, key) => tr.querySelector(`td[data-key="${key}"]`).textContent;
    const rows = [...document.querySelectorAll("#collection-counts tbody tr")].map((tr) => {
      const name = tr.dataset.collection;
      const off = tr.dataset.state === "off";
      return {
        name,
        state: tr.dataset.state,
        label: tr.querySelector("th").textContent,
        received: Number(cell(tr, "received")),
        loaded: off ? cell(tr, "loaded") : Number(cell(tr, "loaded")),
        rejected: off ? cell(tr, "rejected") : Number(cell(tr, "rejected")),
        // What the page got, and what the field reports, independently of the table.
        documentFeatures: received.get(name)?.count ?? 0,
        fieldIssues: issues.filter((i) => collectionOf(i.path) === name).length,
        fieldUnits: units.filter((u) => u.collection === name).length,
      };
    });
    return {
      counts: document.getElementById("counts").textContent,
      rows,
      issues: [...document.querySelectorAll("#issues li.error")].map((li) => li.textContent),
      unitCount: field.unitCount,
      issueCount: issues.length,
    };
  });

/**
 * Asserts that nothing is lost: every collection received is in the table; for each one switched
 * on, units loaded + features rejected = features received, and the numbers are the field's and
 * the document's; the totals line says the same; each rejected feature is listed with its reason.
 */
export function assertNothingLost(acc) {
  assert.ok(acc.rows.length > 0, "the table lists the collections");
  let received = 0;
  let off = 0;
  for (const row of acc.rows) {
    assert.equal(row.received, row.documentFeatures, `${row.name}: received is what the page got`);
    received += row.received;
    if (row.state === "off") {
      off += row.received;
      continue;
    }
    assert.equal(row.loaded + row.rejected, row.received, `${row.name}: loaded ${row.loaded} + rejected ${row.rejected} = received ${row.received}`);
    assert.equal(row.loaded, row.fieldUnits, `${row.name}: loaded = the field's units`);
    assert.equal(row.rejected, row.fieldIssues, `${row.name}: rejected = the field's issues`);
    assert.equal(row.state, row.rejected ? "rejected" : "ok", row.name);
  }
  const offText = off ? ` \\(${off} in collections switched off\\)` : "";
  const copies = "(; \\d+ more were copies of features already received \\(overlapping answers\\), loaded once)?";
  assert.match(acc.counts, new RegExp(`^${acc.unitCount} units loaded, ${acc.issueCount} rejected, of ${received} features received${offText}(; \\d+ warnings? \\(loaded, repaired\\))?${copies}$`));
  assert.equal(acc.unitCount + acc.issueCount + off, received);
  if (acc.issueCount <= 200) assert.equal(acc.issues.length, acc.issueCount, "each rejected feature is listed");
  for (const text of acc.issues) assert.match(text, /^documents\[\d+\]\.(dbs\.[^[]+\[\d+\]|features\[\d+\])[^:]*: \S/, "path: reason");
}

/** A number the page shows for reading ("640 m", "6.2 km", "1,234 km", "0.999") as a number (metres for distances). */
export function readNumber(text) {
  const m = /^(-?[\d,]*\.?\d+)(?: (m|km))?\b/.exec(text);
  return m ? Number(m[1].replace(/,/g, "")) * (m[2] === "km" ? 1000 : 1) : NaN;
}

/**
 * Runs `action` (which starts a request of the route panel, perhaps in a later task: a file is
 * read first) and resolves once that request has begun: the panel's request counter
 * (`route.generation`) passed the value it had before. A wait for a finished state alone could
 * take the last request's "ready" for this one's.
 */
export async function routeRequest(page, action, timeout = 30000) {
  const before = await page.evaluate(() => window.rgeofieldDemo.route.generation);
  await action();
  await page.waitForFunction((g) => window.rgeofieldDemo.route.generation > g, before, { timeout, polling: 10 });
}

/** Waits for the route panel to finish (ready, error or cancelled) and returns what it shows. */
export async function routeDone(page, timeout = 30000) {
  await page.waitForFunction(() => ["ready", "error", "cancelled"].includes(document.getElementById("route-status").dataset.state), null, {
    timeout,
    polling: 20,
  });
  return page.evaluate(() => ({
    state: document.getElementById("route-status").dataset.state,
    message: document.getElementById("route-status").textContent,
    planned: document.querySelectorAll("path.route-plan").length,
    violations: [...document.querySelectorAll("#route-violations li")].map((li) => li.textContent),
    results: Object.fromEntries([...document.querySelectorAll("#route-results b")].map((b) => [b.dataset.key, b.textContent])),
    stale: document.querySelector("#route-results li.route-stale")?.textContent ?? null,
    chart: !document.getElementById("route-chart").hidden,
    section: document.getElementById("route").textContent,
  }));
}

/** Plans the short FREE_START → FREE_GOAL route with the panel's buttons; returns routeDone's answer. */
export async function planFreeRoute(page) {
  await page.fill("#route-start", FREE_START);
  await page.fill("#route-goal", FREE_GOAL);
  await page.click("#route-plan"); // the panel says "busy" within the click: routeDone waits for this plan
  return routeDone(page);
}

/** Runs in the page before its own scripts: records every securitypolicyviolation event in window.__violations. */
export function recordViolations() {
  window.__violations = [];
  document.addEventListener("securitypolicyviolation", (e) => {
    window.__violations.push(`${e.effectiveDirective} blocked ${e.blockedURI || "(inline)"} at ${e.sourceFile}:${e.lineNumber}`);
  });
}

/**
 * One page for a whole test file: the dev server, the browser and the page (openPage's
 * `query` and options) are opened before its tests and closed after them. The object returned
 * gets openPage's fields ({ page, problems, requests, close }) once the page is open.
 */
export function sharedPage(query, options) {
  const shared = {};
  serverAndBrowser({
    start: async ({ chrome, dev }) => Object.assign(shared, await openPage(chrome, dev, query, options)),
    stop: () => shared.close?.(),
  });
  return shared;
}

/**
 * The dev server (`server`: its options) and Chromium (`browser`: launchBrowser's) for the tests
 * of a file or suite: started before them and closed after them. Returns { dev, chrome }, filled
 * in before the first test. `start(env)` runs once both are up (to open a shared page, say),
 * `stop()` before they close; a server with faults has them switched off first, so that no held
 * answer keeps a page from closing.
 */
export function serverAndBrowser({ server = {}, browser = {}, start, stop } = {}) {
  const env = {};
  before(async () => {
    env.dev = await startDevServer(server);
    env.chrome = await launchBrowser(browser);
    await start?.(env);
  });
  after(async () => {
    if (server.faults && env.dev) await setFault(env.dev, "none");
    await stop?.();
    await env.chrome?.close();
    await env.dev?.close();
  });
  return env;
}

/** axe-core's browser build (www/node_modules): an inline script, so its pages open with `bypassCSP`. */
const AXE = join(ROOT, "www", "node_modules", "axe-core", "axe.min.js");
/** The rules run: WCAG 2.0, 2.1 and 2.2 at levels A and AA (target size is 2.2 AA). */
const AXE_TAGS = ["wcag2a", "wcag2aa", "wcag21a", "wcag21aa", "wcag22aa"];

/**
 * Runs axe-core in the page as it is now (injected once per document); returns its violations of
 * serious or critical impact, each as "rule (impact): help — targets".
 */
export async function axeViolations(page) {
  if (!(await page.evaluate(() => "axe" in window))) await page.addScriptTag({ path: AXE });
  return page.evaluate(async (tags) => {
    const { violations } = await window.axe.run(document, { runOnly: { type: "tag", values: tags }, resultTypes: ["violations"] });
    return violations
      .filter((v) => v.impact === "serious" || v.impact === "critical")
      .map((v) => `${v.id} (${v.impact}): ${v.help} — ${v.nodes.map((n) => n.target.join(" ")).join(", ")}`);
  }, AXE_TAGS);
}

/** Presses Tab until the focused element matches `selector` (at most `max` times); returns the presses. */
export async function tabTo(page, selector, { max = 80, back = false } = {}) {
  for (let i = 1; i <= max; i++) {
    await page.keyboard.press(back ? "Shift+Tab" : "Tab");
    if (await page.evaluate((sel) => document.activeElement?.matches(sel), selector)) return i;
  }
  throw new Error(`${selector} not reached in ${max} presses of ${back ? "Shift+Tab" : "Tab"}`);
}

/** Types `text` one key press a character (keyboard.press only, as a keyboard user would). */
export async function pressKeys(page, text) {
  for (const key of text) await page.keyboard.press(key);
}
