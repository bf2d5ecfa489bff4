// Types of rgeofield/openlayers (openlayers.js): the field as an OpenLayers 10 tile layer.
// OpenLayers' own types come with ol.
import type Control from "ol/control/Control.js";
import type BaseEvent from "ol/events/Event.js";
import type { EventsKey } from "ol/events.js";
import type TileLayer from "ol/layer/Tile.js";
import type { Options as TileLayerOptions } from "ol/layer/BaseTile.js";
import type DataTileSource from "ol/source/DataTile.js";
import type { FieldUnit, Legend, ValueReadout } from "./controls.js";
import type { FieldData, FieldLayerCoreOptions, FieldLayerEventDetails, FieldLayerMethods, FieldProbe, LonLatLike } from "./layer-core.js";

export type { DescribeOptions, FieldAt, FieldData, FieldLayerCoreOptions, FieldLayerEventDetails, FieldProbe, FieldSummary, LiveChange, LiveEntry, LonLatBox, LonLatLike, Ramp, RenderOptions, TileRenderer, UpsertOptions } from "./layer-core.js";

/** The options of every rgeofield layer, and ol/layer/Tile's (but its source, which the layer makes). */
export type FieldLayerOptions = FieldLayerCoreOptions & Omit<TileLayerOptions<DataTileSource>, "source" | "opacity">;

/** An event of the layer: an OpenLayers event carrying the detail of its type. */
export type FieldEvent<K extends keyof FieldLayerEventDetails> = BaseEvent & FieldLayerEventDetails[K] & { type: K };

/** "tiledraw": a tile was drawn into its canvas. */
export type TileDrawEvent = BaseEvent & { type: "tiledraw"; tile: HTMLCanvasElement; coords: { z: number; x: number; y: number }; start: number; duration: number };

type FieldOn = {
  <K extends keyof FieldLayerEventDetails>(type: K, listener: (event: FieldEvent<K>) => unknown): EventsKey;
  (type: "tiledraw", listener: (event: TileDrawEvent) => unknown): EventsKey;
};

/**
 * The potential field as an ol/layer/Tile over an ol/source/DataTile: each tile a canvas of
 * 256 · pixel ratio, re-drawn in place (only the tiles temporary changes touch).
 */
export class FieldLayer extends TileLayer<DataTileSource> {
  constructor(data?: FieldData | null, options?: FieldLayerOptions);
  /** The layer's field options (opacity lives in the OpenLayers layer: setOpacity). */
  fieldOptions: Required<FieldLayerCoreOptions>;
  on: TileLayer<DataTileSource>["on"] & FieldOn;
  once: TileLayer<DataTileSource>["once"] & FieldOn;
  /** Ω at [lon, lat] (toLonLat of a map coordinate) of the field drawn (0 without a field). */
  valueAt(position: LonLatLike): number;
  /** Ω and the units reaching a position of the field drawn, as a promise (a worker's answer with the tile pool). */
  probe(position: LonLatLike): Promise<FieldProbe>;
  /** The units reaching [lon, lat]: `unit` indexes getShownField().units. */
  unitsAt(position: LonLatLike): Array<{ unit: number; value: number }>;

}

/**
 * The methods every rgeofield layer shares (layer-core.d.ts); the data given is getFieldData()
 * here, OpenLayers' getData being the pixels at a position.
 */
export interface FieldLayer extends Omit<FieldLayerMethods, "getData"> {
  getFieldData: FieldLayerMethods["getData"];
}

/** `new FieldLayer(data, options)`. */
export function fieldLayer(data?: FieldData | null, options?: FieldLayerOptions): FieldLayer;

/** The legend of `layer`'s ramp (following setRamp) as an OpenLayers control. */
export class LegendControl extends Control {
  constructor(layer: FieldLayer, options?: { caption?: string; unknown?: boolean | string; target?: HTMLElement | string });
  legend: Legend;
}

/** Ω under the pointer (at the map's centre after a move, read aloud then) and the units making it. */
export class ValueControl extends Control {
  constructor(layer: FieldLayer, options?: { label?: (unit: FieldUnit) => string; target?: HTMLElement | string });
  readout: ValueReadout;
}

export function legendControl(layer: FieldLayer, options?: { caption?: string; unknown?: boolean | string; target?: HTMLElement | string }): LegendControl;
export function valueControl(layer: FieldLayer, options?: { label?: (unit: FieldUnit) => string; target?: HTMLElement | string }): ValueControl;
