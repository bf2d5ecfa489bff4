export * from "./rgeofield.js";

/** Does nothing: the Node build is ready as soon as it is imported (kept for code shared with the web build). */
export default function init(_options?: unknown): Promise<void>;

/** Does nothing: the Node build is ready as soon as it is imported (kept for code shared with the web build). */
export function initSync(_options?: unknown): void;
