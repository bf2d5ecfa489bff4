//! One route segment against the field: candidate parts, exact maximum and violations, and the
//! integrals of Ω and T(Ω) = Ω/(1 − Ω) along it.
//!
//! Positions on the segment are `p(t) = p0 + t·(p1 − p0)`, `t ∈ [0, 1]`, linear in input
//! coordinates. The pieces of the parts that can matter come from `gather.rs` (the parts
//! `value_at` can see, less those provably never the envelope). For [`Combine::Max`], Ω = exp(−min q) and everything follows from
//! the pieces of `profile.rs`: the maximum and each unit's sub-level intervals in closed form
//! (numerically outside ellipses). For [`Combine::Union`] the combined Ω is not a function of
//! one unit: its maximum and the intervals where it reaches the limit are found by bracketing on
//! a grid of 64 steps plus every piece's boundaries and minimum, refined to machine precision
//! (`minimize.rs`).

use super::envelope::integrate_max;
use super::gather::gather;
use super::minimize::{analyse, Analysis};
use super::profile::{coefficients, q_of, Kind, Piece};
use super::quad::integrate;
use crate::field::{Combine, Field};
use crate::geo::Frame;
use crate::math;
use glam::DVec2;

/// Grid steps of the numeric analyses (ellipse pieces, union maxima).
const GRID: usize = 64;

/// The limit a check tests against: `Ω ≥ limit` ⇔ `q ≤ q_lim` (as computed in floating point,
/// `exp(−q) ≥ limit` decides).
#[derive(Clone, Copy, Debug)]
pub struct Limit {
    pub limit: f64,
    pub q_lim: f64,
}

impl Limit {
    pub fn new(limit: f64) -> Limit {
        Limit {
            limit,
            q_lim: (-math::ln(limit)).max(0.0),
        }
    }
    pub(super) fn reached(self, q: f64) -> bool {
        math::exp(-q) >= self.limit
    }
}

/// Where one unit reaches the limit on a segment, in `t`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegViolation {
    pub unit: u32,
    pub lo: f64,
    pub hi: f64,
    pub peak: f64,
}

/// The numbers of one segment.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SegReport {
    pub length: f64,
    pub energy: f64,
    pub risk: f64,
    pub max_value: f64,
    /// `t` of the maximum.
    pub t_max: f64,
    pub violations: Vec<SegViolation>,
}

/// Reusable buffers.
#[derive(Debug, Default)]
pub struct Scratch {
    pub(super) cands: Vec<u32>,
    /// Candidates as (lower bound of q on the segment's box, part).
    pub(super) bounds: Vec<(f64, u32)>,
    pub(super) pieces: Vec<Piece>,
    /// Per piece: (t of its minimum, its minimum q).
    pub(super) minima: Vec<(f64, f64)>,
    pub(super) order: Vec<usize>,
    pub(super) keys: Vec<u64>,
    pub(super) kept_pieces: Vec<Piece>,
    pub(super) kept_minima: Vec<(f64, f64)>,
    breaks: Vec<f64>,
    /// The envelope integral's candidate lists.
    stack: Vec<u32>,
    /// The sort keys of `breaks` (here and in the envelope integral).
    break_keys: Vec<u64>,
    /// Near-index candidates shared by consecutive segments (see `gather.rs`).
    pub(super) chunk: Chunk,
}

/// Candidates of the near index for a box around a run of segments, with each one's lower
/// bound of `q` over that box; and the part nearest the last segment gathered, profiled first
/// on the next one for a tight bound at once. `margin` (times the segment's extent) sizes the
/// box; 0 keeps no box.
#[derive(Debug, Default)]
pub(super) struct Chunk {
    pub margin: f64,
    pub bbox: Option<crate::geo::Aabb>,
    pub cands: Vec<(f64, u32)>,
    pub prev: Option<u32>,
}

impl Scratch {
    /// Buffers for checking a polyline: consecutive segments share their candidates.
    pub fn for_polyline() -> Scratch {
        let mut s = Scratch::default();
        s.chunk.margin = 4.0;
        s
    }
}

/// Length of the segment `p0 → p1` (metres in `lonlat`, measured in the east–north frame at
/// its midpoint; plane units in `planar`).
pub fn seg_length(field: &Field, p0: DVec2, p1: DVec2) -> f64 {
    let f = Frame::at(field.mode(), 0.5 * (p0 + p1));
    (f.to_local(p1) - f.to_local(p0)).length()
}

