//! `q` of one part along a straight line, exactly: the line `l(t) = l0 + t·dl` in the part's
//! local frame, `t ∈ [t_lo, t_hi]`.
//!
//! The result is a set of *pieces*; `q(t)` is the minimum over the pieces covering `t`. For a
//! point, a segment (split where the projection parameter crosses 0 and 1), a rectangle (split
//! at its faces) and polygon edges the displacement is linear on a piece, `g(t) = g0 + t·gd`, so
//! `q` is a convex quadratic with a closed-form minimum and sub-level interval. Inside a
//! rectangle, an ellipse (the quadratic `‖B⁻¹v(t)‖² ≤ 1`) or a polygon (exact edge crossings and
//! the even–odd test between them) `q = 0`. Outside an ellipse `q` is not quadratic: such pieces
//! are minimised numerically (see `minimize.rs`).

use crate::field::shape::{Ellipse, Polygon, Rect, Segment, Shape};
use crate::field::{Metric, Part};
use glam::DVec2;

/// How `q` behaves on a piece.
#[derive(Clone, Copy, Debug)]
pub enum Kind {
    /// `q(t) = M(g0 + t·gd)`, convex.
    Linear { g0: DVec2, gd: DVec2 },
    /// Outside an ellipse: `q(t)` = the ellipse's `q` at `l(t)`.
    Ellipse { v0: DVec2, dv: DVec2 },
}

/// One piece of a part's profile.
#[derive(Clone, Copy, Debug)]
pub struct Piece {
    pub t0: f64,
    pub t1: f64,
    pub kind: Kind,
    /// Index of the part in `Field::parts`.
    pub part: u32,
}

/// A line in a part's local frame and the range of `t` of interest.
#[derive(Clone, Copy, Debug)]
pub struct Line {
    pub l0: DVec2,
    pub dl: DVec2,
    pub t_lo: f64,
    pub t_hi: f64,
}

impl Line {
    /// The line from input position `p0` in input direction `dir` seen in `part`'s frame.
    pub fn in_part(part: &Part, p0: DVec2, dir: DVec2, t_lo: f64, t_hi: f64) -> Line {
        Line {
            l0: part.frame.to_local(p0),
            dl: dir * part.frame.scale,
            t_lo,
            t_hi,
        }
    }
}

struct Out<'a> {
    line: Line,
    part: u32,
    out: &'a mut Vec<Piece>,
}

