// Node.js entry of rgeofield: the WebAssembly module is compiled and instantiated
// synchronously when this file is imported, so nothing needs to be awaited.
//
// `init` and `initSync` exist so that code written for the web build
// (`await init(); Field.fromRGeoJSON(...)`) also runs unchanged in Node; here they do nothing.
export * from "./rgeofield.js";

/** Does nothing: the Node build is ready as soon as it is imported. */
export default async function init() {}

/** Does nothing: the Node build is ready as soon as it is imported. */
export function initSync() {}
