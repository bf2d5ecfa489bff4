// Types of rgeofield/pool: the tile pool the map layers draw with by default (pool.js).
import type { RenderOptions, TileRenderer } from "./layer-core.js";

export interface WorkerPoolOptions {
  /** How many module workers (default defaultWorkers()). */
  workers?: number;
  /** The worker's script (default: pool-worker.js beside pool.js). */
  workerUrl?: string | URL | null;
  /** The wasm the workers load (default: the package's, beside rgeofield.js). */
  wasmUrl?: string | URL | null;
}

/** What a pool did: tiles asked for, handed to a worker, left the queue before their turn (aborted), drawn, failed. */
export interface WorkerPoolStats {
  requested: number;
  started: number;
  cancelled: number;
  drawn: number;
  failed: number;
}

/** min(hardwareConcurrency − 1, 4), at least 1. */
export function defaultWorkers(): number;
/** Whether module workers can run here (false in Node: the layers then draw on the main thread). */
export function canUseWorkers(): boolean;

/** Draws tiles in module workers, each holding a copy of the field; a TileRenderer for the layers' `renderer` option. */
export class WorkerPool implements TileRenderer {
  constructor(options?: WorkerPoolOptions);
  readonly size: number;
  readonly stats: WorkerPoolStats;
  render(z: number, x: number, y: number, size: number, options: RenderOptions): Promise<Uint8ClampedArray>;
  /** Terminates the workers (started again by the next tile); tiles waiting are rejected. */
  dispose(): void;
}
