// Types of rgeofield/controls (controls.js): the legend and the value under the cursor, free of
// any map library. The map libraries' controls over them are exported by rgeofield/leaflet,
// rgeofield/maplibre and rgeofield/openlayers (legendControl, valueControl).
import type { FieldProbe, Ramp } from "./layer-core.js";
import type { Field } from "./rgeofield.js";

/** The labels under the legend's bar: 0, 0.25, 0.5, 0.75, 1. */
export const LEGEND_TICKS: readonly number[];
/** Units with σ below this are not listed by a readout. */
export const READOUT_MIN: number;
/** Units a readout lists at most. */
export const READOUT_UNITS: number;

/** The unknown hatch's colours (CSS) and stripes (px): what a map draws where data is missing. */
export const UNKNOWN_HATCH: Readonly<{ fill: string; stripe: string; spacing: number; width: number }>;
/** The legend's caption by default ("… 0 none of them near, 1 restricted"). */
export const LEGEND_CAPTION: string;
/** The legend's key of the unknown hatch by default (`unknown: true`). */
export const UNKNOWN_KEY: string;

/** Fills `path` (omitted: the whole width × height) on `ctx` with the unknown hatch. */
export function paintUnknown(ctx: CanvasRenderingContext2D | OffscreenCanvasRenderingContext2D, width: number, height: number, path?: Path2D): void;

/** RGBA colours of `width` evenly spaced values 0…1 under `ramp`, as the tiles draw them. */
export function rampColours(ramp: Ramp, width: number): Uint8ClampedArray;

/** "40.42700° N, 86.88000° W". */
export function formatLonLat(lon: number, lat: number): string;

/** A unit of Field.units, as far as a readout names it. */
export interface FieldUnit {
  path: string;
  collection?: string | null;
  properties?: Record<string, unknown> | null;
}

/** "Name (COLLECTION)": the unit's `name` property, else its path. */
export function unitLabel(unit: FieldUnit): string;

export interface LegendOptions {
  ramp?: Ramp;
  /** Of the bar, as the layer's (default 1). */
  opacity?: number;
  caption?: string;
  /**
   * A key of the unknown hatch under the bar (true: UNKNOWN_KEY's words; a string: these), for
   * maps that hatch where data is missing (default false).
   */
  unknown?: boolean | string;
  /** A canvas to draw the bar into instead of making one. */
  bar?: HTMLCanvasElement;
  /** An element to put the value labels into instead of making one. */
  ticks?: HTMLElement;
}

/** The colour legend: the ramp's bar from Ω = 0 to 1, value labels, a caption. */
export class Legend {
  constructor(options?: LegendOptions);
  readonly element: HTMLElement;
  readonly bar: HTMLCanvasElement;
  readonly ticks: HTMLElement;
  readonly ramp: Ramp;
  setRamp(ramp: Ramp): void;
  setOpacity(opacity: number): void;
}

/** What a readout needs of a layer: any of the package's three. */
export interface ReadoutLayer {
  getShownField(): Field | null;
  /** The async answer update() and the valueControls use (no Field on the main thread with the tile pool). */
  probe?(position: [number, number]): Promise<FieldProbe>;
  on(type: "fieldchange" | "shownchange" | "livechange", handler: () => void): unknown;
}

export interface ValueReadoutOptions {
  /** How a unit is named (default unitLabel). */
  label?: (unit: FieldUnit) => string;
  /** An element for "Ω = … at …" instead of making one. */
  value?: HTMLElement;
  /** A list element for the units instead of making one. */
  units?: HTMLElement;
  /** The text before the first position. */
  hint?: string;
  /**
   * The sentences saying which data is missing at a position (none: all of it is there); they
   * head the list, and Ω is said to be that of the restrictions loaded only.
   */
  unknown?: (lon: number, lat: number) => string[];
}

/** Ω of the field a layer draws at a position, and the units making it, strongest first. */
export class ValueReadout {
  constructor(layer: ReadoutLayer, options?: ValueReadoutOptions);
  readonly layer: ReadoutLayer;
  readonly element: HTMLElement;
  readonly value: HTMLElement;
  readonly units: HTMLElement;
  /** Shows Ω at lon/lat and the units reaching it (reads the layer's Field: getShownField). */
  show(lon: number, lat: number): { value: number; units: Array<{ unit: number; value: number }>; unknown: string[] };
  /**
   * show() from the layer's probe (a worker's answer with the tile pool, no Field on the main
   * thread); null when a later update overtook it.
   */
  update(lon: number, lat: number): Promise<{ value: number; units: FieldProbe["units"]; unknown: string[] } | null>;
  /** Whether screen readers hear each new value (aria-live polite) or not. */
  setLive(live: boolean): void;
  dispose(): void;
}

/** How a map's pointer and moves drive a readout (the adapters' valueControl). */
export interface ReadoutFollower {
  move(lon: number, lat: number): void;
  leave(): void;
  settled(): void;
  cancel(): void;
}

export function readoutFollower(readout: ValueReadout, centre: () => [number, number]): ReadoutFollower;
