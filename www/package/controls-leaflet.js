// The legend and the value under the cursor as Leaflet controls (rgeofield/leaflet's
// legendControl and valueControl), over the library-free parts of controls.js.
import { Control, DomEvent, Util } from "leaflet";
import { Legend, readoutFollower, ValueReadout } from "./controls.js";

export const LegendControl = Control.extend({
  options: { position: "bottomright", caption: undefined, unknown: false },

  initialize(layer, options) {
    Util.setOptions(this, options);
    this._layer = layer;
    this._onRamp = ({ ramp }) => this.legend.setRamp(ramp);
  },

  onAdd() {
    this.legend = new Legend({ ramp: this._layer.options.ramp, caption: this.options.caption, unknown: this.options.unknown });
    this.legend.element.classList.add("leaflet-control");
    this.legend.element.style.margin = "10px";
    this._layer.on("rampchange", this._onRamp);
    DomEvent.disableClickPropagation(this.legend.element);
    return this.legend.element;
  },

  onRemove() {
    this._layer.off("rampchange", this._onRamp);
  },
});

export const ValueControl = Control.extend({
  options: { position: "bottomleft", label: undefined },

  initialize(layer, options) {
    Util.setOptions(this, options);
    this._layer = layer;
  },

  onAdd(map) {
    this.readout = new ValueReadout(this._layer, this.options.label ? { label: this.options.label } : {});
    this.readout.element.classList.add("leaflet-control");
    this.readout.element.style.margin = "10px";
    const centre = () => {
      const { lat, lng } = map.getCenter().wrap();
      return [lng, lat];
    };
    const follower = readoutFollower(this.readout, centre);
    this._handlers = {
      mousemove: (e) => {
        const { lat, lng } = e.latlng.wrap();
        follower.move(lng, lat);
      },
      mouseout: () => follower.leave(),
      moveend: () => follower.settled(),
    };
    this._follower = follower;
    map.on(this._handlers);
    DomEvent.disableClickPropagation(this.readout.element);
    return this.readout.element;
  },

  onRemove(map) {
    map.off(this._handlers);
    this._follower.cancel();
    this.readout.dispose();
  },
});

/** The legend of `layer`'s ramp (following setRamp) as a Leaflet control; options: position, caption, unknown (Legend's). */
export function legendControl(layer, options) {
  return new LegendControl(layer, options);
}

/** Ω under the pointer (or at the map's centre) and the units making it, as a Leaflet control; options: position, label. */
export function valueControl(layer, options) {
  return new ValueControl(layer, options);
}
