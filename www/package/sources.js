// rgeofield/sources: where restrictions come from, and keeping the visible area loaded.
//
//   larBackend(base)        the LAR-backend REST API: /locs/:lat,:lon,:radius/:dbs, /adds/:address/:dbs,
//                           /test/:address; caches the circles it fetched
//   rgeojsonSource(url)     a plain RGeoJSON file, fetched once; its features form one collection
//   ogcFeatures(url, { collection })   an OGC API – Features collection, bbox queries of the
//                           visible area, paged through `next` links (ogc-features.js)
//   filterCollections(doc, names)   the named collections of a parsed LAR-shaped document (the
//                           layer asks the core instead: its `collections` load option)
//   AreaLoader              fetches what a view needs (debounced), aborts stale requests, keeps the
//                           documents of everything cached (texts: the core merges them,
//                           Field.fromDocuments), reports loading and errors as events
//   parseSearch, circleOfBounds, haversine, formatBytes   small helpers for the above
//
// Every answer is read as it streams in, up to the source's `maxBytes` (DEFAULT_MAX_BYTES, 32 MiB):
// a larger one is cancelled there and refused (SourceError kind "size"), never buffered whole.
//
// No dependencies: `fetch`, `AbortController` and `EventTarget` (browsers, Node >= 20).
import { checkMaxBytes, DEFAULT_MAX_BYTES, formatBytes, getDocument, SourceError } from "./http.js";

export { DEFAULT_MAX_BYTES, formatBytes, SourceError };
import { checkCircle, covers, overlaps } from "./circles.js";

export { OgcFeatures, ogcFeatures, OGC_DEFAULTS } from "./ogc-features.js";
export { circleOfBounds, EARTH_RADIUS_M, haversine, LAR_EARTH_RADIUS_M } from "./circles.js";

/** LAR-backend collection names by id (format §1): `LAR_COLLECTIONS[id]`. */
export const LAR_COLLECTIONS = Object.freeze([
  "AVIATIONFACILITIES",
  "FIRESTATIONS",
  "HOSPITALS",
  "LOCALLAWENFORCEMENT",
  "PUBLICSCHOOLS",
]);

/** The radius (m) of a search given as `lat,lon` only. */
export const DEFAULT_SEARCH_RADIUS_M = 3000;

/**
 * Reads the search box as the prototype did: `lat,lon,radius` (degrees, metres; `lat,lon` takes
 * DEFAULT_SEARCH_RADIUS_M) gives `{ kind: "circle", lat, lon, radius }`; anything else is an
 * address, `{ kind: "address", address }`. Numbers out of range throw a RangeError.
 */
export function parseSearch(text) {
  const trimmed = String(text ?? "").trim();
  if (!trimmed) throw new RangeError("type lat,lon,radius or an address");
  const parts = trimmed.split(",").map((p) => p.trim());
  const numeric = parts.every((p) => /^[-+]?(\d+\.?\d*|\.\d+)(e[-+]?\d+)?$/i.test(p));
  if (numeric && (parts.length === 2 || parts.length === 3)) {
    const [lat, lon, radius = DEFAULT_SEARCH_RADIUS_M] = parts.map(Number);
    return { kind: "circle", ...checkCircle({ lat, lon, radius }) };
  }
  return { kind: "address", address: trimmed };
}

/** Checks the shape of a LAR-backend answer `{ text, body }`: an object with a `dbs` object of arrays. */
function checkBackendAnswer(answer, url) {
  const { body } = answer;
  const dbs = body?.dbs;
  const ok = dbs && typeof dbs === "object" && !Array.isArray(dbs) && Object.values(dbs).every(Array.isArray);
  if (!ok) {
    throw new SourceError(`${url}: expected {"search": …, "dbs": {NAME: [features]}}`, { kind: "json", url });
  }
  return answer;
}

/** The search circle a LAR-backend answer echoes (`search`, or `location` as its docs call it). */
function echoedCircle(body) {
  const s = body?.search ?? body?.location;
  const circle = { lat: Number(s?.latitude), lon: Number(s?.longitude), radius: Number(s?.radius) };
  return Object.values(circle).every(Number.isFinite) ? circle : null;
}

/** Base URLs may be relative to the page (`"/"`); in Node they must be absolute. */
function absolute(base) {
  return new URL(base, globalThis.location?.href);
}

