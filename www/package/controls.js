// rgeofield/controls: the colour legend and the value under the cursor, free of any map library.
// rgeofield/leaflet, rgeofield/maplibre and rgeofield/openlayers put them on their maps
// (legendControl, valueControl: controls-leaflet.js, controls-maplibre.js,
// controls-openlayers.js); a page can also place them anywhere itself.
//
//   const legend = new Legend({ ramp: "viridis" });     panel.append(legend.element);
//   const readout = new ValueReadout(layer);            readout.show(lon, lat);
//
// The legend is drawn by the library itself, so it matches the tiles for any ramp: a planar field
// with one point and A = I has Ω(x, 0) = exp(−x²); one row rendered over x in [0, SPAN] holds
// every value, and each legend pixel takes the pixel whose Ω is its value. Ω is that of the
// restrictions loaded only: where a source holds no data (its load failed, or has not arrived
// yet) nothing is known, which a map shows with the unknown hatch (paintUnknown) and the legend
// keys when asked (the `unknown` option).
import { Field } from "./rgeofield.js";

const SPAN = 4; // exp(−16) ≈ 1e−7: the far end is Ω = 0 for every 8-bit ramp
const SAMPLES = 2048; // steps of at most ~0.002 in Ω, finer than one 8-bit level
export const LEGEND_TICKS = Object.freeze([0, 0.25, 0.5, 0.75, 1]);

/** RGBA colours of `width` evenly spaced values 0…1 under `ramp` (as the tiles draw them). */
export function rampColours(ramp, width) {
  const probe = Field.fromRGeoJSON({ type: "Point", coordinates: [0, 0], repulsion: [[1, 0], [0, 1]] }, { coordinates: "planar" });
  try {
    const row = probe.renderArea(0, -1e-3, SPAN, 1e-3, SAMPLES, 1, { ramp });
    const out = new Uint8ClampedArray(width * 4);
    for (let j = 0; j < width; j++) {
      const value = width > 1 ? j / (width - 1) : 0;
      const x = value > 0 ? Math.sqrt(-Math.log(value)) : SPAN;
      const i = Math.min(SAMPLES - 1, Math.max(0, Math.round((x * SAMPLES) / SPAN - 0.5)));
      out.set(row.subarray(4 * i, 4 * i + 4), 4 * j);
    }
    return out;
  } finally {
    probe.free();
  }
}

/** The unknown hatch: a neutral grey no ramp has, almost opaque, with light stripes. */
export const UNKNOWN_HATCH = Object.freeze({ fill: "rgba(110, 110, 110, 0.8)", stripe: "rgba(225, 225, 225, 0.85)", spacing: 10, width: 2 });
/** The legend's caption by default: Ω 0 is "no restriction loaded near", not "free". */
export const LEGEND_CAPTION = "Ω, the potential field of the restrictions loaded: 0 none of them near, 1 restricted";
/** The legend's key of the hatch by default (the `unknown: true` option). */
export const UNKNOWN_KEY = "Hatched grey: restrictions unknown (their data failed to load or has not arrived yet), never free";

/**
 * One tile of the hatch, UNKNOWN_HATCH.spacing px square: the grey and the stripes x + y = 0, s
 * and 2s through it, so that tiles side by side make the stripes x + y = k·s of the whole plane.
 */
let hatchTile = null;
function unknownTile() {
  if (hatchTile) return hatchTile;
  const s = UNKNOWN_HATCH.spacing;
  const tile = typeof OffscreenCanvas === "function" ? new OffscreenCanvas(s, s) : Object.assign(document.createElement("canvas"), { width: s, height: s });
  const ctx = tile.getContext("2d");
  ctx.fillStyle = UNKNOWN_HATCH.fill;
  ctx.fillRect(0, 0, s, s);
  ctx.strokeStyle = UNKNOWN_HATCH.stripe;
  ctx.lineWidth = UNKNOWN_HATCH.width;
  ctx.beginPath();
  for (const c of [0, s, 2 * s]) {
    // Past the tile's edges both ways, so that no line end falls inside it.
    ctx.moveTo(c - 2 * s, 2 * s);
    ctx.lineTo(c + s, -s);
  }
  ctx.stroke();
  hatchTile = tile;
  return tile;
}

/**
 * Fills `path` (a Path2D; omitted: the whole `width` × `height`) on the 2D context `ctx` with the
 * unknown hatch, stripes running from the bottom left to the top right: one fill with a pattern
 * of one tile (the grey with its stripes), not a fill, a clip and a stroke across the canvas.
 */
export function paintUnknown(ctx, width, height, path) {
  ctx.save();
  ctx.fillStyle = ctx.createPattern(unknownTile(), "repeat");
  if (path) ctx.fill(path);
  else ctx.fillRect(0, 0, width, height);
  ctx.restore();
}

/**
 * Styles of the parts a control makes (set through the CSSOM, which a strict
 * Content-Security-Policy allows): dark text on white (WCAG AA), the labels under the bar.
 */
