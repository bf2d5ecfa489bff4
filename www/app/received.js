// What the page shows of the documents it received: the Data section's counts, the outlines, the
// names of rejected features. A parse of the texts for display only: the field is built by the
// core from the texts themselves (Field.fromDocuments, format §1.11), and paths are the field's.

/** The layer's data as a list of `{ value, prefix, collection, text }` (value: the parse). */
function documentsOf(data) {
  if (data == null) return [];
  const isDocs = Array.isArray(data) && data.every((d) => typeof d === "string" || typeof d?.text === "string");
  if (!isDocs) return [{ value: typeof data === "string" ? parse(data) : data, prefix: "", collection: null, text: null }];
  return data.map((d, i) => {
    const text = typeof d === "string" ? d : d.text;
    return { value: parse(text), prefix: `documents[${i}]`, collection: d.collection ?? null, text };
  });
}

function parse(text) {
  try {
    return JSON.parse(text);
  } catch {
    return null; // the core said why (the load failed)
  }
}

/** `prefix` joined with a path inside a document, as the core writes it. */
const join = (prefix, path) => (!prefix || !path || path.startsWith("[") ? `${prefix}${path}` : `${prefix}.${path}`);

/** The entries `[path, feature, collection]` of one parsed document (format §1.1 containers). */
function entriesOf({ value, prefix, collection }) {
  const out = [];
  const collectionOf = (features, at, name) => features.forEach((f, i) => out.push([join(prefix, `${at}[${i}]`), f, name]));
  if (Array.isArray(value)) {
    value.forEach((item, i) => {
      if (item?.type === "FeatureCollection" && Array.isArray(item.features)) collectionOf(item.features, `[${i}].features`, collection);
      else out.push([join(prefix, `[${i}]`), item, collection]);
    });
  } else if (value?.type === "FeatureCollection") {
    collectionOf(Array.isArray(value.features) ? value.features : [], "features", collection);
  } else if (value && !value.type && value.dbs && typeof value.dbs === "object") {
    for (const [name, list] of Object.entries(value.dbs)) if (Array.isArray(list)) collectionOf(list, `dbs.${name}`, name);
  } else if (value && typeof value === "object") {
    out.push([prefix, value, collection]);
  }
  return out;
}

/** Every prefix of `path` ending with "]" (the feature a path inside it belongs to is one). */
function featurePrefixes(path) {
  const out = [];
  for (let i = path.indexOf("]"); i !== -1; i = path.indexOf("]", i + 1)) out.push(path.slice(0, i + 1));
  if (path === "" || /^documents\[\d+\]$/.test(path)) out.push(path);
  return out;
}

/**
 * What was received, next to the field built from it: `collections` (name → { entries, copies }:
 * the features received in that collection, `{ path, feature, copy }`, and how many the field
 * names nowhere — copies of a feature an earlier answer held, loaded once), `featureAt(path)` (the feature a path of the
 * field points into), `issueOf(path)` (the reason a feature was rejected: errors only), `documents` (with
 * their texts, to tell the sources apart).
 */
export function receivedOf(data, field) {
  const documents = documentsOf(data);
  const byPath = new Map();
  const collections = new Map();
  for (const doc of documents) {
    for (const [path, feature, name] of entriesOf(doc)) {
      byPath.set(path, { feature, name, doc });
      if (!collections.has(name)) collections.set(name, { entries: [], copies: 0 });
      collections.get(name).entries.push({ path, feature });
    }
  }
  const named = new Set((field?.units ?? []).map((u) => u?.path));
  const reasons = new Map();
  for (const { path, message, severity } of field?.issues ?? []) {
    const at = featurePrefixes(path).find((p) => byPath.has(p)) ?? path;
    named.add(at);
    // A warning's feature loaded (format §1.7): only errors are reasons of a rejection.
    if (severity === "error" && !reasons.has(at)) reasons.set(at, message);
  }
  // The collections the field read: one the `collections` load option left out is only counted
  // there, as excluded (format §6.3), its features named nowhere.
  const inField = new Set((field?.collections ?? []).filter((c) => c.loaded + c.rejected > 0 || !c.excluded).map((c) => c.name));
  for (const [name, c] of collections) {
    if (inField.has(name)) {
      for (const e of c.entries) e.copy = !named.has(e.path);
    } else {
      // A collection the field does not hold (switched off): copies told apart as the core would
      // (format §1.11), for the count only.
      const seen = new Set();
      for (const e of c.entries) {
        const key = e.feature?.id != null ? `id:${JSON.stringify(e.feature.id)}` : `value:${JSON.stringify(e.feature)}`;
        e.copy = seen.has(key);
        seen.add(key);
      }
    }
    c.copies = c.entries.filter((e) => e.copy).length;
  }
  const entryAt = (path) => byPath.get(featurePrefixes(path).find((p) => byPath.has(p)));
  return {
    documents,
    collections,
    featureAt: (path) => entryAt(path)?.feature,
    documentAt: (path) => entryAt(path)?.doc,
    issueOf: (path) => reasons.get(path),
  };
}