/// Minimum of a piece on its interval: `(t, q)`.
pub(super) fn piece_min(field: &Field, p: &Piece) -> (f64, f64) {
    let Some(part) = field.parts().get(p.part as usize) else {
        return (p.t0, f64::INFINITY);
    };
    match p.kind {
        Kind::Linear { g0, gd } => {
            let (a, b, _) = coefficients(g0, gd, &part.metric);
            let t = if a > 0.0 {
                math::clamp(-b / a, p.t0, p.t1)
            } else {
                p.t0
            };
            (t, part.metric.q(g0 + gd * t))
        }
        Kind::Ellipse { .. } => {
            let mut f = |t: f64| q_of(&p.kind, t, &part.shape, &part.metric);
            let a = analyse(&mut f, p.t0, p.t1, GRID, &[], f64::NEG_INFINITY);
            (a.t_min, a.f_min)
        }
    }
}

/// Sub-level intervals `{q ≤ q_lim}` of a piece whose minimum reaches the limit.
fn piece_below(field: &Field, p: &Piece, min: (f64, f64), lim: Limit, out: &mut Vec<SegViolation>) {
    let Some(part) = field.parts().get(p.part as usize) else {
        return;
    };
    let unit = part.unit;
    match p.kind {
        Kind::Linear { g0, gd } => {
            let (a, b, _) = coefficients(g0, gd, &part.metric);
            let (lo, hi) = if a > 0.0 {
                let tv = -b / a;
                let qv = part.metric.q(g0 + gd * tv);
                let w = ((lim.q_lim - qv).max(0.0) / a).sqrt();
                let (lo, hi) = ((tv - w).max(p.t0), (tv + w).min(p.t1));
                if lo <= hi {
                    (lo, hi)
                } else {
                    (min.0, min.0)
                }
            } else {
                (p.t0, p.t1)
            };
            out.push(SegViolation {
                unit,
                lo,
                hi,
                peak: math::exp(-min.1),
            });
        }
        Kind::Ellipse { .. } => {
            let mut f = |t: f64| q_of(&p.kind, t, &part.shape, &part.metric);
            let a = analyse(&mut f, p.t0, p.t1, GRID, &[min.0], lim.q_lim);
            let mut any = false;
            for b in a.below {
                any = true;
                out.push(SegViolation {
                    unit,
                    lo: b.lo,
                    hi: b.hi,
                    peak: math::exp(-b.f_min),
                });
            }
            if !any {
                // exp(−q) rounds to the limit although q > q_lim: a single point.
                out.push(SegViolation {
                    unit,
                    lo: min.0,
                    hi: min.0,
                    peak: math::exp(-min.1),
                });
            }
        }
    }
}

/// Merges the intervals of each unit (sorted by unit, then start), keeping the highest peak.
fn merge(mut v: Vec<SegViolation>) -> Vec<SegViolation> {
    // A segment has a few violations at most: a small sort.
    math::sort_small_by(&mut v, |a, b| (a.unit, a.lo) < (b.unit, b.lo));
    let mut out: Vec<SegViolation> = Vec::with_capacity(v.len());
    for x in v {
        match out.last_mut() {
            // Touching pieces meet at one t, computed two ways: allow a few ulps.
            Some(last) if last.unit == x.unit && x.lo <= last.hi + 1e-12 => {
                last.hi = last.hi.max(x.hi);
                last.peak = last.peak.max(x.peak);
            }
            _ => out.push(x),
        }
    }
    math::sort_small_by(&mut out, |a, b| (a.lo, a.unit) < (b.lo, b.unit));
    out
}

/// The per-unit minimum `q` at `t` of the gathered pieces, as `(unit, q)` pairs into `out`.
fn unit_qs(field: &Field, pieces: &[Piece], t: f64, out: &mut Vec<(u32, f64)>) {
    out.clear();
    for p in pieces {
        if t < p.t0 || t > p.t1 {
            continue;
        }
        let Some(part) = field.parts().get(p.part as usize) else {
            continue;
        };
        let q = q_of(&p.kind, t, &part.shape, &part.metric);
        match out.last_mut() {
            Some(last) if last.0 == part.unit => last.1 = last.1.min(q),
            _ => out.push((part.unit, q)),
        }
    }
}

/// The smallest `q` at `t` over the pieces (`Combine::Max`).
fn min_q(field: &Field, pieces: &[Piece], t: f64) -> f64 {
    let mut q = f64::INFINITY;
    for p in pieces {
        if t >= p.t0 && t <= p.t1 {
            if let Some(part) = field.parts().get(p.part as usize) {
                q = q.min(q_of(&p.kind, t, &part.shape, &part.metric));
            }
        }
    }
    q
}

