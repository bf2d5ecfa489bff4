// rgeofield's tile renderer: what turns a tile of the field drawn into pixels, behind one small
// interface so that the map layers (layer-core.js and its adapters) do not care where the work
// happens. The renderer here draws on the calling thread (Field.renderTile); a renderer drawing in
// workers gives the same answer to the same call and replaces it through the layers' `renderer`
// option, the adapters unchanged.
//
//   renderer.render(z, x, y, size, { field, version, ramp, made, signal, bitmap }) → Promise<Uint8ClampedArray | ImageBitmap>
//
// `field`: the Field drawn (Field.at of the layer's field when it draws a time and altitude);
// `version`: grows whenever what is drawn changes (new data, other collections, a new snapshot,
// temporary units, the ramp), so a renderer holding copies of the field knows when to bring them
// up to date; `made`: what the field drawn is made of, for such copies — `{ data, load, live, at }`
// (the data as given, texts as they arrived, or null for a Field given as it is; its load
// options; the temporary units held, id → { feature, options, version }; the `at` drawn);
// `ramp`: the colour ramp; `signal`: an AbortSignal, aborted when the map no longer needs
// the tile (the promise then rejects with its reason, and the pixels are not wanted); `bitmap`:
// the caller takes an ImageBitmap of the pixels too (a worker makes one off the main thread;
// this renderer answers with the pixels). The pixels: size × size RGBA, row by row from the
// north-west corner.

/** Draws on the calling thread: Field.renderTile, within the call. */
export class MainThreadRenderer {
  render(z, x, y, size, { field, ramp, signal } = {}) {
    if (signal?.aborted) return Promise.reject(signal.reason);
    try {
      return Promise.resolve(field.renderTile(z, x, y, { size, ramp }));
    } catch (e) {
      return Promise.reject(e);
    }
  }

  /** Nothing to let go of. */
  dispose() {}
}
