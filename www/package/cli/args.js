// Command-line arguments of the rgeofield CLI: node:util's parseArgs, and readers for the values
// the commands take (positions, boxes, zoom ranges, tile addresses). Every reader throws a
// UsageError saying what was expected; the CLI prints it with the command's usage, exit status 2.
import { parseArgs } from "node:util";

/** An argument the command cannot use: the CLI prints the message and exits with status 2. */
export class UsageError extends Error {
  constructor(message) {
    super(message);
    this.name = "UsageError";
  }
}

/**
 * Parses `argv` for a command: `options` as parseArgs takes them (plus `help`), `positionals`
 * the names of the positional arguments required (a name ending in "…" takes one or more).
 * Returns { values, positionals } or null when --help was asked for.
 */
export function parseCommand(argv, { options = {}, positionals = [] }) {
  const { args, restore } = shieldNegatives(argv, options);
  let parsed;
  try {
    parsed = parseArgs({
      args,
      options: { ...options, help: { type: "boolean", short: "h" } },
      allowPositionals: true,
      strict: true,
    });
  } catch (e) {
    throw new UsageError(e.message.replace(/\. To specify a positional argument.*$/s, ""));
  }
  if (parsed.values.help) return null;
  parsed.positionals = parsed.positionals.map(restore);
  const many = positionals.at(-1)?.endsWith("…");
  const least = positionals.length;
  const got = parsed.positionals.length;
  if (got < least || (!many && got > least)) {
    const expected = positionals.join(" ");
    throw new UsageError(`expected ${expected}, found ${got} argument${got === 1 ? "" : "s"}`);
  }
  return parsed;
}

/**
 * Arguments that start with a minus and a digit (west longitudes: -86.9,40.4) are values, not
 * options: after a string option they become its value (`--bbox=-87,…`), elsewhere they stand in
 * as placeholders while parseArgs reads the rest, and `restore` gives them back.
 */
function shieldNegatives(argv, options) {
  const held = [];
  const args = [];
  for (const arg of argv) {
    if (!/^-[\d.]/.test(arg)) {
      args.push(arg);
      continue;
    }
    const prev = args.at(-1);
    const name = prev?.startsWith("--") && !prev.includes("=") ? prev.slice(2) : null;
    if (name && options[name]?.type === "string") args[args.length - 1] = `${prev}=${arg}`;
    else args.push(`\u0000${held.push(arg) - 1}`);
  }
  const restore = (p) => (p.startsWith("\u0000") ? held[Number(p.slice(1))] : p);
  return { args, restore };
}

/** A finite number; `what` names it in the error. */
export function number(text, what) {
  const v = text === undefined || text.trim() === "" ? NaN : Number(text);
  if (!Number.isFinite(v)) throw new UsageError(`${what} must be a number, found "${text}"`);
  return v;
}

/** An integer in [min, max]. */
export function integer(text, what, min, max) {
  const v = number(text, what);
  if (!Number.isInteger(v) || v < min || v > max) {
    throw new UsageError(`${what} must be an integer from ${min} to ${max}, found "${text}"`);
  }
  return v;
}

/** `LON,LAT` in degrees, as a position [lon, lat]. */
export function lonLat(text, what) {
  const parts = text.split(",");
  if (parts.length !== 2) throw new UsageError(`${what} must be LON,LAT in degrees, found "${text}"`);
  const [lon, lat] = parts.map((p, i) => number(p, `${what}'s ${i === 0 ? "longitude" : "latitude"}`));
  if (Math.abs(lon) > 180 || Math.abs(lat) > 90) {
    throw new UsageError(`${what} must have a longitude in [-180, 180] and a latitude in [-90, 90], found "${text}"`);
  }
  return [lon, lat];
}

/** `W,S,E,N` in degrees: a box with W < E and S < N, latitudes within Web Mercator's ±85.0511°. */
export function bbox(text) {
  const parts = text.split(",");
  if (parts.length !== 4) throw new UsageError(`--bbox must be W,S,E,N in degrees, found "${text}"`);
  const [w, s, e, n] = parts.map((p, i) => number(p, `--bbox's ${["west", "south", "east", "north"][i]}`));
  if (!(w >= -180 && e <= 180 && w < e)) throw new UsageError(`--bbox: west and east must be in [-180, 180] with west < east, found "${text}"`);
  if (!(s >= -85.0511 && n <= 85.0511 && s < n)) {
    throw new UsageError(`--bbox: south and north must be in [-85.0511, 85.0511] with south < north, found "${text}"`);
  }
  return [w, s, e, n];
}

/** `Z` or `Z0-Z1`: the zoom levels, 0–24 (tiles the CLI writes), in order. */
export function zooms(text) {
  const m = /^(\d+)(?:-(\d+))?$/.exec(text);
  if (!m) throw new UsageError(`--zooms must be Z or Z0-Z1 (such as 8-14), found "${text}"`);
  const lo = integer(m[1], "--zooms' first zoom", 0, 24);
  const hi = m[2] === undefined ? lo : integer(m[2], "--zooms' last zoom", 0, 24);
  if (hi < lo) throw new UsageError(`--zooms: the first zoom must not pass the last, found "${text}"`);
  return [lo, hi];
}

/** `Z/X/Y`: a Web Mercator tile (x, y below 2^z; z at most 30). */
export function tileAddress(text) {
  const m = /^(\d+)\/(\d+)\/(\d+)$/.exec(text);
  if (!m) throw new UsageError(`the tile must be Z/X/Y (such as 12/1043/1532), found "${text}"`);
  const z = integer(m[1], "the tile's zoom", 0, 30);
  const x = integer(m[2], "the tile's x", 0, 2 ** z - 1);
  const y = integer(m[3], "the tile's y", 0, 2 ** z - 1);
  return [z, x, y];
}
