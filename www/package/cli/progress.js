// A progress bar on standard error, drawn only when it is a terminal (a pipe or a file gets
// nothing): `[######------]  412/1305 tiles  31%`.

export function progressBar(total, { stream = process.stderr, label = "tiles" } = {}) {
  if (!stream.isTTY || total === 0) return { tick() {}, done() {} };
  let count = 0;
  let shown = -1;
  const draw = () => {
    const percent = Math.floor((100 * count) / total);
    if (percent === shown && count !== total) return;
    shown = percent;
    const width = Math.max(10, Math.min(40, (stream.columns ?? 80) - 30));
    const filled = Math.round((width * count) / total);
    stream.write(`\r[${"#".repeat(filled)}${"-".repeat(width - filled)}] ${count}/${total} ${label} ${percent}%`);
  };
  draw();
  return {
    tick() {
      count += 1;
      draw();
    },
    done() {
      stream.write("\n");
    },
  };
}
