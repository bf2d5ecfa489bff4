//! After the grid search: shortening (drop waypoints where the direct segment is compliant and
//! no dearer) and a continuous refinement of the interior waypoints along the analytic gradient
//! of the cost, with a line search that keeps every segment compliant. Segment costs here are
//! the check's integrals to [`COST_TOL`] of the cost (adaptive quadrature) with the exact
//! maximum, so a step is taken only when it is cheaper to within that and compliant.

// `!(a <= b)` is meant: it is also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::gather::gather;
use super::segment::{analyse_segment_to, Limit, Scratch, Tol};
use crate::field::Field;
use crate::geo::Frame;
use crate::math;
use glam::DVec2;

/// A segment's cost in the refinement is computed to this fraction of itself. The refinement
/// stops once a sweep gains less than 10⁻⁴ of the route's cost (`FINAL_GAIN` in plan.rs), so
/// finer digits only decide steps too small to count; the plan's reported cost and compliance
/// come from the exact check after it (10⁻⁶, the maximum exact either way). 10⁻⁶ here cost 7 %
/// more instructions on the route benchmark's 10⁴-cell plan (98.1 against 91.0 M natively) for
/// the same cost to 0.1 m and the same number of segment costs.
const COST_TOL: f64 = 1e-4;

/// Gauss–Legendre nodes and weights on [0, 1] (8 points).
const GL: [(f64, f64); 8] = [
    (0.019_855_071_751_231_9, 0.050_614_268_145_188_1),
    (0.101_666_761_293_186_6, 0.111_190_517_226_687_2),
    (0.237_233_795_041_835_5, 0.156_853_322_938_943_6),
    (0.408_282_678_752_175_1, 0.181_341_891_689_181_1),
    (0.591_717_321_247_825, 0.181_341_891_689_181_1),
    (0.762_766_204_958_164_5, 0.156_853_322_938_943_6),
    (0.898_333_238_706_813_4, 0.111_190_517_226_687_2),
    (0.980_144_928_248_768_1, 0.050_614_268_145_188_1),
];

/// The cost of segments for the post-processing, in input coordinates.
pub struct Coster<'f> {
    pub field: &'f Field,
    pub frame: Frame,
    pub lim: Limit,
    pub lambda: f64,
    pub scratch: Scratch,
    /// Segment evaluations so far.
    pub evaluations: usize,
    /// The parts that can be nearest somewhere on the segment last gathered for a gradient.
    parts: Vec<u32>,
    /// The segment whose pieces the scratch holds (local ends).
    gathered: (DVec2, DVec2),
}

