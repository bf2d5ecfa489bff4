// Types of rgeofield/leaflet (leaflet.js). Leaflet's own types come from @types/leaflet.
import type { Coords, DoneCallback, GridLayer, GridLayerOptions, LatLng, LeafletEvent } from "leaflet";
import type { Field } from "./rgeofield.js";
import type { AreaLoader, AreaLoaderOptions, LarDocument, Source } from "./sources.js";

/** A colour ramp by name, or colour stops [[value, [r, g, b, a]], …]. */
export type Ramp = "prototype" | "heat" | "viridis" | Array<[number, [number, number, number, number]]>;

/** RGeoJSON text or object (any container Field.fromRGeoJSON accepts), or a Field. */
export type FieldData = string | object | Field;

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
  fieldOptions?: object | null;
  /** Sources to fetch the visible area from when the map stops moving. */
  sources?: Source[] | null;
  /** Options of the AreaLoader made for `sources`. */
  loaderOptions?: AreaLoaderOptions | null;
  /** Canvas pixels per CSS pixel; null (default) follows window.devicePixelRatio. */
  pixelRatio?: number | null;
  /** Draw the field at this time and altitude (Field.at); null (default) draws every unit. */
  at?: FieldAt | null;
}

/** "tiledraw": a tile was drawn (also when new data re-draws it). */
export interface TileDrawEvent extends LeafletEvent {
  tile: HTMLCanvasElement;
  coords: Coords;
  /** performance.now() when drawing began, and how long it took (ms). */
  start: number;
  duration: number;
}

/**
 * The potential field as a GridLayer. The canvas of a tile Leaflet unloads is shrunk to 0×0 and
 * dropped from the draw queue at once. Events: "fieldchange" { field }, "dataloading" { area },
 * "dataload" { field, document }, "dataerror" { error, errors }, "dataidle" { aborted },
 * "tiledraw" (TileDrawEvent), and GridLayer's own.
 */
export class FieldLayer extends GridLayer {
  constructor(data?: FieldData | null, options?: FieldLayerOptions);
  options: FieldLayerOptions;
  createTile(coords: Coords, done: DoneCallback): HTMLCanvasElement;
  /** Replaces the data and re-draws; throws (keeping the old field) when it cannot be loaded. */
  setData(data: FieldData): this;
  /** Draws only these collections (null: all). */
  setCollections(names: string[] | null): this;
  setRamp(ramp: Ramp): this;
  /** Draws Field.at(at) of the data held (null: the whole field), re-drawing in place. */
  setAt(at: FieldAt | null): this;
  getAt(): FieldAt | null;
  /** The Field drawn: getField().at(getAt()), or getField() without `at`. */
  getShownField(): Field | null;
  /** Re-draws every tile on screen in place. */
  rerender(): this;
  /** With `sources`: asks them again for the view; the current field stays until an answer replaces it. */
  reload(): this;
  /** True while tiles wait to be drawn. */
  isDrawing(): boolean;
  getField(): Field | null;
  getData(): object | null;
  getLoader(): AreaLoader | null;
  /** Ω at a position (0 without a field). */
  valueAt(latlng: LatLng): number;
  /** The units reaching a position: `unit` indexes getField().units. */
  unitsAt(latlng: LatLng): Array<{ unit: number; value: number }>;
}

/** `new FieldLayer(data, options)`. */
export function fieldLayer(data?: FieldData | null, options?: FieldLayerOptions): FieldLayer;

/** Keeps the named collections of a LAR-backend-shaped document (all when null). */
export function filterCollections<T>(doc: T, names: string[] | null): T | LarDocument;
