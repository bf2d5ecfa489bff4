// One worker of rgeofield's tile pool (pool.js), a module worker: it loads the package's wasm
// from the package's own URL (rgeofield.js beside this file), holds a copy of the field a map
// layer draws, and draws tiles of it. Each message is one tile, with the changes that bring the
// copy up to what the layer drew when it asked for the tile, applied in the order given:
//
//   { id, sync: { load?: { data, options }, remove: [id…], upsert: [[id, feature, options]…],
//     at?: { at } }, z, x, y, size, ramp }
//
// `load`: the data as the layer was given it (RGeoJSON text or object, or documents as texts) and
// its load options: a new field (the temporary units of the old one go with it); `remove` and
// `upsert`: the temporary units changed since; `at`: the time and altitude drawn (Field.at of the
// field; null: the whole field). The answer: { id, pixels } (the buffer transferred), or { id,
// error } (a message) when the data could not be loaded or the tile not drawn.
import init, { Field } from "./rgeofield.js";
import { resolveAround } from "./timezones.js";

const ready = new Promise((resolve) => {
  self.addEventListener("message", (e) => resolve(init(e.data.wasm ? { module_or_path: e.data.wasm } : undefined)), { once: true });
});

let field = null;
let at = null;
let shown = null; // field.at(at), rebuilt when the field or `at` changed
let shownStale = true;

function load({ data, options }) {
  const next = Array.isArray(data) ? Field.fromDocuments(data, options) : Field.fromRGeoJSON(data, options);
  field?.free();
  field = next;
  shownStale = true;
}

function applySync({ load: given, remove, upsert, at: moved }) {
  if (given) load(given);
  if (!field) throw new Error("the worker has no field");
  for (const id of remove) field.remove(id);
  for (const [id, feature, options] of upsert) {
    // The layer kept only the units its own field took: one this copy refuses is a defect to show.
    field.upsert(id, feature, options ?? undefined);
  }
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

async function onMessage({ data: job }) {
  if (job.type === "init") return;
  try {
    await ready;
    applySync(job.sync);
    const pixels = drawn().renderTile(job.z, job.x, job.y, { size: job.size, ramp: job.ramp });
    self.postMessage({ id: job.id, pixels }, [pixels.buffer]);
  } catch (e) {
    self.postMessage({ id: job.id, error: e instanceof Error ? e.message : String(e) });
  }
}

// One tile at a time, in the order sent: each waits for the one before (the wasm's first load).
let turn = Promise.resolve();
self.addEventListener("message", (e) => {
  turn = turn.then(() => onMessage(e));
});
