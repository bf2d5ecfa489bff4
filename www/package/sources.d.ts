// Types of rgeofield/sources (sources.js): where restrictions come from.

/** A search circle: centre in degrees, radius in metres. */
export interface Circle {
  lat: number;
  lon: number;
  radius: number;
}

/**
 * A document as sources hand it to the core (Field.fromDocuments): its text as it arrived, and
 * the collection its features form when it names none itself (a LAR-backend answer keeps its own).
 */
export interface SourceDocument {
  text: string;
  collection?: string;
}

/** A LAR-backend answer, parsed (`search` is called `location` in its docs). */
export interface LarDocument {
  search?: { longitude: number; latitude: number; radius: number };
  location?: { longitude: number; latitude: number; radius: number };
  dbs: Record<string, unknown[]>;
}

/** LAR-backend collection names by id: 0 AVIATIONFACILITIES … 4 PUBLICSCHOOLS. */
export const LAR_COLLECTIONS: readonly string[];
/** The radius (m) of rgeofield's sphere, the core's earthRadius() (6 378 137): search circles are measured on it. */
export const EARTH_RADIUS_M: number;
/** The mean Earth radius (m, 6 371 008.8) of the LAR backend's haversine (its radius filter). */
export const LAR_EARTH_RADIUS_M: number;
/** The radius (m) of a search given as `lat,lon` only. */
export const DEFAULT_SEARCH_RADIUS_M: number;
/** The largest answer a source reads unless told otherwise: 32 MiB. */
export const DEFAULT_MAX_BYTES: number;
/** A byte count for people: "32 MiB", "1.5 MiB", "812 KiB", "97 B". */
export function formatBytes(bytes: number): string;

/** Great-circle distance in metres between two positions in degrees, on a sphere of `radius` m (default LAR_EARTH_RADIUS_M). */
export function haversine(lat1: number, lon1: number, lat2: number, lon2: number, radius?: number): number;
/** The circle around a box: its centre and its farthest corner (metres on EARTH_RADIUS_M). */
export function circleOfBounds(south: number, west: number, north: number, east: number): Circle;
/**
 * The search box's text: `lat,lon,radius` (or `lat,lon`) is a circle, anything else an address.
 * Throws a RangeError for numbers out of range.
 */
export function parseSearch(text: string): ({ kind: "circle" } & Circle) | { kind: "address"; address: string };

/**
 * A failed request; `kind` says how it failed ("size": the answer is over the source's
 * `maxBytes` and was not read past it), `status` holds the HTTP status of "http".
 */
export class SourceError extends Error {
  /**
   * "limit": an OGC API – Features area holds more items than the source's maxPages/maxFeatures;
   * nothing of it was kept (a part would look like the whole).
   */
  readonly kind: "http" | "json" | "timeout" | "network" | "size" | "limit";
  readonly url: string | undefined;
  readonly status: number | null;
}

/** What AreaLoader needs of a source. */
export interface Source {
  /** True when the cached data holds everything within `need`. */
  has(need: Circle): boolean;
  /** Fetches (`fetch`, a circle containing `need`) unless cached; resolves to true when it fetched. */
  load(need: Circle, options?: { signal?: AbortSignal; fetch?: Circle }): Promise<boolean>;
  /** The cached data as the core takes it: texts as they arrived. */
  documents(): SourceDocument[];
  clear(): void;
  /** Optional: drops what is cached around `circle`, so that AreaLoader.reload asks again. */
  forget?(circle: Circle): void;
  /**
   * Optional: false when nothing within `circle` is held (no cached area overlaps it), so that
   * no smaller circle inside it is held either; true otherwise. A page drawing what is unknown
   * (the demo's hatch) then need not ask `has` of every part of such an area.
   */
  meets?(circle: Circle): boolean;
}

export interface RequestOptions {
  signal?: AbortSignal;
}

export interface LarBackendOptions {
  /** Collection ids to ask for (default [0, 1, 2, 3, 4]). */
  dbs?: number[];
  /** Milliseconds before a request counts as timed out (default 10000). */
  timeout?: number;
  /**
   * The largest answer read, in bytes (default DEFAULT_MAX_BYTES, 32 MiB; Infinity: no limit).
   * A larger one is refused while it streams in (nothing past the limit is kept): a SourceError
   * of kind "size" naming its size and the limit.
   */
  maxBytes?: number;
  /** Answers kept (default 16). */
  cacheSize?: number;
  fetch?: typeof fetch;
}