/// `(Ω, T(Ω))` at `t`, with `T = Ω/(1 − Ω)` computed from `q` without cancellation.
fn values(field: &Field, pieces: &[Piece], t: f64, buf: &mut Vec<(u32, f64)>) -> [f64; 2] {
    match field.combine() {
        Combine::Max => {
            let q = min_q(field, pieces, t);
            [math::exp(-q), 1.0 / math::exp_m1(q)]
        }
        Combine::Union => {
            unit_qs(field, pieces, t, buf);
            let log_keep: f64 = buf.iter().map(|&(_, q)| math::ln_1p(-math::exp(-q))).sum();
            let omega = -math::exp_m1(log_keep);
            [omega, omega / math::exp(log_keep)]
        }
    }
}

/// How precisely a segment's integrals are wanted: `rel` of each, and at least `abs[j]` per
/// unit of `t` for component `j` (`[∫Ω, ∫T]`; `f64::MAX` when a component does not matter).
#[derive(Clone, Copy, Debug)]
pub struct Tol {
    pub rel: f64,
    pub abs: [f64; 2],
}

impl Tol {
    /// Both integrals to `rel` of themselves (the check's report).
    pub fn report(rel: f64) -> Tol {
        Tol {
            rel,
            abs: [1e-15, 1e-15],
        }
    }

    /// Only the cost `length·(1 + λ∫T dt)`, to `rel` of itself: `∫T` to `rel/λ` absolute
    /// (what moves the cost by `rel·length`), `∫Ω` not at all.
    pub fn cost(rel: f64, lambda: f64) -> Tol {
        Tol {
            rel,
            abs: [f64::MAX, math::clamp(rel / lambda, 1e-15, f64::MAX)],
        }
    }
}

/// Analyses segment `p0 → p1`, both integrals to `rel_tol`.
pub fn analyse_segment(
    field: &Field,
    p0: DVec2,
    p1: DVec2,
    lim: Limit,
    rel_tol: f64,
    s: &mut Scratch,
) -> SegReport {
    analyse_segment_to(field, p0, p1, lim, Tol::report(rel_tol), s)
}

/// Analyses segment `p0 → p1`, the integrals to `tol`.
pub fn analyse_segment_to(
    field: &Field,
    p0: DVec2,
    p1: DVec2,
    lim: Limit,
    tol: Tol,
    s: &mut Scratch,
) -> SegReport {
    let length = seg_length(field, p0, p1);
    gather(field, p0, p1, lim, s);
    let mut r = SegReport {
        length,
        ..SegReport::default()
    };
    if s.pieces.is_empty() {
        return r;
    }
    s.breaks.clear();
    if field.combine() == Combine::Union {
        // The union's numeric analyses start from every piece's ends and minimum.
        s.breaks.extend([0.0, 1.0]);
        for (p, m) in s.pieces.iter().zip(&s.minima) {
            s.breaks.extend([p.t0, p.t1, m.0]);
        }
        s.breaks.retain(|t| (0.0..=1.0).contains(t));
        crate::math::sort_f64_with(&mut s.breaks, &mut s.break_keys);
        s.breaks.dedup();
    }
    match field.combine() {
        Combine::Max => max_exact(field, lim, s, &mut r),
        Combine::Union => max_union(field, lim, s, &mut r),
    }
    if length > 0.0 {
        let reaches_one = r.max_value >= 1.0;
        let value = match field.combine() {
            Combine::Max => integrate_max(
                field,
                &s.pieces,
                &s.minima,
                tol,
                !reaches_one,
                (&mut s.breaks, &mut s.stack, &mut s.break_keys),
            ),
            Combine::Union => {
                let mut buf = Vec::new();
                let pieces = &s.pieces;
                let mut f = |t: f64| {
                    let v = values(field, pieces, t, &mut buf);
                    [v[0], if reaches_one { 0.0 } else { v[1] }]
                };
                integrate(&mut f, &s.breaks, tol.rel, tol.abs).value
            }
        };
        r.energy = value[0] * length;
        r.risk = if reaches_one {
            f64::INFINITY
        } else {
            value[1] * length
        };
    }
    r
}

/// `Combine::Max`: maximum and violations in closed form from the pieces.
fn max_exact(field: &Field, lim: Limit, s: &Scratch, r: &mut SegReport) {
    let mut q_best = f64::INFINITY;
    let mut v = Vec::new();
    for (p, &m) in s.pieces.iter().zip(&s.minima) {
        if m.1 < q_best {
            q_best = m.1;
            r.t_max = m.0;
        }
        if lim.reached(m.1) {
            piece_below(field, p, m, lim, &mut v);
        }
    }
    r.max_value = math::exp(-q_best);
    r.violations = merge(v);
}

