// A drawn tile onto the canvas a map library shows (Leaflet's tiles, OpenLayers' tile images).
// A worker's ImageBitmap is handed to the canvas as it is (a "bitmaprenderer" context: no copy
// and no conversion of the pixels on this thread, where putting pixels in a "2d" context converts
// each of them and the canvas copies them again for the compositor); pixels drawn on this thread
// (`workers: 0`) go in through a "2d" context. A canvas keeps the kind of context it was first
// given: one showing bitmaps takes later pixels as a bitmap of them, one holding a "2d" context
// draws later bitmaps into it.

/** canvas → { bitmaps: shows ImageBitmaps, shown: how many images it was given } */
const canvases = new WeakMap();

/**
 * Shows `image` on `canvas`: an ImageBitmap (closed once shown), the RGBA pixels of the whole
 * canvas (a Uint8ClampedArray), or null to clear it. Returns a promise only when pixels must first
 * become a bitmap (a canvas that shows bitmaps given pixels); the canvas shows the last image
 * given, whichever is ready first, and is cleared when those pixels cannot become a bitmap.
 */
export function showTileImage(canvas, image) {
  const isBitmap = typeof ImageBitmap === "function" && image instanceof ImageBitmap;
  let state = canvases.get(canvas);
  if (!state) {
    if (image === null) return; // a new canvas is clear, and takes either kind of context still
    state = { bitmaps: isBitmap, shown: 0 };
    canvases.set(canvas, state);
  }
  const shown = ++state.shown;
  if (state.bitmaps) {
    const renderer = canvas.getContext("bitmaprenderer");
    if (isBitmap || image === null) return void renderer.transferFromImageBitmap(image);
    return createImageBitmap(new ImageData(image, canvas.width, canvas.height)).then(
      (bitmap) => {
        if (state.shown === shown) renderer.transferFromImageBitmap(bitmap);
        else bitmap.close();
      },
      // Pixels that cannot become a bitmap leave the tile empty (unknown), not an older image.
      () => state.shown === shown && renderer.transferFromImageBitmap(null),
    );
  }
  const context = canvas.getContext("2d");
  if (image && !isBitmap) return void context.putImageData(new ImageData(image, canvas.width, canvas.height), 0, 0);
  context.clearRect(0, 0, canvas.width, canvas.height);
  if (isBitmap) {
    context.drawImage(image, 0, 0);
    image.close();
  }
}
