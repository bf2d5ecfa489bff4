//! After the grid search: shortening (drop waypoints where the direct segment is compliant and
//! no dearer) and a continuous refinement of the interior waypoints along the analytic gradient
//! of the cost, with a line search that keeps every segment compliant. Segment costs here are
//! the exact check's (adaptive quadrature), so a step is taken only when it really is cheaper.

// `!(a <= b)` is meant: it is also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::segment::{analyse_segment, Limit, Scratch};
use crate::field::Field;
use crate::geo::Frame;
use crate::math;
use glam::DVec2;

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
}

impl Coster<'_> {
    /// `length + λ·risk` of the segment `a → b` (local coordinates), `None` when it reaches the
    /// limit.
    pub fn seg(&mut self, a: DVec2, b: DVec2) -> Option<f64> {
        self.evaluations += 1;
        let (pa, pb) = (self.frame.to_input(a), self.frame.to_input(b));
        let r = analyse_segment(self.field, pa, pb, self.lim, 1e-6, &mut self.scratch);
        (r.max_value < self.lim.limit).then(|| super::check::cost_of(r.length, r.risk, self.lambda))
    }

    /// `f = 1 + λT(Ω)` and `∇f` per local unit at local position `x`.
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

    /// Ω and `∇Ω` per local unit at input position `p` (one nearest-part look-up under the
    /// max rule).
    fn omega_grad(&self, p: DVec2) -> (f64, DVec2) {
        let f = self.field;
        if f.combine() != crate::Combine::Max {
            let g = f.gradient_at(p) * f.mode().units_per_input(p) / self.frame.scale;
            return (f.value_at(p), g);
        }
        let Some(part) = f.nearest(p).and_then(|(i, _)| f.parts().get(i)) else {
            return (0.0, DVec2::ZERO);
        };
        let (q, gq) = part.q_grad_at(p);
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
    fn vertex_grad(&self, a: DVec2, x: DVec2, b: DVec2) -> DVec2 {
        let mut g = DVec2::ZERO;
        for (from, to) in [(a, x), (b, x)] {
            let d = to - from;
            let len = d.length();
            if len == 0.0 {
                continue;
            }
            let u = d / len;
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
                let x = pts[k] + d * s;
                if let (Some(l), Some(r)) = (c.seg(pts[k - 1], x), c.seg(x, pts[k + 1])) {
                    if l + r < old {
                        pts[k] = x;
                        seg[k - 1] = l;
                        seg[k] = r;
                        moved = true;
                        break;
                    }
                }
                s *= 0.5;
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
