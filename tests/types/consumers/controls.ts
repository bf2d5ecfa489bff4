// A consumer of "rgeofield/controls": the legend and the readout without a map library.
import { formatLonLat, Legend, rampColours, ValueReadout } from "rgeofield/controls";
import { fieldLayer } from "rgeofield/maplibre";

const legend = new Legend({ ramp: "heat", caption: "Ω" });
document.body.append(legend.element);
legend.setRamp("viridis");
const colours: Uint8ClampedArray = rampColours("prototype", 64);
const readout = new ValueReadout(fieldLayer(null), { label: (unit) => `${unit.path} (${unit.collection ?? "?"})` });
const { value, units } = readout.show(-86.9, 40.43);
console.log(colours.length, value.toFixed(4), units.length, formatLonLat(-86.9, 40.43));

// @ts-expect-error: a ramp is a name or stops
new Legend({ ramp: 3 });
