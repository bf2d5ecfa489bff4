// Numbers and messages for people: the route panel and the search show these; the exact values
// stay in the API (checkRoute's report, the core's and the sources' messages).
//
// Ω is cut, not rounded, to 3 decimals (more when needed), so that the number read never
// contradicts the verdict computed from the exact value: a compliant max Ω of 0.99999835 reads
// "0.999", never "1.000"; a peak at or above the limit never reads below it.

/**
 * Ω for reading: cut to 3 decimals, or as many more (up to 12) as it takes for "reads below
 * `limit`" to agree with `below` (default: x < limit).
 */
export function omegaText(x, limit = 1, below = x < limit) {
  if (!Number.isFinite(x)) return "unknown";
  for (let digits = 3; digits <= 12; digits++) {
    const k = 10 ** digits;
    // x·k just under an integer by rounding error (0.29·1000) is that integer; else the cut.
    for (const cut of [Math.floor(x * k + 1e-6), Math.floor(x * k)]) {
      const text = (cut / k).toFixed(digits);
      if (Number(text) < limit === below) return text;
    }
  }
  return String(x);
}

const grouped = (x, digits) => x.toLocaleString("en", { minimumFractionDigits: digits, maximumFractionDigits: digits });

/** A distance in metres for reading: "640 m", "6.2 km", "6,224 km"; Infinity in words. */
export function metresText(x, infinite = "unbounded") {
  if (x === Infinity) return infinite;
  if (!Number.isFinite(x)) return "unknown";
  if (x > 0 && x < 0.05) return "less than 0.1 m";
  if (Math.round(Math.abs(x)) < 1000) return `${grouped(x, x !== 0 && Math.abs(x) < 10 ? 1 : 0)} m`;
  return `${grouped(x / 1000, Math.abs(x) < 100000 ? 1 : 0)} km`;
}

/** A number for reading (3 significant digits at most past the point: "25.6", "0.5"). */
const plain = (x) => (Number.isFinite(x) ? String(Number(x.toPrecision(3))) : String(x));

/**
 * Why a plan found no route, in words (the core's message, RouteError's NoRoute, keeps the exact
 * numbers); any other message is given as it is, its first letter capitalised.
 */
export function planFailureWords(message) {
  const number = "(-?[\\d.]+(?:e[-+]?\\d+)?|inf|NaN)";
  const inside = new RegExp(`the (start|goal) is inside a restriction \\(value ${number} is not below the limit ${number}\\)`).exec(message);
  if (inside) {
    const [, end, value, limit] = inside;
    return `The ${end} is inside a restricted area (Ω there is ${omegaText(Number(value), Number(limit), false)}, not below the limit ${plain(Number(limit))}): move the ${end}, or raise the limit.`;
  }
  const enclosed = new RegExp(`no compliant route within the search area \\((\\d+) cells of ${number}\\)`).exec(message);
  if (enclosed) {
    const [, cells, size] = enclosed;
    return `No route keeps below the limit within the area searched (${Number(cells).toLocaleString("en")} grid cells of about ${metresText(Number(size))}): the goal may be walled off (a road or the river is a wall at any limit); a lower λ does not help, a higher limit or other points may.`;
  }
  const reaches = new RegExp(`the best route found reaches ${number} \\(limit ${number}\\)`).exec(message);
  if (reaches) {
    const [, value, limit] = reaches;
    return `The best route found still reaches Ω ${omegaText(Number(value), Number(limit), false)} (limit ${plain(Number(limit))}) between grid points; a finer resolution may find one below it.`;
  }
  return message ? message[0].toUpperCase() + message.slice(1) : "Something went wrong.";
}

/**
 * A failed search in words, and whether trying again can help (`retry`): a place the server does
 * not know (HTTP 404) or a malformed query will not be found by asking again; a server down, slow
 * or failing (network, timeout, 5xx) may answer later.
 */
export function searchFailure(text, error) {
  const what = `"${text}"`;
  if (error?.kind === "http" && error.status === 404) {
    return { message: `No place called ${what} was found. Try another address, or type lat,lon,radius (degrees, metres).`, retry: false };
  }
  if (error?.kind === "http" && error.status >= 500) return { message: `The search for ${what} failed: the server had a problem. Try again in a moment.`, retry: true };
  if (error?.kind === "network") return { message: `The search for ${what} failed: the server cannot be reached.`, retry: true };
  if (error?.kind === "timeout") return { message: `The search for ${what} failed: the server did not answer in time.`, retry: true };
  if (error instanceof RangeError) return { message: `${what} is not a search: ${error.message}.`, retry: false };
  if (error?.kind === "http") return { message: `The search for ${what} failed: the server refused it (error ${error.status}).`, retry: false };
  return { message: `The search for ${what} failed: the answer cannot be used.`, retry: false };
}
