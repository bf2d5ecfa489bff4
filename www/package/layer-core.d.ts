// Types shared by rgeofield's map layers (rgeofield/leaflet, rgeofield/maplibre,
// rgeofield/openlayers): their data, options, results, events, and the tile renderer a layer
// draws with (renderer.js; a worker pool may take its place through the `renderer` option).
import type { CollectionCount, ExcludedZone, Field, Issue, LoadOptions, LonLatBox, Ramp, UnitInfo, UpsertOptions } from "./rgeofield.js";
import type { AreaLoader, AreaLoaderOptions, Circle, Source, SourceDocument } from "./sources.js";

/** The ramp, box and upsert options of the web build (rgeofield.js), as the layers take them. */
export type { LonLatBox, Ramp, UpsertOptions };

/**
 * RGeoJSON text or object (Field.fromRGeoJSON), documents (texts or `{ text, collection }`,
 * loaded together by Field.fromDocuments: what `sources` give), or a Field drawn as it is.
 */
export type FieldData = string | object | Array<string | SourceDocument> | Field;

/** An instant (RFC 3339 text or ms since 1970) and an operating altitude in metres. */
export interface FieldAt {
  time?: string | number | null;
  altitude?: number | null;
}

/** What a temporary change touched: outside these boxes the drawn field cannot change (σ < e⁻⁸). */
export interface LiveChange {
  bounds: LonLatBox[];
}

/** What expire dropped: the ids and where. */
export interface ExpireResult extends LiveChange {
  ids: string[];
}

/** A temporary feature the layer holds (and applies again to the fields of later data). */
export interface LiveEntry {
  /** As given to upsert: an RGeoJSON Feature, as an object or as JSON text. */
  readonly feature: string | object;
  readonly options: UpsertOptions | null | undefined;
  /** The boxes its last upsert returned. */
  readonly bounds: LonLatBox[];
  /** Grows with every upsert of any id: tells a copy (a worker's field) what changed. */
  readonly version: number;
}

/** What a renderer is asked to draw a tile with. */
export interface RenderOptions {
  /** The Field drawn (Field.at of the layer's field when it draws a time and altitude). */
  field: Field;
  /** Grows whenever what is drawn changes (data, collections, snapshot, temporary units, ramp). */
  version: number;
  ramp: Ramp;
  /**
   * What the field drawn is made of, for a renderer keeping copies of it (workers): the data as
   * given (texts as they arrived; null for a Field given as it is), its load options, the
   * temporary units held (their versions grow with each change) and the `at` drawn.
   */
  made: { data: Exclude<FieldData, Field> | null; load: LoadOptions; live: ReadonlyMap<string, LiveEntry>; at: FieldAt | null };
  /** Aborted when the map no longer needs the tile: the promise then rejects with its reason. */
  signal: AbortSignal;
  /** The caller takes an ImageBitmap of the pixels too (MapLibre): a worker may answer with one, made off the main thread. */
  bitmap?: boolean;
}

/** Turns a Web Mercator tile of the field into size × size RGBA pixels, row by row from the north-west. */
export interface TileRenderer {
  render(z: number, x: number, y: number, size: number, options: RenderOptions): Promise<Uint8ClampedArray | ImageBitmap>;
  /** Lets go of what the renderer holds (workers, copies of the field). */
  dispose?(): void;
}

/** The options every layer takes. */
export interface FieldLayerCoreOptions {
  /** Layer opacity, 0–1 (default 0.5). */
  opacity?: number;
  /** Colour ramp (default "prototype": red where restricted, green where free). */
  ramp?: Ramp;
  /** Collections drawn (LAR-backend `dbs` keys); null (default) draws all. */
  collections?: string[] | null;
  /** Options of Field.fromRGeoJSON: defaultRepulsion, collectionRepulsion, combine, cutoff. */
  fieldOptions?: LoadOptions | null;
  /** Draw the field at this time and altitude (Field.at); null (default) draws every unit. */
  at?: FieldAt | null;
  /** Sources to fetch the visible area from when the map stops moving. */
  sources?: Source[] | null;
  /** Options of the AreaLoader made for `sources`. */
  loaderOptions?: AreaLoaderOptions | null;
  /** Canvas pixels per CSS pixel; null (default) follows the map's (devicePixelRatio). */
  pixelRatio?: number | null;
  /**
   * ms at least between two re-draws of temporary changes (default 100); a busy layer waits
   * longer (4 times the cost of the last batch), gathering the changes meanwhile.
   */
  liveInterval?: number;
  /**
   * Module workers drawing the tiles (a WorkerPool of rgeofield/pool; null, the default:
   * min(hardwareConcurrency − 1, 4)); 0 draws on the main thread (Field.renderTile, renderer.js),
   * as does an environment without module workers.
   */
  workers?: number | null;
  /** Draws the tiles instead (a TileRenderer of your own, or a WorkerPool shared by layers); `workers` is then not read. */
  renderer?: TileRenderer | null;
}

/**
 * What a field loaded, without the Field itself (answered by a worker of the tile pool, or read
 * from a Field on the main thread): as Field's properties of those names, `timeSpan` as
 * `[first, last]` ms or null; `units` only when asked for (describe({ units: true }): Field.units;
 * describe({ units: "loaded" }): Field.loadedUnits, the temporary units left out).
 */
