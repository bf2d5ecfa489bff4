// The panel's parts. Everything from the data (names, properties, reasons) is set with
// textContent, never as HTML.
const $ = (id) => document.getElementById(id);

/** Readable names of the LAR-backend collections and of the dev server's extra ones. */
const LABELS = {
  AVIATIONFACILITIES: "Aviation facilities",
  FIRESTATIONS: "Fire stations",
  HOSPITALS: "Hospitals",
  LOCALLAWENFORCEMENT: "Local law enforcement",
  PUBLICSCHOOLS: "Public schools",
  MAJORROADS: "Major roads",
  WATERWAYS: "Waterways",
  EVENTVENUES: "Event venues",
  CAMPUSBUILDINGS: "Campus buildings",
  TEMPORARY: "Temporary restrictions",
  AGENTS: "Drones (demo tracks)",
};

export const labelOf = (name) => LABELS[name] ?? name ?? "(no collection)";

function element(tag, text, attributes = {}) {
  const el = document.createElement(tag);
  if (text !== undefined) el.textContent = text;
  for (const [k, v] of Object.entries(attributes)) el.setAttribute(k, v);
  return el;
}

/** "loading" | "ready" | "error", with a message. */
export function setStatus(state, message) {
  $("status").dataset.state = state;
  $("status").textContent = message;
  $("map").classList.toggle("is-loading", state === "loading");
}

let retryBanner = null;

/**
 * Shows the banner: `kind` "error" (something failed) or "warning" (it loaded, with problems);
 * with `retry` (a function) its Retry button is shown and calls it (the banner hides meanwhile).
 */
export function showBanner(message, { kind = "error", retry = null } = {}) {
  $("banner-text").textContent = message;
  $("banner").dataset.kind = kind;
  $("banner-retry").hidden = !retry;
  retryBanner = retry;
  $("banner").hidden = false;
}

export function hideBanner() {
  $("banner").hidden = true;
  retryBanner = null;
}

/** Wires the banner's buttons (once). */
export function wireBanner() {
  $("banner-close").addEventListener("click", hideBanner);
  $("banner-retry").addEventListener("click", () => {
    const retry = retryBanner;
    hideBanner();
    retry?.();
  });
}

/** What went wrong, in words, for a SourceError `kind` (rgeofield/sources). */
function failureInWords(error) {
  switch (error?.kind) {
    case "network": return "the server cannot be reached (it is down, or it closed the connection without an answer)";
    case "timeout": return "the server did not answer in time";
    case "http": return `the server answered with an error (HTTP ${error.status})`;
    case "json": return "the answer was cut off or is not valid JSON";
    case "size": return "the answer is too large to load";
    case "limit": return "the area holds more restrictions than the source reads at once (zoom in): it is not drawn, as a part of it would look like all of it";
    default: return "the data cannot be used";
  }
}

/**
 * The banner's text for a failed load: from which sources (`missing`: their names, app/unknown.js),
 * what happened in words, what the map shows now (`kept`: what those sources held before is still
 * drawn; else nothing of theirs ever arrived), then each error's message.
 */
export function loadFailureText(errors, { missing = [], kept = false } = {}) {
  const words = [...new Set(errors.map(failureInWords))].join("; ");
  const details = errors.map((e) => e?.message ?? String(e)).join("\n");
  if (missing.length === 0) return `Loading restrictions failed: ${words}.\n${details}`; // (not a source's: e.g. the field could not be built)
  const from = ` from ${missing.join(" and ")}`;
  const shows = kept
    ? "The map keeps the last field; where it has no data the map is hatched grey: restrictions unknown."
    : `Nothing has arrived${from}: where its restrictions are missing the map is hatched grey (unknown), not free.`;
  return `Loading restrictions${from} failed: ${words}. ${shows}\n${details}`;
}

/** The status line after a failed load (`missing`: the names of the sources without their data). */
export function loadFailureStatus(missing) {
  if (missing.length === 0) return "The last load failed (see the banner).";
  return `Restrictions from ${missing.join(" and ")} could not be loaded: the hatched grey areas are unknown, not free (see the banner).`;
}

/**
 * The Data section's line on the sources whose data is missing (`names`; none: no line): their
 * collections are not counted above because nothing of them arrived, not because they are empty.
 */
export function showMissing(names) {
  let line = $("data-missing");
  if (!line) {
    line = element("p", "", { id: "data-missing", class: "unknown" });
    $("counts").after(line);
  }
  line.hidden = names.length === 0;
  line.textContent = names.length ? `Not loaded here: ${names.join(" and ")}. Its restrictions are unknown (hatched on the map), not absent.` : "";
}

/**
 * The banner's text when an answer held features that cannot be used (`issues` of those;
 * `received`: receivedOf of the data, app/received.js).
 */
export function rejectedText(issues, received) {
  const shown = issues.slice(0, 5).map((issue) => issueText(issue, received));
  const more = issues.length > shown.length ? `\n… and ${issues.length - shown.length} more (see Data)` : "";
  const n = issues.length === 1 ? "1 feature" : `${issues.length} features`;
  return `The server's answer holds ${n} that cannot be used; ${issues.length === 1 ? "it is" : "they are"} not drawn, the rest loaded.\n${shown.join("\n")}${more}`;
}

