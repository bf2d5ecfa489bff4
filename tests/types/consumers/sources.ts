// A consumer of "rgeofield/sources" and "rgeofield/timezones" in Node: the loader's events and
// the sources' errors.
import { Field } from "rgeofield";
import { AreaLoader, larBackend, ogcFeatures, rgeojsonSource, SourceError } from "rgeofield/sources";
import { resolveAround, zoneTable, type ZoneRow } from "rgeofield/timezones";

const loader = new AreaLoader([larBackend("http://127.0.0.1:3000"), rgeojsonSource("http://127.0.0.1:3000/demo.rgeojson"), ogcFeatures("http://127.0.0.1:5000", { collection: "zones" })], { margin: 1000 });
loader.addEventListener("data", (e) => {
  const field = Field.fromDocuments(e.detail.documents);
  const done = resolveAround(field, Date.now());
  console.log(field.unitCount, done?.resolved);
  field.free();
});
loader.addEventListener("error", (e) => {
  for (const error of e.detail.errors) {
    if (!(error instanceof SourceError)) continue;
    const status: number | null = error.status;
    if (error.kind === "http") console.warn(error.url, status);
  }
});
loader.addEventListener("idle", (e) => console.log(e.detail.aborted, e.detail.area.radius));
// @ts-expect-error: an idle event's detail has no documents
loader.addEventListener("idle", (e) => e.detail.documents);
await loader.load({ lat: 40.42, lon: -86.9, radius: 5000 });
const rows: ZoneRow[] = zoneTable("America/Indiana/Indianapolis", 0, Date.now());
console.log(rows.length);
