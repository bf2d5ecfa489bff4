// Rendering tiles as PNG for `rgeofield tiles`: one Field from the document's text, each tile
// renderTile'd and encoded. Used in-process (--workers 1) and by each worker (tile-worker.js).
import { Field } from "../node/index.js";
import { encodePng } from "./png.js";

/** A renderer of one document: render([z, x, y]) → PNG bytes; free() releases the field. */
export function tileRenderer(text, options) {
  const field = Field.fromRGeoJSON(text);
  return {
    render: ([z, x, y]) => encodePng(field.renderTile(z, x, y, options), options.size, options.size),
    free: () => field.free(),
  };
}
