// Sources in words, for what the page says about data that did not arrive ("nothing from the
// restrictions server (127.0.0.1:8080)"): free of any map library (the Leaflet page's unknown
// areas and the other maps' pages both use it).
import { LarBackend, OgcFeatures, RGeoJSONSource } from "rgeofield/sources";

const hostOf = (url) => {
  try {
    return new URL(url).host;
  } catch {
    return String(url);
  }
};

/** A source in words: "the restrictions server 127.0.0.1:8080", "the file data/demo.rgeojson", … */
export function sourceName(source) {
  if (source.label) return source.label;
  if (source instanceof LarBackend) return `the restrictions server (${hostOf(source.base)})`;
  if (source instanceof RGeoJSONSource) {
    const { pathname, host } = source.url;
    return `the file ${host === location.host ? pathname.replace(/^\//, "") : source.url.href}`;
  }
  if (source instanceof OgcFeatures) return `the OGC API server ${hostOf(source.url)} (collection ${source.collection})`;
  return "a data source";
}
