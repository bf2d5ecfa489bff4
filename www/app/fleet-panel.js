// The panel of the fleet mode (?demo=fleet): what the simulation does, its numbers in plain words
// (rounded for reading; the exact ones are in window.rgeofieldDemo.fleet), and the time slider.

/** "14:05:30 UTC" */
export const clockText = (ms) => `${new Date(ms).toISOString().slice(11, 19)} UTC`;

const percent = (x) => `${Math.round(100 * Math.max(0, x))} %`;
const millis = (x) => `${x < 10 ? x.toFixed(1) : Math.round(x)} ms`;

function el(tag, attrs = {}, text = "") {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text) e.textContent = text;
  return e;
}

/** Replaces the panel's sections with the fleet's: returns its elements by role. */
export function buildPanel(panel, { city, count }) {
  const heading = panel.querySelector("h1");
  const section = el("section", { id: "fleet", "aria-labelledby": "fleet-title" });
  section.append(
    el("h2", { id: "fleet-title" }, `Fleet simulation: ${city}`),
    el("p", { id: "fleet-about", class: "note" },
      `${count} delivery flights from hospitals to police stations. Each one is planned in the field of every flight filed before it, checked as flown, then filed: its predicted track becomes a temporary restriction for the flights after it.`),
    el("p", { id: "fleet-key", class: "note" },
      "On the map: green circles are the depots (hospitals), purple ones the destinations (police stations), blue lines the routes filed, yellow dots the drones in the air at the time shown; the field is drawn at that time."),
    el("p", { id: "fleet-planner", class: "note" }),
    el("p", { id: "status", "data-state": "loading", "aria-live": "polite" }, "Starting the simulation…"),
    el("ul", { id: "fleet-results" }),
  );
  const when = el("fieldset", { id: "fleet-when" });
  const slider = el("input", { type: "range", id: "fleet-time", min: "0", max: "0", step: "1", value: "0", "aria-describedby": "fleet-now" });
  const label = el("label", {}, "time ");
  label.append(slider);
  const play = el("button", { type: "button", id: "fleet-play", "aria-pressed": "false" }, "Play");
  when.append(el("legend", {}, "Time"), label,
    el("p", {}, ""), el("p", { id: "fleet-now", class: "note" }, "No flight filed yet."));
  when.querySelector("p").append(el("output", { id: "fleet-clock", for: "fleet-time" }, "–"), " ", play);
  panel.replaceChildren(heading, section, when);
  return {
    status: section.querySelector("#status"),
    planner: section.querySelector("#fleet-planner"),
    results: section.querySelector("#fleet-results"),
    slider, play,
    clock: when.querySelector("#fleet-clock"),
    now: when.querySelector("#fleet-now"),
  };
}

/** The status line while the simulation runs, and once it is done. */
export function progressText(done, total, filed) {
  return done < total ? `Planning flight ${done + 1} of ${total}… (${filed} filed so far)` : `Done: ${filed} flights filed.`;
}

/** The results in words: one line each. */
export function resultLines(s, independent) {
  const lines = [
    `Flights filed: ${s.flights} of ${s.requests}${s.notFlown ? ` (${s.notFlown} not flown: no route or no free slot within the delays allowed)` : ""}.`,
    `Conflicts between filed flights: ${s.conflicts}.`,
    `Flown checks compliant: ${s.compliant} of ${s.flights}.`,
    `Route cost over each flight's solo optimum (the same flight alone in the static field): ${percent(s.costOverhead.mean)} on average, at most ${percent(s.costOverhead.p95)} for 95 % of the flights.`,
    `Delayed on the ground: ${s.delayed} flight${s.delayed === 1 ? "" : "s"}${s.delayed ? `, by ${Math.round(s.delaySeconds.meanOfDelayed)} s on average` : ""}.`,
    `Plan time: ${millis(s.planMs.p50)} for half of the plans, at most ${millis(s.planMs.p95)} for 95 % of them.`,
  ];
  if (independent) {
    lines.push(`Planned without regard for each other, the same flights would have ${independent.conflicts} conflict${independent.conflicts === 1 ? "" : "s"}.`);
  }
  return lines;
}

export function showResults(list, lines) {
  list.replaceChildren(...lines.map((line) => el("li", {}, line)));
}
