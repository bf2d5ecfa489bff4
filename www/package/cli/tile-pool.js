// Renders a list of tiles with N workers (node:worker_threads; N = 1: in this thread), calling
// onTile(tile, png) for each as it is done, in whatever order the workers finish them.
import { Worker } from "node:worker_threads";
import { tileRenderer } from "./tile-render.js";

/** Tiles sent to a worker at a time: enough to keep it busy, few enough to share the tail. */
const BATCH = 8;

export async function renderTiles(text, tiles, { workers, options, onTile }) {
  if (workers <= 1) return renderHere(text, tiles, options, onTile);
  let next = 0;
  const take = () => tiles.slice(next, (next += BATCH));
  const runs = Array.from({ length: Math.min(workers, Math.ceil(tiles.length / BATCH)) }, () =>
    runWorker(text, options, take, onTile),
  );
  await Promise.all(runs);
}

async function renderHere(text, tiles, options, onTile) {
  const renderer = tileRenderer(text, options);
  try {
    for (const tile of tiles) {
      onTile(tile, renderer.render(tile));
      // Let the progress bar and signals through between tiles.
      if (tiles.length > 1) await new Promise((resolve) => setImmediate(resolve));
    }
  } finally {
    renderer.free();
  }
}

/** One worker: batches from take() until it returns none, then it is closed. */
function runWorker(text, options, take, onTile) {
  return new Promise((resolve, reject) => {
    const worker = new Worker(new URL("./tile-worker.js", import.meta.url), { workerData: { text, options } });
    let pending = 0;
    const send = () => {
      const batch = take();
      pending = batch.length;
      worker.postMessage(batch.length ? batch : null);
    };
    worker.on("message", ({ tile, png }) => {
      onTile(tile, Buffer.from(png.buffer, png.byteOffset, png.length));
      if (--pending === 0) send();
    });
    worker.on("error", reject);
    worker.on("exit", (code) => (code === 0 ? resolve() : reject(new Error(`a tile worker stopped (exit code ${code})`))));
    send();
  });
}
