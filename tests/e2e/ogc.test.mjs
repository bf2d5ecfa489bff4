// The OGC API – Features source (rgeofield/sources' ogcFeatures) against a real server, pygeoapi
// (scripts/setup.sh installs it into target/pygeoapi-venv), started here on a free loopback port
// with GeoJSON collections: bbox queries paged through `next` links, the page cap, cancelling, a
// missing collection; the core loading the pages' texts together; and the demo page pointed at it
// (?ogc=URL&collection=…): the field it draws is the one of the same data loaded directly, and a
// zone's properties show where it is hovered, clicked, or asked for with the keyboard.
import assert from "node:assert/strict";
import { existsSync } from "node:fs";
import { mkdtemp, readFile, rm, writeFile } from "node:fs/promises";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { after, before, describe, test } from "node:test";
import { ogcFeatures, SourceError } from "../../www/package/sources.js";
import { ROOT } from "./browser.mjs";
import { openPage, screenPoint, serverAndBrowser, settled } from "./page.mjs";
import { startPygeoapi, VENV } from "./pygeoapi.mjs";
import { failure } from "./failure.mjs";

const FIXTURES = join(ROOT, "tests/fixtures/ogc");
const LAFAYETTE = join(ROOT, "www/data/lafayette.rgeojson"); // the bundled dataset, served in the standard encoding
const PLAIN = join(FIXTURES, "plain.geojson"); // plain GeoJSON: 30 points, 4 squares, 1 far away
const ZONES = join(FIXTURES, "zones.geojson"); // two ED-318 GeoZones, 0–120 m AGL
const VIEW = { lat: 40.425, lon: -86.92, radius: 6000 }; // holds every fixture feature but the far one

let ogc;
let plain;
let work;

/**
 * The bundled dataset in the standard-GeoJSON encoding (format §1.10: RFC 7946 geometries, which
 * pygeoapi's GeoJSON provider can index), written by the core's toGeoJSON; each feature gets its
 * index as `id` (as the converter's --ids does), for the server's paging.
 */
async function standardLafayette(dir) {
  const { Field } = await import(join(ROOT, "pkg/node/index.js"));
  const field = Field.fromRGeoJSON(await readFile(LAFAYETTE, "utf8"));
  const doc = JSON.parse(field.toGeoJSON({ encoding: "standard" }));
  field.free();
  doc.features.forEach((f, i) => (f.id ??= i + 1));
  const file = join(dir, "lafayette.geojson");
  await writeFile(file, JSON.stringify(doc));
  return file;
}

before(async () => {
  assert.ok(existsSync(join(VENV, "bin/pygeoapi")), "pygeoapi is not installed: run scripts/setup.sh (step pygeoapi)");
  work = await mkdtemp(join(tmpdir(), "rgeofield-ogc-"));
  ogc = await startPygeoapi({ plain: PLAIN, zones: ZONES, lafayette: await standardLafayette(work) });
  plain = JSON.parse(await readFile(PLAIN, "utf8"));
});
after(async () => {
  await ogc?.close();
  if (work) await rm(work, { recursive: true, force: true });
});

/** A fetch that records each request's URL and Accept header. */
function recordingFetch() {
  const calls = [];
  const f = (url, init) => {
    calls.push({ url: String(url), accept: init?.headers?.accept });
    return fetch(url, init);
  };
  return Object.assign(f, { calls });
}

