// The demo's development server: Node's own `http`, no framework, bound to 127.0.0.1 only.
//
//   /pkg/...            the npm package built by scripts/build.sh (../pkg)
//   /vendor/leaflet/... Leaflet's dist/ folder from www/node_modules (for the map page)
//   /vendor/maplibre-gl/..., /vendor/ol/... MapLibre GL JS's dist/ and OpenLayers' modules (with
//                       rbush and quickselect, which it imports), for ?map=maplibre|openlayers
//   /locs/..., /adds/..., /test/...   the LAR-backend REST API over data/lafayette.rgeojson
//                       (server/lar-backend.mjs; offline geocoder: data/places.json)
//   /config.json        the page's server-side settings: {"tiles": URL template | "none" | null}
//   /__fault            only with --faults: the test-only fault switch (server/faults.mjs)
//   /...                the files of www/ (index.html for a folder)
//
// Every answer carries a Content-Security-Policy (contentSecurityPolicy below: scripts, styles,
// workers and the wasm from this server only; no eval, only 'wasm-unsafe-eval') and
// X-Content-Type-Options: nosniff.
//
// Usage: node www/dev-server.mjs [--port 8080] [--tiles URL|none] [--connect ORIGIN,…] [--faults]
//        (or PORT=8080, RGEOFIELD_TILES=..., RGEOFIELD_CONNECT=..., RGEOFIELD_DEV_FAULTS=1);
//        scripts/demo.sh runs it.
// Importable too: `startServer({ port: 0, faults: true, tiles: "none" })` resolves to
// { server, url, policy } (for browser tests).
import { createHash } from "node:crypto";
import { createReadStream } from "node:fs";
import { readFile, stat } from "node:fs/promises";
import { createServer } from "node:http";
import { extname, join, resolve, sep } from "node:path";
import { fileURLToPath } from "node:url";
import { OSM_TILES } from "./app/settings.js"; // the page's default base map
import { faultSwitch } from "./server/faults.mjs";
import { larBackend, loadDataset, loadGeocoder, sendJSON } from "./server/lar-backend.mjs";

const WWW = fileURLToPath(new URL(".", import.meta.url));
const ROOT = resolve(WWW, "..");
export const HOST = "127.0.0.1";

const MIME = {
  ".html": "text/html; charset=utf-8",
  ".js": "text/javascript; charset=utf-8",
  ".mjs": "text/javascript; charset=utf-8",
  ".css": "text/css; charset=utf-8",
  ".json": "application/json; charset=utf-8",
  ".geojson": "application/geo+json; charset=utf-8",
  ".rgeojson": "application/geo+json; charset=utf-8",
  ".rgj": "application/geo+json; charset=utf-8",
  ".wasm": "application/wasm",
  ".map": "application/json; charset=utf-8",
  ".ts": "text/plain; charset=utf-8",
  ".md": "text/plain; charset=utf-8",
  ".txt": "text/plain; charset=utf-8",
  ".png": "image/png",
  ".jpg": "image/jpeg",
  ".svg": "image/svg+xml",
  ".ico": "image/x-icon",
};

/** Sends a short plain-text response. */
function sendText(res, status, text) {
  res.writeHead(status, { "content-type": "text/plain; charset=utf-8", "cache-control": "no-store" });
  res.end(`${text}\n`);
}

/** A handler serving the files under `dir`, for the request path after the route's prefix. */
export function staticFiles(dir) {
  const base = resolve(dir);
  return async (req, res, rest) => {
    if (req.method !== "GET" && req.method !== "HEAD") {
      res.setHeader("allow", "GET, HEAD");
      return sendText(res, 405, "method not allowed");
    }
    let file = resolve(base, `.${sep}${rest}`);
    if (file !== base && !file.startsWith(base + sep)) return sendText(res, 403, "forbidden");
    let info = await stat(file).catch(() => null);
    if (info?.isDirectory()) {
      file = join(file, "index.html");
      info = await stat(file).catch(() => null);
    }
    if (!info?.isFile()) return sendText(res, 404, `not found: ${req.url}`);
    res.writeHead(200, {
      "content-type": MIME[extname(file).toLowerCase()] ?? "application/octet-stream",
      "content-length": info.size,
      "cache-control": "no-store",
    });
    if (req.method === "HEAD") return res.end();
    createReadStream(file).on("error", () => res.destroy()).pipe(res);
  };
}

