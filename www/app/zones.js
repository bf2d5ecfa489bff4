// A zone's kept properties where it is hovered (a tooltip) or clicked (the Zone details panel):
// identifier, names with their language, type, reasons, message, authority (the ED-318 names of
// a geozone's properties), and for RGeoJSON the name and collection. The units come from the
// field drawn (`unitsAt`, `units[i].properties`). Every text is set with textContent.
//
// Keyboard: with the map focused, Enter shows the details at the map's centre (unless a route's
// points are being picked: app/pick.js); the panel gets the focus, and Escape (or its Close
// button) gives it back. The Overlay section lists the zones of the field drawn, a button each
// (in a closed <details> while not needed: one tab stop), for their details without the map.
import { Tooltip, tooltip } from "leaflet";
import { boundsOf } from "./outlines.js";
import { labelOf } from "./panel.js";
import { receivedOf } from "./received.js";

const $ = (id) => document.getElementById(id);

/** A unit counts as the zone under the pointer where its σ reaches this (inside a polygon: 1). */
const ZONE_MIN = 0.5;
/** Zones listed in the panel at most (the rest are counted). */
const LISTED = 500;

/** "text (lang)" of ED-318 texts `[{ text, lang }]`, or a plain string. */
function texts(value) {
  if (typeof value === "string") return [value];
  if (!Array.isArray(value)) return [];
  return value.flatMap((t) => (typeof t === "string" ? [t] : typeof t?.text === "string" ? [t.lang ? `${t.text} (${t.lang})` : t.text] : []));
}

/** One authority of `zoneAuthority`: its name(s), service, then how to reach it. */
function authorityText(a) {
  const parts = [...texts(a?.name), ...texts(a?.service)];
  for (const key of ["contactName", "email", "phone", "siteURL", "purpose"]) {
    if (typeof a?.[key] === "string") parts.push(a[key]);
  }
  return parts.join(" · ");
}

/** `[[label, text], …]`: what is shown of a unit (`field.units[i]`). */
export function zoneRows(unit) {
  const p = unit?.properties && typeof unit.properties === "object" ? unit.properties : {};
  const rows = [];
  const add = (label, list) => list.length && rows.push([label, list.join("; ")]);
  add("Name", texts(p.name));
  const id = typeof p.identifier === "string" ? p.identifier : unit?.id != null ? String(unit.id) : null;
  if (id) rows.push(["Identifier", id]);
  add("Type", typeof p.type === "string" ? [p.type] : []);
  add("Reason", texts(p.reason));
  add("Message", texts(p.message));
  add("Authority", (Array.isArray(p.zoneAuthority) ? p.zoneAuthority : []).map(authorityText).filter(Boolean));
  rows.push(["Collection", labelOf(unit?.collection)]);
  return rows;
}

/** A short title: the first name, else the identifier, else the path. */
function titleOf(unit) {
  const p = unit?.properties ?? {};
  return texts(p.name)[0] ?? (typeof p.identifier === "string" ? p.identifier : unit?.id != null ? String(unit.id) : unit?.path ?? "(unnamed)");
}

/** The zones among `unitsAt` (the layer's, at a position), strongest first: `[{ unit, value }]`. */
function zonesOf(unitsAt) {
  return unitsAt.filter((u) => u.value >= ZONE_MIN).sort((a, b) => b.value - a.value);
}

function definitionList(unit) {
  const dl = document.createElement("dl");
  for (const [label, text] of zoneRows(unit)) {
    const dt = document.createElement("dt");
    dt.textContent = label;
    const dd = document.createElement("dd");
    dd.textContent = text;
    dl.append(dt, dd);
  }
  return dl;
}

/** The tooltip where a zone is hovered and the details panel where one is clicked. */
export class ZoneDetails {
  /** `busy()`: true while map clicks mean something else (picking a route's points). */
  constructor(map, layer, { busy = () => false } = {}) {
    this.map = map;
    this.layer = layer;
    this.busy = busy;
    this.tip = tooltip({ direction: "top", offset: [0, -8], className: "zone-tip" });
    this.units = null; // the field drawn's units, read when needed
    layer.on("fieldchange shownchange livechange", () => (this.units = null));
    map.on("click", (e) => !this.busy() && this.show(e.latlng));
    map.on("mouseout", () => this.tip.remove());
    map.getContainer().addEventListener("keydown", (e) => {
      if (e.key === "Enter" && e.target === map.getContainer() && !this.busy()) this.show(map.getCenter());
    });
    $("zone-close").addEventListener("click", () => this.close());
    $("zone-details").addEventListener("keydown", (e) => e.key === "Escape" && this.close());
    this.returnTo = null; // the path of the list's button the focus goes back to on close (null: the map)
    this._wireList();
  }

