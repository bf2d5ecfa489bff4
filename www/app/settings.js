// The page's settings: the query string first, then the dev server's /config.json, then defaults.
//
//   ?tiles=none | URL template          base map ("{z}/{x}/{y}" etc. as in L.tileLayer); default OSM
//   ?backend=URL | none                 the LAR backend (default: this server, "/")
//   ?dbs=0,1,2                          collection ids to ask the backend for (default 0–8: the five
//                                       LAR collections and the dev server's four extra ones)
//   ?data=URL (repeatable) | none       plain RGeoJSON files merged in (default data/demo.rgeojson)
//   ?ogc=URL&collection=ID (repeatable) an OGC API – Features server and the collections of it
//                                       merged in (each an ogcFeatures source of
//                                       rgeofield/sources: bbox queries of the view, next links)
//   &ogclimit=N                         items asked for per page (default OGC_DEFAULTS.limit)
//   ?view=lat,lon,zoom                  the first view (default Lafayette, IN)
//   ?timeout=MS                         per backend request (default 10000)
//   ?maxbytes=N                         the largest answer read, bytes (default DEFAULT_MAX_BYTES of
//                                       rgeofield/sources, 32 MiB)
//   ?ramp=prototype|heat|viridis        the colour ramp
//   ?demo=agents                        demo mode: DEMO.data (three drones' filed tracks) merged
//                                       in, the time control at DEMO.start, and simulated agents
//                                       (app/agents.js) reporting through layer.upsert while the
//                                       clock runs (Play)
//   &agents=N                           how many simulated agents (default 5; demo mode only)
//   &play=1                             start the simulation's clock at once (demo mode only)
//   &start=RFC3339                      the simulation's first instant (default DEMO.start)
//   ?static=N                           N synthetic static units around the first view merged in
//                                       (app/scene.js; the benchmark's large field)
//   ?workers=N                          the layer's tile workers (0: tiles drawn on the main
//                                       thread; default: the package's, rgeofield/pool)
export const OSM_TILES = "https://tile.openstreetmap.org/{z}/{x}/{y}.png";
export const OSM_ATTRIBUTION = '&copy; <a href="https://www.openstreetmap.org/copyright">OpenStreetMap</a> contributors';

/** The demo mode (?demo=agents): its data, collection, first instant and first view. */
export const DEMO = Object.freeze({
  data: "data/agents.rgeojson",
  collection: "AGENTS",
  start: "2026-06-01T14:00:00Z",
  view: { lat: 40.475, lon: -86.975, zoom: 14 },
  agents: 5,
});

/** The most agents (?agents) and synthetic units (?static) a page takes. */
const MAX_AGENTS = 100000;
const MAX_STATIC = 1000000;

const DEFAULTS = {
  tiles: OSM_TILES,
  backend: "/",
  dbs: [0, 1, 2, 3, 4, 5, 6, 7, 8],
  data: ["data/demo.rgeojson"],
  ogc: null, // { url, collections: [id, …] }
  view: { lat: 40.43, lon: -86.9, zoom: 13 },
  timeout: 10000,
  maxBytes: undefined, // the sources' own default, DEFAULT_MAX_BYTES
  ramp: "prototype",
  demo: false,
  agents: 0,
  play: false,
  start: null, // ms: the simulation's first instant (DEMO.start in demo mode)
  static: 0,
  workers: null, // the layer's default tile pool
};

/** /config.json of the dev server, or {} (another server, or none). */
async function serverConfig() {
  try {
    const response = await fetch("/config.json", { headers: { accept: "application/json" } });
    return response.ok ? await response.json() : {};
  } catch {
    return {};
  }
}

function parseView(text) {
  const [lat, lon, zoom] = text.split(",").map(Number);
  if (![lat, lon, zoom].every(Number.isFinite)) throw new Error(`?view must be lat,lon,zoom, found "${text}"`);
  return { lat, lon, zoom };
}

function parseCount(q, key, max) {
  const n = Number(q.get(key));
  if (!(Number.isInteger(n) && n >= 0 && n <= max)) throw new Error(`?${key} must be a whole number from 0 to ${max}, found "${q.get(key)}"`);
  return n;
}

function parseDbs(text) {
  const ids = text.split(",").map(Number);
  if (!ids.length || !ids.every((d) => Number.isInteger(d) && d >= 0)) throw new Error(`?dbs must be collection ids like 0,1,2, found "${text}"`);
  return ids;
}

/** ?ogc=URL&collection=ID…: the server and the collections of it (at least one). */
function parseOgc(q) {
  const url = q.get("ogc");
  const collections = q.getAll("collection").filter(Boolean);
  if (!url) throw new Error("?collection needs ?ogc=URL (the OGC API – Features server)");
  if (!collections.length) throw new Error(`?ogc=${url} needs &collection=ID (the collection of the server to draw)`);
  try {
    new URL(url, location.href);
  } catch {
    throw new Error(`?ogc must be a URL, found "${url}"`);
  }
  const limit = q.has("ogclimit") ? Number(q.get("ogclimit")) : undefined;
  if (limit !== undefined && !(Number.isInteger(limit) && limit > 0)) throw new Error(`?ogclimit must be a positive whole number, found "${q.get("ogclimit")}"`);
  return { url, collections, limit };
}

/** Reads the settings; throws an Error naming the bad parameter. */
export async function readSettings(search = location.search) {
  const q = new URLSearchParams(search);
  const config = await serverConfig();
  const s = { ...DEFAULTS };
  s.tiles = q.get("tiles") ?? config.tiles ?? DEFAULTS.tiles;
  if (q.has("backend")) s.backend = q.get("backend");
  if (q.has("dbs")) s.dbs = parseDbs(q.get("dbs"));
  if (q.has("data")) s.data = q.getAll("data").filter((d) => d !== "none");
  if (q.has("ogc") || q.has("collection")) s.ogc = parseOgc(q);
  if (q.has("demo")) {
    if (q.get("demo") !== "agents") throw new Error(`?demo must be "agents", found "${q.get("demo")}"`);
    s.demo = true;
    s.view = DEMO.view;
    s.agents = DEMO.agents;
    s.start = Date.parse(DEMO.start);
  }
  for (const key of ["agents", "play", "start"]) {
    if (q.has(key) && !s.demo) throw new Error(`?${key} needs ?demo=agents`);
  }
  if (q.has("agents")) s.agents = parseCount(q, "agents", MAX_AGENTS);
  if (q.has("play")) s.play = q.get("play") !== "0";
  if (q.has("start")) {
    s.start = Date.parse(q.get("start"));
    if (!Number.isFinite(s.start)) throw new Error(`?start must be an RFC 3339 time like ${DEMO.start}, found "${q.get("start")}"`);
  }
  if (q.has("static")) s.static = parseCount(q, "static", MAX_STATIC);
  if (q.has("workers")) s.workers = parseCount(q, "workers", 16);
  if (q.has("view")) s.view = parseView(q.get("view"));
  if (q.has("timeout")) {
    s.timeout = Number(q.get("timeout"));
    if (!(s.timeout > 0)) throw new Error(`?timeout must be a positive number of ms, found "${q.get("timeout")}"`);
  }
  if (q.has("maxbytes")) {
    s.maxBytes = Number(q.get("maxbytes"));
    if (!(Number.isInteger(s.maxBytes) && s.maxBytes > 0)) throw new Error(`?maxbytes must be a positive number of bytes, found "${q.get("maxbytes")}"`);
  }
  if (q.has("ramp")) s.ramp = q.get("ramp");
  return s;
}
