// Timing helpers shared by the Node benchmark programs.

/** The median of a list of numbers. */
export function median(xs) {
  const s = [...xs].sort((a, b) => a - b);
  return s[s.length >> 1];
}

/** Runs `f` `runs` times: `{ ms, out }`, the median time in milliseconds and the last result. */
export function time(runs, f) {
  const t = [];
  let out;
  for (let k = 0; k < runs; k++) {
    const s = process.hrtime.bigint();
    out = f();
    t.push(Number(process.hrtime.bigint() - s) / 1e6);
  }
  return { ms: median(t), out };
}
