// The "Time and altitude" section: a slider over a time window, Now, Any time, Play, and an
// altitude selector. The overlay shows layer.setAt({ time, altitude }) (Field.at: only the units
// active then and there); "any time" and "all" altitudes show the whole field. The window is the
// span of the loaded data's absolute time windows (the core's Field.timeSpan), or the next 24 h
// when the data has none; the route panel reads when() for its plan and check.
//
// With a clock (the demo's AgentSimulation: now, running, start(ms), stop(), onTick(fn)), Play
// runs the clock at real speed from the instant shown and the instant follows it, a second at a
// time (the field is shown at the simulation's time); Now is the clock's time; moving the slider
// while playing moves the clock there.
const $ = (id) => document.getElementById(id);

/** Slider steps, seconds: the smallest giving at most MAX_STEPS positions over the window. */
const STEPS = [1, 5, 10, 30, 60, 300, 900, 3600];
const MAX_STEPS = 1500;
/** ms between two steps of Play. */
export const PLAY_INTERVAL = 250;
const DAY = 24 * 3600 * 1000;

/** The local time of day, as toLocaleTimeString writes it: one formatter, made on first use (the page's first use of the locale's data). */
let localTime = null;

/** "2026-06-01 14:03:20 UTC (10:03:20 local)" */
export function instantText(ms) {
  const d = new Date(ms);
  const utc = d.toISOString().replace("T", " ").replace(/\.\d+Z$/, " UTC");
  localTime ??= new Intl.DateTimeFormat([], { hour: "2-digit", minute: "2-digit", second: "2-digit", hour12: false });
  return `${utc} (${localTime.format(d)} local)`;
}

export class TimeControl {
  /**
   * `layer`: the FieldLayer; `start`: the instant shown first (ms), or null for any time;
   * `clock`: a simulation clock Play runs and the instant follows, or null.
   */
  constructor(layer, { start = null, clock = null } = {}) {
    this.layer = layer;
    this.clock = clock;
    this.instant = start; // ms, or null: any time
    this.altitude = null; // metres, or null: all
    this.window = null; // { start, end, step (ms), fromData }
    this.timer = null;
    this.listeners = new Set();
    this._pending = null;
    this._fitWindow();
    this._wire();
    layer.on("fieldchange", () => this._fitWindow());
    clock?.onTick((ms) => this._follow(ms));
    this.apply();
  }

  /** True while Play runs. */
  get playing() {
    return this.timer !== null;
  }

  /** The clock moved: while playing, the instant follows it in whole seconds. */
  _follow(ms) {
    if (!this.playing) return;
    const second = Math.floor(ms / 1000) * 1000;
    if (second !== this.instant) this.setInstant(second);
  }

  /** What the route panel plans and checks with: { time: ms | null, altitude: m | null }. */
  when() {
    return { time: this.instant, altitude: this.altitude };
  }

  /** Calls fn() after each change of the time or the altitude. */
  onChange(fn) {
    this.listeners.add(fn);
  }

  _wire() {
    $("time-slider").addEventListener("input", () => {
      const w = this.window;
      this.instant = w.start + Number($("time-slider").value) * w.step;
      if (this.clock && this.playing) this.clock.start(this.instant);
      // Dragging fires many inputs: one snapshot per frame.
      this._pending ??= requestAnimationFrame(() => {
        this._pending = null;
        this.apply();
      });
    });
    $("time-now").addEventListener("click", () => this.setInstant(this.clock ? Math.floor(this.clock.now / 1000) * 1000 : Date.now()));
    $("time-any").addEventListener("click", () => {
      this.stop();
      this.setInstant(null);
    });
    $("time-play").addEventListener("click", () => (this.timer ? this.stop() : this.play()));
    $("altitude").addEventListener("change", () => this.setAltitude($("altitude").value === "" ? null : Number($("altitude").value)));
  }

