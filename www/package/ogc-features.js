// rgeofield/sources' OGC API – Features source (OGC 17-069r4, Part 1: Core): the items of one
// collection within the visible area, `GET {url}/collections/{collection}/items?bbox=W,S,E,N&
// limit=N&f=json` with `Accept: application/geo+json`, each page a GeoJSON FeatureCollection whose
// `links` name the next one (rel "next"). Pages are followed up to `maxPages` pages and
// `maxFeatures` features; an area holding more is refused whole (SourceError kind "limit"), since
// a part of it would look like all of it. Cancelling, timeouts, size limits and errors are those of
// every source (http.js).
import { boxOfCircle, checkCircle, covers, overlaps } from "./circles.js";
import { checkMaxBytes, DEFAULT_MAX_BYTES, getDocument, SourceError } from "./http.js";

/** ogcFeatures' defaults (see the class). */
export const OGC_DEFAULTS = Object.freeze({
  limit: 500, // features asked for per page (the server may send fewer: it has its own maximum)
  maxPages: 20, // pages followed for one area
  maxFeatures: 10000, // features read for one area
  timeout: 10000, // ms per page
  maxBytes: DEFAULT_MAX_BYTES, // per page
  cacheSize: 16, // areas kept
});

/** Checks a count option: a positive integer (`what` names it). */
function positive(value, what) {
  if (!(Number.isInteger(value) && value > 0)) throw new TypeError(`${what} must be a positive integer, found ${JSON.stringify(value)}`);
  return value;
}

/** The `next` link of a page of items (rel "next", a JSON type or none), resolved against `url`. */
function nextLink(body, url) {
  const links = Array.isArray(body?.links) ? body.links : [];
  const next = links.find((l) => l?.rel === "next" && typeof l.href === "string" && (!l.type || /json/i.test(l.type)));
  return next ? new URL(next.href, url) : null;
}

/**
 * The items of one OGC API – Features collection. `url`: the API's landing page (e.g.
 * "https://example.org/ogcapi/"). Options (OGC_DEFAULTS): `collection` (its id, required),
 * `limit`, `maxPages`, `maxFeatures`, `timeout`, `maxBytes`, `cacheSize`, `name` (the collection
 * name the features get in the field, default the collection id), `fetch`.
 */
export class OgcFeatures {
  constructor(url, options = {}) {
    const { collection, name = collection, fetch = globalThis.fetch, ...rest } = options;
    for (const key of Object.keys(rest)) {
      if (!(key in OGC_DEFAULTS)) throw new TypeError(`unknown ogcFeatures option "${key}"; expected collection, name, fetch or one of ${Object.keys(OGC_DEFAULTS).join(", ")}`);
    }
    if (typeof collection !== "string" || !collection) throw new TypeError("ogcFeatures needs { collection }: the id of a collection of the API");
    const given = Object.fromEntries(Object.entries(rest).filter(([, v]) => v !== undefined)); // undefined: the default
    const o = { ...OGC_DEFAULTS, ...given };
    this.url = new URL(url, globalThis.location?.href);
    if (!this.url.pathname.endsWith("/")) this.url.pathname += "/";
    this.collection = collection;
    this.name = name;
    this.limit = positive(o.limit, "limit");
    this.maxPages = positive(o.maxPages, "maxPages");
    this.maxFeatures = positive(o.maxFeatures, "maxFeatures");
    this.cacheSize = positive(o.cacheSize, "cacheSize");
    this.timeout = o.timeout;
    this.maxBytes = checkMaxBytes(o.maxBytes);
    this._fetch = fetch;
    this._cache = []; // [{ circle, pages: [{ text, features }] }], most recent last
  }

  /** The first page's URL for the box `[west, south, east, north]`. */
  itemsUrl(box) {
    // Written out rather than through searchParams, which would escape the bbox's commas.
    return new URL(`collections/${encodeURIComponent(this.collection)}/items?bbox=${box.join(",")}&limit=${this.limit}&f=json`, this.url);
  }

  /**
   * Every page of the items within the box around `circle`, `next` links followed: `{ box,
   * pages: [{ text, features }], matched }` (`matched`: the server's numberMatched, or null).
   * Rejects with a SourceError (kind "limit" past maxPages/maxFeatures, "json" for a page that
   * is no FeatureCollection or a link that loops) or the caller's AbortError.
   */
  async items(circle, { signal } = {}) {
    const box = boxOfCircle(checkCircle(circle));
    const pages = [];
    const seen = new Set();
    let features = 0;
    let matched = null;
    for (let url = this.itemsUrl(box); url; ) {
      if (pages.length === this.maxPages || features >= this.maxFeatures) throw this._tooMany(box, pages.length, features, matched);
      seen.add(url.href);
      const { text, body } = await getDocument(url.href, { signal, timeout: this.timeout, fetch: this._fetch, maxBytes: this.maxBytes, accept: "application/geo+json" });
      if (body?.type !== "FeatureCollection" || !Array.isArray(body.features)) {
        throw new SourceError(`${url.href}: expected a GeoJSON FeatureCollection of items`, { kind: "json", url: url.href });
      }
      pages.push({ text, features: body.features });
      features += body.features.length;
      if (Number.isInteger(body.numberMatched)) matched = body.numberMatched;
      url = body.features.length ? nextLink(body, url) : null;
      if (url && seen.has(url.href)) throw new SourceError(`${url.href}: the "next" link leads back to a page already read`, { kind: "json", url: url.href });
    }
    return { box, pages, matched };
  }

  _tooMany(box, pages, features, matched) {
    const url = this.itemsUrl(box).href;
    const total = matched !== null ? ` of ${matched}` : "";
    return new SourceError(
      `${url}: the area holds more items than this source reads (${features}${total} read in ${pages} pages; maxPages = ${this.maxPages}, maxFeatures = ${this.maxFeatures}); nothing of it was loaded: zoom in, or raise the limits`,
      { kind: "limit", url },
    );
  }

  /** Makes sure the items within `need` are cached (fetching the circle `fetch` ⊇ `need`); true when it fetched. */
  async load(need, { signal, fetch = need } = {}) {
    if (this.has(need)) return false;
    const { pages } = await this.items(fetch, { signal });
    this._cache.push({ circle: fetch, pages: pages.map(({ text }) => ({ text })) });
    if (this._cache.length > this.cacheSize) this._cache.shift();
    return true;
  }

  /** True when a cached area contains the circle `need`. */
  has(need) {
    return this._cache.some((entry) => covers(entry.circle, need));
  }

  /** True when a cached area overlaps `circle` (false: nothing of it is held). */
  meets(circle) {
    return this._cache.some((entry) => overlaps(entry.circle, circle));
  }

  /** The cached pages as the core takes them, `{ text, collection: name }`, oldest first. */
  documents() {
    return this._cache.flatMap((entry) => entry.pages.map((page) => ({ text: page.text, collection: this.name })));
  }

  /** Drops the cached areas overlapping `circle` (the next load asks again). */
  forget(circle) {
    this._cache = this._cache.filter((entry) => !overlaps(entry.circle, circle));
  }

  clear() {
    this._cache = [];
  }
}

/** `new OgcFeatures(url, options)`. */
export function ogcFeatures(url, options) {
  return new OgcFeatures(url, options);
}