/** A client of the LAR-backend REST API. */
export class LarBackend implements Source {
  constructor(base: string | URL, options?: LarBackendOptions);
  readonly base: URL;
  readonly dbs: number[];
  readonly maxBytes: number;
  /** GET /locs/:lat,:lon,:radius/:dbs: the answer's text (what the core loads) and its parse. */
  fetchLocations(circle: Circle, options?: RequestOptions & { dbs?: number[] }): Promise<{ text: string; body: LarDocument }>;
  /** GET /adds/:address/:dbs: the answer's text and its parse. */
  fetchAddress(address: string, options?: RequestOptions & { dbs?: number[] }): Promise<{ text: string; body: LarDocument }>;
  /** fetchLocations' parse alone. */
  locations(circle: Circle, options?: RequestOptions & { dbs?: number[] }): Promise<LarDocument>;
  /** fetchAddress' parse alone. */
  address(address: string, options?: RequestOptions & { dbs?: number[] }): Promise<LarDocument>;
  /** GET /test/:address */
  test(address: string, options?: RequestOptions): Promise<unknown>;
  has(need: Circle): boolean;
  /** True when a cached answer's circle overlaps `circle`. */
  meets(circle: Circle): boolean;
  load(need: Circle, options?: { signal?: AbortSignal; fetch?: Circle }): Promise<boolean>;
  /** Adds an answer to the cache; its circle is the smaller of `asked` and the one it echoes. */
  remember(answer: { text: string; body: LarDocument }, asked?: Circle | null): void;
  /** The cached answers' texts, oldest first. */
  documents(): SourceDocument[];
  /** Drops the cached answers whose circle overlaps `circle`. */
  forget(circle: Circle): void;
  clear(): void;
}
export function larBackend(base: string | URL, options?: LarBackendOptions): LarBackend;

export interface RGeoJSONSourceOptions {
  /** The collection its features form (default "RGEOJSON"). */
  collection?: string;
  timeout?: number;
  /** The largest file read, in bytes (default DEFAULT_MAX_BYTES, 32 MiB). */
  maxBytes?: number;
  fetch?: typeof fetch;
}

/** A plain RGeoJSON file, fetched once. */
export class RGeoJSONSource implements Source {
  constructor(url: string | URL, options?: RGeoJSONSourceOptions);
  readonly url: URL;
  readonly collection: string;
  readonly maxBytes: number;
  has(need?: Circle): boolean;
  /** True once the file is cached. */
  meets(circle?: Circle): boolean;
  load(need?: Circle, options?: { signal?: AbortSignal }): Promise<boolean>;
  /** The file's text, its features forming `collection` (a LAR-backend answer keeps its own). */
  documents(): SourceDocument[];
  clear(): void;
}
export function rgeojsonSource(url: string | URL, options?: RGeoJSONSourceOptions): RGeoJSONSource;

export interface OgcFeaturesOptions {
  /** The id of the collection (`/collections/{collection}/items`); required. */
  collection: string;
  /** The collection name its features get in the field (default: `collection`). */
  name?: string;
  /** Items asked for per page (the `limit` parameter; default 500; the server may send fewer). */
  limit?: number;
  /**
   * Pages followed (`next` links) for one area (default 20) and items read for one area (default
   * 10000): an area holding more is refused whole, a SourceError of kind "limit" (a "dataerror"
   * on a layer), nothing of it kept.
   */
  maxPages?: number;
  maxFeatures?: number;
  /** Milliseconds per page before it counts as timed out (default 10000). */
  timeout?: number;
  /** The largest page read, in bytes (default DEFAULT_MAX_BYTES), refused while it streams in. */
  maxBytes?: number;
  /** Areas kept (default 16). */
  cacheSize?: number;
  fetch?: typeof fetch;
}

/** ogcFeatures' defaults. */
export const OGC_DEFAULTS: Readonly<Required<Omit<OgcFeaturesOptions, "collection" | "name" | "fetch">>>;

/** One page of items: its text as it arrived and its features. */
export interface OgcPage {
  text: string;
  features: unknown[];
}

/**
 * The items of one OGC API – Features (Part 1) collection in the visible area: `GET
 * {url}/collections/{collection}/items?bbox=W,S,E,N&limit=N&f=json` (Accept:
 * application/geo+json), `next` links followed up to maxPages/maxFeatures.
 */