impl Out<'_> {
    /// Adds `kind` on `[t0, t1] ∩ [t_lo, t_hi]` when that is not empty.
    fn push(&mut self, t0: f64, t1: f64, kind: Kind) {
        let (t0, t1) = (t0.max(self.line.t_lo), t1.min(self.line.t_hi));
        if t0 <= t1 {
            self.out.push(Piece {
                t0,
                t1,
                kind,
                part: self.part,
            });
        }
    }

    fn point(&mut self, c: DVec2) {
        let (l0, dl) = (self.line.l0, self.line.dl);
        self.push(
            f64::NEG_INFINITY,
            f64::INFINITY,
            Kind::Linear { g0: l0 - c, gd: dl },
        );
    }

    fn segment(&mut self, s: &Segment) {
        let (l0, dl) = (self.line.l0, self.line.dl);
        let r0 = l0 - s.a;
        let s0 = s.d.dot(r0) * s.inv_len2;
        let ds = s.d.dot(dl) * s.inv_len2;
        let before = Kind::Linear { g0: r0, gd: dl };
        let inner = Kind::Linear {
            g0: r0 - s.d * s0,
            gd: dl - s.d * ds,
        };
        let after = Kind::Linear {
            g0: r0 - s.d,
            gd: dl,
        };
        let (ninf, inf) = (f64::NEG_INFINITY, f64::INFINITY);
        if ds == 0.0 || s.inv_len2 == 0.0 {
            let k = if s0 <= 0.0 || s.inv_len2 == 0.0 {
                before
            } else if s0 >= 1.0 {
                after
            } else {
                inner
            };
            self.push(ninf, inf, k);
            return;
        }
        let (ta, tb) = (-s0 / ds, (1.0 - s0) / ds);
        if ds > 0.0 {
            self.push(ninf, ta, before);
            self.push(ta, tb, inner);
            self.push(tb, inf, after);
        } else {
            self.push(ninf, tb, after);
            self.push(tb, ta, inner);
            self.push(ta, inf, before);
        }
    }

    fn rect(&mut self, r: &Rect) {
        let (l0, dl) = (self.line.l0, self.line.dl);
        let mut cuts = [f64::NAN; 4];
        if dl.x != 0.0 {
            cuts[0] = (r.min.x - l0.x) / dl.x;
            cuts[1] = (r.max.x - l0.x) / dl.x;
        }
        if dl.y != 0.0 {
            cuts[2] = (r.min.y - l0.y) / dl.y;
            cuts[3] = (r.max.y - l0.y) / dl.y;
        }
        let mut ts: Vec<f64> = vec![self.line.t_lo, self.line.t_hi];
        ts.extend(
            cuts.iter()
                .copied()
                .filter(|t| *t > self.line.t_lo && *t < self.line.t_hi),
        );
        crate::math::sort_f64(&mut ts);
        // Per axis: g = l − min below, 0 inside, l − max above.
        let axis = |l: f64, d: f64, lo: f64, hi: f64, mid: f64| -> (f64, f64) {
            if mid < lo {
                (l - lo, d)
            } else if mid > hi {
                (l - hi, d)
            } else {
                (0.0, 0.0)
            }
        };
        for w in ts.windows(2) {
            let (a, b) = (w[0], w[1]);
            let m = l0 + dl * (0.5 * (a + b));
            let (gx, dx) = axis(l0.x, dl.x, r.min.x, r.max.x, m.x);
            let (gy, dy) = axis(l0.y, dl.y, r.min.y, r.max.y, m.y);
            self.push(
                a,
                b,
                Kind::Linear {
                    g0: DVec2::new(gx, gy),
                    gd: DVec2::new(dx, dy),
                },
            );
        }
    }

    fn ellipse(&mut self, e: &Ellipse) {
        let (v0, dv) = (self.line.l0 - e.c, self.line.dl);
        let (w0, dw) = (e.b_inv * v0, e.b_inv * dv);
        // ‖w0 + t·dw‖² ≤ 1 ⇔ α t² + 2β t + (γ − 1) ≤ 0.
        let (alpha, beta, gamma) = (dw.dot(dw), w0.dot(dw), w0.dot(w0));
        let outside = Kind::Ellipse { v0, dv };
        let zero = Kind::Linear {
            g0: DVec2::ZERO,
            gd: DVec2::ZERO,
        };
        let (ninf, inf) = (f64::NEG_INFINITY, f64::INFINITY);
        if alpha == 0.0 {
            self.push(ninf, inf, if gamma <= 1.0 { zero } else { outside });
            return;
        }
        let disc = beta * beta - alpha * (gamma - 1.0);
        if disc < 0.0 {
            self.push(ninf, inf, outside);
            return;
        }
        let s = disc.sqrt();
        // Stable roots of the quadratic.
        let qq = -(beta + beta.signum() * s);
        let (mut r1, mut r2) = if qq != 0.0 {
            (qq / alpha, (gamma - 1.0) / qq)
        } else {
            (0.0, 0.0)
        };
        if r1 > r2 {
            std::mem::swap(&mut r1, &mut r2);
        }
        self.push(ninf, r1, outside);
        self.push(r1, r2, zero);
        self.push(r2, inf, outside);
    }

    fn polygon(&mut self, p: &Polygon) {
        let (l0, dl) = (self.line.l0, self.line.dl);
        let mut ts = vec![self.line.t_lo, self.line.t_hi];
        for e in &p.edges {
            // l0 + t·dl = a + u·d.
            let den = dl.perp_dot(e.d);
            if den != 0.0 {
                let r = e.a - l0;
                let t = r.perp_dot(e.d) / den;
                let u = r.perp_dot(dl) / den;
                if (0.0..=1.0).contains(&u) && t > self.line.t_lo && t < self.line.t_hi {
                    ts.push(t);
                }
            }
            self.segment(e);
        }
        crate::math::sort_f64(&mut ts);
        let zero = Kind::Linear {
            g0: DVec2::ZERO,
            gd: DVec2::ZERO,
        };
        for w in ts.windows(2) {
            if p.contains(l0 + dl * (0.5 * (w[0] + w[1]))) {
                self.push(w[0], w[1], zero);
            }
        }
        // A line that only grazes a vertex or runs along an edge is caught by the edge pieces.
    }
}

/// Appends the pieces of part `index` along `line` to `out`.
pub fn profile(part: &Part, index: u32, line: Line, out: &mut Vec<Piece>) {
    let mut o = Out {
        line,
        part: index,
        out,
    };
    match &part.shape {
        Shape::Point(p) => o.point(p.c),
        Shape::Segment(s) => o.segment(s),
        Shape::Rect(r) => o.rect(r),
        Shape::Ellipse(e) => o.ellipse(e),
        Shape::Polygon(p) => o.polygon(p),
    }
}

/// `q` of a `Linear` piece as `a t² + 2 b t + c`.
#[inline]
pub fn coefficients(g0: DVec2, gd: DVec2, m: &Metric) -> (f64, f64, f64) {
    (m.q(gd), g0.dot(m.apply(gd)), m.q(g0))
}

/// `q` of piece kind `k` at `t` (`shape` is the part's shape, for ellipses).
#[inline]
pub fn q_of(k: &Kind, t: f64, shape: &Shape, m: &Metric) -> f64 {
    match k {
        Kind::Linear { g0, gd } => m.q(*g0 + *gd * t),
        Kind::Ellipse { v0, dv } => match shape {
            Shape::Ellipse(e) => {
                let v = *v0 + *dv * t;
                let r = (e.b_inv * v).length();
                if r <= 1.0 {
                    0.0
                } else {
                    m.q((1.0 - 1.0 / r) * v)
                }
            }
            _ => f64::INFINITY,
        },
    }
}
