//! One loop per row for a segment (a line part or a polygon edge), over the columns its reach
//! can cover.
//!
//! With `t` the Euclidean projection parameter, `ν` the unit normal and `w = t − clamp(t, 0, 1)`,
//! the displacement is `g = s·ν + w·d` (`s = ν·(x − a)`), so that
//! `q = κ·s² + 2μ·s·w + δ·w²` with `κ = νᵀMν`, `μ = νᵀMd`, `δ = dᵀMd`: along a row `s` and `t` are
//! linear in the column, and the three pieces of the segment (its ends and its inside) are one
//! expression per lane — no split of the row, one span per segment and row.

// `!(a <= b)` is deliberate: a NaN bound must skip the span, not scan it.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::lanes::min_lanes;
use super::part::{ceil, floor, Scan};
use crate::field::shape::Segment;
use glam::DVec2;

/// Relative slack on the reach, so that rounding never drops a pixel at its edge.
const SLACK: f64 = 1e-9;

impl Scan<'_> {
    /// Lowers `row` (local northing `n`) to the segment's `q` where it can be below the cut.
    pub(super) fn segment(&self, row: &mut [f32], seg: &Segment, n: f64) {
        let (a, d, inv) = (seg.a, seg.d, seg.inv_len2);
        if inv == 0.0 {
            self.point(row, f64::NEG_INFINITY, f64::INFINITY, a.x, n - a.y);
            return;
        }
        // A pixel with q ≤ cut is within `reach` (per axis) of a point of the segment, whose
        // `t` is then in the slab |a.y + t·d.y − n| ≤ reach.y.
        let r = self.reach * (1.0 + SLACK);
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        if d.y != 0.0 {
            let (u, v) = ((n - r.y - a.y) / d.y, (n + r.y - a.y) / d.y);
            t0 = t0.max(u.min(v));
            t1 = t1.min(u.max(v));
        } else if !((a.y - n).abs() <= r.y) {
            return;
        }
        if !(t0 <= t1) {
            return;
        }
        let (x0, x1) = (a.x + t0 * d.x, a.x + t1 * d.x);
        let s = ceil(((x0.min(x1) - r.x - self.e0) * self.inv_de).max(self.lo));
        let e = floor(((x0.max(x1) + r.x - self.e0) * self.inv_de).min(self.hi));
        if !(s <= e) {
            return;
        }
        let Some(span) = row.get_mut(s as usize..=e as usize) else {
            return;
        };
        let nu = DVec2::new(-d.y, d.x) * inv.sqrt();
        let md = self.m.apply(d);
        let r0 = DVec2::new(self.e0 + s * self.de - a.x, n - a.y);
        let step = Step {
            t: (d.dot(r0) * inv) as f32,
            dt: (d.x * self.de * inv) as f32,
            s: nu.dot(r0) as f32,
            ds: (nu.x * self.de) as f32,
        };
        let form = Form {
            kappa: self.m.q(nu) as f32,
            mu2: (2.0 * nu.dot(md)) as f32,
            delta: d.dot(md) as f32,
        };
        lanes(span, &step, &form);
    }
}

/// `t` and `s` at the first column of a span, and their steps per column.
struct Step {
    t: f32,
    dt: f32,
    s: f32,
    ds: f32,
}

/// `κ`, `2μ` and `δ`.
struct Form {
    kappa: f32,
    mu2: f32,
    delta: f32,
}

#[inline]
fn q_at(f: &Form, t: f32, s: f32) -> f32 {
    // `w = min(t, 0) + max(t − 1, 0)` as two plain selects (not `f32::max`, whose NaN rule,
    // nor an if–else chain, which branches), so that the four lanes vectorise.
    let below = if t < 0.0 { t } else { 0.0 };
    let past = t - 1.0;
    let w = below + if past > 0.0 { past } else { 0.0 };
    s * (f.kappa * s + f.mu2 * w) + f.delta * w * w
}

/// `span[k] = min(span[k], q(k))` over the span's lanes.
#[inline]
fn lanes(span: &mut [f32], st: &Step, f: &Form) {
    let (t, dt, s, ds) = (st.t, st.dt, st.s, st.ds);
    min_lanes(span, |k| q_at(f, t + k * dt, s + k * ds));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::Metric;

    /// The row form equals the f64 `Segment::q` at every lane (f32 rounding aside), for the
    /// inside, both ends and the degenerate directions.
    #[test]
    fn row_form_matches_segment_q() {
        let m = Metric::new([[40.0, 12.0], [12.0, 25.0]]).unwrap_or_else(|e| panic!("{e}"));
        let segs = [
            Segment::new(DVec2::new(-3.0, 1.0), DVec2::new(7.0, 5.0)),
            Segment::new(DVec2::new(2.0, -6.0), DVec2::new(2.0, 6.0)),
            Segment::new(DVec2::new(-5.0, 0.5), DVec2::new(5.0, 0.5)),
            Segment::new(DVec2::new(6.0, 3.0), DVec2::new(-4.0, -2.0)),
        ];
        let (e0, de) = (-12.0, 0.37);
        for seg in &segs {
            for j in -20..20 {
                let n = f64::from(j) * 0.61;
                let nu = DVec2::new(-seg.d.y, seg.d.x) * seg.inv_len2.sqrt();
                let md = m.apply(seg.d);
                let s = 5.0;
                let r0 = DVec2::new(e0 + s * de - seg.a.x, n - seg.a.y);
                let st = Step {
                    t: (seg.d.dot(r0) * seg.inv_len2) as f32,
                    dt: (seg.d.x * de * seg.inv_len2) as f32,
                    s: nu.dot(r0) as f32,
                    ds: (nu.x * de) as f32,
                };
                let f = Form {
                    kappa: m.q(nu) as f32,
                    mu2: (2.0 * nu.dot(md)) as f32,
                    delta: seg.d.dot(md) as f32,
                };
                let mut span = vec![f32::INFINITY; 57];
                lanes(&mut span, &st, &f);
                for (k, &v) in span.iter().enumerate() {
                    let x = DVec2::new(e0 + (s + k as f64) * de, n);
                    let exact = seg.q(x, &m);
                    let err = (f64::from(v) - exact).abs();
                    assert!(
                        err <= 1e-5 * exact.max(1.0),
                        "{seg:?} n {n} k {k}: {v} vs {exact}"
                    );
                }
            }
        }
    }
}
