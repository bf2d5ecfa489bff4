//! The TypeScript types of the binding's options, results and errors (format §6), added to the
//! generated `rgeofield.d.ts`. The methods name them with `unchecked_param_type` and
//! `unchecked_return_type`; none of this reaches the wasm or the JS glue's code.

use wasm_bindgen::prelude::*;

#[wasm_bindgen(typescript_custom_section)]
const TYPES: &'static str = r#"
/** Any JSON value, as the core hands back what a document held (`id`, `properties`). */
export type JsonValue = null | boolean | number | string | JsonValue[] | { [key: string]: JsonValue };

/** An instant: milliseconds since 1970 (`Date.now()`) or RFC 3339 text (format §6.3). */
export type Time = number | string;

/** A position `[x, y]` (`lonlat`: longitude, latitude in degrees) or `[x, y, z]` (z ignored). */
export type Position = [number, number] | [number, number, number];

/** A lon/lat box `[west, south, east, north]` in degrees (input coordinates in `planar`). */
export type LonLatBox = [number, number, number, number];

/** A repulsion matrix `[[a11, a12], [a21, a22]]`, symmetric positive-definite (format §1.4). */
export type Matrix2 = [[number, number], [number, number]];

/** A colour ramp by name, or colour stops `[[value, [r, g, b, a]], …]` (format §4.1). */
export type Ramp = "prototype" | "heat" | "viridis" | Array<[number, [number, number, number, number]]>;

/** The zone types of ED-318 and ED-269 (format §9.4). */
export type ZoneType = "PROHIBITED" | "REQ_AUTHORIZATION" | "CONDITIONAL" | "NO_RESTRICTION";

/** The UTC offsets of time zones: `{ NAME: [[fromMs, toMs, offsetMinutes], …] }` (format §7.1). */
export type ZoneTables = Record<string, Array<[number, number, number]>>;

/** RGeoJSON, ED-318 or ED-269 as JSON text or as a parsed object. */
export type DocumentInput = string | object;

/** One of several documents of `Field.fromDocuments`: its text, and the collection its features form. */
export type DocumentText = string | { text: string; collection?: string | null };

/** A GeoJSON LineString. */
export interface LineString {
  type: "LineString";
  coordinates: Position[];
}

/** A GeoJSON Feature holding a LineString. */
export interface LineStringFeature<P = JsonValue> {
  type: "Feature";
  geometry: LineString;
  properties: P;
  id?: string | number;
}

/** A route (format §5.1): JSON text, a LineString, a Feature holding one, or the positions. */
export type RouteInput = string | LineString | LineStringFeature<unknown> | Position[];

/** A start or goal: a position, or its JSON text. */
export type PositionInput = Position | string;

/** The options of `Field.fromRGeoJSON` and `Field.fromDocuments` (format §6.3). */
export interface LoadOptions {
  coordinates?: "lonlat" | "planar" | null;
  defaultRepulsion?: Matrix2 | null;
  collectionRepulsion?: Record<string, Matrix2> | null;
  combine?: "max" | "union" | null;
  cutoff?: number | null;
  maxDepth?: number | null;
  maxBytes?: number | null;
  maxFeatures?: number | null;
  maxPositions?: number | null;
  format?: "auto" | "rgeojson" | "ed318" | "ed269" | null;
  zoneTypes?: ZoneType[] | null;
  authorizations?: string[] | null;
  zoneRepulsion?: Partial<Record<ZoneType, Matrix2>> | null;
  collections?: string[] | null;
  timeZones?: ZoneTables | null;
}

/** The options of `toGeoJSON` (format §1.10). */
export interface ExportOptions {
  encoding?: "rgeojson" | "standard" | null;
}

/** The options of `renderArea` (format §4). */
export interface AreaOptions {
  ramp?: Ramp | null;
}

/** The options of `renderTile`: the tile's side in pixels (default 256) and the ramp. */
export interface TileOptions extends AreaOptions {
  size?: number | null;
}

/** The options of `at` (format §7.3): the instant, metres above ground, the ground's metres AMSL. */
export interface AtOptions {
  time?: Time | null;
  altitude?: number | null;
  ground?: number | null;
}

/** The options of `upsert`: from this instant on the units are inactive (format §8.1). */
export interface UpsertOptions {
  expires?: Time | null;
}

/** What a check or a plan is flown in: one instant, or a flight leaving at `departure` (format §5.4). */
export interface FlightOptions {
  limit?: number | null;
  lambda?: number | null;
  time?: Time | null;
  departure?: Time | null;
  speed?: number | null;
  altitude?: number | null;
  ground?: number | null;
}

/** The options of `checkRoute` (format §5.2–5.4); `profile`: Ω at that many points (2 … 10 000). */
export interface CheckOptions extends FlightOptions {
  tolerance?: number | null;
  profile?: number | null;
  /** A route of `[x, y, altitude]` positions flown: metres per second climbed or descended (default: no time). */
  climb?: { rate?: number | null } | null;
}

/** A band of heights to plan in, metres above ground (format §5.5). */
export interface AltitudeLayer {
  lower: number;
  upper: number;
}