describe("ogcFeatures against pygeoapi", () => {
  test("bbox query of the area, paged through next links with a small limit", async () => {
    const f = recordingFetch();
    const source = ogcFeatures(ogc.url, { collection: "plain", limit: 4, fetch: f });
    const { box, pages, matched } = await source.items(VIEW);
    const [west, south, east, north] = box;
    assert.ok(west < VIEW.lon && east > VIEW.lon && south < VIEW.lat && north > VIEW.lat, `the box ${box} holds the view`);
    const ids = pages.flatMap((p) => p.features.map((x) => x.id));
    assert.equal(matched, plain.features.length - 1, "every feature but the far one matches");
    assert.deepEqual(ids.sort((a, b) => a - b), plain.features.slice(0, -1).map((x) => x.id), "each once, none missing");
    assert.equal(pages.length, Math.ceil(matched / 4));
    assert.ok(pages.every((p) => p.features.length <= 4));
    assert.equal(f.calls.length, pages.length);
    const first = new URL(f.calls[0].url);
    assert.equal(first.pathname, "/collections/plain/items");
    assert.equal(first.searchParams.get("bbox"), box.join(","));
    assert.equal(first.searchParams.get("limit"), "4");
    assert.equal(first.searchParams.get("f"), "json");
    assert.ok(f.calls.every((c) => c.accept === "application/geo+json"), "Accept: application/geo+json");
    assert.ok(f.calls.slice(1).every((c) => new URL(c.url).searchParams.has("offset")), "later pages are pygeoapi's next links");
    // The pages' texts are what the server sent (the core reads them, not a parse).
    const text = await (await fetch(f.calls[0].url, { headers: { accept: "application/geo+json" } })).text();
    const stamp = /"timeStamp":"[^"]*"/; // the one member pygeoapi writes afresh each time
    assert.match(pages[0].text, stamp);
    assert.equal(pages[0].text.replace(stamp, ""), text.replace(stamp, ""));
  });

  test("the cache answers views inside a loaded area; forget() drops it", async () => {
    const f = recordingFetch();
    const source = ogcFeatures(ogc.url, { collection: "plain", fetch: f });
    assert.equal(await source.load(VIEW), true);
    assert.equal(await source.load({ ...VIEW, radius: 1000 }), false, "inside the loaded circle");
    assert.equal(f.calls.length, 1);
    assert.deepEqual(source.documents().map((d) => d.collection), ["plain"]);
    source.forget({ ...VIEW, radius: 10 });
    assert.equal(source.has(VIEW), false);
  });

  test("past maxPages the area is refused whole (kind limit), nothing cached", async () => {
    const source = ogcFeatures(ogc.url, { collection: "plain", limit: 5, maxPages: 2 });
    const e = await failure(source.load(VIEW));
    assert.ok(e instanceof SourceError);
    assert.equal(e.kind, "limit");
    assert.match(e.message, /10 of 34 read in 2 pages; maxPages = 2, maxFeatures = 10000\); nothing of it was loaded/);
    assert.equal(source.has(VIEW), false);
    assert.deepEqual(source.documents(), []);
    const capped = ogcFeatures(ogc.url, { collection: "plain", limit: 5, maxFeatures: 12 });
    assert.equal((await failure(capped.load(VIEW))).kind, "limit", "maxFeatures too");
    assert.equal(await ogcFeatures(ogc.url, { collection: "plain", limit: 5, maxPages: 7 }).load(VIEW), true, "7 pages are enough");
  });

  test("cancelling stops the paging: the caller's AbortError, nothing cached", async () => {
    const controller = new AbortController();
    const f = recordingFetch();
    const aborting = (url, init) => {
      if (f.calls.length === 2) controller.abort();
      return f(url, init);
    };
    const source = ogcFeatures(ogc.url, { collection: "plain", limit: 3, fetch: aborting });
    const e = await failure(source.load(VIEW, { signal: controller.signal }));
    assert.equal(e.name, "AbortError");
    assert.equal(f.calls.length, 3, "no page asked after the abort");
    assert.equal(source.has(VIEW), false);
  });

  test("a collection the server does not have: an HTTP error with the server's reason", async () => {
    const e = await failure(ogcFeatures(ogc.url, { collection: "nowhere" }).load(VIEW));
    assert.equal(e.kind, "http");
    assert.equal(e.status, 404);
    assert.match(e.message, /\/collections\/nowhere\/items\?bbox=.*: HTTP 404 NOT FOUND: Collection not found$/);
  });

  test("options are checked", () => {
    assert.throws(() => ogcFeatures(ogc.url, {}), /needs \{ collection \}/);
    assert.throws(() => ogcFeatures(ogc.url, { collection: "plain", limt: 3 }), /unknown ogcFeatures option "limt"/);
    assert.throws(() => ogcFeatures(ogc.url, { collection: "plain", maxPages: 0 }), /maxPages must be a positive integer/);
  });

  test("the core loads the pages' texts as one field: the fixture's units, each once", async () => {
    const { Field } = await import(join(ROOT, "pkg/node/index.js"));
    const source = ogcFeatures(ogc.url, { collection: "plain", limit: 4 });
    await source.load(VIEW);
    await source.load({ lat: 40.45, lon: -86.9, radius: 3000 }); // overlaps: features again
    const field = Field.fromDocuments(source.documents());
    const direct = Field.fromRGeoJSON({ ...plain, features: plain.features.slice(0, -1) });
    assert.equal(field.unitCount, direct.unitCount, "overlapping answers: each feature once");
    assert.ok(field.units.every((u) => /^documents\[\d+\]\.features\[\d\]$/.test(u.path) && u.collection === "plain"));
    for (const [x, y] of [[-86.95, 40.4], [-86.93, 40.45], [-86.9, 40.43]]) assert.equal(field.valueAt(x, y), direct.valueAt(x, y));
    field.free();
    direct.free();
  });
});

