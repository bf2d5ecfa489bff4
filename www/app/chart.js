// The Ω chart of the Route panel: checkRoute's profile ({ distance, value }: metres from the start,
// Ω there) on a canvas with its axes and ticks, the limit dashed, stretches at or above it in red.
// The canvas is a slider over the route's samples: the pointer over it, or the arrow keys (Home,
// End, Page Up/Down) once it has the focus, choose a sample; the readout under it says where and
// what Ω is there, and `onPoint(index)` (null when none) lets the map mark that place.
const COLOURS = { line: "#1f5fa8", over: "#d00000", axis: "#595959", cursor: "#111" };
const PAD = { left: 30, right: 8, top: 6, bottom: 18 };
const FONT = "11px system-ui, sans-serif";

/** Ω for reading: three decimals, cut (not rounded) so 0.9999 never reads as 1.000. */
export const omegaText = (v) => (Number.isFinite(v) ? (Math.floor(v * 1000) / 1000).toFixed(3) : "unknown");

/** Metres for reading: "850 m", "1.25 km". */
export function metresText(m) {
  if (!Number.isFinite(m)) return "unknown";
  return m < 1000 ? `${Math.round(m)} m` : `${Number((m / 1000).toFixed(m < 10000 ? 2 : 1))} km`;
}

/** A step of 1, 2 or 5 × 10ⁿ giving about `count` ticks over `span`. */
function tickStep(span, count) {
  const raw = span / count;
  const p = 10 ** Math.floor(Math.log10(raw));
  return [1, 2, 5, 10].map((k) => k * p).find((s) => s >= raw);
}

export class RouteChart {
  /** `canvas` (role slider), `readout` (an element for the text), `onPoint(index | null)`. */
  constructor(canvas, readout, onPoint = () => {}) {
    this.canvas = canvas;
    this.readout = readout;
    this.onPoint = onPoint;
    this.profile = null;
    this.limit = 1;
    this.index = null; // the sample chosen, or null
    canvas.addEventListener("pointermove", (e) => this._pointer(e));
    canvas.addEventListener("pointerdown", (e) => this._pointer(e));
    canvas.addEventListener("pointerleave", () => document.activeElement !== canvas && this.select(null));
    canvas.addEventListener("focus", () => this.index == null && this.select(0));
    canvas.addEventListener("blur", () => this.select(null));
    canvas.addEventListener("keydown", (e) => this._key(e));
  }

  /** Draws `profile` with the limit; no sample chosen. */
  show(profile, limit) {
    this.profile = profile;
    this.limit = limit;
    this.index = null;
    const { distance: d, value: omega } = profile;
    const total = d.at(-1) || 0;
    this.canvas.setAttribute("aria-label", `Ω along the route: ${d.length} samples over ${Math.round(total)} m, highest ${omegaText(Math.max(...omega))}`);
    this.canvas.setAttribute("aria-valuemin", "0");
    this.canvas.setAttribute("aria-valuemax", String(Math.round(total)));
    this.select(null);
  }

  /** Chooses sample `index` (null: none): redraws, and says it in the readout and to the map. */
  select(index) {
    const n = this.profile?.distance.length ?? 0;
    this.index = index == null || n === 0 ? null : Math.min(n - 1, Math.max(0, index));
    if (this.profile) this._draw();
    const text = this.index == null ? "" : this._sampleText(this.index);
    this.readout.textContent = this.index == null ? "Point at the chart, or focus it and use the arrow keys, to see a place on the map." : text;
    this.canvas.setAttribute("aria-valuenow", String(this.index == null ? 0 : Math.round(this.profile.distance[this.index])));
    this.canvas.setAttribute("aria-valuetext", this.index == null ? "no place chosen" : text);
    this.onPoint(this.index);
  }

  _sampleText(i) {
    const v = this.profile.value[i];
    return `${metresText(this.profile.distance[i])} from the start: Ω ${omegaText(v)}${v >= this.limit ? `, at or above the limit ${this.limit}` : ""}`;
  }

  _pointer(e) {
    if (!this.profile) return;
    const box = this.canvas.getBoundingClientRect();
    const f = (e.clientX - box.left - PAD.left) / Math.max(1, box.width - PAD.left - PAD.right);
    const d = this.profile.distance;
    const s = Math.min(1, Math.max(0, f)) * (d.at(-1) || 0);
    let best = 0;
    for (let i = 1; i < d.length; i++) if (Math.abs(d[i] - s) < Math.abs(d[best] - s)) best = i;
    this.select(best);
  }

