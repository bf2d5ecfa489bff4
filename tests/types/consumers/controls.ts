// A consumer of "rgeofield/controls": the legend and the readout without a map library.
import { formatLonLat, Legend, LEGEND_CAPTION, paintUnknown, rampColours, UNKNOWN_HATCH, ValueReadout } from "rgeofield/controls";
import { fieldLayer } from "rgeofield/maplibre";

const legend = new Legend({ ramp: "heat", caption: "Ω" });
document.body.append(legend.element);
legend.setRamp("viridis");
const colours: Uint8ClampedArray = rampColours("prototype", 64);
const readout = new ValueReadout(fieldLayer(null), { label: (unit) => `${unit.path} (${unit.collection ?? "?"})` });
const { value, units } = readout.show(-86.9, 40.43);
console.log(colours.length, value.toFixed(4), units.length, formatLonLat(-86.9, 40.43));

// The unknown hatch: keyed by a legend, said by a readout, painted by the page.
const keyed = new Legend({ unknown: true, caption: LEGEND_CAPTION });
new Legend({ unknown: "Hatched: not loaded" });
const told = new ValueReadout(fieldLayer(null), { unknown: (lon, lat) => (lon < 0 && lat > 0 ? ["nothing from the server has arrived"] : []) });
const said: string[] = told.show(-86.9, 40.43).unknown;
const canvas = document.createElement("canvas");
const ctx = canvas.getContext("2d");
if (ctx) paintUnknown(ctx, canvas.width, canvas.height, new Path2D());
console.log(keyed.element, said.length, UNKNOWN_HATCH.spacing);

// @ts-expect-error: a ramp is a name or stops
new Legend({ ramp: 3 });
// @ts-expect-error: the readout's unknown gives sentences, not a count
new ValueReadout(fieldLayer(null), { unknown: () => 2 });
