// rgeofield's record of temporary units: the features a map layer was given through upsert
// (kept until remove or expire drops them) and applied again to every new field the layer
// builds (new data, other collections). Free of any map library.

export class LiveUnits {
  constructor() {
    /** id → { feature, options, bounds, version }. */
    this.entries = new Map();
    this._version = 0;
  }

  /** The version of the newest upsert (every later one's is greater). */
  get version() {
    return this._version;
  }

  /** Records the upsert of `id` (`bounds`: the boxes it returned); its version is the newest. */
  set(id, feature, options, bounds) {
    this.entries.set(id, { feature, options, bounds, version: ++this._version });
  }

  delete(id) {
    this.entries.delete(id);
  }

  /** Upserts every feature held into `field`; those it rejects are dropped, returned as Errors. */
  applyTo(field) {
    const errors = [];
    for (const [id, { feature, options }] of this.entries) {
      try {
        field.upsert(id, feature, options ?? undefined);
      } catch (e) {
        this.entries.delete(id);
        errors.push(new Error(`temporary unit "${id}" dropped: ${e.message}`));
      }
    }
    return errors;
  }
}
