// A consumer of "rgeofield/maplibre": options, methods, events and controls are typed.
import { Map } from "maplibre-gl";
import { fieldLayer, legendControl, valueControl, type FieldLayerOptions, type LiveChange } from "rgeofield/maplibre";
import { larBackend } from "rgeofield/sources";

declare const map: Map;
const options: FieldLayerOptions = { opacity: 0.6, ramp: "viridis", sources: [larBackend("https://lar.example/api")], at: { time: Date.now(), altitude: 60 }, beforeId: "labels" };
const layer = fieldLayer(null, options).addTo(map);
layer.on("dataerror", (e) => console.warn(e.errors.length, e.area?.radius, e.target === layer));
layer.on("tiledraw", (e) => console.log(e.coords.z, e.tile.url, e.duration));
layer.on("redraw", (e) => console.log(e.tiles, e.bounds[0]?.[0]));
const change: LiveChange = layer.upsert("drone-7", { type: "Feature" }, { expires: "2026-06-01T14:00:00Z" });
const boxes: number = change.bounds.length + layer.expire(Date.now()).ids.length;
const value: number = layer.valueAt([-86.9, 40.43]) + layer.valueAt({ lng: -86.9, lat: 40.43 });
layer.setAt({ time: 0 }).setRamp("heat").setOpacity(0.4).rerender();
const probed: Promise<number> = layer.probe({ lng: -86.9, lat: 40.43 }).then((p) => p.value);
const moved: Promise<number> = layer.upsertAsync("drone-7", { type: "Feature" }).then((c) => c.bounds.length);
const removed: Promise<boolean> = layer.removeUnitAsync("drone-7").then((c) => c === null);
console.log(probed, moved, removed, layer.getSummary()?.timeSpan?.[0]);
map.addControl(legendControl(layer));
map.addControl(valueControl(layer, { label: (unit) => unit.path }), "top-right");
console.log(boxes, value, layer.getShownField()?.unitCount, layer.drawnTiles);

// @ts-expect-error: a ramp the renderer does not know
layer.setRamp("rainbow");
// @ts-expect-error: positions are [lon, lat] or { lng, lat }
layer.valueAt("-86.9,40.43");
// @ts-expect-error: the detail of a redraw has no `field`
layer.on("redraw", (e) => e.field);
