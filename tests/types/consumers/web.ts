// A consumer of "rgeofield" in a browser or bundler (the web build): init first, then Field.
import init, { Field, type TileOptions } from "rgeofield";

export async function drawTile(canvas: HTMLCanvasElement, text: string): Promise<void> {
  await init();
  const field = Field.fromDocuments([text, { text, collection: "COPY" }], { combine: "union" });
  const options: TileOptions = { size: canvas.width, ramp: "viridis" };
  const pixels = field.renderTile(12, 1058, 1539, options);
  canvas.getContext("2d")?.putImageData(new ImageData(pixels, canvas.width, canvas.height), 0, 0);
  field.free();
}

// @ts-expect-error: documents are texts or { text, collection }, not parsed objects
Field.fromDocuments([{ type: "FeatureCollection", features: [] }]);