export const DATASET = join(WWW, "data", "lafayette.rgeojson");
export const PLACES = join(WWW, "data", "places.json");
export const PAGE = join(WWW, "index.html");


/** Servers on this machine, any port: backends, files and tiles the page may be pointed at. */
const LOOPBACK = ["http://127.0.0.1:*", "http://localhost:*"];

/** 'sha256-…' sources of the inline <script> elements of an HTML file (the page's import map). */
async function inlineScriptHashes(file) {
  const html = await readFile(file, "utf8");
  return [...html.matchAll(/<script\b(?![^>]*\bsrc\s*=)[^>]*>([\s\S]*?)<\/script>/gi)].map(
    ([, body]) => `'sha256-${createHash("sha256").update(body, "utf8").digest("base64")}'`,
  );
}

/** The origin of a URL template as a CSP source ("{s}.tile…" → "*.tile…"); null for this server's own. */
function originOf(template) {
  const m = /^(https?:)\/\/([^/?#]+)/i.exec(template);
  return m ? `${m[1]}//${m[2].replace(/\{[^}]*\}/g, "*")}` : null;
}

/**
 * The Content-Security-Policy of every answer. Scripts: this server's files, the page's inline
 * import map by its hash, and WebAssembly ('wasm-unsafe-eval'; never 'unsafe-eval' or
 * 'unsafe-inline'); styles: files only (the page sets styles through the CSSOM, never with
 * style="" or <style>); images: this server, data:/blob:, the base map's origin (`tiles`, default
 * OpenStreetMap's) and loopback servers; fetches: this server, loopback servers and the origins
 * in `connect` (for a LAR backend elsewhere).
 */
export async function contentSecurityPolicy({ tiles = null, connect = [], page = PAGE } = {}) {
  const tileOrigin = tiles === "none" ? null : originOf(tiles ?? OSM_TILES);
  const list = (...sources) => sources.flat().filter(Boolean).join(" ");
  return [
    "default-src 'self'",
    `script-src ${list("'self'", "'wasm-unsafe-eval'", await inlineScriptHashes(page))}`,
    "worker-src 'self'",
    `img-src ${list("'self'", "data:", "blob:", LOOPBACK, tileOrigin)}`,
    "style-src 'self'",
    `connect-src ${list("'self'", LOOPBACK, connect.map(originOf))}`,
    "object-src 'none'",
    "base-uri 'none'",
    "form-action 'self'",
    "frame-ancestors 'none'",
  ].join("; ");
}

/**
 * The routes: path prefix → handler(req, res, restOfPath); the longest matching prefix wins.
 * `faults` mounts /__fault and puts the fault switch in front of the backend routes; `tiles` is
 * what /config.json tells the page (null: the page's default, OpenStreetMap).
 */
export async function routes({ faults = false, tiles = null, dataset = DATASET, places = PLACES } = {}) {
  const backend = larBackend(await loadDataset(dataset), await loadGeocoder(places));
  const fault = faults ? faultSwitch() : null;
  const guard = (handler) => (fault ? fault.wrap(handler) : handler);
  return [
    ["/pkg/", staticFiles(join(ROOT, "pkg"))],
    ["/vendor/leaflet/", staticFiles(join(WWW, "node_modules", "leaflet", "dist"))],
    // The other map libraries (?map=maplibre|openlayers), and OpenLayers' one dependency (rbush, quickselect).
    ["/vendor/maplibre-gl/", staticFiles(join(WWW, "node_modules", "maplibre-gl", "dist"))],
    ...["ol", "rbush", "quickselect"].map((name) => [`/vendor/${name}/`, staticFiles(join(WWW, "node_modules", name))]),
    ["/locs/", guard(backend.locs)],
    ["/adds/", guard(backend.adds)],
    ["/test/", guard(backend.test)],
    ["/config.json", (req, res, rest) => (rest ? sendText(res, 404, `not found: ${req.url}`) : sendJSON(res, 200, { tiles }))],
    ...(fault ? [["/__fault", fault.control]] : []),
    ["/", staticFiles(WWW)],
  ];
}

/** Finds the route of a request and calls it; errors become a 500 without stopping the server. */
async function handle(routes, req, res) {
  let path;
  try {
    path = decodeURIComponent(new URL(req.url, "http://localhost").pathname);
  } catch {
    return sendText(res, 400, "bad request path");
  }
  if (path.includes("\0")) return sendText(res, 400, "bad request path");
  const route = routes.filter(([prefix]) => path.startsWith(prefix)).sort((a, b) => b[0].length - a[0].length)[0];
  if (!route) return sendText(res, 404, `not found: ${req.url}`);
  try {
    await route[1](req, res, path.slice(route[0].length));
  } catch (e) {
    console.error(`dev-server: ${req.method} ${req.url}: ${e.stack ?? e}`);
    if (!res.headersSent) sendText(res, 500, "internal error");
    else res.destroy();
  }
}

/**
 * Starts the server on 127.0.0.1; resolves to { server, url, policy } once it listens. Options:
 * `port` (0 picks a free one), `connect` (origins the page may fetch from besides this server and
 * loopback; see contentSecurityPolicy) and those of routes().
 */
export async function startServer({ port = 8080, connect = [], ...options } = {}) {
  const table = await routes(options);
  const policy = await contentSecurityPolicy({ tiles: options.tiles, connect });
  const server = createServer((req, res) => {
    res.setHeader("content-security-policy", policy);
    res.setHeader("x-content-type-options", "nosniff");
    void handle(table, req, res);
  });
  return new Promise((resolvePromise, reject) => {
    server.once("error", reject);
    server.listen(port, HOST, () => {
      server.off("error", reject);
      resolvePromise({ server, url: `http://${HOST}:${server.address().port}/`, policy });
    });
  });
}

function optionsFromArgs(argv, env) {
  const value = (flag) => {
    const i = argv.indexOf(flag);
    return i >= 0 ? argv[i + 1] : undefined;
  };
  const known = new Set(["--port", "--tiles", "--connect", "--faults"]);
  for (let i = 0; i < argv.length; i++) {
    if (!known.has(argv[i])) throw new Error(`unknown argument "${argv[i]}"; usage: dev-server.mjs [--port N] [--tiles URL|none] [--connect ORIGIN,…] [--faults]`);
    if (argv[i] !== "--faults") i++;
  }
  const connect = (value("--connect") ?? env.RGEOFIELD_CONNECT ?? "").split(",").map((s) => s.trim()).filter(Boolean);
  for (const origin of connect) {
    if (!originOf(origin)) throw new Error(`--connect: expected origins like https://backend.example:5000, found "${origin}"`);
  }
  return {
    port: portFrom(value("--port") ?? env.PORT ?? "8080"),
    tiles: value("--tiles") ?? env.RGEOFIELD_TILES ?? null,
    connect,
    faults: argv.includes("--faults") || env.RGEOFIELD_DEV_FAULTS === "1",
  };
}

function portFrom(text) {
  const port = Number(text);
  if (!Number.isInteger(port) || port < 0 || port > 65535) {
    throw new Error(`invalid port "${text}": expected an integer in 0..65535`);
  }
  return port;
}

async function main() {
  const options = optionsFromArgs(process.argv.slice(2), process.env);
  const { server, url } = await startServer(options);
  const notes = [
    options.tiles ? `base map: ${options.tiles}` : null,
    options.connect.length ? `may also fetch from ${options.connect.join(", ")}` : null,
    options.faults ? "fault switch on: /__fault" : null,
  ];
  console.log(`dev-server: serving ${url} (the demo page, /pkg/, the LAR backend${notes.filter(Boolean).map((n) => `; ${n}`).join("")}); Ctrl-C stops it`);
  for (const signal of ["SIGINT", "SIGTERM"]) {
    process.on(signal, () => {
      server.close(() => process.exit(0));
      server.closeAllConnections();
    });
  }
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  main().catch((e) => {
    console.error(`dev-server: ${e.message}`);
    process.exit(1);
  });
}
