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

export function showBanner(message) {
  $("banner-text").textContent = message;
  $("banner").hidden = false;
}

export function hideBanner() {
  $("banner").hidden = true;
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

/** The feature a field path such as "dbs.HOSPITALS[3].geometry" points at, if any. */
function featureAt(doc, path) {
  const m = /^dbs\.([^[]+)\[(\d+)\]/.exec(path);
  return m ? doc?.dbs?.[m[1]]?.[Number(m[2])] : undefined;
}

/** "N units loaded, M rejected" and the rejected features with their reasons. */
export function showCounts(field, doc) {
  const issues = field.issues;
  $("counts").textContent = `${field.unitCount} units loaded, ${issues.length} rejected`;
  $("issues").replaceChildren(
    ...issues.map(({ path, message }) => {
      const name = featureAt(doc, path)?.properties?.name;
      return element("li", `${path}${typeof name === "string" ? ` (${name})` : ""}: ${message}`);
    }),
  );
}

/** Units with σ below this are not listed under the cursor (they show as 0.000). */
const PROBE_MIN = 0.0005;

/** Ω at the cursor and the units that make it, strongest first. */
export function showProbe(latlng, value, unitsAt, units) {
  const ns = latlng.lat >= 0 ? "N" : "S";
  const ew = latlng.lng >= 0 ? "E" : "W";
  $("probe-value").textContent =
    `Ω = ${value.toFixed(4)} at ${Math.abs(latlng.lat).toFixed(5)}° ${ns}, ${Math.abs(latlng.lng).toFixed(5)}° ${ew}`;
  const top = unitsAt.filter((u) => u.value >= PROBE_MIN).sort((a, b) => b.value - a.value).slice(0, 4);
  if (top.length === 0) return $("probe-units").replaceChildren(element("li", "no restriction reaches here"));
  $("probe-units").replaceChildren(
    ...top.map(({ unit, value: v }) => {
      const u = units[unit];
      const name = typeof u?.properties?.name === "string" ? u.properties.name : u?.path;
      return element("li", `${v.toFixed(3)}  ${name} (${labelOf(u?.collection)})`);
    }),
  );
}

export function showBaseMap(state, message) {
  $("basemap").dataset.state = state;
  $("basemap").textContent = message;
}
