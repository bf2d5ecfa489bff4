// Types of rgeofield/leaflet (leaflet.js). Leaflet's own types come from @types/leaflet. The
// modules the layer is built on (layer-core.js, tile-scheduler.js, renderer.js, draw-queue.js,
// live-batch.js, live-units.js) are internal; the types it shares with rgeofield/maplibre and
// rgeofield/openlayers are in layer-core.d.ts.
import type { Control, ControlOptions, Coords, DoneCallback, GridLayer, GridLayerOptions, LatLng, LeafletEvent, LeafletEventHandlerFn, LeafletEventHandlerFnMap } from "leaflet";
import type { FieldUnit, Legend, ValueReadout } from "./controls.js";
import type { Field } from "./rgeofield.js";
import type { AreaLoader, SourceDocument } from "./sources.js";
import type { DescribeOptions, ExpireResult, FieldAt, FieldData, FieldLayerCoreOptions, FieldLayerEventDetails, FieldProbe, FieldSummary, LiveChange, LiveEntry, LonLatBox, LonLatLike, Ramp, UpsertOptions } from "./layer-core.js";

export type { DescribeOptions, ExpireResult, FieldAt, FieldData, FieldLayerCoreOptions, FieldLayerEventDetails, FieldProbe, FieldSummary, LiveChange, LiveEntry, LonLatBox, Ramp, RenderOptions, TileRenderer, UpsertOptions } from "./layer-core.js";

/** The options of every rgeofield layer (layer-core.d.ts), and GridLayer's. */
export interface FieldLayerOptions extends GridLayerOptions, FieldLayerCoreOptions {}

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

/** "livechange": upsert, remove or expire changed these ids (fired at once, or when a worker answered an async change; the tiles follow). */
export interface LiveChangeEvent extends LeafletEvent {
  ids: string[];
  bounds: LonLatBox[];
}

/** "tiledraw": a tile was drawn (also when new data re-draws it). */
export interface TileDrawEvent extends LeafletEvent {
  tile: HTMLCanvasElement;
  /** The tile drawn, x wrapped into 0…2^z − 1 (as renderTile takes it). */
  coords: { z: number; x: number; y: number };
  /** performance.now() when drawing began, and how long it took (ms). */
  start: number;
  duration: number;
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
  on<K extends keyof FieldLayerEventDetails>(type: K, fn: (event: LeafletEvent & FieldLayerEventDetails[K]) => void, context?: unknown): this;
  on(type: "tiledraw", fn: (event: TileDrawEvent) => void, context?: unknown): this;
  on(type: string, fn: LeafletEventHandlerFn, context?: unknown): this;
  on(eventMap: LeafletEventHandlerFnMap): this;
  once<K extends keyof FieldLayerEventDetails>(type: K, fn: (event: LeafletEvent & FieldLayerEventDetails[K]) => void, context?: unknown): this;
  once(type: "tiledraw", fn: (event: TileDrawEvent) => void, context?: unknown): this;
  once(type: string, fn: LeafletEventHandlerFn, context?: unknown): this;
  once(eventMap: LeafletEventHandlerFnMap): this;
  off<K extends keyof FieldLayerEventDetails>(type: K, fn?: (event: LeafletEvent & FieldLayerEventDetails[K]) => void, context?: unknown): this;
  off(type: "tiledraw", fn?: (event: TileDrawEvent) => void, context?: unknown): this;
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
  /** Ω and the units reaching a position of the field drawn, as a promise (a worker's answer with the tile pool). */
  probe(position: LatLng | LonLatLike): Promise<FieldProbe>;
  /**
   * Re-draws the tiles meeting these boxes (world copies included), batched with the other
   * changes of the next liveInterval ms; the snapshot of `at` is rebuilt first when stale.
   */
  redrawBounds(bounds: LonLatBox[]): this;
  /** With `sources`: asks them again for the view; the current field stays until an answer replaces it. */
  reload(): this;
  /** True while tiles wait to be drawn, or temporary changes wait for their re-draw. */
  isDrawing(): boolean;
  /** The Field of the data (with the tile pool: calling getField builds a Field on the main thread, kept in step after). */
  getField(): Field | null;
  /** The data the field was built from, as given (with `sources`: their documents). */
  getData(): string | object | SourceDocument[] | null;
  getLoader(): AreaLoader | null;
  /** Ω at a position (0 without a field). */
  valueAt(latlng: LatLng): number;
  /** The units reaching a position: `unit` indexes getField().units. */
  unitsAt(latlng: LatLng): Array<{ unit: number; value: number }>;
}

/** `new FieldLayer(data, options)`. */
export function fieldLayer(data?: FieldData | null, options?: FieldLayerOptions): FieldLayer;

/** The legend of `layer`'s ramp (following setRamp) as a Leaflet control. */
export class LegendControl extends Control {
  constructor(layer: FieldLayer, options?: ControlOptions & { caption?: string; unknown?: boolean | string });
  /** The legend (rgeofield/controls), made when the control is added to a map. */
  legend: Legend;
}

/** Ω under the pointer (at the map's centre after a move, read aloud then) and the units making it. */
export class ValueControl extends Control {
  constructor(layer: FieldLayer, options?: ControlOptions & { label?: (unit: FieldUnit) => string });
  /** The readout (rgeofield/controls), made when the control is added to a map. */
  readout: ValueReadout;
}

export function legendControl(layer: FieldLayer, options?: ControlOptions & { caption?: string; unknown?: boolean | string }): LegendControl;
export function valueControl(layer: FieldLayer, options?: ControlOptions & { label?: (unit: FieldUnit) => string }): ValueControl;

/** Keeps the named collections of a LAR-backend-shaped document (all when null); rgeofield/sources' own, exported here too. */
export { filterCollections } from "./sources.js";