const PANEL_STYLE = { background: "#ffffff", color: "#1a1a1a", padding: "4px 8px", font: "12px/1.4 system-ui, sans-serif", borderRadius: "4px", margin: "0" };
const TICKS_STYLE = { position: "relative", height: "1.4em", width: "256px" };
const TICK_STYLE = { position: "absolute", transform: "translateX(-50%)" };

/** An element `tag` with a class, made in the page's document. */
function make(tag, className) {
  const el = document.createElement(tag);
  if (className) el.className = className;
  return el;
}

/**
 * The legend: a bar of the ramp's colours from Ω = 0 to 1, value labels under it, a caption.
 * Options: `ramp`, `opacity` (of the bar, as the layer's), `caption`, `unknown` (true, or the
 * words: a key of the unknown hatch under the bar, for maps that draw it), and `bar` (a canvas),
 * `ticks` (an element) to draw into instead of making them (given both, the legend is the page's
 * own: `element` is their parent, no caption is made).
 */
export class Legend {
  constructor({ ramp = "prototype", opacity = 1, caption = LEGEND_CAPTION, unknown = false, bar, ticks } = {}) {
    this.bar = bar ?? make("canvas", "rgeofield-legend-bar");
    this.ticks = ticks ?? make("div", "rgeofield-legend-ticks");
    this._styleTicks = !ticks;
    if (bar && ticks) {
      this.element = bar.parentElement; // the page's own legend, drawn into
    } else {
      this.element = make("figure", "rgeofield-legend");
      Object.assign(this.element.style, PANEL_STYLE);
      if (!bar) {
        this.bar.width = 256;
        this.bar.height = 12;
        this.bar.setAttribute("aria-hidden", "true");
      }
      if (!ticks) Object.assign(this.ticks.style, TICKS_STYLE);
      const figcaption = make("figcaption");
      figcaption.textContent = caption;
      this.element.append(this.bar, this.ticks, figcaption);
    }
    if (unknown) this.element.append(unknownKey(unknown === true ? UNKNOWN_KEY : String(unknown)));
    this.setRamp(ramp);
    this.setOpacity(opacity);
  }

  /** Draws the bar and its labels for `ramp`. */
  setRamp(ramp) {
    this.ramp = ramp;
    const { width, height } = this.bar;
    const colours = rampColours(ramp, width);
    const image = new ImageData(width, height);
    for (let y = 0; y < height; y++) image.data.set(colours, y * width * 4);
    this.bar.getContext("2d").putImageData(image, 0, 0);
    this.ticks.replaceChildren(
      ...LEGEND_TICKS.map((t) => {
        const span = make("span");
        if (this._styleTicks) Object.assign(span.style, TICK_STYLE);
        span.style.left = `${t * 100}%`;
        span.textContent = String(t);
        return span;
      }),
    );
  }

  setOpacity(opacity) {
    this.bar.style.opacity = String(opacity);
  }
}

/** The legend's row keying the unknown hatch: a swatch of it, then `words`. */
function unknownKey(words) {
  const row = make("p", "rgeofield-legend-unknown");
  Object.assign(row.style, { margin: "0.3em 0 0" });
  const swatch = make("canvas");
  Object.assign(swatch, { width: 28, height: 14 });
  swatch.setAttribute("aria-hidden", "true");
  swatch.style.verticalAlign = "middle";
  paintUnknown(swatch.getContext("2d"), swatch.width, swatch.height);
  const text = make("span");
  text.textContent = words;
  row.append(swatch, " ", text);
  return row;
}

/** Units with σ below this are not listed (they would show as 0.000). */
export const READOUT_MIN = 0.0005;
/** Units listed at most, strongest first. */
export const READOUT_UNITS = 4;

/** "40.42700° N, 86.88000° W". */
export function formatLonLat(lon, lat) {
  return `${Math.abs(lat).toFixed(5)}° ${lat >= 0 ? "N" : "S"}, ${Math.abs(lon).toFixed(5)}° ${lon >= 0 ? "E" : "W"}`;
}

/** A unit's name (its `name` property, else its path) and collection: "Name (COLLECTION)". */
export function unitLabel(unit) {
  const name = typeof unit?.properties?.name === "string" ? unit.properties.name : unit?.path;
  return unit?.collection ? `${name} (${unit.collection})` : String(name);
}

/**
 * The value under the cursor: Ω of the field a layer draws (its getShownField()) at a position,
 * and the units that make it, strongest first. `layer`: any of the package's layers (its
 * fieldchange, shownchange and livechange events keep the unit list fresh); options: `label(unit)`
 * (how a unit is named; default unitLabel), `value` and `units` (elements to write into instead of
 * making them), `hint` (the text before the first position), `unknown(lon, lat)` → the sentences
 * saying which data is missing there (none: all of it is loaded; then Ω is said to be that of the
 * restrictions loaded only, and the sentences head the list).
 */
