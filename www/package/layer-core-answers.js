// What a map layer answers about its field without handing out the Field itself, the same
// wherever the field is held: on the main thread (layer-core.js, `workers: 0`, or a Field built
// there on demand) or in a worker of the tile pool (pool-worker.js). Plain data only, so that an
// answer crosses from a worker as it is.

/**
 * `{ coordinates, unitCount, collections, issues, excluded, timeSpan, timeZones }` of a Field
 * (`timeSpan`: `[first, last]` ms or null), and `units` when `withUnits`: Field.units (true), or
 * Field.loadedUnits ("loaded": without the temporary units, which live agents make by thousands).
 */
export function summaryOf(field, withUnits = false) {
  const span = field.timeSpan;
  return {
    coordinates: field.coordinates,
    unitCount: field.unitCount,
    collections: field.collections,
    issues: field.issues,
    excluded: field.excluded,
    timeSpan: span ? [span[0], span[1]] : null,
    timeZones: field.timeZones,
    ...(withUnits ? { units: withUnits === "loaded" ? field.loadedUnits : field.units } : {}),
  };
}

/** `{ value, units: [{ unit, value, info }] }` at lon/lat of a Field: Ω, and each unit reaching there with its UnitInfo. */
export function probeOf(field, lon, lat) {
  const reaching = field.unitsAt(lon, lat);
  const infos = reaching.length ? field.units : [];
  return { value: field.valueAt(lon, lat), units: reaching.map(({ unit, value }) => ({ unit, value, info: infos[unit] ?? null })) };
}