/**
 * The collection checkboxes: one per name of `counts` (name → features), checked unless hidden.
 * The last checked one is disabled: at least one collection stays on. `onChange(hidden)` gets
 * the set of unchecked names.
 */
export class CollectionToggles {
  constructor(container, onChange) {
    this.container = container;
    this.hidden = new Set();
    this.boxes = new Map();
    this.onChange = onChange;
  }

  update(counts) {
    for (const [name, n] of Object.entries(counts)) {
      let entry = this.boxes.get(name);
      if (!entry) {
        const box = element("input", undefined, { type: "checkbox", "data-collection": name });
        box.checked = !this.hidden.has(name);
        box.addEventListener("change", () => {
          if (box.checked) this.hidden.delete(name);
          else this.hidden.add(name);
          this.guard();
          this.onChange(this.hidden);
        });
        const count = element("span", "", { class: "count" });
        const label = element("label");
        label.append(box, ` ${labelOf(name)} `, count);
        this.container.append(label);
        entry = { box, count };
        this.boxes.set(name, entry);
      }
      entry.count.textContent = `(${n})`;
    }
    this.guard();
  }

  /** Names to draw: all known but the hidden ones. */
  shown() {
    return [...this.boxes.keys()].filter((name) => !this.hidden.has(name));
  }

  guard() {
    const checked = [...this.boxes.values()].filter(({ box }) => box.checked);
    for (const { box } of this.boxes.values()) {
      box.disabled = checked.length === 1 && box.checked;
      box.title = box.disabled ? "At least one collection stays on" : "";
    }
  }
}

/** "path (name): reason" of a rejected feature. */
function issueText({ path, message }, received) {
  const name = received.featureAt(path)?.properties?.name;
  return `${path}${typeof name === "string" ? ` (${name})` : ""}: ${message}`;
}

/** Rejected features listed one by one; past this many, the list says how many more there are. */
const ISSUES_LISTED = 200;

/**
 * The accounting of the data: per collection of what was received (`received`, receivedOf of the
 * data: app/received.js), the features received (copies of one an earlier answer held count
 * once, as the field loads them), the units loaded and the features rejected (field.collections),
 * which add up; collections switched off (not in `shown`, an array, or null for all) are not in
 * the field. Then the rejected features with their reasons. Returns the totals.
 */
export function showCounts(field, received, shown = null) {
  const byName = new Map((field.collections ?? []).map((c) => [c.name, c]));
  const totals = { received: 0, loaded: 0, rejected: 0, off: 0, unaccounted: 0, copies: 0 };
  const rows = [...received.collections].map(([name, { entries, copies }]) => {
    const isOff = shown && !shown.includes(name);
    const n = entries.length - copies;
    totals.copies += copies;
    const row = element("tr", undefined, { "data-collection": name });
    const cell = (key, text) => element("td", String(text), { "data-key": key });
    totals.received += n;
    if (isOff) {
      totals.off += n;
      row.dataset.state = "off";
      row.append(element("th", labelOf(name), { scope: "row" }), cell("received", n), cell("loaded", "off"), cell("rejected", "off"));
      return row;
    }
    const { loaded = 0, rejected = 0 } = byName.get(name) ?? {};
    totals.loaded += loaded;
    totals.rejected += rejected;
    totals.unaccounted += n - loaded - rejected;
    row.dataset.state = loaded + rejected === n ? (rejected ? "rejected" : "ok") : "mismatch";
    row.append(element("th", labelOf(name), { scope: "row" }), cell("received", n), cell("loaded", loaded), cell("rejected", rejected));
    if (row.dataset.state === "mismatch") row.title = `${n - loaded - rejected} features neither loaded nor rejected`;
    return row;
  });
  $("collection-counts").tBodies[0].replaceChildren(...rows);
  const off = totals.off ? ` (${totals.off} in collections switched off)` : "";
  const lost = totals.unaccounted ? `; ${totals.unaccounted} unaccounted for` : "";
  const copies = totals.copies ? `; ${totals.copies} more were copies of features already received (overlapping answers), loaded once` : "";
  // Errors reject their feature; warnings say what was repaired in a feature that loaded.
  const all = field.issues;
  const issues = all.filter((i) => i.severity === "error");
  const warnings = all.length - issues.length;
  const warned = warnings ? `; ${warnings} ${warnings === 1 ? "warning" : "warnings"} (loaded, repaired)` : "";
  $("counts").textContent = `${field.unitCount} units loaded, ${issues.length} rejected, of ${totals.received} features received${off}${lost}${warned}${copies}`;
  const listed = [...issues, ...all.filter((i) => i.severity !== "error")];
  const items = listed.slice(0, ISSUES_LISTED).map((issue) => element("li", issueText(issue, received), { class: issue.severity }));
  if (listed.length > ISSUES_LISTED) items.push(element("li", `… and ${listed.length - ISSUES_LISTED} more`, { class: "more" }));
  $("issues").replaceChildren(...items);
  $("issues-title").hidden = listed.length === 0;
  return totals;
}

export function showBaseMap(state, message) {
  $("basemap").dataset.state = state;
  $("basemap").textContent = message;
}
