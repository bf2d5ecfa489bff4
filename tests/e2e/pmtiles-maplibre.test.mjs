// `rgeofield tiles` → a PMTiles archive that a MapLibre GL JS page displays: the archive served
// with HTTP range requests on a loopback port, read by the pmtiles library's MapLibre protocol
// (its TileJSON from the archive's header), drawn over black in headless Chromium with software
// WebGL; the pixels of the map must be renderTile's, composited.
import assert from "node:assert/strict";
import { execFile } from "node:child_process";
import { readFile, mkdtemp, rm } from "node:fs/promises";
import { createServer } from "node:http";
import { createRequire } from "node:module";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { after, before, test } from "node:test";
import { promisify } from "node:util";
import { CHROMIUM, ROOT } from "./browser.mjs";

const require = createRequire(join(ROOT, "www", "package.json"));
const { chromium } = require("playwright-core");
const CLI = join(ROOT, "pkg", "cli", "main.js");
const DATA = join(ROOT, "www", "data", "lafayette.rgeojson");
const [Z, X, Y] = [14, 4236, 6177]; // the map shows tiles X…X+1, Y…Y+1 at zoom Z (Purdue, KLAF)
// Software WebGL (SwiftShader) for MapLibre, instead of --disable-gpu.
const FLAGS = ["--headless", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--no-first-run", "--disable-background-networking"];

const PAGE = `<!doctype html><html lang="en"><head><meta charset="utf-8"><title>PMTiles on MapLibre</title>
<link rel="stylesheet" href="/maplibre-gl.css"></head><body style="margin:0">
<div id="map" style="width:512px;height:512px"></div>
<script src="/maplibre-gl.js"></script><script src="/pmtiles.js"></script>
<script>
  const protocol = new pmtiles.Protocol();
  maplibregl.addProtocol("pmtiles", protocol.tile);
  const params = new URLSearchParams(location.search);
  window.map = new maplibregl.Map({
    container: "map",
    canvasContextAttributes: { preserveDrawingBuffer: true },
    pixelRatio: 1,
    interactive: false,
    attributionControl: false,
    fadeDuration: 0,
    center: [Number(params.get("lon")), Number(params.get("lat"))],
    zoom: Number(params.get("zoom")),
    style: {
      version: 8,
      sources: { field: { type: "raster", url: "pmtiles://" + location.origin + "/field.pmtiles", tileSize: 256 } },
      layers: [
        { id: "black", type: "background", paint: { "background-color": "#000000" } },
        { id: "field", type: "raster", source: "field", paint: { "raster-fade-duration": 0, "raster-resampling": "nearest" } },
      ],
    },
  });
  map.on("idle", () => { window.mapIdle = true; });
  map.on("error", (e) => { window.mapError = String(e.error?.message ?? e.error); });
</script></body></html>`;

let dir;
let server;
let url;
let browser;
let Field;

/** Serves the page, MapLibre, pmtiles and the archive (with Range requests, as pmtiles reads it). */
function serve(files) {
  return new Promise((resolve) => {
    const s = createServer(async (req, res) => {
      const path = new URL(req.url, "http://x").pathname;
      const file = files[path];
      if (!file) return res.writeHead(404).end();
      const body = typeof file.body === "string" ? Buffer.from(file.body) : await readFile(file.path);
      const range = /^bytes=(\d+)-(\d+)$/.exec(req.headers.range ?? "");
      if (range) {
        const [start, end] = [Number(range[1]), Math.min(Number(range[2]), body.length - 1)];
        res.writeHead(206, { "content-type": file.type, "content-range": `bytes ${start}-${end}/${body.length}`, "accept-ranges": "bytes" });
        return res.end(body.subarray(start, end + 1));
      }
      res.writeHead(200, { "content-type": file.type, "accept-ranges": "bytes" }).end(body);
    });
    s.listen(0, "127.0.0.1", () => resolve(s));
  });
}

/** Longitude and latitude of the north-west corner of tile x, y at zoom z. */
function corner(z, x, y) {
  const n = 2 ** z;
  return [(x / n) * 360 - 180, (Math.atan(Math.sinh(Math.PI * (1 - (2 * y) / n))) * 180) / Math.PI];
}

before(async () => {
  dir = await mkdtemp(join(tmpdir(), "rgeofield-pmtiles-map-"));
  const archive = join(dir, "field.pmtiles");
  const [w, n] = corner(Z, X, Y);
  const [e, s] = corner(Z, X + 2, Y + 2);
  const bbox = [w + 1e-6, s + 1e-6, e - 1e-6, n - 1e-6].join(",");
  await promisify(execFile)(process.execPath, [CLI, "tiles", DATA, "--bbox", bbox, "--zooms", `${Z - 1}-${Z}`, "--out", archive, "--workers", "1"]);
  const maplibre = join(require.resolve("maplibre-gl"), "..");
  server = await serve({
    "/": { body: PAGE, type: "text/html" },
    "/maplibre-gl.js": { path: join(maplibre, "maplibre-gl.js"), type: "text/javascript" },
    "/maplibre-gl.css": { path: join(maplibre, "maplibre-gl.css"), type: "text/css" },
    "/pmtiles.js": { path: join(require.resolve("pmtiles"), "..", "..", "pmtiles.js"), type: "text/javascript" },
    "/field.pmtiles": { path: archive, type: "application/vnd.pmtiles" },
  });
  url = `http://127.0.0.1:${server.address().port}/`;
  browser = await chromium.launch({ executablePath: CHROMIUM, args: FLAGS });
  ({ Field } = await import(join(ROOT, "pkg", "node", "index.js")));
});
after(async () => {
  await browser?.close();
  await new Promise((done) => (server ? server.close(done) : done()));
  if (dir) await rm(dir, { recursive: true, force: true });
});

test("MapLibre shows the archive's tiles: renderTile's pixels over black (±3 per channel)", async () => {
  const page = await browser.newPage({ viewport: { width: 512, height: 512 }, deviceScaleFactor: 1 });
  const [lon, lat] = corner(Z, X + 1, Y + 1);
  // MapLibre's zoom counts 512-pixel tiles: 256-pixel tiles of zoom Z are drawn 1:1 at Z − 1.
  await page.goto(`${url}?lon=${lon}&lat=${lat}&zoom=${Z - 1}`);
  await page.waitForFunction(() => window.mapIdle || window.mapError, null, { timeout: 60000 });
  assert.equal(await page.evaluate(() => window.mapError ?? null), null);
  const shown = await page.evaluate(() => {
    const gl = window.map.getCanvas();
    const copy = Object.assign(document.createElement("canvas"), { width: gl.width, height: gl.height });
    const ctx = copy.getContext("2d");
    ctx.drawImage(gl, 0, 0);
    return { width: gl.width, height: gl.height, data: Array.from(ctx.getImageData(0, 0, gl.width, gl.height).data) };
  });
  if (process.env.SHOT) await page.screenshot({ path: process.env.SHOT });
  await page.close();
  assert.deepEqual([shown.width, shown.height], [512, 512]);
  const field = Field.fromRGeoJSON(await readFile(DATA, "utf8"));
  let worst = 0;
  let compared = 0;
  const greens = new Set();
  for (const [dx, dy] of [[0, 0], [1, 0], [0, 1], [1, 1]]) {
    const tile = field.renderTile(Z, X + dx, Y + dy, { size: 256 });
    for (let j = 8; j < 256; j += 16) {
      for (let i = 8; i < 256; i += 16) {
        const t = (j * 256 + i) * 4;
        const m = ((dy * 256 + j) * 512 + dx * 256 + i) * 4;
        greens.add(tile[t + 1]);
        for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(shown.data[m + c] - (tile[t + c] * tile[t + 3]) / 255));
        compared += 1;
      }
    }
  }
  field.free();
  assert.equal(compared, 4 * 16 * 16);
  assert.ok(greens.size > 20, "the tiles compared are not uniform: a misplaced tile would show");
  assert.ok(worst <= 3, `largest difference ${worst.toFixed(1)} levels`);
});
