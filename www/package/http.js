// What every source of rgeofield/sources shares: GETting a JSON document as text, read as it
// streams in up to a size limit, and the errors of such requests (SourceError and its kinds).
// Internal (not an export of the package): sources.js re-exports what is public.

/**
 * A failed request of a source. `kind`: "http" (the server answered with an error status;
 * `status` holds it), "json" (the answer is not JSON or not the expected shape), "timeout",
 * "network" (no answer at all), "size" (the answer is larger than the source's `maxBytes`; it was
 * not read past the limit), "limit" (an OGC API – Features area holds more than the source's
 * `maxPages`/`maxFeatures`: nothing of it was kept, since a part would look like the whole). The
 * message says which URL failed and why.
 */
export class SourceError extends Error {
  constructor(message, { kind, url, status = null, cause } = {}) {
    super(message, cause ? { cause } : undefined);
    this.name = "SourceError";
    this.kind = kind;
    this.url = url;
    this.status = status;
  }
}

/** The largest answer a source reads by default: 32 MiB (some 250 000 small point features). */
export const DEFAULT_MAX_BYTES = 32 * 1024 * 1024;

/** "32 MiB", "1.5 MiB", "812 KiB", "97 B". */
export function formatBytes(n) {
  const units = [["GiB", 2 ** 30], ["MiB", 2 ** 20], ["KiB", 2 ** 10]];
  for (const [unit, size] of units) {
    if (n >= size) return `${Number((n / size).toFixed(1))} ${unit}`;
  }
  return `${n} B`;
}

/** Checks a `maxBytes` option: a positive number of bytes (Infinity: no limit). */
export function checkMaxBytes(maxBytes) {
  if (!(typeof maxBytes === "number" && maxBytes > 0)) {
    throw new TypeError(`maxBytes must be a positive number of bytes (Infinity: no limit), found ${JSON.stringify(maxBytes)}`);
  }
  return maxBytes;
}

/**
 * The body of `response` as text, read chunk by chunk: once more than `maxBytes` arrived (or the
 * Content-Length says there will be), reading stops, the rest of the body is cancelled (never
 * buffered) and a SourceError of kind "size" names the size and the limit.
 */
async function readBody(response, url, maxBytes) {
  const limit = `the limit of ${formatBytes(maxBytes)} (maxBytes)`;
  const tooLarge = (what) => new SourceError(`${url}: ${what}; nothing of it was loaded`, { kind: "size", url, status: response.status });
  const declared = Number(response.headers.get("content-length") ?? NaN);
  if (declared > maxBytes) {
    await response.body?.cancel().catch(() => {});
    throw tooLarge(`the answer is ${formatBytes(declared)} (Content-Length), over ${limit}`);
  }
  if (!response.body) return "";
  const reader = response.body.getReader();
  const decoder = new TextDecoder();
  const parts = [];
  let size = 0;
  for (;;) {
    const { done, value } = await reader.read();
    if (done) break;
    size += value.byteLength;
    if (size > maxBytes) {
      await reader.cancel().catch(() => {});
      throw tooLarge(`the answer is over ${limit}: ${formatBytes(size)} had arrived when reading stopped`);
    }
    parts.push(decoder.decode(value, { stream: true }));
  }
  parts.push(decoder.decode());
  return parts.join("");
}

/**
 * GETs a JSON document: `{ text, body }`, the text as it arrived (what the core loads) and its
 * parse (for the source's own checks: shape, links). Rejects with a SourceError, or with the
 * caller's AbortError when `signal` aborted. The server's `{"error": "…"}` or OGC `{"description":
 * "…"}` body, when there is one, is part of an HTTP error's message. Bodies larger than
 * `maxBytes` are refused while they stream in. `accept`: the Accept header (application/json).
 */
export async function getDocument(url, { signal, timeout, fetch, maxBytes = DEFAULT_MAX_BYTES, accept = "application/json" }) {
  const timer = AbortSignal.timeout(timeout);
  const both = signal ? AbortSignal.any([signal, timer]) : timer;
  const failed = (e) => {
    if (signal?.aborted) return signal.reason ?? e;
    if (e instanceof SourceError) return e;
    if (timer.aborted) return new SourceError(`${url}: no answer within ${timeout / 1000} s`, { kind: "timeout", url });
    return new SourceError(`${url}: cannot reach the server (${e.message ?? e})`, { kind: "network", url, cause: e });
  };
  let text;
  let response;
  try {
    response = await fetch(url, { signal: both, headers: { accept } });
    text = await readBody(response, url, maxBytes);
  } catch (e) {
    throw failed(e);
  }
  let body;
  try {
    body = JSON.parse(text);
  } catch (e) {
    if (response.ok) {
      throw new SourceError(`${url}: the answer is cut off or not valid JSON (${e.message})`, { kind: "json", url, status: response.status });
    }
  }
  if (!response.ok) {
    const said = [body?.error, body?.description].find((d) => typeof d === "string");
    const detail = said ? `: ${said}` : "";
    throw new SourceError(`${url}: HTTP ${response.status} ${response.statusText}${detail}`.trimEnd(), {
      kind: "http",
      url,
      status: response.status,
    });
  }
  return { text, body };
}