/** The options of `planRoute` (format §5.5); `onProgress` gets the fraction searched, `false` cancels. */
export interface PlanOptions extends FlightOptions {
  resolution?: number | null;
  margin?: number | null;
  maxCells?: number | null;
  onProgress?: ((fraction: number) => boolean | void) | null;
  /** Plan against where each unit is when the drone gets there (a flight only; default: when `wait` is given). */
  spaceTime?: boolean | null;
  /** Hovers allowed: `max` seconds at most each, `costPerSecond` (default 0) added per second. */
  wait?: { max: number; costPerSecond?: number | null } | null;
  /** With `spaceTime`: the repulsion the flight will be filed with (default the load's); filed with it, the plan conflicts with no earlier flight. */
  repulsion?: Matrix2 | null;
  /** Bands to plan across, upwards, none overlapping; the plan's positions carry their altitude. */
  layers?: AltitudeLayer[] | null;
  /** Between layers: metres per second (default: no time) and cost per metre (default 1). */
  climb?: { rate?: number | null; cost?: number | null } | null;
}

/** The options of `fileFlight` (format §8.4): when the flight leaves, its ground speed, its repulsion. */
export interface FileFlightOptions {
  departure: Time;
  speed: number;
  repulsion?: Matrix2 | null;
}

/** The options of `conflicts`: a value at or above `limit` (in (0, 1], default 1) is a conflict. */
export interface ConflictOptions {
  limit?: number | null;
}

/**
 * Two filed flights within each other's limit (format §8.4), `a < b`: whether `a` comes into
 * `b`'s field (`aInB`) and `b` into `a`'s, from when (`start`, ms) to when (`end`) either does,
 * and the closest approach: the largest value, when (ms), and where `a` and `b` are then.
 */
export interface Conflict {
  a: string;
  b: string;
  aInB: boolean;
  bInA: boolean;
  start: number;
  end: number;
  maxValue: number;
  time: number;
  positions: [[number, number], [number, number]];
}

/** The calls `validateOptions` checks options for. */
export type OptionsKind = "load" | "render" | "check" | "plan" | "at";

/** A problem of one feature: `"error"` rejected it, `"warning"` says what was repaired (format §1.7). */
export interface Issue {
  path: string;
  message: string;
  severity: "error" | "warning";
}

/** What is known of one unit (format §6.2); `kind` is its geometry type. */
export interface UnitInfo {
  path: string;
  kind: string;
  collection: string | null;
  id: JsonValue;
  properties: JsonValue;
}

/** A zone read but not loaded (format §9.4). */
export interface ExcludedZone {
  path: string;
  identifier: string;
  reason: string;
}

/** The counts of one collection (`name` null outside LAR-backend input). */
export interface CollectionCount {
  name: string | null;
  loaded: number;
  rejected: number;
  excluded: number;
}

/** σ of one unit at a position; `unit` indexes `units`. */
export interface UnitValue {
  unit: number;
  value: number;
}

/** A stretch of segment `segment` where unit `unit` reaches the limit (format §5.2). */
export interface Violation {
  segment: number;
  unit: number;
  collection: string | null;
  enter: number;
  exit: number;
  peak: number;
}

/** The numbers of a route (format §5.2); `risk` is `Infinity` when the route reaches Ω = 1. */
export interface RouteMeasures {
  length: number;
  energy: number;
  risk: number;
  cost: number;
  maxValue: number;
  compliant: boolean;
  violations: Violation[];
}

/** Ω at evenly spaced points along a route, and their distances from the start. */
export interface RouteProfile {
  distance: Float64Array;
  value: Float64Array;
}

/** `checkRoute`'s report; `profile` only with the option `profile`. */
export interface CheckReport extends RouteMeasures {
  profile?: RouteProfile;
}

/** The properties of a plan: the check of the route, and the grid's size and cell. */
export interface PlanProperties extends RouteMeasures {
  cells: number;
  resolution: number;
  /** A space-time plan's hovers: at vertex `vertex` for `seconds` (absent when none). */
  waits?: { vertex: number; seconds: number }[];
  /** A plan across layers: metres climbed and descended (absent otherwise). */
  climbed?: number;
}

/** A planned route (format §5.5). */
export type Plan = LineStringFeature<PlanProperties>;

/** Where a change touched the field: outside these boxes it cannot change (format §8.3). */
export interface Touched {
  bounds: LonLatBox[];
}

/** What `expire` dropped: the ids, and where. */
export interface Expired extends Touched {
  ids: string[];
}

/** The units switching between two instants; `all`: more than 256 boxes, everything may change. */
export interface Switched extends Touched {
  all: boolean;
}

/** The `kind` of every Error the binding throws (format §6.4). */
export type ErrorKind =
  | "json"
  | "not-rgeojson"
  | "nothing-loaded"
  | "option"
  | "limit"
  | "input"
  | "no-route"
  | "not-compliant"
  | "cancelled"
  | "internal";

/** An Error the binding threw: branch on `kind`, a stable name (messages may be reworded). */
export interface FieldError extends Error {
  readonly kind: ErrorKind;
}
"#;
