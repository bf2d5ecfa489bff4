// The colour legend, drawn by the library itself so that it matches the tiles for any ramp: a
// planar field with one point and A = I has Ω(x, 0) = exp(-x²); one row rendered over x in
// [0, SPAN] holds every value, and each legend pixel takes the pixel whose Ω is its value. Below
// it, the key of what is not Ω at all: the hatch of the areas whose restrictions are unknown.
import { Field } from "rgeofield";
import { paintHatch } from "./unknown.js";

const SPAN = 4; // exp(-16) ≈ 1e-7: the far end is Ω = 0 for every 8-bit ramp
const SAMPLES = 2048; // steps of at most ~0.002 in Ω, finer than one 8-bit level
const TICKS = [0, 0.25, 0.5, 0.75, 1];

/** RGBA colours of `width` evenly spaced values 0…1 under `ramp`. */
export function rampColours(ramp, width) {
  const probe = Field.fromRGeoJSON({ type: "Point", coordinates: [0, 0], repulsion: [[1, 0], [0, 1]] }, { coordinates: "planar" });
  try {
    const row = probe.renderArea(0, -1e-3, SPAN, 1e-3, SAMPLES, 1, { ramp });
    const out = new Uint8ClampedArray(width * 4);
    for (let j = 0; j < width; j++) {
      const value = j / (width - 1);
      const x = value > 0 ? Math.sqrt(-Math.log(value)) : SPAN;
      const i = Math.min(SAMPLES - 1, Math.max(0, Math.round((x * SAMPLES) / SPAN - 0.5)));
      out.set(row.subarray(4 * i, 4 * i + 4), 4 * j);
    }
    return out;
  } finally {
    probe.free();
  }
}

/** Draws the bar (canvas) and its value labels (an element for the ticks). */
export function drawLegend(canvas, ticks, ramp) {
  const { width, height } = canvas;
  const colours = rampColours(ramp, width);
  const image = new ImageData(width, height);
  for (let y = 0; y < height; y++) image.data.set(colours, y * width * 4);
  canvas.getContext("2d").putImageData(image, 0, 0);
  ticks.replaceChildren(
    ...TICKS.map((t) => {
      const span = document.createElement("span");
      span.style.left = `${t * 100}%`;
      span.textContent = String(t);
      return span;
    }),
  );
}

/** What the bar means, in words: Ω 0 is "no restriction loaded here", not "free". */
export const LEGEND_CAPTION = "Ω, the potential field of the restrictions loaded: 0 none of them near, 1 restricted";
export const UNKNOWN_KEY = "Hatched grey: restrictions unknown (their data failed to load or has not arrived yet), never free";

/**
 * Writes the caption of `figure` (the legend) and adds, once, the key of the unknown areas: a
 * swatch of their hatch and its meaning.
 */
export function drawUnknownKey(figure) {
  const caption = figure.querySelector("figcaption");
  if (caption) caption.textContent = LEGEND_CAPTION;
  if (figure.querySelector(".legend-unknown")) return;
  const row = document.createElement("p");
  row.className = "legend-unknown";
  Object.assign(row.style, { margin: "0.3rem 0 0", fontSize: "0.8rem" }); // (the CSSOM: allowed by the page's policy)
  const swatch = document.createElement("canvas");
  Object.assign(swatch, { width: 28, height: 14 });
  swatch.setAttribute("aria-hidden", "true");
  swatch.style.verticalAlign = "middle";
  const ctx = swatch.getContext("2d");
  const all = new Path2D();
  all.rect(0, 0, swatch.width, swatch.height);
  paintHatch(ctx, all, swatch.width, swatch.height);
  const text = document.createElement("span");
  text.textContent = UNKNOWN_KEY;
  row.append(swatch, " ", text);
  figure.append(row);
}