describe("the page pointed at pygeoapi", () => {
  const env = serverAndBrowser();

  const query = (collection, view, more = "") =>
    `?tiles=none&backend=none&data=none&ogc=${encodeURIComponent(ogc.url)}&collection=${collection}&view=${view}${more}`;

  test("?ogc=URL&collection=…: the field drawn is the one of the same data loaded directly", async () => {
    const s = await openPage(env.chrome, env.dev, query("plain", "40.425,-86.92,13", "&ogclimit=6"));
    try {
      const text = await readFile(PLAIN, "utf8");
      const result = await s.page.evaluate(async (fixture) => {
        const { Field } = await import("rgeofield");
        const { layer } = window.rgeofieldDemo;
        const field = layer.getField();
        const direct = Field.fromRGeoJSON(fixture);
        const tiles = Object.values(layer._tiles).map((t) => t.coords);
        let differing = 0;
        for (const { z, x, y } of tiles) {
          const a = field.renderTile(z, x, y, { size: 256 });
          const b = direct.renderTile(z, x, y, { size: 256 });
          if (a.length !== b.length || a.some((v, i) => v !== b[i])) differing++;
        }
        const out = { tiles: tiles.length, differing, units: field.unitCount, direct: direct.unitCount, documents: layer.getData().length };
        direct.free();
        return out;
      }, text);
      assert.ok(result.tiles >= 4, `tiles compared: ${result.tiles}`);
      assert.equal(result.differing, 0, "every tile on screen is the directly loaded field's");
      assert.equal(result.units, result.direct - 1, "every feature but the far one");
      assert.ok(result.documents >= 6, `paged: ${result.documents} pages of at most 6 items`);
      const counts = await s.page.locator("#counts").textContent();
      assert.match(counts, /^34 units loaded, 0 rejected, of 34 features received/);
      assert.deepEqual(s.problems, []);
    } finally {
      await s.close();
    }
  });

  test("the bundled dataset served in the standard encoding draws the field of the file itself", async () => {
    const s = await openPage(env.chrome, env.dev, query("lafayette", "40.43,-86.9,13", "&ogclimit=10"));
    try {
      const text = await readFile(LAFAYETTE, "utf8");
      const result = await s.page.evaluate(async (file) => {
        const { Field } = await import("rgeofield");
        const { layer } = window.rgeofieldDemo;
        const field = layer.getField();
        const direct = Field.fromRGeoJSON(file);
        const tiles = Object.values(layer._tiles).map((t) => t.coords);
        let differing = 0;
        for (const { z, x, y } of tiles) {
          const a = field.renderTile(z, x, y, { size: 256 });
          const b = direct.renderTile(z, x, y, { size: 256 });
          if (a.some((v, i) => v !== b[i])) differing++;
        }
        const kinds = [...new Set(field.units.map((u) => u.kind))].sort();
        const out = { tiles: tiles.length, differing, units: field.unitCount, pages: layer.getData().length, kinds };
        direct.free();
        return out;
      }, text);
      assert.ok(result.tiles >= 4, `tiles compared: ${result.tiles}`);
      assert.equal(result.differing, 0, "every tile on screen is the file's own field");
      assert.ok(result.units >= 30 && result.pages >= 3, JSON.stringify(result));
      assert.ok(result.kinds.includes("Rectangle") && result.kinds.includes("Ellipse"), `read back as RGeoJSON kinds: ${result.kinds}`);
      assert.deepEqual(s.problems, []);
    } finally {
      await s.close();
    }
  });

  test("an area past the source's cap is reported, not drawn in part", async () => {
    const s = await openPage(env.chrome, env.dev, query("plain", "40.425,-86.92,13", "&ogclimit=1"), { settle: false });
    try {
      await s.page.waitForFunction(() => document.getElementById("status").dataset.state === "error", null, { timeout: 20000 });
      const banner = await s.page.locator("#banner-text").textContent();
      assert.match(banner, /more restrictions than the source reads at once/);
      assert.match(banner, /maxPages = 20/);
      assert.equal(await s.page.evaluate(() => window.rgeofieldDemo.layer.getField()), null, "nothing drawn");
      // The area is shown as unknown (it must not look free), the source and the reason said there.
      assert.ok((await s.page.evaluate(() => window.rgeofieldDemo.unknown.unknownCells)) > 0, "hatched as unknown");
      const missing = await s.page.evaluate(() => {
        const { unknown, map } = window.rgeofieldDemo;
        return unknown.at(map.getCenter()).map(({ name, reason }) => `${name}: ${reason}`);
      });
      assert.equal(missing.length, 1);
      assert.match(missing[0], /^the OGC API server 127\.0\.0\.1:\d+ \(collection plain\): .*maxPages = 20/);
    } finally {
      await s.close();
    }
  });

  test("a zone's properties: a tooltip where it is hovered, the details panel where it is clicked or asked with Enter", async () => {
    const zoneA = [40.4347, -86.9169];
    const s = await openPage(env.chrome, env.dev, query("zones", `${zoneA[0]},${zoneA[1]},15`));
    try {
      const { page } = s;
      const at = await screenPoint(page, zoneA);
      await page.mouse.move(at.x, at.y);
      await page.mouse.move(at.x + 2, at.y + 1);
      // Read as ED-318 (format §9): the zones' layer, 0–120 m above ground, is their altitude band.
      const bands = await page.evaluate(() => {
        const field = window.rgeofieldDemo.layer.getField();
        const above = field.at({ altitude: 200 });
        const out = { units: field.unitCount, above: above.unitCount, ids: field.units.map((u) => u.id) };
        above.free();
        return out;
      });
      assert.deepEqual(bands, { units: 2, above: 0, ids: ["ZONE-A", "ZONE-B"] });
      const tip = page.locator(".zone-tip");
      await tip.waitFor({ timeout: 5000 });
      assert.equal(await tip.textContent(), "Stade de test (fr-FR) · PROHIBITED · zones");
      await page.mouse.click(at.x, at.y);
      const panel = page.locator("#zone-details");
      await panel.waitFor({ state: "visible", timeout: 5000 });
      const rows = () =>
        page.evaluate(() =>
          [...document.querySelectorAll("#zone-list article")].map((a) =>
            Object.fromEntries([...a.querySelectorAll("dt")].map((dt) => [dt.textContent, dt.nextElementSibling.textContent])),
          ),
        );
      assert.deepEqual(await rows(), [
        {
          Name: "Stade de test (fr-FR); Test stadium (en-US)",
          Identifier: "ZONE-A",
          Type: "PROHIBITED",
          Reason: "SENSITIVE; PUBLIC_ORDER",
          Message: "No drones during events.",
          Authority: "Test Authority (en-US) · zones@example.org · AUTHORIZATION",
          Collection: "zones",
        },
      ]);
      assert.equal(await page.evaluate(() => document.activeElement.id), "zone-title", "the panel has the focus");
      await page.keyboard.press("Escape");
      assert.equal(await panel.isHidden(), true);
      assert.equal(await page.evaluate(() => document.activeElement.id), "map", "the focus is back on the map");
      // Keyboard only: pan to zone B's helipad, Enter asks for the details at the centre.
      await page.evaluate(() => window.rgeofieldDemo.map.setView([40.4272, -86.8807], 15, { animate: false }));
      await settled(page);
      await page.keyboard.press("Enter");
      await panel.waitFor({ state: "visible", timeout: 5000 });
      const [b] = await rows();
      assert.equal(b.Identifier, "ZONE-B");
      assert.equal(b.Authority, "Hospital operations (en-US) · +1-555-0100");
      assert.deepEqual(s.problems, []);
    } finally {
      await s.close();
    }
  });
});