/**
 * A client of the LAR-backend REST API at `base` (e.g. "http://127.0.0.1:8080/").
 * Options: `dbs` collection ids to ask for (default 0–4), `timeout` per request in ms (10 000),
 * `maxBytes` the largest answer read (DEFAULT_MAX_BYTES, 32 MiB; larger ones are refused while
 * they stream in, as SourceErrors of kind "size"), `cacheSize` answers kept (16), `fetch`
 * (default the global one).
 */
export class LarBackend {
  constructor(base, { dbs = [0, 1, 2, 3, 4], timeout = 10000, maxBytes = DEFAULT_MAX_BYTES, cacheSize = 16, fetch = globalThis.fetch } = {}) {
    if (!Array.isArray(dbs) || dbs.length === 0 || !dbs.every((d) => Number.isInteger(d) && d >= 0)) {
      throw new TypeError(`dbs must be a non-empty array of collection ids (integers >= 0), found ${JSON.stringify(dbs)}`);
    }
    this.base = absolute(base);
    this.dbs = dbs;
    this.timeout = timeout;
    this.maxBytes = checkMaxBytes(maxBytes);
    this.cacheSize = cacheSize;
    this._fetch = fetch;
    this._cache = []; // [{ circle, text }], most recent last
  }

  /**
   * `GET /locs/:lat,:lon,:radius/:dbs`, the collections' features within `radius` m: `{ text,
   * body }`, the answer as it arrived (what the core loads) and its parse (to look at).
   */
  fetchLocations({ lat, lon, radius }, { signal, dbs = this.dbs } = {}) {
    checkCircle({ lat, lon, radius });
    const url = new URL(`locs/${lat.toFixed(6)},${lon.toFixed(6)},${Math.ceil(radius)}/${dbs.join(",")}`, this.base);
    return this._get(url, signal).then((answer) => checkBackendAnswer(answer, url.href));
  }

  /** `GET /adds/:address/:dbs` (the backend geocodes the address and searches around it): `{ text, body }`. */
  fetchAddress(address, { signal, dbs = this.dbs } = {}) {
    const url = new URL(`adds/${encodeURIComponent(address)}/${dbs.join(",")}`, this.base);
    return this._get(url, signal).then((answer) => checkBackendAnswer(answer, url.href));
  }

  /** fetchLocations' parse alone. */
  locations(circle, options) {
    return this.fetchLocations(circle, options).then((answer) => answer.body);
  }

  /** fetchAddress' parse alone. */
  address(address, options) {
    return this.fetchAddress(address, options).then((answer) => answer.body);
  }

  /** `GET /test/:address`: checks that the backend answers (and, here, geocodes the address). */
  test(address, { signal } = {}) {
    return this._get(new URL(`test/${encodeURIComponent(address)}`, this.base), signal).then((answer) => answer.body);
  }

  /**
   * Makes sure the features within `need` are cached: fetches `fetch` (a circle containing `need`,
   * default `need`) unless a cached answer's circle already contains `need`. Resolves to true when
   * it fetched.
   */
  async load(need, { signal, fetch = need } = {}) {
    if (this.has(need)) return false;
    this.remember(await this.fetchLocations(fetch, { signal }), fetch);
    return true;
  }

  /** True when a cached answer's circle contains the circle `need`. */
  has(need) {
    return this._cache.some((entry) => covers(entry.circle, need));
  }

  /** True when a cached answer's circle overlaps `circle` (false: nothing of it is held). */
  meets(circle) {
    return this._cache.some((entry) => overlaps(entry.circle, circle));
  }

  /**
   * Adds an answer `{ text, body }` to the cache (e.g. one of `fetchAddress()`); its circle is the
   * smaller of `asked` and the one it echoes.
   */
  remember({ text, body }, asked = null) {
    const echoed = echoedCircle(body);
    // A server may clip the radius: trust the smaller of the asked and the echoed circle.
    const circle = echoed && (!asked || echoed.radius < asked.radius) ? echoed : asked;
    this._cache.push({ circle: circle ?? { lat: 0, lon: 0, radius: 0 }, text });
    if (this._cache.length > this.cacheSize) this._cache.shift();
  }

  /** The cached answers as the core takes them, `{ text }` (each keeps its collections), oldest first. */
  documents() {
    return this._cache.map((entry) => ({ text: entry.text }));
  }

