// The demo page: loads the web build of rgeofield, evaluates the field of data/demo.rgeojson on
// a lon/lat grid (one sample per pixel centre) and draws it with the prototype's colour ramp
// (DESIGN §4) at opacity 0.5 over a plain background. No framework, no map library yet.
import init, { Field } from "/pkg/rgeofield.js";

const DATA_URL = "data/demo.rgeojson";
/** Margin around the data's bounding box, in metres. */
const MARGIN_M = 600;
const METRES_PER_DEGREE = (6378137 * Math.PI) / 180;

const $ = (id) => document.getElementById(id);

/** Members that hold no positions (matrices, attributes, the LAR-backend search circle). */
const NOT_POSITIONS = new Set(["properties", "repulsion", "shape", "search", "location"]);

/** Bounding box [west, south, east, north] of every position in a GeoJSON-like value. */
function bboxOf(value, box = [Infinity, Infinity, -Infinity, -Infinity]) {
  if (Array.isArray(value)) {
    if (typeof value[0] === "number" && typeof value[1] === "number") {
      box[0] = Math.min(box[0], value[0]);
      box[1] = Math.min(box[1], value[1]);
      box[2] = Math.max(box[2], value[0]);
      box[3] = Math.max(box[3], value[1]);
    } else {
      for (const v of value) bboxOf(v, box);
    }
  } else if (value && typeof value === "object") {
    for (const [key, v] of Object.entries(value)) {
      if (!NOT_POSITIONS.has(key)) bboxOf(v, box);
    }
  }
  return box;
}

/**
 * The area to draw: the data's box plus a margin, widened so that a pixel is square in metres
 * at the box's centre latitude, for a canvas of `width` × `height` pixels.
 */
function viewOf(box, width, height) {
  const lat = (box[1] + box[3]) / 2;
  const lon = (box[0] + box[2]) / 2;
  const kx = METRES_PER_DEGREE * Math.cos((lat * Math.PI) / 180); // metres per degree of longitude
  const ky = METRES_PER_DEGREE;
  let halfW = ((box[2] - box[0]) / 2) * kx + MARGIN_M; // metres
  let halfH = ((box[3] - box[1]) / 2) * ky + MARGIN_M;
  if (halfW / halfH < width / height) halfW = (halfH * width) / height;
  else halfH = (halfW * height) / width;
  return { west: lon - halfW / kx, east: lon + halfW / kx, south: lat - halfH / ky, north: lat + halfH / ky };
}

/** Pixel-centre positions [lon0, lat0, lon1, lat1, …], row by row from the north-west corner. */
function pixelCentres(view, width, height) {
  const xy = new Float64Array(width * height * 2);
  const dx = (view.east - view.west) / width;
  const dy = (view.north - view.south) / height;
  let k = 0;
  for (let j = 0; j < height; j++) {
    const lat = view.north - (j + 0.5) * dy;
    for (let i = 0; i < width; i++) {
      xy[k++] = view.west + (i + 0.5) * dx;
      xy[k++] = lat;
    }
  }
  return xy;
}

/** DESIGN §4 ramp: R = 255Ω, G = 255(1 − Ω), B = 0, A = 255Ω + 150(1 − Ω), straight alpha. */
function colour(values, width, height) {
  const rgba = new Uint8ClampedArray(width * height * 4); // rounds as the ramp specifies
  for (let p = 0; p < values.length; p++) {
    const w = values[p];
    rgba[4 * p] = 255 * w;
    rgba[4 * p + 1] = 255 * (1 - w);
    rgba[4 * p + 2] = 0;
    rgba[4 * p + 3] = 255 * w + 150 * (1 - w);
  }
  return new ImageData(rgba, width, height);
}

function drawBackground(ctx, width, height) {
  ctx.fillStyle = "#f4f1ea";
  ctx.fillRect(0, 0, width, height);
  ctx.strokeStyle = "#d8d2c4";
  for (let x = 0; x <= width; x += 40) ctx.strokeRect(x + 0.5, -1, 0, height + 2);
  for (let y = 0; y <= height; y += 40) ctx.strokeRect(-1, y + 0.5, width + 2, 0);
}

function showIssues(issues) {
  const list = $("issues");
  list.replaceChildren(
    ...(issues.length ? issues : [{ path: "", message: "none: every feature loaded" }]).map(({ path, message }) => {
      const li = document.createElement("li");
      li.textContent = path ? `${path}: ${message}` : message;
      return li;
    }),
  );
}

function followPointer(canvas, field, view) {
  canvas.addEventListener("pointermove", (e) => {
    const r = canvas.getBoundingClientRect();
    const lon = view.west + ((e.clientX - r.left) / r.width) * (view.east - view.west);
    const lat = view.north - ((e.clientY - r.top) / r.height) * (view.north - view.south);
    $("probe").textContent = `Ω(${lon.toFixed(5)}, ${lat.toFixed(5)}) = ${field.valueAt(lon, lat).toFixed(4)}`;
  });
}

async function main() {
  await init();
  const response = await fetch(DATA_URL);
  if (!response.ok) throw new Error(`${DATA_URL}: HTTP ${response.status}`);
  const text = await response.text();
  const field = Field.fromRGeoJSON(text, { coordinates: "lonlat" });

  const canvas = $("field");
  const { width, height } = canvas;
  const view = viewOf(bboxOf(JSON.parse(text)), width, height);
  drawBackground($("base").getContext("2d"), width, height);

  const t0 = performance.now();
  const values = field.sample(pixelCentres(view, width, height));
  const t1 = performance.now();
  canvas.getContext("2d").putImageData(colour(values, width, height), 0, 0);

  $("unit-count").textContent = String(field.unitCount);
  $("bounds").textContent =
    `lon ${view.west.toFixed(4)} … ${view.east.toFixed(4)}, lat ${view.south.toFixed(4)} … ${view.north.toFixed(4)}`;
  $("timing").textContent = `${values.length} samples in ${(t1 - t0).toFixed(1)} ms`;
  showIssues(field.issues);
  followPointer(canvas, field, view);

  $("status").textContent = `${field.unitCount} units loaded, ${field.issues.length} rejected.`;
  $("status").dataset.state = "ready";
  // For browser tests: the loaded field and what was drawn.
  window.rgeofieldDemo = { field, view, width, height, values };
}

main().catch((e) => {
  $("status").textContent = `The demo failed: ${e.message ?? e}`;
  $("status").dataset.state = "error";
  console.error(e);
});
