// rgeofield/timezones: UTC offsets of time zones from Intl, for weekly schedules that name a zone.

/** One interval of a zone's table: [fromMs, toMs, offsetMinutes] (offset = local time − UTC). */
export type ZoneRow = [fromMs: number, toMs: number, offsetMinutes: number];

/** What Field.setTimeZones and the load option `timeZones` take: rows by IANA zone name. */
export type ZoneTables = Record<string, ZoneRow[]>;

/** The fields resolveTimeZones works with (a Field of "rgeofield"). */
export interface ZonedField {
  unresolvedTimeZones(from: number | string, to?: number | string): string[];
  setTimeZones(tables: ZoneTables): void;
}

/** How far beyond the span asked resolveTimeZones makes tables (ms): more than the core's week. */
export const TABLE_MARGIN: number;

/** Whether the JavaScript engine knows zone `name` (Intl accepts it). */
export function isKnownZone(name: string): boolean;

/** Local time minus UTC in zone `name` at `ms`, in minutes; throws a RangeError for an unknown zone. */
export function utcOffset(name: string, ms: number): number;

/**
 * The offsets of zone `name` from `fromMs` to `toMs`: contiguous rows covering exactly that span.
 * Throws a RangeError for an unknown zone or a span that is not two finite times in order.
 */
export function zoneTable(name: string, fromMs: number, toMs: number): ZoneRow[];

/**
 * Gives `field` the tables of the zones not resolved from `fromMs` to `toMs`, made TABLE_MARGIN
 * beyond it. `resolved`: the zones given a table; `unknown`: zones the engine does not know (their
 * schedules keep counting as active); `from`, `to`: the span of the tables made (ms).
 */
export function resolveTimeZones(
  field: ZonedField,
  fromMs: number,
  toMs?: number,
): { resolved: string[]; unknown: string[]; from: number; to: number };

/** resolveAround resolves from this long before an instant (ms)… */
export const AROUND_BEFORE: number;
/** …to this long after it (ms). */
export const AROUND_AFTER: number;

/**
 * When some of `field`'s schedules are not resolved at `time` (ms or RFC 3339) in a zone the engine
 * knows, resolveTimeZones from AROUND_BEFORE before it to AROUND_AFTER after it, and its answer;
 * null when nothing was to be done.
 */
export function resolveAround(
  field: ZonedField & { readonly timeZones: string[] },
  time: number | string | null | undefined,
): { resolved: string[]; unknown: string[]; from: number; to: number } | null;
