// One worker of rgeofield's tile pool (pool.js), a module worker: it loads the package's wasm
// from the package's own URL (rgeofield.js beside this file), holds a copy of the field a map
// layer draws — parsed here, from the data as the layer was given it —, draws tiles of it and
// answers questions about it. Each message carries the changes that bring the copy up to what the
// layer held when it sent the message, applied first, in the order given:
//
//   { id, sync: { load?: { data, options }, remove: [id…], upsert: [[id, feature, options]…],
//     at?: { at } }, …one of:
//     z, x, y, size, ramp,     a tile → { id, pixels } (the buffer transferred), or with
//     bitmap }                 `bitmap` → { id, image }: an ImageBitmap of them (transferred)
//     ask: { type, … }         a question about the copy (answerOf) → { id, answer }
//     ops: [[kind, …]…]        temporary changes in the order made (applyOps) → { id, answer }
//   }
//
// `load`: the data as the layer was given it (RGeoJSON text or object, or documents as texts) and
// its load options: a new field (the temporary units of the old one go with it); `remove` and
// `upsert`: the temporary units changed since (one this copy refuses is left out: the layer hears
// of it from the answer of the worker asked, `refused`); `at`: the time and altitude drawn
// (Field.at of the field; null: the whole field). A failure answers { id, error } (a message).
import { probeOf, summaryOf } from "./layer-core-answers.js";
import init, { Field } from "./rgeofield.js";
import { resolveAround } from "./timezones.js";

const ready = new Promise((resolve) => {
  self.addEventListener("message", (e) => resolve(init(e.data.wasm ? { module_or_path: e.data.wasm } : undefined)), { once: true });
});

let field = null;
let at = null;
let shown = null; // field.at(at), rebuilt when the field or `at` changed
let shownStale = true;
let refused = []; // [id, message] of the temporary units the copy refused when it last loaded data

function load({ data, options }) {
  const next = Array.isArray(data) ? Field.fromDocuments(data, options) : Field.fromRGeoJSON(data, options);
  field?.free();
  field = next;
  refused = [];
  shownStale = true;
}

/** Field.upsert; a feature refused is left out (and said in `refused` when `loading`: the units applied to new data). */
function upsertKept(id, feature, options, loading) {
  try {
    field.upsert(id, feature, options ?? undefined);
  } catch (e) {
    if (loading) refused.push([id, e instanceof Error ? e.message : String(e)]);
  }
}

function applySync({ load: given, remove, upsert, at: moved }) {
  if (given) load(given);
  if (!field) throw new Error("the worker has no field");
  for (const id of remove) field.remove(id);
  for (const [id, feature, options] of upsert) upsertKept(id, feature, options, Boolean(given));
  if (remove.length || upsert.length) shownStale = true;
  if (moved) {
    at = moved.at;
    shownStale = true;
  }
}

/** The field drawn: Field.at(at) of the copy (time zones resolved around the time, as the layer does). */
function drawn() {
  if (!at) return field;
  if (shownStale || !shown) {
    resolveAround(field, at.time);
    shown?.free();
    shown = field.at(at);
    shownStale = false;
  }
  return shown;
}

/** The answer to a question about the copy. */
function answerOf(ask) {
  switch (ask.type) {
    case "summary":
      return { ...summaryOf(ask.shown ? drawn() : field, ask.units), refused };
    case "probe":
      return probeOf(drawn(), ask.lon, ask.lat);
    case "switched": {
      // New time-zone tables may change the field at any instant: everything then.
      const zoned = resolveAround(field, ask.to);
      if (zoned?.resolved.length) return { all: true, bounds: [] };
      return field.switchedBetween(ask.from, ask.to);
    }
    default:
      throw new Error(`a tile worker does not know the question "${ask.type}"`);
  }
}

/** Temporary changes in the order the layer made them: each one's result, or its error. */
function applyOps(ops) {
  shownStale = true;
  return ops.map(([kind, a, b, c]) => {
    try {
      if (kind === "upsert") return { result: field.upsert(a, b, c ?? undefined) };
      if (kind === "remove") return { result: field.remove(a) };
      return { result: field.expire(a) };
    } catch (e) {
      return { error: e instanceof Error ? e.message : String(e) };
    }
  });
}

async function onMessage({ data: job }) {
  if (job.type === "init") return;
  try {
    await ready;
    applySync(job.sync);
    if (job.ask) return self.postMessage({ id: job.id, answer: answerOf(job.ask) });
    if (job.ops) return self.postMessage({ id: job.id, answer: applyOps(job.ops) });
    const pixels = drawn().renderTile(job.z, job.x, job.y, { size: job.size, ramp: job.ramp });
    if (job.bitmap && typeof createImageBitmap === "function") {
      // Made here, not on the page's thread: the map takes the bitmap as it is (MapLibre).
      const image = await createImageBitmap(new ImageData(pixels, job.size, job.size));
      return self.postMessage({ id: job.id, image }, [image]);
    }
    self.postMessage({ id: job.id, pixels }, [pixels.buffer]);
  } catch (e) {
    self.postMessage({ id: job.id, error: e instanceof Error ? e.message : String(e) });
  }
}

// One message at a time, in the order sent: each waits for the one before (the wasm's first load).
let turn = Promise.resolve();
self.addEventListener("message", (e) => {
  turn = turn.then(() => onMessage(e));
});