  /** The slider's window from the data (or the next 24 h); keeps the instant chosen. */
  _fitWindow() {
    const span = this.layer.getSummary()?.timeSpan ?? null; // the core's span of the loaded windows (no Field needed)
    let start;
    let end;
    if (span) {
      [start, end] = span;
    } else if (this.window && !this.window.fromData) {
      return; // keep the 24 h chosen at start
    } else {
      start = Math.floor(Date.now() / 60000) * 60000;
      end = start + DAY;
    }
    const seconds = Math.max(1, (end - start) / 1000);
    const step = 1000 * (STEPS.find((s) => seconds / s <= MAX_STEPS) ?? STEPS.at(-1));
    start = Math.floor(start / step) * step;
    const steps = Math.max(1, Math.ceil((end - start) / step));
    const w = this.window;
    if (w && w.start === start && w.step === step && w.steps === steps) return;
    this.window = { start, end: start + steps * step, step, steps, fromData: !!span };
    $("time-slider").max = String(steps);
    // Without time windows the slider has nothing to show: say so (this note is its accessible description).
    $("time-window").textContent = span
      ? `the data's time windows: ${instantText(this.window.start)} – ${instantText(this.window.end)}, steps of ${step / 1000} s`
      : `The data loaded has no time windows: every restriction applies at all times, so moving the slider changes nothing on the map (it still sets the departure of a route: the next 24 h, ${instantText(this.window.start)} – ${instantText(this.window.end)}).`;
    this._showInstant();
  }

  setInstant(ms) {
    this.instant = ms == null ? null : Number(ms);
    this.apply();
  }

  setAltitude(metres) {
    this.altitude = metres == null ? null : Number(metres);
    $("altitude").value = this.altitude == null ? "" : String(this.altitude);
    this.apply();
  }

  /**
   * Play: the instant advances one step every PLAY_INTERVAL ms, back to the start at the end;
   * with a clock, the clock runs from the instant shown (the window's start at any time) and the
   * instant follows it.
   */
  play() {
    if (this.timer) return;
    $("time-play").setAttribute("aria-pressed", "true");
    $("time-play").textContent = "Pause";
    const w = () => this.window;
    if (this.clock) {
      this.timer = "clock";
      if (this.instant == null) this.setInstant(w().start);
      this.clock.start(this.instant);
      return;
    }
    if (this.instant == null || this.instant < w().start || this.instant >= w().end) this.setInstant(w().start);
    this.timer = setInterval(() => {
      const next = this.instant + w().step;
      this.setInstant(next > w().end ? w().start : next);
    }, PLAY_INTERVAL);
  }

  stop() {
    if (this.timer === "clock") this.clock.stop();
    else clearInterval(this.timer);
    this.timer = null;
    $("time-play").setAttribute("aria-pressed", "false");
    $("time-play").textContent = "Play";
  }

  _showInstant() {
    const label = $("time-label");
    const w = this.window;
    if (this.instant == null) {
      label.dataset.state = "any";
      label.textContent = "any time";
      $("time-slider").value = "0";
      $("time-slider").setAttribute("aria-valuetext", "any time"); // said for the slider, not its step
      return;
    }
    const outside = this.instant < w.start || this.instant > w.end;
    label.dataset.state = outside ? "outside" : "at";
    label.textContent = instantText(this.instant) + (outside ? " (outside the window)" : "");
    $("time-slider").setAttribute("aria-valuetext", label.textContent);
    $("time-slider").value = String(Math.min(w.steps, Math.max(0, Math.round((this.instant - w.start) / w.step))));
  }

  /** Shows the field at the instant and altitude chosen (the whole field for any time, all). */
  apply() {
    this._showInstant();
    const at = this.instant == null && this.altitude == null ? null : {};
    if (at && this.instant != null) at.time = this.instant;
    if (at && this.altitude != null) at.altitude = this.altitude;
    try {
      this.layer.setAt(at);
    } catch (e) {
      console.warn(`rgeofield: cannot show the field at ${JSON.stringify(at)}: ${e.message}`);
    }
    for (const fn of this.listeners) fn(this.when());
  }
}
