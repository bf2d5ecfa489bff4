// A small event emitter for the map layers whose library gives layers none (MapLibre): `on`,
// `off`, `once` and `fire`, handlers called with `{ type, target, ...detail }` as Leaflet and
// OpenLayers call theirs, so that one handler serves every adapter.
export class LayerEvents {
  constructor(target) {
    this._target = target;
    this._handlers = new Map(); // type → Set of handlers
  }

  on(type, handler) {
    for (const t of type.split(/\s+/).filter(Boolean)) {
      if (!this._handlers.has(t)) this._handlers.set(t, new Set());
      this._handlers.get(t).add(handler);
    }
  }

  off(type, handler) {
    for (const t of type.split(/\s+/).filter(Boolean)) this._handlers.get(t)?.delete(handler);
  }

  once(type, handler) {
    const wrapped = (event) => {
      this.off(type, wrapped);
      handler(event);
    };
    this.on(type, wrapped);
  }

  fire(type, detail) {
    const handlers = this._handlers.get(type);
    if (!handlers?.size) return;
    const event = { ...detail, type, target: this._target };
    for (const handler of [...handlers]) handler(event);
  }
}

/** [lon, lat] of a position given as [lon, lat], { lng, lat } or { lon, lat }, longitude wrapped into ±180°. */
export function lonLatOf(position) {
  const [lon, lat] = Array.isArray(position) ? position : [position?.lng ?? position?.lon, position?.lat];
  if (!Number.isFinite(lon) || !Number.isFinite(lat)) throw new TypeError("expected a position as [lon, lat], { lng, lat } or { lon, lat }");
  return [((((lon + 180) % 360) + 360) % 360) - 180, lat];
}