export class OgcFeatures implements Source {
  constructor(url: string | URL, options: OgcFeaturesOptions);
  /** The API's landing page (ending with "/"). */
  readonly url: URL;
  readonly collection: string;
  readonly name: string;
  readonly limit: number;
  readonly maxPages: number;
  readonly maxFeatures: number;
  readonly maxBytes: number;
  /** The first page's URL for a box [west, south, east, north]. */
  itemsUrl(box: [number, number, number, number]): URL;
  /**
   * Every page of the items in the box around `circle` (every longitude when it reaches a pole or
   * crosses the antimeridian); `matched` is the server's numberMatched, or null.
   */
  items(circle: Circle, options?: RequestOptions): Promise<{ box: [number, number, number, number]; pages: OgcPage[]; matched: number | null }>;
  has(need: Circle): boolean;
  /** True when a cached area overlaps `circle`. */
  meets(circle: Circle): boolean;
  load(need: Circle, options?: { signal?: AbortSignal; fetch?: Circle }): Promise<boolean>;
  /** The cached pages' texts, each forming the collection `name`, oldest first. */
  documents(): SourceDocument[];
  /** Drops the cached areas overlapping `circle`. */
  forget(circle: Circle): void;
  clear(): void;
}
export function ogcFeatures(url: string | URL, options: OgcFeaturesOptions): OgcFeatures;

/** Keeps the named collections of a LAR-backend-shaped document (all when null); other documents whole. */
export function filterCollections<T>(doc: T, names: string[] | null): T | LarDocument;

/** AreaLoader's events by type, each a CustomEvent with this `detail`. */
export interface AreaLoaderEventMap {
  loading: CustomEvent<{ area: Circle }>;
  data: CustomEvent<{ documents: SourceDocument[] }>;
  /** `errors`: what the failed sources rejected with (SourceErrors for the sources of this module). */
  error: CustomEvent<{ errors: unknown[]; area: Circle }>;
  idle: CustomEvent<{ area: Circle; aborted: boolean }>;
}

export interface AreaLoaderOptions {
  /** ms of quiet after the last request() (default 250). */
  debounce?: number;
  /** m added around the view (default 2000). */
  margin?: number;
  /** Fetch a circle this much larger than needed (default 0.5). */
  padding?: number;
  /** Largest circle fetched, m (default 100000). */
  maxRadius?: number;
}
export const AREA_LOADER_DEFAULTS: Readonly<Required<AreaLoaderOptions>>;

/**
 * Keeps a view's restrictions loaded from several sources. Events (CustomEvent `detail`):
 * "loading" { area }, "data" { documents }, "error" { errors, area }, "idle" { area, aborted }.
 */
export class AreaLoader extends EventTarget {
  constructor(sources: Source[], options?: AreaLoaderOptions);
  addEventListener<K extends keyof AreaLoaderEventMap>(type: K, listener: (event: AreaLoaderEventMap[K]) => void, options?: boolean | AddEventListenerOptions): void;
  addEventListener(type: string, listener: EventListenerOrEventListenerObject | null, options?: boolean | AddEventListenerOptions): void;
  removeEventListener<K extends keyof AreaLoaderEventMap>(type: K, listener: (event: AreaLoaderEventMap[K]) => void, options?: boolean | EventListenerOptions): void;
  removeEventListener(type: string, listener: EventListenerOrEventListenerObject | null, options?: boolean | EventListenerOptions): void;
  readonly sources: Source[];
  readonly options: Required<AreaLoaderOptions>;
  /** The documents of everything cached, texts as they arrived (Field.fromDocuments merges them). */
  readonly documents: SourceDocument[];
  /** True while a load is in flight. */
  readonly loading: boolean;
  /** True while a request() waits out its debounce or a load is in flight. */
  readonly busy: boolean;
  /** The view of the latest load(), or null. */
  readonly lastView: Circle | null;
  /** Loads the view once requests pause for `debounce` ms. */
  request(view: Circle): void;
  /** Loads the view now, aborting the load in flight; never rejects. */
  load(view: Circle): Promise<void>;
  /**
   * Loads the view again (default: the latest), asking afresh (sources with `forget` drop what
   * they cached around it first); the current document stays until an answer replaces it.
   */
  reload(view?: Circle): Promise<void>;
  /** The search box: resolves to the circle to show. */
  search(text: string, options?: RequestOptions): Promise<Circle>;
  abort(): void;
  clear(): void;
}