  /** Drops the cached answers whose circle overlaps `circle` (the next load asks again). */
  forget(circle) {
    this._cache = this._cache.filter((entry) => !overlaps(entry.circle, circle));
  }

  clear() {
    this._cache = [];
  }

  _get(url, signal) {
    return getDocument(url.href, { signal, timeout: this.timeout, fetch: this._fetch, maxBytes: this.maxBytes });
  }
}

/** `new LarBackend(base, options)`. */
export function larBackend(base, options) {
  return new LarBackend(base, options);
}

/**
 * A plain RGeoJSON file (a FeatureCollection, a Feature, a geometry or an array of these), fetched
 * once and cached; its features become the collection named `collection` (default "RGEOJSON").
 * A file that is itself a LAR-backend answer keeps its own collections. Options: `collection`,
 * `timeout` (10 000 ms), `maxBytes` (DEFAULT_MAX_BYTES), `fetch`.
 */
export class RGeoJSONSource {
  constructor(url, { collection = "RGEOJSON", timeout = 10000, maxBytes = DEFAULT_MAX_BYTES, fetch = globalThis.fetch } = {}) {
    this.url = absolute(url);
    this.collection = collection;
    this.timeout = timeout;
    this.maxBytes = checkMaxBytes(maxBytes);
    this._fetch = fetch;
    this._text = null;
  }

  /** Fetches the file unless it is cached; resolves to true when it fetched. */
  async load(_need, { signal } = {}) {
    if (this.has()) return false;
    this._text = (await getDocument(this.url.href, { signal, timeout: this.timeout, fetch: this._fetch, maxBytes: this.maxBytes })).text;
    return true;
  }

  /** True once the file is cached (it holds every area). */
  has() {
    return this._text !== null;
  }

  /** True once the file is cached (it meets every area). */
  meets() {
    return this._text !== null;
  }

  documents() {
    return this._text === null ? [] : [{ text: this._text, collection: this.collection }];
  }

  clear() {
    this._text = null;
  }
}

/** `new RGeoJSONSource(url, options)`. */
export function rgeojsonSource(url, options) {
  return new RGeoJSONSource(url, options);
}

/**
 * Keeps the collections of a LAR-backend-shaped document named in `names` (all when null).
 * Documents without collections (plain RGeoJSON) are kept whole.
 */
export function filterCollections(doc, names) {
  if (!names || !doc || typeof doc !== "object" || Array.isArray(doc) || !doc.dbs || doc.type) return doc;
  const keep = new Set(names);
  return { ...doc, dbs: Object.fromEntries(Object.entries(doc.dbs).filter(([name]) => keep.has(name))) };
}

/** AreaLoader's defaults (see the class). */
export const AREA_LOADER_DEFAULTS = Object.freeze({
  debounce: 250, // ms of quiet after the last request() before fetching
  margin: 2000, // m added around the view: restrictions just outside it still colour it
  padding: 0.5, // fetch a circle this much larger, so that small pans need no request
  maxRadius: 100000, // m; larger views fetch this circle around their centre
});

/**
 * Keeps the restrictions of a view loaded from several sources (one field: the paper's regional
 * databases). `request(view)` is debounced; a new load aborts the one in flight; what was fetched
 * is cached by the sources, and the documents of everything cached (texts, as they arrived: the
 * core loads them together, Field.fromDocuments) stay until new data replaces them (a failed load
 * keeps them). Events (`addEventListener`), each a CustomEvent whose `detail` says more:
 *
 *   "loading"  a request went out           { area }
 *   "data"     the documents changed        { documents: [{ text, collection? }] }
 *   "error"    some source failed           { errors: [SourceError], area }
 *   "idle"     the load finished (any way)  { area, aborted }
 *
 * A source is any object with `has(need)` (is the circle cached?), `load(need, { signal, fetch })`
 * (fetch the circle `fetch` ⊇ `need` unless cached), `documents()` (the cached data as the core
 * takes it: `{ text, collection }`, `collection` naming the collection of a document that names
 * none itself), `clear()` and optionally `forget(circle)` (drop what it cached there, for
 * reload()); LarBackend, RGeoJSONSource and OgcFeatures are three. Each load asks for the view's
 * circle plus `margin` (restrictions just outside still colour the view), fetches `padding` more,
 * and skips sources whose cache already holds it.
 */
