// The demo's development server: Node's own `http`, no framework, bound to 127.0.0.1 only.
//
//   /pkg/...            the npm package built by scripts/build.sh (../pkg)
//   /vendor/leaflet/... Leaflet's dist/ folder from www/node_modules (for the map page)
//   /...                the files of www/ (index.html for a folder)
//
// Routes are a table of path prefixes and handlers (ROUTES below): the LAR-backend endpoints
// (`/locs/...`, `/adds/...`, `/test/...`) are meant to be added there as handlers of their own.
//
// Usage: node www/dev-server.mjs [--port 8080]   (or PORT=8080); scripts/demo.sh runs it.
// Importable too: `startServer({ port: 0 })` resolves to { server, url } (for browser tests).
import { createReadStream } from "node:fs";
import { stat } from "node:fs/promises";
import { createServer } from "node:http";
import { extname, join, resolve, sep } from "node:path";
import { fileURLToPath } from "node:url";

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

/** Path prefix → handler(req, res, restOfPath); the longest matching prefix wins. */
export const ROUTES = [
  ["/pkg/", staticFiles(join(ROOT, "pkg"))],
  ["/vendor/leaflet/", staticFiles(join(WWW, "node_modules", "leaflet", "dist"))],
  // ["/locs/", larLocations], ["/adds/", larAdditions], ["/test/", larTest],   (LAR backend, later)
  ["/", staticFiles(WWW)],
];

/** Finds the route of a request and calls it; errors become a 500 without stopping the server. */
async function handle(req, res) {
  let path;
  try {
    path = decodeURIComponent(new URL(req.url, "http://localhost").pathname);
  } catch {
    return sendText(res, 400, "bad request path");
  }
  if (path.includes("\0")) return sendText(res, 400, "bad request path");
  const route = ROUTES.filter(([prefix]) => path.startsWith(prefix)).sort((a, b) => b[0].length - a[0].length)[0];
  if (!route) return sendText(res, 404, `not found: ${req.url}`);
  try {
    await route[1](req, res, path.slice(route[0].length));
  } catch (e) {
    console.error(`dev-server: ${req.method} ${req.url}: ${e.stack ?? e}`);
    if (!res.headersSent) sendText(res, 500, "internal error");
    else res.destroy();
  }
}

/** Starts the server on 127.0.0.1; resolves to { server, url } once it listens. */
export function startServer({ port = 8080 } = {}) {
  const server = createServer((req, res) => void handle(req, res));
  return new Promise((resolvePromise, reject) => {
    server.once("error", reject);
    server.listen(port, HOST, () => {
      server.off("error", reject);
      resolvePromise({ server, url: `http://${HOST}:${server.address().port}/` });
    });
  });
}

function portFromArgs(argv) {
  const i = argv.indexOf("--port");
  const text = i >= 0 ? argv[i + 1] : (process.env.PORT ?? "8080");
  const port = Number(text);
  if (!Number.isInteger(port) || port < 0 || port > 65535) {
    throw new Error(`invalid port "${text}": expected an integer in 0..65535`);
  }
  return port;
}

async function main() {
  const { server, url } = await startServer({ port: portFromArgs(process.argv.slice(2)) });
  console.log(`dev-server: serving ${url} (www/ and /pkg/); Ctrl-C stops it`);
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
