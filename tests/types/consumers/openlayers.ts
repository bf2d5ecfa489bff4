// A consumer of "rgeofield/openlayers": the layer is an OpenLayers tile layer; options, methods,
// events and controls are typed.
import OlMap from "ol/Map.js";
import { toLonLat } from "ol/proj.js";
import { FieldLayer, legendControl, valueControl, type FieldLayerOptions } from "rgeofield/openlayers";

declare const map: OlMap;
const options: FieldLayerOptions = { ramp: [[0, [0, 0, 0, 0]], [1, [255, 0, 0, 255]]], zIndex: 2, liveInterval: 50, collections: ["HOSPITALS"] };
const layer = new FieldLayer(null, options);
map.addLayer(layer);
map.addControl(legendControl(layer));
map.addControl(valueControl(layer));
layer.on("dataload", (e) => console.log(e.documents.length, e.summary.unitCount, e.field?.unitCount));
// With the tile pool the field lives in the workers: the async answers need no Field here.
void layer.probe([-86.9, 40.43]).then((p) => p.units.map((u) => `${u.value.toFixed(3)} ${u.info?.path ?? ""}`));
void layer.describe({ units: true }).then((s) => s?.units?.length ?? s?.unitCount);
void layer.describe({ units: "loaded" }).then((s) => s?.units?.map((u) => u?.path));
void layer.expireAsync(Date.now()).then((r) => r.ids);
// @ts-expect-error: the field of an event is null while it lives in the workers
layer.on("fieldchange", (e) => e.field.unitCount);
layer.on("livechange", (e) => console.log(e.ids.join(", ")));
map.on("click", (e) => console.log(layer.valueAt(toLonLat(e.coordinate))));
const held: number = layer.getLive().size + (layer.getFieldData() === null ? 0 : 1);
layer.setCollections(null).setAt(null);
layer.setOpacity(0.5); // OpenLayers' own
console.log(held, layer.fieldOptions.ramp, layer.removeUnit("drone-7")?.bounds);

// @ts-expect-error: the layer makes its own source
new FieldLayer(null, { source: null });
// @ts-expect-error: setAt takes { time, altitude } or null
layer.setAt(5);