  /**
   * The list of the zones drawn: its count kept up (live units change it often: at most once a
   * second then, read from unitCount, no unit converted), its buttons made while it is open.
   */
  _wireList() {
    const details = $("restrictions");
    let later = null;
    const count = () => {
      clearTimeout(later);
      later = null;
      // The layer's async answer (a worker's with the tile pool: no Field on the main thread).
      this.layer.describe({ shown: true }).then((s) => ($("restrictions-count").textContent = `(${s?.unitCount ?? 0})`), () => {});
    };
    details.addEventListener("toggle", () => details.open && this._fillList());
    this.layer.on("livechange", () => (later ??= setTimeout(count, 1000)));
    this.layer.on("fieldchange shownchange", () => {
      count();
      if (details.open) this._fillList();
    });
  }

  async _fillList() {
    const units = await this._units();
    const focused = document.activeElement?.closest?.("#restriction-list button")?.dataset.path;
    const items = units.slice(0, LISTED).map((unit, i) => {
      const button = document.createElement("button");
      button.type = "button";
      button.dataset.path = String(unit?.path);
      button.textContent = `${titleOf(unit)} · ${labelOf(unit?.collection)}`;
      button.addEventListener("click", () => {
        this.returnTo = button.dataset.path;
        this._showZones([{ unit: i, value: null, info: unit }]);
        this._fitTo(unit);
      });
      const li = document.createElement("li");
      li.append(button);
      return li;
    });
    if (units.length > LISTED) {
      const li = document.createElement("li");
      li.textContent = `… and ${units.length - LISTED} more (zoom in, or switch collections off)`;
      items.push(li);
    }
    $("restriction-list").replaceChildren(...items);
    if (focused != null) this._listButton(focused)?.focus();
  }

  /** The list's button of the unit at `path`, if listed. */
  _listButton(path) {
    return [...$("restriction-list").querySelectorAll("button")].find((b) => b.dataset.path === path) ?? null;
  }

  /** Moves the map onto a unit's outline (the feature received at its path), when it has one. */
  _fitTo(unit) {
    const feature = receivedOf(this.layer.getData(), null).featureAt(unit?.path ?? "");
    const bounds = feature && boundsOf(feature);
    if (bounds) this.map.fitBounds(bounds, { maxZoom: 16, padding: [40, 40] });
  }

  /** The units of the field drawn (a promise: the layer's async answer, asked once per change). */
  _units() {
    this.units ??= this.layer.describe({ shown: true, units: true }).then((s) => s?.units ?? [], () => []);
    return this.units;
  }

  /** The tooltip at `latlng` (`unitsAt`: the layer's probe there, `[{ unit, value, info }]`): the strongest zone's title and kind, or none. */
  hover(latlng, unitsAt) {
    const [top] = zonesOf(unitsAt);
    if (!top || this._outlineTip()) return this.tip.remove();
    const unit = top.info;
    const el = document.createElement("span");
    const type = typeof unit?.properties?.type === "string" ? ` · ${unit.properties.type}` : "";
    el.textContent = `${titleOf(unit)}${type} · ${labelOf(unit?.collection)}`;
    this.tip.setLatLng(latlng).setContent(el);
    if (!this.map.hasLayer(this.tip)) this.tip.addTo(this.map);
  }

  /** Whether an outline's own tooltip is open (it names the same restriction: one is enough). */
  _outlineTip() {
    let open = false;
    this.map.eachLayer((l) => {
      if (l instanceof Tooltip && l !== this.tip) open = true;
    });
    return open;
  }

  /** The details panel of every zone at `latlng`, focused. */
  show(latlng) {
    this.returnTo = null;
    this.layer.probe(latlng).then(({ units }) => this._showZones(zonesOf(units)));
  }

  /** The details panel of `zones` ([{ unit, value, info }], value null when not at a place), focused. */
  _showZones(zones) {
    const list = $("zone-list");
    if (!zones.length) {
      const p = document.createElement("p");
      p.textContent = "No restriction zone here.";
      list.replaceChildren(p);
    } else {
      list.replaceChildren(
        ...zones.map(({ unit, value, info }) => {
          const article = document.createElement("article");
          article.dataset.unit = String(unit);
          const h = document.createElement("h3");
          h.textContent = value == null ? titleOf(info) : `${titleOf(info)} (σ = ${value.toFixed(3)})`;
          article.append(h, definitionList(info));
          return article;
        }),
      );
    }
    $("zone-details").hidden = false;
    $("zone-title").focus();
  }

  close() {
    $("zone-details").hidden = true;
    const button = this.returnTo == null ? null : this._listButton(this.returnTo);
    (button ?? this.map.getContainer()).focus();
  }
}