impl<'f> Coster<'f> {
    pub fn new(field: &'f Field, frame: Frame, lim: Limit, lambda: f64) -> Coster<'f> {
        Coster {
            field,
            frame,
            lim,
            lambda,
            scratch: Scratch::default(),
            evaluations: 0,
            parts: Vec::new(),
            gathered: (DVec2::NAN, DVec2::NAN),
        }
    }

    /// `length + λ·risk` of the segment `a → b` (local coordinates), `None` when it reaches the
    /// limit. The integral is only as precise as the refinement needs ([`COST_TOL`] of it).
    pub fn seg(&mut self, a: DVec2, b: DVec2) -> Option<f64> {
        self.evaluations += 1;
        self.gathered = (a, b);
        let (pa, pb) = (self.frame.to_input(a), self.frame.to_input(b));
        let tol = Tol::cost(COST_TOL, self.lambda);
        let r = analyse_segment_to(self.field, pa, pb, self.lim, tol, &mut self.scratch);
        (r.max_value < self.lim.limit).then(|| super::check::cost_of(r.length, r.risk, self.lambda))
    }

    /// `f = 1 + λT(Ω)` and `∇f` per local unit at local position `x` on the segment whose
    /// parts were last gathered.
    fn f_grad(&self, x: DVec2) -> (f64, DVec2) {
        let p = self.frame.to_input(x);
        let (omega, g) = self.omega_grad(p);
        let keep = 1.0 - omega;
        if keep <= 0.0 {
            return (f64::INFINITY, DVec2::ZERO);
        }
        (
            1.0 + self.lambda * omega / keep,
            self.lambda * g / (keep * keep),
        )
    }

    /// Under the max rule, the parts that can be nearest somewhere on `a → b` (local): every
    /// part the segment's integrand sees (`gather.rs`), so the nearest of them at a point of
    /// the segment is the field's nearest part there.
    fn gather_parts(&mut self, a: DVec2, b: DVec2) {
        self.parts.clear();
        if self.field.combine() != crate::Combine::Max {
            return;
        }
        // The scratch may hold this segment already (the last one evaluated or gathered,
        // either way round: the same parts can be nearest on it).
        if self.gathered != (a, b) && self.gathered != (b, a) {
            let (pa, pb) = (self.frame.to_input(a), self.frame.to_input(b));
            gather(self.field, pa, pb, self.lim, &mut self.scratch);
            self.gathered = (a, b);
        }
        // The pieces come in part order.
        self.parts
            .extend(self.scratch.pieces.iter().map(|p| p.part));
        self.parts.dedup();
    }

    /// Ω and `∇Ω` per local unit at input position `p` (under the max rule from the parts of
    /// [`Coster::gather_parts`], `p` on that segment).
    fn omega_grad(&self, p: DVec2) -> (f64, DVec2) {
        let f = self.field;
        if f.combine() != crate::Combine::Max {
            let g = f.gradient_at(p) * f.mode().units_per_input(p) / self.frame.scale;
            return (f.value_at(p), g);
        }
        let mut nearest = (f64::INFINITY, DVec2::ZERO);
        for &i in &self.parts {
            if let Some(part) = f.parts().get(i as usize) {
                let qg = part.q_grad_at(p);
                if qg.0 < nearest.0 {
                    nearest = qg;
                }
            }
        }
        let (q, gq) = nearest;
        if !(q <= f.cutoff_q()) {
            return (0.0, DVec2::ZERO);
        }
        let omega = crate::math::exp(-q);
        // ∇σ = −σ∇q per input unit; per local unit divide by the frame's scale.
        let g = if omega > 0.0 && gq.is_finite() {
            -omega * gq / self.frame.scale
        } else {
            DVec2::ZERO
        };
        (omega, g)
    }

    /// Gradient of the cost of segments `a → x` and `x → b` with respect to `x`.
    fn vertex_grad(&mut self, a: DVec2, x: DVec2, b: DVec2) -> DVec2 {
        let mut g = DVec2::ZERO;
        for (from, to) in [(a, x), (b, x)] {
            let d = to - from;
            let len = d.length();
            if len == 0.0 {
                continue;
            }
            let u = d / len;
            self.gather_parts(from, to);
            for &(t, w) in &GL {
                let (f, gf) = self.f_grad(from + d * t);
                g += w * (t * len * gf + f * u);
            }
        }
        g
    }
}

/// Greedy shortening: from each kept waypoint, the farthest later one (within a look-ahead and
/// at most `max_len` away) whose direct segment is compliant and no dearer than the path it
/// replaces.
pub fn shorten(c: &mut Coster, pts: &[DVec2], max_len: f64) -> Vec<DVec2> {
    const LOOK: usize = 48;
    let n = pts.len();
    let mut prefix = vec![0.0; n];
    for k in 1..n {
        let s = c.seg(pts[k - 1], pts[k]).unwrap_or(f64::INFINITY);
        prefix[k] = prefix[k - 1] + s;
    }
    let mut out = vec![pts[0]];
    let mut i = 0;
    while i + 1 < n {
        let mut best = i + 1;
        let mut fails = 0;
        let mut j = i + 2;
        while j < n && j <= i + LOOK && fails < 6 && (pts[j] - pts[i]).length() <= max_len {
            match c.seg(pts[i], pts[j]) {
                Some(s) if s <= prefix[j] - prefix[i] + 1e-12 * prefix[j] => {
                    best = j;
                    fails = 0;
                }
                _ => fails += 1,
            }
            j += 1;
        }
        out.push(pts[best]);
        i = best;
    }
    out
}

/// Splits segments so that none is longer than `max_len`.
pub fn subdivide(pts: &[DVec2], max_len: f64) -> Vec<DVec2> {
    let mut out = Vec::with_capacity(pts.len() * 2);
    for w in pts.windows(2) {
        let k = math::clamp(((w[1] - w[0]).length() / max_len).ceil(), 1.0, 1e4) as usize;
        for s in 0..k {
            out.push(w[0] + (w[1] - w[0]) * (s as f64 / k as f64));
        }
    }
    out.extend(pts.last());
    out
}

/// Gauss–Seidel refinement of interior waypoints (local coordinates): at most `sweeps` sweeps,
/// ending when one gains less than `gain` (a fraction of the cost).
pub fn refine(c: &mut Coster, pts: &mut [DVec2], step: f64, sweeps: usize, gain: f64) {
    let n = pts.len();
    if n < 3 {
        return;
    }
    let mut seg: Vec<f64> = (0..n - 1)
        .map(|k| c.seg(pts[k], pts[k + 1]).unwrap_or(f64::INFINITY))
        .collect();
    let mut steps = vec![step; n];
    for _ in 0..sweeps {
        let before: f64 = seg.iter().sum();
        // A convex cost gains at most |g|·s from a step s: steps that cannot gain a vertex's
        // share of the sweep's bar are not tried.
        let floor = gain * before / n as f64;
        for k in 1..n - 1 {
            let g = c.vertex_grad(pts[k - 1], pts[k], pts[k + 1]);
            let gl = g.length();
            if !(gl > 0.0 && gl.is_finite()) {
                continue;
            }
            let d = -g / gl;
            let old = seg[k - 1] + seg[k];
            let mut s = steps[k];
            let mut moved = false;
            for _ in 0..6 {
                if gl * s < floor {
                    break;
                }
                let x = pts[k] + d * s;
                let trial = c
                    .seg(pts[k - 1], x)
                    .and_then(|l| Some((l, c.seg(x, pts[k + 1])?)));
                let Some((l, r)) = trial else {
                    s *= 0.5;
                    continue;
                };
                if l + r < old {
                    pts[k] = x;
                    seg[k - 1] = l;
                    seg[k] = r;
                    moved = true;
                    break;
                }
                // Next, the minimum of the parabola through the slope at 0 and the cost at s
                // (between a tenth and a half of s).
                let excess = l + r - old + gl * s;
                s *= if excess > 0.0 {
                    math::clamp(0.5 * gl * s / excess, 0.1, 0.5)
                } else {
                    0.5
                };
            }
            steps[k] = if moved { (s * 1.5).min(4.0 * step) } else { s };
        }
        let after: f64 = seg.iter().sum();

        if !(before - after > gain * after) {
            break;
        }
    }
}

/// Drops interior waypoints whose neighbours can be joined directly, compliant and no dearer.
pub fn drop_vertices(c: &mut Coster, pts: Vec<DVec2>) -> Vec<DVec2> {
    let mut out: Vec<DVec2> = Vec::with_capacity(pts.len());
    let mut cost_in = 0.0; // cost of the segment ending at out.last()
    for &p in &pts {
        if out.len() >= 2 {
            if let (Some(&a), Some(&m)) = (out.get(out.len() - 2), out.last()) {
                let here = c.seg(m, p).unwrap_or(f64::INFINITY);
                match c.seg(a, p) {
                    Some(direct) if direct <= (cost_in + here) * (1.0 + 1e-12) => {
                        out.pop();
                        // The cost into `a` is not tracked further back: recompute.
                        cost_in = direct;
                        out.push(p);
                        continue;
                    }
                    _ => cost_in = here,
                }
            }
        } else if let Some(&m) = out.last() {
            cost_in = c.seg(m, p).unwrap_or(f64::INFINITY);
        }
        out.push(p);
    }
    out
}
