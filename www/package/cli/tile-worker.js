// A worker of `rgeofield tiles --workers N`: loads the document it is given once, then renders
// the tiles it is sent, posting each PNG back (its buffer transferred).
import { parentPort, workerData } from "node:worker_threads";
import { tileRenderer } from "./tile-render.js";

const renderer = tileRenderer(workerData.text, workerData.options);
parentPort.on("message", (tiles) => {
  if (tiles === null) {
    renderer.free();
    parentPort.close();
    return;
  }
  for (const tile of tiles) {
    const png = renderer.render(tile);
    const bytes = new Uint8Array(png.buffer, png.byteOffset, png.length).slice();
    parentPort.postMessage({ tile, png: bytes }, [bytes.buffer]);
  }
});
