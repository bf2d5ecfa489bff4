// The legend and the value under the cursor as MapLibre controls (IControl: map.addControl;
// rgeofield/maplibre's legendControl and valueControl), over the library-free parts of controls.js.
import { Legend, readoutFollower, ValueReadout } from "./controls.js";

export class LegendControl {
  /** `layer`: rgeofield/maplibre's FieldLayer; options: caption, unknown (Legend's). */
  constructor(layer, { caption, unknown = false } = {}) {
    this._layer = layer;
    this._caption = caption;
    this._unknown = unknown;
    this._onRamp = ({ ramp }) => this.legend.setRamp(ramp);
  }

  onAdd() {
    this.legend = new Legend({ ramp: this._layer.options.ramp, caption: this._caption, unknown: this._unknown });
    this.legend.element.classList.add("maplibregl-ctrl");
    this.legend.element.style.margin = "10px";
    this._layer.on("rampchange", this._onRamp);
    return this.legend.element;
  }

  onRemove() {
    this._layer.off("rampchange", this._onRamp);
    this.legend.element.remove();
  }

  getDefaultPosition() {
    return "bottom-right";
  }
}

export class ValueControl {
  /** `layer`: rgeofield/maplibre's FieldLayer; options: label(unit). */
  constructor(layer, { label } = {}) {
    this._layer = layer;
    this._label = label;
  }

  onAdd(map) {
    this._map = map;
    this.readout = new ValueReadout(this._layer, this._label ? { label: this._label } : {});
    this.readout.element.classList.add("maplibregl-ctrl");
    this.readout.element.style.margin = "10px";
    const centre = () => map.getCenter().wrap().toArray();
    const follower = readoutFollower(this.readout, centre);
    this._follower = follower;
    this._handlers = {
      mousemove: (e) => {
        const { lng, lat } = e.lngLat.wrap();
        follower.move(lng, lat);
      },
      mouseout: () => follower.leave(),
      moveend: () => follower.settled(),
    };
    for (const [type, fn] of Object.entries(this._handlers)) map.on(type, fn);
    return this.readout.element;
  }

  onRemove() {
    for (const [type, fn] of Object.entries(this._handlers)) this._map.off(type, fn);
    this._follower.cancel();
    this.readout.dispose();
    this.readout.element.remove();
  }

  getDefaultPosition() {
    return "bottom-left";
  }
}

/** The legend of `layer`'s ramp (following setRamp) as a MapLibre control. */
export function legendControl(layer, options) {
  return new LegendControl(layer, options);
}

/** Ω under the pointer (or at the map's centre) and the units making it, as a MapLibre control. */
export function valueControl(layer, options) {
  return new ValueControl(layer, options);
}
