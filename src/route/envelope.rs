//! The integrals of Ω and T(Ω) along a segment under [`Combine::Max`](crate::Combine::Max),
//! where Ω = exp(−min q) over the pieces: the segment is cut at the pieces' breaks and into at
//! intervals at most `SPLIT` long (with more than a few pieces), and on each interval only the pieces that can be the
//! envelope there are evaluated. A piece whose minimum on the interval exceeds the largest
//! value some other piece takes on all of it (convex `Linear` pieces: the larger end value) is
//! never the envelope there and is skipped: exactly, the integrand is unchanged.

use super::profile::{coefficients, q_of, Kind, Piece};
use super::quad::{integrate, Integral};
use crate::field::{Field, Part};
use crate::math;

/// Intervals are at most this long in `t` when there are more than `FEW` pieces.
const SPLIT: f64 = 1.0 / 16.0;
const FEW: usize = 8;

/// One piece with its part, as the integrand needs it.
#[derive(Clone, Copy)]
struct Live<'f> {
    piece: Piece,
    part: &'f Part,
}

impl Live<'_> {
    fn q(&self, t: f64) -> f64 {
        q_of(&self.piece.kind, t, &self.part.shape, &self.part.metric)
    }
}

/// The minimum of a piece on `[u, v] ∩ [t0, t1]` (`Linear`: closed form; `Ellipse`: its
/// minimum over the whole piece, a lower bound).
fn lower_on(l: &Live, min: f64, u: f64, v: f64) -> f64 {
    let (lo, hi) = (u.max(l.piece.t0), v.min(l.piece.t1));
    match l.piece.kind {
        Kind::Linear { g0, gd } => {
            let (a, b, _) = coefficients(g0, gd, &l.part.metric);
            let t = if a > 0.0 { (-b / a).clamp(lo, hi) } else { lo };
            l.q(t).min(l.q(lo)).min(l.q(hi))
        }
        Kind::Ellipse { .. } => min,
    }
}

/// `[∫Ω dt, ∫T dt]` over `[0, 1]` (`T` skipped when `with_t` is false) from the pieces and their
/// minima, to relative tolerance `rel_tol` on every interval.
pub fn integrate_max(
    field: &Field,
    pieces: &[Piece],
    minima: &[(f64, f64)],
    breaks: &[f64],
    rel_tol: f64,
    with_t: bool,
) -> [f64; 2] {
    let all: Vec<(Live, f64)> = pieces
        .iter()
        .zip(minima)
        .filter_map(|(p, m)| {
            let part = field.parts.get(p.part as usize)?;
            Some((Live { piece: *p, part }, m.1))
        })
        .collect();
    let mut live: Vec<Live> = Vec::with_capacity(all.len());
    let mut total = [0.0; 2];
    for w in breaks.windows(2) {
        let (a, b) = (w[0], w[1]);
        if b <= a || b.is_nan() || a.is_nan() {
            continue;
        }
        let k = if all.len() > FEW {
            ((b - a) / SPLIT).ceil().clamp(1.0, 64.0) as usize
        } else {
            1
        };
        for j in 0..k {
            let u = a + (b - a) * (j as f64 / k as f64);
            let v = if j + 1 == k {
                b
            } else {
                a + (b - a) * ((j + 1) as f64 / k as f64)
            };
            select(&all, u, v, &mut live);
            let mut f = |t: f64| {
                let mut q = f64::INFINITY;
                for l in &live {
                    if t >= l.piece.t0 && t <= l.piece.t1 {
                        q = q.min(l.q(t));
                    }
                }
                [
                    math::exp(-q),
                    if with_t { 1.0 / math::exp_m1(q) } else { 0.0 },
                ]
            };
            let Integral { value, .. } = integrate(&mut f, &[u, v], rel_tol, [1e-15, 1e-15]);
            total[0] += value[0];
            total[1] += value[1];
        }
    }
    total
}

/// The pieces that may be the envelope somewhere on `[u, v]`, into `out`.
fn select<'f>(all: &[(Live<'f>, f64)], u: f64, v: f64, out: &mut Vec<Live<'f>>) {
    out.clear();
    let mut upper = f64::INFINITY;
    for (l, _) in all {
        if let Kind::Linear { .. } = l.piece.kind {
            if l.piece.t0 <= u && l.piece.t1 >= v {
                upper = upper.min(l.q(u).max(l.q(v)));
            }
        }
    }
    for (l, min) in all {
        if l.piece.t1 >= u && l.piece.t0 <= v && lower_on(l, *min, u, v) <= upper {
            out.push(*l);
        }
    }
}
