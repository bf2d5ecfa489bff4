// rgeofield/timezones: the UTC offsets of time zones, read from the JavaScript engine's Intl, for
// the weekly schedules that name a zone (properties.time.weekly.timeZone, format §7.1).
//
//   import { resolveTimeZones } from "rgeofield/timezones";
//   const field = Field.fromRGeoJSON(text);
//   resolveTimeZones(field, Date.now(), Date.now() + 7 * 86_400_000);   // then field.at({ time })
//
// The wasm holds no time-zone database (docs/decisions.md, "Time zones"): a field names the zones
// its schedules need (field.timeZones) and takes, per zone, a table of contiguous intervals
// [fromMs, toMs, offsetMinutes] (field.setTimeZones). It evaluates a schedule from its table at
// instants at least a week inside the table, and counts it as active anywhere else — so tables
// are made TABLE_MARGIN beyond the span asked. The offsets are found by probing Intl every
// STEP and bisecting each change to the millisecond (changes fall on whole seconds).

const SECOND = 1000;
const MINUTE = 60 * SECOND;
const HOUR = 60 * MINUTE;
const DAY = 24 * HOUR;

/** Probing step: an offset change is found within it (zones change at most a few times a year). */
const STEP = HOUR;

/** How far beyond the span asked resolveTimeZones makes tables: more than the core's week. */
export const TABLE_MARGIN = 8 * DAY;

/** One Intl.DateTimeFormat per zone name (making one is the costly part). */
const formats = new Map();
/** Names the engine does not know. */
const unknownNames = new Set();

/** The formatter of zone `name`; throws a RangeError when the engine knows no such zone. */
function formatter(name) {
  let f = formats.get(name);
  if (!f) {
    f = new Intl.DateTimeFormat("en-US", {
      timeZone: name,
      hourCycle: "h23",
      era: "short",
      year: "numeric",
      month: "numeric",
      day: "numeric",
      hour: "numeric",
      minute: "numeric",
      second: "numeric",
    });
    formats.set(name, f);
  }
  return f;
}

/** Whether the engine knows zone `name` (Intl accepts it). */
export function isKnownZone(name) {
  if (unknownNames.has(name)) return false;
  try {
    formatter(name);
    return true;
  } catch (e) {
    if (!(e instanceof RangeError)) throw e;
    unknownNames.add(name);
    return false;
  }
}

/** Local time minus UTC in zone `name` at `ms` (ms since 1970), in minutes. */
export function utcOffset(name, ms) {
  const parts = formatter(name).formatToParts(ms);
  const part = (type) => parts.find((p) => p.type === type)?.value;
  const year = Number(part("year"));
  const local = new Date(0);
  local.setUTCFullYear(part("era") === "BC" ? 1 - year : year, Number(part("month")) - 1, Number(part("day")));
  local.setUTCHours(Number(part("hour")), Number(part("minute")), Number(part("second")), 0);
  return (local.getTime() - Math.floor(ms / SECOND) * SECOND) / MINUTE;
}

/** The first instant in (lo, hi] (ms) whose offset differs from `offset`, that at `lo`. */
function change(name, lo, hi, offset) {
  while (hi - lo > 1) {
    const mid = Math.floor((lo + hi) / 2);
    if (utcOffset(name, mid) === offset) lo = mid;
    else hi = mid;
  }
  return hi;
}

/**
 * The UTC offsets of zone `name` (an IANA name) from `fromMs` to `toMs`: contiguous rows
 * [fromMs, toMs, offsetMinutes] covering exactly that span, one per offset in force (local time
 * = UTC + offset), what Field.setTimeZones takes. Throws a RangeError for a zone the engine does
 * not know, or a span that is not two finite times in order.
 */
export function zoneTable(name, fromMs, toMs) {
  if (!(Number.isFinite(fromMs) && Number.isFinite(toMs) && fromMs < toMs)) {
    throw new RangeError(`zoneTable("${name}", from, to) takes two times in ms with from before to, found ${fromMs} and ${toMs}`);
  }
  const rows = [];
  let start = fromMs;
  let offset = utcOffset(name, fromMs);
  for (let t = fromMs; t < toMs - 1; ) {
    const next = Math.min(t + STEP, toMs - 1);
    if (utcOffset(name, next) === offset) {
      t = next;
      continue;
    }
    const at = change(name, t, next, offset);
    rows.push([start, at, offset]);
    start = at;
    offset = utcOffset(name, at);
    t = at;
  }
  rows.push([start, toMs, offset]);
  return rows;
}

/**
 * Gives `field` the tables of the zones its schedules name that are not resolved from `fromMs`
 * to `toMs` (field.unresolvedTimeZones), made TABLE_MARGIN beyond that span, so that its
 * schedules are exact across daylight-saving changes there. Returns { resolved, unknown, from,
 * to }: the zones given a table, those the engine does not know (their schedules keep counting
 * as active), and the span of the tables made.
 */
export function resolveTimeZones(field, fromMs, toMs = fromMs) {
  if (!(Number.isFinite(fromMs) && Number.isFinite(toMs) && fromMs <= toMs)) {
    throw new RangeError(`resolveTimeZones(field, from, to) takes two times in ms with from not after to, found ${fromMs} and ${toMs}`);
  }
  const from = fromMs - TABLE_MARGIN;
  const to = toMs + TABLE_MARGIN;
  const tables = {};
  const unknown = [];
  for (const name of field.unresolvedTimeZones(fromMs, toMs)) {
    if (isKnownZone(name)) tables[name] = zoneTable(name, from, to);
    else unknown.push(name);
  }
  const resolved = Object.keys(tables);
  if (resolved.length) field.setTimeZones(tables);
  return { resolved, unknown, from, to };
}

/** resolveAround resolves from this long before an instant… */
export const AROUND_BEFORE = 7 * DAY;
/** …to this long after it (a month: moving the time shown rarely leaves it). */
export const AROUND_AFTER = 31 * DAY;

/**
 * What a map or a route check at one instant needs: when some of `field`'s schedules are not
 * resolved at `time` (ms or an RFC 3339 string) in a zone the engine knows, resolveTimeZones from
 * AROUND_BEFORE before it to AROUND_AFTER after it, and its answer; null when nothing was to be
 * done (no time, no zone, resolved already, or only zones the engine does not know).
 */
export function resolveAround(field, time) {
  const ms = typeof time === "string" ? Date.parse(time) : time;
  if (!Number.isFinite(ms) || field.timeZones.length === 0) return null;
  if (!field.unresolvedTimeZones(ms).some(isKnownZone)) return null;
  return resolveTimeZones(field, ms - AROUND_BEFORE, ms + AROUND_AFTER);
}
