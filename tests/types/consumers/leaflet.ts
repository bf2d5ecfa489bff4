// A consumer of "rgeofield/leaflet": options, methods and the layer's events are typed.
import * as L from "leaflet";
import { fieldLayer, type FieldLayerOptions, type LiveChange } from "rgeofield/leaflet";
import { larBackend, SourceError } from "rgeofield/sources";

const options: FieldLayerOptions = {
  opacity: 0.6,
  ramp: "heat",
  sources: [larBackend("https://lar.example/api")],
  fieldOptions: { combine: "max", defaultRepulsion: [[250 ** 2, 0], [0, 250 ** 2]] },
  at: { time: Date.now(), altitude: 100 },
};
// @ts-expect-error: fieldOptions are the load options
const wrong: FieldLayerOptions = { fieldOptions: { combine: 3 } };
void wrong;

const map = L.map("map").setView([40.42, -86.9], 12);
const layer = fieldLayer(null, options).addTo(map);
layer.on("dataerror", (e) => {
  for (const error of e.errors) {
    if (error instanceof SourceError && error.kind === "timeout") console.warn("slow source", error.url);
  }
});
layer.on("tiledraw", (e) => console.log(e.coords.z, e.duration.toFixed(1)));
layer.on("redraw", (e) => console.log(e.tiles, e.bounds.length));
layer.on("timezones", (e) => console.log(e.resolved, e.unknown));
// @ts-expect-error: a tiledraw event has no "errors"
layer.on("tiledraw", (e) => e.errors);
const change: LiveChange = layer.upsert("drone", { type: "Feature", geometry: { type: "Point", coordinates: [-86.9, 40.4] } });
const value: number = layer.valueAt(L.latLng(40.42, -86.9));
console.log(change.bounds, value, layer.unitsAt(L.latLng(40.42, -86.9)).map((u) => u.unit));
// The async answers (a worker's with the tile pool: no Field on the main thread).
layer.on("fieldchange", (e) => console.log(e.summary.unitCount, e.summary.collections.map((c) => c.loaded + c.rejected)));
async function answers(): Promise<string> {
  const { value: omega, units } = await layer.probe(L.latLng(40.42, -86.9));
  const loaded = await layer.describe({ shown: true, units: true });
  const moved = await layer.upsertAsync("drone", { type: "Feature" }, { expires: Date.now() + 60000 });
  return `${omega} ${units[0]?.info?.collection ?? ""} ${loaded?.issues.length ?? 0} ${moved.bounds.length}`;
}
void answers();
// @ts-expect-error: describe takes options, not a position
void layer.describe(L.latLng(40.42, -86.9));

// Tiles in workers: the layers' `workers` option, or a pool of one's own shared by layers.
import { WorkerPool, defaultWorkers } from "rgeofield/pool";
const pool = new WorkerPool({ workers: Math.min(2, defaultWorkers()), wasmUrl: new URL("https://cdn.example/rgeofield_bg.wasm") });
fieldLayer(null, { workers: 0 });
fieldLayer(null, { renderer: pool }).addTo(map);
const started: number = pool.stats.started + pool.stats.cancelled;
console.log(started);
// @ts-expect-error: workers is a count
fieldLayer(null, { workers: "2" });
