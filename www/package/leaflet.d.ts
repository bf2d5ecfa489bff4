// Types of rgeofield/leaflet (leaflet.js). Leaflet's own types come from @types/leaflet. The
// modules the layer is built on (draw-queue.js, live-batch.js, live-units.js) are internal.
import type { Coords, DoneCallback, GridLayer, GridLayerOptions, LatLng, LeafletEvent, LeafletEventHandlerFn, LeafletEventHandlerFnMap } from "leaflet";
import type { Field, LoadOptions, LonLatBox, Ramp, UnitValue, UpsertOptions } from "./rgeofield.js";
import type { AreaLoader, AreaLoaderOptions, Circle, Source, SourceDocument } from "./sources.js";

export type { LonLatBox, Ramp, UpsertOptions } from "./rgeofield.js";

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

export interface FieldLayerOptions extends GridLayerOptions {
  /** Layer opacity, 0–1 (default 0.5). */
  opacity?: number;
  /** Colour ramp (default "prototype": red where restricted, green where free). */
  ramp?: Ramp;
  /** Collections drawn (LAR-backend `dbs` keys); null (default) draws all. */
  collections?: string[] | null;
  /** Options of Field.fromRGeoJSON: defaultRepulsion, collectionRepulsion, combine, cutoff. */
  fieldOptions?: LoadOptions | null;
  /** Sources to fetch the visible area from when the map stops moving. */
  sources?: Source[] | null;
  /** Options of the AreaLoader made for `sources`. */
  loaderOptions?: AreaLoaderOptions | null;
  /** Canvas pixels per CSS pixel; null (default) follows window.devicePixelRatio. */
  pixelRatio?: number | null;
  /** Draw the field at this time and altitude (Field.at); null (default) draws every unit. */
  at?: FieldAt | null;
  /**
   * ms at least between two re-draws of temporary changes (default 100); a busy layer waits
   * longer (4 times the cost of the last batch), gathering the changes meanwhile.
   */
  liveInterval?: number;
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

/**
 * "redraw": a batch of changes (upsert, remove, expire, redrawBounds, a move of the time drawn
 * that switches units on or off) queued the tiles on screen it touches.
 */
export interface RedrawEvent extends LeafletEvent {
  /** Tiles queued (on screen; touched tiles off screen are drawn when they come into view). */
  tiles: number;
  bounds: LonLatBox[];
  /** performance.now() when the batch began, and ms of its rebuild of the snapshot and queueing. */
  start: number;
  duration: number;
}

/** "livechange": upsert, remove or expire changed these ids (fired at once; the tiles follow). */
export interface LiveChangeEvent extends LeafletEvent {
  ids: string[];
  bounds: LonLatBox[];
}

/** "tiledraw": a tile was drawn (also when new data re-draws it). */
export interface TileDrawEvent extends LeafletEvent {
  tile: HTMLCanvasElement;
  coords: Coords;
  /** performance.now() when drawing began, and how long it took (ms). */
  start: number;
  duration: number;
}

/** "fieldchange" and "shownchange" ({ at }: what setAt was given): the field held or drawn changed. */
export interface FieldChangeEvent extends LeafletEvent {
  field: Field;
}
export interface ShownChangeEvent extends FieldChangeEvent {
  at: FieldAt | null;
}

/** "dataloading": the sources were asked for `area`. */
export interface DataLoadingEvent extends LeafletEvent {
  area: Circle;
}

/** "dataload": the sources' documents became the field. */
export interface DataLoadEvent extends LeafletEvent {
  field: Field;
  documents: SourceDocument[];
}

/**
 * "dataerror": some data failed — SourceErrors of the sources (then `area`), the Error
 * (FieldError) of a load, or the issues of features rejected; `error` is the first.
 */
export interface DataErrorEvent extends LeafletEvent {
  errors: unknown[];
  error: unknown;
  area?: Circle;
}

/** "dataidle": a load of the sources ended (`aborted` by a newer one, or done). */
export interface DataIdleEvent extends LeafletEvent {
  area: Circle;
  aborted: boolean;
}

/** "timezones": the field took time-zone offsets from Intl for `from`–`to` (ms). */
export interface TimeZonesEvent extends LeafletEvent {
  resolved: string[];
  unknown: string[];
  from: number;
  to: number;
}

/** The layer's own events by type. */
export interface FieldLayerEventMap {
  fieldchange: FieldChangeEvent;
  shownchange: ShownChangeEvent;
  dataloading: DataLoadingEvent;
  dataload: DataLoadEvent;
  dataerror: DataErrorEvent;
  dataidle: DataIdleEvent;
  tiledraw: TileDrawEvent;
  livechange: LiveChangeEvent;
  redraw: RedrawEvent;
  timezones: TimeZonesEvent;
}

/**
 * The potential field as a GridLayer. The canvas of a tile Leaflet unloads is shrunk to 0×0 and
 * dropped from the draw queue at once. Events: "fieldchange" { field }, "dataloading" { area },
 * "dataload" { field, documents }, "dataerror" { error, errors }, "dataidle" { aborted },
 * "tiledraw" (TileDrawEvent), "shownchange" { field, at }, "livechange" (LiveChangeEvent),
 * "redraw" (RedrawEvent), "timezones" { resolved, unknown, from, to } (the field took the
 * offsets of its schedules' time zones from Intl for a month around the time shown:
 * rgeofield/timezones' resolveAround), and GridLayer's own.
 */
export class FieldLayer extends GridLayer {
  constructor(data?: FieldData | null, options?: FieldLayerOptions);
  options: FieldLayerOptions;
  on<K extends keyof FieldLayerEventMap>(type: K, fn: (event: FieldLayerEventMap[K]) => void, context?: unknown): this;
  on(type: string, fn: LeafletEventHandlerFn, context?: unknown): this;
  on(eventMap: LeafletEventHandlerFnMap): this;
  once<K extends keyof FieldLayerEventMap>(type: K, fn: (event: FieldLayerEventMap[K]) => void, context?: unknown): this;
  once(type: string, fn: LeafletEventHandlerFn, context?: unknown): this;
  once(eventMap: LeafletEventHandlerFnMap): this;
  off<K extends keyof FieldLayerEventMap>(type: K, fn?: (event: FieldLayerEventMap[K]) => void, context?: unknown): this;
  off(type?: string, fn?: LeafletEventHandlerFn, context?: unknown): this;
  off(eventMap: LeafletEventHandlerFnMap): this;
  /** Tiles drawn since the layer was made (every renderTile: new tiles, re-draws, refreshes). */
  readonly drawnTiles: number;
  /** Tiles queued again by redrawBounds and its callers (upsert, remove, expire, a time move). */
  readonly redrawnTiles: number;
  createTile(coords: Coords, done: DoneCallback): HTMLCanvasElement;
  /** Replaces the data and re-draws; throws (keeping the old field) when it cannot be loaded. */
  setData(data: FieldData): this;
  /** Draws only these collections (null: all). */
  setCollections(names: string[] | null): this;
  setRamp(ramp: Ramp): this;
  /**
   * Draws Field.at(at) of the data held (null: the whole field), re-drawing in place; moving only
   * the time re-draws only the tiles of the units switching on or off (Field.switchedBetween),
   * or everything when the field first takes time-zone offsets for the new time.
   * Throws what Field.at would, changing nothing.
   */
  setAt(at: FieldAt | null): this;
  getAt(): FieldAt | null;
  /** The Field drawn: getField().at(getAt()) (rebuilt first when temporary units changed since), or getField() without `at`. */
  getShownField(): Field | null;
  /** Re-draws every tile on screen in place. */
  rerender(): this;
  /**
   * Adds or replaces the temporary unit(s) `id` from one RGeoJSON Feature (Field.upsert) and
   * re-draws only the tiles meeting the boxes returned; throws, changing nothing, for a feature
   * the field rejects or before the layer has a field. Kept and applied to later fields.
   */
  upsert(id: string, feature: string | object, options?: UpsertOptions | null): LiveChange;
  /** Removes the temporary unit(s) `id`: where the field changed, or null when not held. */
  removeUnit(id: string): LiveChange | null;
  /** Drops the temporary units expired at `time` (ms since 1970 or RFC 3339). */
  expire(time: string | number): ExpireResult;
  /** The temporary features held, by id. */
  getLive(): ReadonlyMap<string, LiveEntry>;
  /**
   * Re-draws the tiles meeting these boxes (world copies included), batched with the other
   * changes of the next liveInterval ms; the snapshot of `at` is rebuilt first when stale.
   */
  redrawBounds(bounds: LonLatBox[]): this;
  /** With `sources`: asks them again for the view; the current field stays until an answer replaces it. */
  reload(): this;
  /** True while tiles wait to be drawn, or temporary changes wait for their re-draw. */
  isDrawing(): boolean;
  getField(): Field | null;
  /** The data the field was built from, as given (with `sources`: their documents). */
  getData(): string | object | SourceDocument[] | null;
  getLoader(): AreaLoader | null;
  /** Ω at a position (0 without a field). */
  valueAt(latlng: LatLng): number;
  /** The units reaching a position: `unit` indexes getField().units. */
  unitsAt(latlng: LatLng): UnitValue[];
}

/** `new FieldLayer(data, options)`. */
export function fieldLayer(data?: FieldData | null, options?: FieldLayerOptions): FieldLayer;

/** Keeps the named collections of a LAR-backend-shaped document (all when null); rgeofield/sources' own, exported here too. */
export { filterCollections } from "./sources.js";
