// A page built by Vite that imports rgeofield as an npm dependency: init() fetches the wasm that
// Vite emitted among its assets, then a field is loaded, sampled and rendered.
import init, { Field } from "rgeofield";

const status = document.querySelector("#status");

async function run() {
  await init();
  const field = Field.fromRGeoJSON({ type: "Feature", geometry: { type: "Point", coordinates: [-86.9, 40.4] } });
  const tile = field.renderTile(12, 1058, 1539, { size: 256 });
  let sum = 0;
  for (const byte of tile) sum += byte;
  const result = { value: field.valueAt(-86.9, 40.401), length: tile.length, sum };
  field.free();
  return result;
}

run().then(
  (result) => {
    window.rgeofieldResult = result;
    status.textContent = `Loaded: Ω = ${result.value.toFixed(3)}`;
  },
  (error) => {
    window.rgeofieldResult = { error: String(error) };
    status.textContent = `Failed: ${error}`;
  },
);
