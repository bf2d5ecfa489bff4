// Types of rgeofield/maplibre (maplibre.js): the field as a raster source and layer of a
// MapLibre GL JS 5 map. MapLibre's own types come with maplibre-gl.
import type { ControlPosition, IControl, Map as MapLibreMap } from "maplibre-gl";
import type { FieldUnit, Legend, ValueReadout } from "./controls.js";
import type { FieldData, FieldLayerCoreOptions, FieldLayerEventDetails, FieldLayerMethods, FieldProbe, LonLatLike } from "./layer-core.js";

export type { DescribeOptions, FieldAt, FieldData, FieldLayerCoreOptions, FieldLayerEventDetails, FieldProbe, FieldSummary, LiveChange, LiveEntry, LonLatBox, LonLatLike, Ramp, RenderOptions, TileRenderer, UpsertOptions } from "./layer-core.js";

export interface FieldLayerOptions extends FieldLayerCoreOptions {
  /** Of the source and the style layer (default "rgeofield"). */
  id?: string;
  /** The style layer drawn above this one (default: none, on top). */
  beforeId?: string;
  /** Deepest zoom of the tiles (default 22); deeper views over-zoom them. */
  maxzoom?: number;
}

/** A layer event: the detail of its type, with `type` and `target`. */
export type FieldLayerEvent<K extends keyof FieldLayerEventDetails> = FieldLayerEventDetails[K] & { type: K; target: FieldLayer };

/** "tiledraw": a tile was drawn (`tile`: the request it answered). */
export interface TileDrawEvent {
  type: "tiledraw";
  target: FieldLayer;
  tile: { z: number; x: number; y: number; url: string };
  coords: { z: number; x: number; y: number };
  start: number;
  duration: number;
}

export interface FieldLayerEvents extends FieldLayerEventDetails {
  add: Record<string, never>;
  remove: Record<string, never>;
}

type Handler<K> = K extends "tiledraw" ? (event: TileDrawEvent) => void : K extends keyof FieldLayerEvents ? (event: FieldLayerEvents[K] & { type: K; target: FieldLayer }) => void : never;

/**
 * The potential field on a MapLibre map: a raster source whose tiles come through a protocol of
 * the layer's own. Re-draws only the tiles temporary changes touch (map.refreshTiles); HiDPI at
 * the map's pixel ratio.
 */
export class FieldLayer {
  constructor(data?: FieldData | null, options?: FieldLayerOptions);
  options: Required<Omit<FieldLayerOptions, "beforeId">> & { beforeId?: string };
  /** Adds the source and the style layer to `map` (its style loaded) and starts loading. */
  addTo(map: MapLibreMap): this;
  /** Takes the source and the style layer off the map; the data stays. */
  remove(): this;
  getMap(): MapLibreMap | null;
  on<K extends keyof FieldLayerEvents | "tiledraw">(type: K, handler: Handler<K>): this;
  off<K extends keyof FieldLayerEvents | "tiledraw">(type: K, handler: Handler<K>): this;
  once<K extends keyof FieldLayerEvents | "tiledraw">(type: K, handler: Handler<K>): this;
  setOpacity(opacity: number): this;
  getOpacity(): number;
  /** Ω at a position of the field drawn (0 without a field). */
  valueAt(position: LonLatLike): number;
  /** Ω and the units reaching a position of the field drawn, as a promise (a worker's answer with the tile pool). */
  probe(position: LonLatLike): Promise<FieldProbe>;
  /** The units reaching a position: `unit` indexes getShownField().units. */
  unitsAt(position: LonLatLike): Array<{ unit: number; value: number }>;
  /** Takes the layer off its map and frees the field it built. */
  dispose(): void;

}

/** The methods every rgeofield layer shares (layer-core.d.ts). */
export interface FieldLayer extends FieldLayerMethods {}

/** `new FieldLayer(data, options)`. */
export function fieldLayer(data?: FieldData | null, options?: FieldLayerOptions): FieldLayer;

/** The legend of `layer`'s ramp (following setRamp) as a MapLibre control (map.addControl). */
export class LegendControl implements IControl {
  constructor(layer: FieldLayer, options?: { caption?: string; unknown?: boolean | string });
  legend: Legend;
  onAdd(map: MapLibreMap): HTMLElement;
  onRemove(map: MapLibreMap): void;
  getDefaultPosition(): ControlPosition;
}

/** Ω under the pointer (at the map's centre after a move, read aloud then) and the units making it. */
export class ValueControl implements IControl {
  constructor(layer: FieldLayer, options?: { label?: (unit: FieldUnit) => string });
  readout: ValueReadout;
  onAdd(map: MapLibreMap): HTMLElement;
  onRemove(map: MapLibreMap): void;
  getDefaultPosition(): ControlPosition;
}

export function legendControl(layer: FieldLayer, options?: { caption?: string; unknown?: boolean | string }): LegendControl;
export function valueControl(layer: FieldLayer, options?: { label?: (unit: FieldUnit) => string }): ValueControl;
