// Types of rgeofield/pool: the tile pool the map layers draw with by default (pool.js).
import type { FieldProbe, FieldSummary, RenderOptions, TileRenderer } from "./layer-core.js";
import type { Expired, Switched, Time, Touched } from "./rgeofield.js";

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
  /** The pixels, or with `bitmap` an ImageBitmap of them made in the worker. */
  render(z: number, x: number, y: number, size: number, options: RenderOptions): Promise<Uint8ClampedArray | ImageBitmap>;
  /** An answer about the field of `made` (the layers' describe, probe, and setAt's switched boxes), asked of the first free worker. */
  ask(question: { type: "summary"; shown?: boolean; units?: boolean }, of: PoolFieldOf): Promise<FieldSummary & { refused: Array<[string, string]> }>;
  ask(question: { type: "probe"; lon: number; lat: number }, of: PoolFieldOf): Promise<FieldProbe>;
  ask(question: { type: "switched"; from: Time; to: Time }, of: PoolFieldOf): Promise<Switched>;
  /** Temporary changes, already in `made`, applied by the first worker in this order: each one's result or error. */
  change(ops: PoolChange[], of: PoolFieldOf): Promise<Array<{ result: Touched | Expired | null; error?: undefined } | { error: string; result?: undefined }>>;
  /** Terminates the workers (started again by the next tile); tiles waiting are rejected. */
  dispose(): void;
}

/** The field a question or change is about: the layer's version and what its field is made of (RenderOptions). */
export type PoolFieldOf = Pick<RenderOptions, "version" | "made">;

/** A temporary change for WorkerPool.change (`version`: the LiveEntry's). */
export type PoolChange =
  | ["upsert", string, string | object, { expires?: Time | null } | null, number]
  | ["remove", string]
  | ["expire", Time];