/// `Combine::Union`: maximum and violations of the combined Ω by bracketing and refinement.
fn max_union(field: &Field, lim: Limit, s: &Scratch, r: &mut SegReport) {
    let mut buf = Vec::new();
    let pieces = &s.pieces;
    let mut f = |t: f64| -values(field, pieces, t, &mut buf)[0];
    let a: Analysis = analyse(&mut f, 0.0, 1.0, GRID, &s.breaks, -lim.limit);
    r.max_value = -a.f_min;
    r.t_max = a.t_min;
    for b in a.below {
        unit_qs(field, pieces, b.t_min, &mut buf);
        let unit = buf
            .iter()
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .map_or(0, |e| e.0);
        r.violations.push(SegViolation {
            unit,
            lo: b.lo,
            hi: b.hi,
            peak: -b.f_min,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{load_str, LoadOptions};

    /// Consecutive segments sharing candidates (and the previous nearest part) give exactly the
    /// numbers of segments gathered one by one.
    #[test]
    fn shared_candidates_change_nothing() {
        let mut state = 7u64;
        let mut r = |lo: f64, hi: f64| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            lo + (hi - lo) * ((state >> 11) as f64 / (1u64 << 53) as f64)
        };
        let mut features = Vec::new();
        for k in 0..600 {
            let (x, y) = (r(-87.0, -86.95), r(40.0, 40.04));
            let g = if k % 3 == 0 {
                format!(
                    r#"{{"type": "LineString", "coordinates": [[{x}, {y}], [{}, {}]]}}"#,
                    x + r(-0.002, 0.002),
                    y + r(-0.002, 0.002)
                )
            } else {
                format!(r#"{{"type": "Point", "coordinates": [{x}, {y}]}}"#)
            };
            features.push(format!(r#"{{"type": "Feature", "geometry": {g}}}"#));
        }
        let text = format!(
            r#"{{"type": "FeatureCollection", "features": [{}]}}"#,
            features.join(",")
        );
        let field = load_str(&text, &LoadOptions::default()).unwrap();
        let route: Vec<DVec2> = (0..400)
            .map(|k| {
                let t = f64::from(k) / 399.0;
                DVec2::new(
                    -87.0 + 0.05 * t + r(-2e-4, 2e-4),
                    40.0 + 0.04 * t + r(-2e-4, 2e-4),
                )
            })
            .collect();
        let lim = Limit::new(0.9);
        let (mut one, mut shared) = (Scratch::default(), Scratch::for_polyline());
        let mut violations = 0;
        for w in route.windows(2) {
            let a = analyse_segment(&field, w[0], w[1], lim, 1e-6, &mut one);
            let b = analyse_segment(&field, w[0], w[1], lim, 1e-6, &mut shared);
            assert_eq!(a, b);
            violations += a.violations.len();
        }
        assert!(violations > 0, "the route should meet some units");
    }

    /// A cost to `Tol::cost` is within its tolerance of the cost from the full report, with
    /// the same maximum.
    #[test]
    fn a_cost_alone_is_as_precise_as_asked() {
        let doc = r#"{"type": "FeatureCollection", "features": [
          {"type": "Feature", "geometry": {"type": "Point", "coordinates": [50, 4],
           "repulsion": [[100, 0], [0, 100]]}},
          {"type": "Feature", "geometry": {"type": "LineString",
           "coordinates": [[120, 50], [140, 70]], "repulsion": [[600, 0], [0, 600]]}}
        ]}"#;
        let field = load_str(doc, &LoadOptions::planar()).unwrap();
        let lim = Limit::new(0.99);
        let mut s = Scratch::default();
        let mut compared = 0;
        for (k, lambda) in [(0, 1.0), (1, 10.0), (2, 0.1)] {
            for j in 0..20 {
                let y = -40.0 + 4.0 * f64::from(j) + f64::from(k);
                let (p0, p1) = (DVec2::new(0.0, y), DVec2::new(200.0, -y));
                let full = analyse_segment(&field, p0, p1, lim, 1e-12, &mut s);
                let cost = analyse_segment_to(&field, p0, p1, lim, Tol::cost(1e-6, lambda), &mut s);
                assert_eq!(cost.max_value, full.max_value);
                if full.max_value < 1.0 {
                    let exact = full.length + lambda * full.risk;
                    let got = cost.length + lambda * cost.risk;
                    assert!((got - exact).abs() <= 1e-6 * exact, "{got} vs {exact}");
                    compared += 1;
                }
            }
        }
        assert!(compared > 30, "{compared}");
    }
}