export class AreaLoader extends EventTarget {
  constructor(sources, options = {}) {
    super();
    for (const key of Object.keys(options)) {
      if (!(key in AREA_LOADER_DEFAULTS)) {
        throw new TypeError(`unknown AreaLoader option "${key}"; expected one of ${Object.keys(AREA_LOADER_DEFAULTS).join(", ")}`);
      }
    }
    this.sources = sources;
    this.options = { ...AREA_LOADER_DEFAULTS, ...options };
    this.documents = [];
    this.loading = false;
    this._timer = null;
    this._controller = null;
    this.lastView = null;
  }

  /** Loads the view `{lat, lon, radius}` (e.g. circleOfBounds of the map) once requests pause. */
  request(view) {
    clearTimeout(this._timer);
    this._timer = setTimeout(() => {
      this._timer = null;
      void this.load(view);
    }, this.options.debounce);
  }

  /** True while a request() waits out its debounce or a load is in flight. */
  get busy() {
    return this._timer !== null || this.loading;
  }

  /**
   * Loads the view now (aborting the load in flight). Resolves when done; never rejects: failures
   * become "error" events.
   */
  async load(view) {
    this.abort();
    this.lastView = view;
    const { margin, padding, maxRadius } = this.options;
    const radius = Math.min(view.radius + margin, maxRadius);
    const need = { lat: view.lat, lon: view.lon, radius };
    const fetch = { ...need, radius: Math.min(radius * (1 + padding), maxRadius) };
    const missing = this.sources.filter((source) => !source.has(need));
    if (missing.length === 0) return; // everything is cached: nothing to tell
    const controller = new AbortController();
    this._controller = controller;
    const { signal } = controller;
    this.loading = true;
    this._emit("loading", { area: fetch });
    const results = await Promise.allSettled(missing.map((source) => source.load(need, { signal, fetch })));
    if (signal.aborted) return this._emit("idle", { area: fetch, aborted: true });
    this._controller = null;
    this.loading = false;
    if (results.some((r) => r.status === "fulfilled")) this._update();
    const errors = results.filter((r) => r.status === "rejected").map((r) => r.reason);
    if (errors.length) this._emit("error", { errors, area: fetch });
    this._emit("idle", { area: fetch, aborted: false });
  }

  /**
   * Loads the view again (default: the last one load() was given), asking afresh: sources with
   * `forget` drop what they cached around it first (a LarBackend its answers overlapping it);
   * the others (a plain file, one fetch for every area) are asked again only when they hold
   * nothing. The current document stays until an answer replaces it, as with load(): a reload
   * that fails keeps it. This is what a Retry button calls.
   */
  reload(view = this.lastView) {
    if (!view) return Promise.resolve();
    const need = { lat: view.lat, lon: view.lon, radius: Math.min(view.radius + this.options.margin, this.options.maxRadius) };
    for (const source of this.sources) source.forget?.(need);
    return this.load(view);
  }

  /**
   * Runs the search box's text: `lat,lon,radius` resolves to that circle; an address is sent to
   * the first source with a `fetchAddress()` method (the LAR backend), whose answer is cached, and
   * resolves to the circle the backend echoes. Rejects with a RangeError or a SourceError.
   */
  async search(text, { signal } = {}) {
    const parsed = parseSearch(text);
    if (parsed.kind === "circle") return { lat: parsed.lat, lon: parsed.lon, radius: parsed.radius };
    const source = this.sources.find((s) => typeof s.fetchAddress === "function");
    if (!source) throw new RangeError(`no source can look up an address ("${parsed.address}"); type lat,lon,radius`);
    const answer = await source.fetchAddress(parsed.address, { signal });
    source.remember(answer);
    this._update();
    const circle = echoedCircle(answer.body);
    if (!circle) throw new SourceError(`the answer for "${parsed.address}" has no search circle`, { kind: "json" });
    return circle;
  }

  /** Aborts the load in flight and any pending request() (its "idle" event says aborted). */
  abort() {
    clearTimeout(this._timer);
    this._timer = null;
    this._controller?.abort();
    this._controller = null;
    this.loading = false;
  }

  /** Forgets every source's cache (the current document stays until the next load). */
  clear() {
    for (const source of this.sources) source.clear();
  }

  _update() {
    this.documents = this.sources.flatMap((s) => s.documents());
    this._emit("data", { documents: this.documents });
  }

  _emit(type, detail) {
    this.dispatchEvent(new CustomEvent(type, { detail }));
  }
}
