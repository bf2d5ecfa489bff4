// The legend and the value under the cursor as OpenLayers controls (ol/control/Control:
// map.addControl; rgeofield/openlayers' legendControl and valueControl), over the library-free
// parts of controls.js.
import Control from "ol/control/Control.js";
import { unByKey } from "ol/Observable.js";
import { toLonLat } from "ol/proj.js";
import { Legend, readoutFollower, ValueReadout } from "./controls.js";

export class LegendControl extends Control {
  /** `layer`: rgeofield/openlayers' FieldLayer; options: caption, unknown (Legend's), and ol/control/Control's target. */
  constructor(layer, { caption, unknown = false, target } = {}) {
    const legend = new Legend({ ramp: layer.fieldOptions.ramp, caption, unknown });
    legend.element.classList.add("ol-unselectable", "ol-control");
    if (!target) Object.assign(legend.element.style, { right: "0.5em", bottom: "0.5em" });
    super({ element: legend.element, target });
    this.legend = legend;
    this._key = layer.on("rampchange", ({ ramp }) => legend.setRamp(ramp));
  }

  disposeInternal() {
    unByKey(this._key);
    super.disposeInternal();
  }
}

export class ValueControl extends Control {
  /** `layer`: rgeofield/openlayers' FieldLayer; options: label(unit), and ol/control/Control's target. */
  constructor(layer, { label, target } = {}) {
    const readout = new ValueReadout(layer, label ? { label } : {});
    readout.element.classList.add("ol-unselectable", "ol-control");
    if (!target) Object.assign(readout.element.style, { left: "0.5em", bottom: "0.5em" });
    super({ element: readout.element, target });
    this.readout = readout;
    this._keys = [];
    this._leave = null;
  }

  /** OpenLayers' hook when the control joins or leaves a map: the pointer and the moves followed there. */
  setMap(map) {
    const old = this.getMap();
    if (old) {
      unByKey(this._keys);
      old.getViewport().removeEventListener("pointerleave", this._leave);
      this._follower?.cancel();
    }
    super.setMap(map);
    if (!map) return;
    const centre = () => {
      const [lon, lat] = toLonLat(map.getView().getCenter(), map.getView().getProjection());
      return [((((lon + 180) % 360) + 360) % 360) - 180, lat];
    };
    const follower = readoutFollower(this.readout, centre);
    this._follower = follower;
    this._keys = [
      map.on("pointermove", (e) => {
        if (e.dragging) return;
        const [lon, lat] = toLonLat(e.coordinate, map.getView().getProjection());
        follower.move(((((lon + 180) % 360) + 360) % 360) - 180, lat);
      }),
      map.on("moveend", () => follower.settled()),
    ];
    this._leave = () => follower.leave();
    map.getViewport().addEventListener("pointerleave", this._leave);
  }

  disposeInternal() {
    this.readout.dispose();
    super.disposeInternal();
  }
}

/** The legend of `layer`'s ramp (following setRamp) as an OpenLayers control. */
export function legendControl(layer, options) {
  return new LegendControl(layer, options);
}

/** Ω under the pointer (or at the map's centre) and the units making it, as an OpenLayers control. */
export function valueControl(layer, options) {
  return new ValueControl(layer, options);
}