export interface FieldSummary {
  coordinates: "lonlat" | "planar";
  unitCount: number;
  collections: CollectionCount[];
  issues: Issue[];
  excluded: ExcludedZone[];
  timeSpan: [number, number] | null;
  timeZones: string[];
  units?: Array<UnitInfo | null>;
}

/**
 * The options of describe: of the field drawn (Field.at of `at`) instead of the field; with
 * Field.units (true) or Field.loadedUnits ("loaded").
 */
export interface DescribeOptions {
  shown?: boolean;
  units?: boolean | "loaded";
}

/** Ω at a position of the field drawn, and each unit reaching it (`unit`: its index in Field.units of the field drawn; `info`: that entry). */
export interface FieldProbe {
  value: number;
  units: Array<{ unit: number; value: number; info: UnitInfo | null }>;
}

/** The detail of each event of a layer, by type (every adapter fires its events with these properties). */
export interface FieldLayerEventDetails {
  /** `field`: null while the field lives in the tile pool's workers only (no Field on the main thread). */
  fieldchange: { field: Field | null; summary: FieldSummary };
  shownchange: { field: Field | null; at: FieldAt | null };
  livechange: { ids: string[]; bounds: LonLatBox[] };
  /** A batch of changes queued the tiles on screen it touches (`tiles`: how many). */
  redraw: { tiles: number; bounds: LonLatBox[]; start: number; duration: number };
  rampchange: { ramp: Ramp };
  dataloading: { area: Circle };
  dataload: { field: Field | null; documents: SourceDocument[]; summary: FieldSummary };
  /**
   * Data that failed to arrive or load: what the sources rejected with (SourceErrors for those of
   * rgeofield/sources; then `area`: where), the Error of a load, or the temporary units dropped.
   */
  dataerror: { errors: unknown[]; error: unknown; area?: Circle };
  dataidle: { aborted: boolean };
  timezones: { resolved: string[]; unknown: string[]; from: number; to: number };
}

/** A position: [lon, lat] (e.g. OpenLayers' toLonLat), or an object with `lng` (or `lon`) and `lat`, in degrees. */
export type LonLatLike = readonly number[] | { lng: number; lat: number } | { lon: number; lat: number };

/** The methods the three layers share. */
export interface FieldLayerMethods {
  /** Replaces the data and re-draws; throws (keeping the old field) when it cannot be loaded. */
  setData(data: FieldData): this;
  /** Draws only these collections (null: all). */
  setCollections(names: string[] | null): this;
  setRamp(ramp: Ramp): this;
  /**
   * Draws Field.at(at) of the data held (null: the whole field), re-drawing in place; moving only
   * the time re-draws only the tiles of the units switching on or off. Throws what Field.at would.
   */
  setAt(at: FieldAt | null): this;
  getAt(): FieldAt | null;
  /** The Field drawn: getField().at(getAt()), or getField() without `at`. */
  getShownField(): Field | null;
  /** Re-draws every tile held. */
  rerender(): this;
  /** Adds or replaces the temporary unit(s) `id` (Field.upsert); re-draws only the tiles it touches. */
  upsert(id: string, feature: string | object, options?: UpsertOptions | null): LiveChange;
  /** Removes the temporary unit(s) `id`: where the field changed, or null when not held. */
  removeUnit(id: string): LiveChange | null;
  /** Drops the temporary units expired at `time` (ms since 1970 or RFC 3339). */
  expire(time: string | number): ExpireResult;
  getLive(): ReadonlyMap<string, LiveEntry>;
  /**
   * upsert as a promise of its result. With the field in the tile pool's workers (the default)
   * no Field is built on the main thread: the change goes to the workers in order, and the
   * promise rejects (the unit dropped) when the field refuses the feature. (upsert itself builds
   * a Field on the main thread on first use.)
   */
  upsertAsync(id: string, feature: string | object, options?: UpsertOptions | null): Promise<LiveChange>;
  /** removeUnit as a promise (see upsertAsync). */
  removeUnitAsync(id: string): Promise<LiveChange | null>;
  /** expire as a promise (see upsertAsync). */
  expireAsync(time: string | number): Promise<ExpireResult>;
  /**
   * What was loaded, as a promise (null without data): of the field, or of the field drawn with
   * `shown`; `units` adds Field.units. Answered by a worker with the tile pool (no Field on the
   * main thread).
   */
  describe(options?: DescribeOptions): Promise<FieldSummary | null>;
  /** The summary of what was loaded last, as "fieldchange" gave it (no units), or null. */
  getSummary(): FieldSummary | null;
  /** Re-draws the tiles meeting these boxes, batched with the other changes of the next liveInterval ms. */
  redrawBounds(bounds: LonLatBox[]): this;
  /** With `sources`: asks them again for the view. */
  reload(): this;
  /** True while tiles wait to be drawn, or temporary changes wait for their re-draw. */
  isDrawing(): boolean;
  /** The Field of the data (with the tile pool: built on the main thread on first call, kept in step after). */
  getField(): Field | null;
  getData(): string | object | SourceDocument[] | null;
  getLoader(): AreaLoader | null;
  /** Tiles drawn since the layer was made. */
  readonly drawnTiles: number;
  /** Tiles queued again by batches of changes. */
  readonly redrawnTiles: number;
}