export class ValueReadout {
  constructor(layer, { label = unitLabel, value, units, hint = "Move the pointer over the map.", unknown = () => [] } = {}) {
    this.layer = layer;
    this._label = label;
    this._unknown = unknown;
    this._units = null; // the field's units, read when first needed after a change
    this._asked = 0; // updates asked for (the answer of the last one only is shown)
    this.element = make("section", "rgeofield-readout");
    this.value = value ?? make("p", "rgeofield-readout-value");
    this.units = units ?? make("ul", "rgeofield-readout-units");
    Object.assign(this.element.style, PANEL_STYLE, { maxWidth: "22em" });
    if (!units) Object.assign(this.units.style, { margin: "0", paddingLeft: "1.2em" });
    if (!value) {
      this.value.textContent = hint;
      this.value.style.margin = "0 0 2px";
      this.element.append(this.value);
    }
    if (!units) this.element.append(this.units);
    this._forget = () => (this._units = null);
    for (const type of ["fieldchange", "shownchange", "livechange"]) layer.on(type, this._forget);
  }

  /** Shows Ω at lon/lat, what is unknown there and the units reaching it; returns `{ value, units, unknown }` (reads the layer's Field: getShownField). */
  show(lon, lat) {
    const field = this.layer.getShownField();
    const value = field ? field.valueAt(lon, lat) : 0;
    const at = field ? field.unitsAt(lon, lat) : [];
    const top = at.filter((u) => u.value >= READOUT_MIN);
    if (top.length) this._units ??= field.units;
    return this._say(lon, lat, value, at, (unit) => this._units[unit]);
  }

  /**
   * show() from the layer's async answer (its probe: a worker's, with the tile pool), no Field on
   * the main thread; an answer overtaken by a later update is not shown. The promise: show()'s
   * result, with each unit's `info`.
   */
  async update(lon, lat) {
    const asked = ++this._asked;
    const { value, units } = await this.layer.probe([lon, lat]);
    if (asked !== this._asked) return null;
    const infos = new Map(units.map((u) => [u.unit, u.info]));
    return this._say(lon, lat, value, units, (unit) => infos.get(unit));
  }

  /** Writes Ω and the strongest units (`infoOf(unit)`: its UnitInfo) at lon/lat. */
  _say(lon, lat, value, at, infoOf) {
    const unknown = this._unknown(lon, lat);
    const partial = unknown.length ? " from the restrictions loaded; the others are unknown here" : "";
    this.value.textContent = `Ω = ${value.toFixed(4)}${partial} at ${formatLonLat(lon, lat)}`;
    const top = at.filter((u) => u.value >= READOUT_MIN).sort((a, b) => b.value - a.value).slice(0, READOUT_UNITS);
    const item = (text, className) => {
      const li = make("li", className);
      li.textContent = text;
      return li;
    };
    const items = unknown.map((text) => item(text, "rgeofield-readout-unknown"));
    for (const { unit, value: v } of top) items.push(item(`${v.toFixed(3)}  ${this._label(infoOf(unit))}`));
    if (!top.length) items.push(item(unknown.length ? "no restriction loaded reaches here" : "no restriction reaches here"));
    this.units.replaceChildren(...items);
    return { value, units: at, unknown };
  }

  /**
   * Whether a screen reader hears each new value: on for positions chosen by keyboard (the map's
   * centre after a move), off while a pointer sweeps over the map (a value per pixel).
   */
  setLive(live) {
    this.value.setAttribute("aria-live", live ? "polite" : "off");
  }

  /** Stops following the layer's events. */
  dispose() {
    const off = this.layer.un ? "un" : "off"; // OpenLayers' name, or Leaflet's and MapLibre's
    for (const type of ["fieldchange", "shownchange", "livechange"]) this.layer[off](type, this._forget);
  }
}

/**
 * What a map's pointer and moves do to a readout, for the adapters' valueControl: `move(lon,
 * lat)` (the pointer, at most once a frame, not read aloud), `leave()` and `settled()` (the
 * pointer is off the map, or the map stopped moving with no pointer on it: the value at
 * `centre()` → [lon, lat], read aloud), `cancel()`.
 */
export function readoutFollower(readout, centre) {
  let latest = null;
  let frame = null;
  let pointer = false;
  // The layer's async answer where it has one (no Field on the main thread), else show().
  const say = (lon, lat) => (readout.layer.probe ? readout.update(lon, lat).catch(() => {}) : readout.show(lon, lat));
  const atCentre = () => {
    readout.setLive(true);
    say(...centre());
  };
  return {
    move(lon, lat) {
      pointer = true;
      latest = [lon, lat];
      readout.setLive(false);
      frame ??= requestAnimationFrame(() => {
        frame = null;
        if (pointer) say(...latest);
      });
    },
    leave() {
      pointer = false;
      atCentre();
    },
    settled() {
      if (!pointer) atCentre();
    },
    cancel() {
      if (frame !== null) cancelAnimationFrame(frame);
      frame = null;
    },
  };
}
