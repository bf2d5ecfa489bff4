// The panel's controls that work alike on the three maps: the field's look (the legend, the
// opacity slider, the colour ramp) and the search box.
import { Legend } from "rgeofield/controls";
import { searchFailure } from "./readable.js";
import { setStatus, showBanner } from "./panel.js";

const $ = (id) => document.getElementById(id);

/**
 * The legend (rgeofield/controls, with the key of the unknown areas' hatch: app/unknown.js), the
 * opacity slider and the colour ramp for `layer`, made with `settings.ramp`: the opacity is
 * applied now, both on every change. Returns
 * { legend, opacity() }: the slider's value as a number.
 */
export function wireLook(layer, settings) {
  const legend = new Legend({ bar: $("legend-bar"), ticks: $("legend-ticks"), ramp: settings.ramp, unknown: true });
  const slider = $("opacity");
  const opacity = () => Number(slider.value);
  const setOpacity = () => {
    layer.setOpacity(opacity());
    $("opacity-value").textContent = opacity().toFixed(2);
    legend.setOpacity(slider.value);
  };
  slider.addEventListener("input", setOpacity);
  setOpacity();
  const ramp = $("ramp");
  ramp.value = settings.ramp;
  const setRamp = () => {
    layer.setRamp(ramp.value);
    legend.setRamp(ramp.value);
  };
  ramp.addEventListener("change", setRamp); // (the layer was made with settings.ramp)
  return { legend, opacity };
}

/**
 * The search box: the layer's loader finds the place, `fit({ lat, lon, radius })` shows it. A
 * failure is said in words, with Retry only where asking again can succeed (not for a place the
 * server does not know); the exact error goes to the console, for developers.
 */
export function wireSearch(layer, fit) {
  $("search").addEventListener("submit", async (e) => {
    e.preventDefault();
    const text = $("search-text").value;
    try {
      setStatus("loading", `Searching for ${text}…`);
      const found = await layer.getLoader().search(text);
      fit(found);
      setStatus("ready", `Showing ${found.lat.toFixed(5)}, ${found.lon.toFixed(5)} within ${Math.round(found.radius)} m.`);
    } catch (error) {
      const { message, retry } = searchFailure(text, error);
      showBanner(message, { retry: retry ? () => $("search").requestSubmit() : null });
      setStatus("error", retry ? "The search failed (see the banner)." : "Nothing found (see the banner).");
      console.info(`rgeofield: search "${text}": ${error.message}`);
    }
  });
}
