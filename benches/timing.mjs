// Timing helpers shared by the Node benchmark programs.

/** The median of a list of numbers. */
export function median(xs) {
  const s = [...xs].sort((a, b) => a - b);
  return s[s.length >> 1];
}

/**
 * Runs `f` `runs` times: `{ ms, out }`, the median time in milliseconds and the last result;
 * after `warm` untimed runs (V8 compiles wasm lazily and runs it in its baseline compiler,
 * Liftoff, until a function is hot enough for TurboFan: the first calls of a process measure
 * the compilers, not the code).
 */
export function time(runs, f, warm = 0) {
  for (let k = 0; k < warm; k++) f();
  const t = [];
  let out;
  for (let k = 0; k < runs; k++) {
    const s = process.hrtime.bigint();
    out = f();
    t.push(Number(process.hrtime.bigint() - s) / 1e6);
  }
  return { ms: median(t), out };
}
