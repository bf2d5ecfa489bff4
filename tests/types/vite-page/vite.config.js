// The Vite configuration rgeofield needs: none for `vite build` (the glue's
// `new URL("rgeofield_bg.wasm", import.meta.url)` makes Vite emit the wasm as an asset), and, for
// `vite dev`, keeping rgeofield out of dependency pre-bundling, which would move the glue away
// from the wasm beside it.
export default {
  optimizeDeps: { exclude: ["rgeofield"] },
};