  _key(e) {
    const n = this.profile?.distance.length ?? 0;
    const at = this.index ?? 0;
    const page = Math.max(1, Math.round(n / 10));
    const moves = { ArrowRight: at + 1, ArrowUp: at + 1, ArrowLeft: at - 1, ArrowDown: at - 1, PageUp: at + page, PageDown: at - page, Home: 0, End: n - 1 };
    if (!(e.key in moves) || n === 0) return;
    e.preventDefault();
    this.select(moves[e.key]);
  }

  _draw() {
    const { canvas } = this;
    const ratio = window.devicePixelRatio || 1;
    const { width: w, height: h } = canvas.getBoundingClientRect();
    canvas.width = Math.round(w * ratio);
    canvas.height = Math.round(h * ratio);
    const ctx = canvas.getContext("2d");
    ctx.scale(ratio, ratio);
    ctx.clearRect(0, 0, w, h);
    const { distance: d, value: omega } = this.profile;
    const total = d.at(-1) || 1;
    const [pw, ph] = [w - PAD.left - PAD.right, h - PAD.top - PAD.bottom];
    const x = (s) => PAD.left + (pw * s) / total;
    const y = (v) => PAD.top + ph * (1 - Math.min(1, Math.max(0, v)));
    this._axes(ctx, x, y, total);
    ctx.setLineDash([4, 3]);
    ctx.strokeStyle = COLOURS.over;
    ctx.beginPath();
    ctx.moveTo(PAD.left, y(this.limit));
    ctx.lineTo(w - PAD.right, y(this.limit));
    ctx.stroke();
    ctx.setLineDash([]);
    ctx.lineWidth = 1.5;
    for (let i = 1; i < d.length; i++) {
      ctx.strokeStyle = Math.max(omega[i - 1], omega[i]) >= this.limit ? COLOURS.over : COLOURS.line;
      ctx.beginPath();
      ctx.moveTo(x(d[i - 1]), y(omega[i - 1]));
      ctx.lineTo(x(d[i]), y(omega[i]));
      ctx.stroke();
    }
    if (this.index != null) {
      const [cx, cy] = [x(d[this.index]), y(omega[this.index])];
      ctx.strokeStyle = COLOURS.cursor;
      ctx.lineWidth = 1;
      ctx.beginPath();
      ctx.moveTo(cx, PAD.top);
      ctx.lineTo(cx, PAD.top + ph);
      ctx.stroke();
      ctx.fillStyle = COLOURS.cursor;
      ctx.beginPath();
      ctx.arc(cx, cy, 3.5, 0, 2 * Math.PI);
      ctx.fill();
    }
  }

  /** The axes: Ω 0, 0.5, 1 on the left, metres from the start below. */
  _axes(ctx, x, y, total) {
    ctx.strokeStyle = COLOURS.axis;
    ctx.fillStyle = COLOURS.axis;
    ctx.font = FONT;
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.moveTo(PAD.left - 0.5, y(1));
    ctx.lineTo(PAD.left - 0.5, y(0) + 0.5);
    ctx.lineTo(x(total), y(0) + 0.5);
    ctx.stroke();
    ctx.textAlign = "right";
    ctx.textBaseline = "middle";
    for (const v of [0, 0.5, 1]) {
      ctx.fillText(String(v), PAD.left - 5, y(v));
      ctx.fillRect(PAD.left - 3, Math.round(y(v)), 3, 1);
    }
    ctx.fillText("Ω", PAD.left - 16, y(0.75));
    ctx.textBaseline = "top";
    const step = tickStep(Math.max(1, total), 4);
    let last = null;
    for (let s = 0; s <= total + 1e-9; s += step) {
      const label = metresText(s);
      if (label === last) continue; // a route of a metre or two
      last = label;
      ctx.textAlign = s === 0 ? "left" : x(s) > x(total) - 20 ? "right" : "center";
      ctx.fillRect(Math.round(x(s)), y(0), 1, 3);
      ctx.fillText(label, x(s), y(0) + 4);
    }
  }
}
