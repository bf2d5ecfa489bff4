// The numbers of a fleet run (www/app/fleet-sim.js): what benches/fleet.mjs prints, the page
// shows and tests/js/fleet.test.mjs asserts on.

/** The q-quantile of numbers (nearest rank), or NaN for none. */
export function quantile(values, q) {
  if (!values.length) return NaN;
  const sorted = [...values].sort((a, b) => a - b);
  return sorted[Math.min(sorted.length - 1, Math.max(0, Math.ceil(q * sorted.length) - 1))];
}

/** p50 and p95 of `times` over the plan calls that returned a plan. */
function timesOf(run, times) {
  const ok = times.filter((_, i) => run.planOk[i]);
  return { calls: ok.length, p50: quantile(ok, 0.5), p95: quantile(ok, 0.95) };
}

const mean = (v) => (v.length ? v.reduce((s, x) => s + x, 0) / v.length : NaN);

/** Each flown flight's overhead over its solo optimum, both in the static field: cost and length, as fractions. */
export function overheads(run) {
  const out = [];
  run.results.forEach((r, i) => {
    const solo = run.solo[i]?.plan?.properties;
    if (!r.flown || !solo) return;
    out.push({ id: r.id, cost: r.cost / solo.cost - 1, length: r.length / solo.length - 1 });
  });
  return out;
}

/** The most flights held in the live field in each `bin` ms from `start` (by the departures planned then). */
export function liveOverTime(run, start, bin) {
  const bins = [];
  for (const r of run.results) {
    const k = Math.max(0, Math.floor((r.request.departure - start) / bin));
    bins[k] = Math.max(bins[k] ?? 0, r.live);
  }
  return Array.from(bins, (v) => v ?? 0);
}

/** A run's summary: counts, conflicts, compliance, overheads, plan times, delays, live flights over time. */
export function summarize(run, conflicts, { start, bin = 300000 } = {}) {
  const flown = run.results.filter((r) => r.flown);
  const over = overheads(run);
  const delays = flown.map((r) => r.delays * (run.o.delayStep / 1000));
  const waits = flown.map((r) => r.waits.reduce((s, w) => s + w.seconds, 0));
  return {
    mode: run.mode,
    requests: run.results.length,
    flights: flown.length,
    notFlown: run.results.length - flown.length,
    conflicts: conflicts.length,
    conflictingFlights: new Set(conflicts.flatMap((c) => [c.a, c.b])).size,
    compliant: flown.filter((r) => r.compliant).length,
    costOverhead: { mean: mean(over.map((o) => o.cost)), p95: quantile(over.map((o) => o.cost), 0.95), min: Math.min(...over.map((o) => o.cost)) },
    lengthOverhead: { mean: mean(over.map((o) => o.length)), p95: quantile(over.map((o) => o.length), 0.95) },
    planMs: { calls: run.planMs.length, p50: quantile(run.planMs, 0.5), p95: quantile(run.planMs, 0.95) },
    planCpuMs: { p50: quantile(run.planCpuMs, 0.5), p95: quantile(run.planCpuMs, 0.95) },
    plannedMs: timesOf(run, run.planMs), // the calls that returned a plan
    plannedCpuMs: timesOf(run, run.planCpuMs),
    requestMs: { p50: quantile(run.results.map((r) => r.ms), 0.5), p95: quantile(run.results.map((r) => r.ms), 0.95) },
    delayed: flown.filter((r) => r.delays > 0).length,
    delaySeconds: { mean: mean(delays), p95: quantile(delays, 0.95), meanOfDelayed: mean(delays.filter((d) => d > 0)) },
    hovered: waits.filter((w) => w > 0).length,
    refusals: { ...run.refusals },
    live: liveOverTime(run, start ?? run.requests[0]?.departure ?? 0, bin),
  };
}
