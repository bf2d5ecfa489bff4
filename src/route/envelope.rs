//! The integrals of Ω and T(Ω) along a segment under [`Combine::Max`](crate::Combine::Max),
//! where Ω = exp(−min q) over the pieces. `[0, 1]` is halved recursively; each half keeps only
//! the pieces that can be the envelope on it — a piece whose minimum there exceeds the largest
//! value another piece takes on all of it (convex `Linear` pieces: the larger end value) is
//! never the envelope there — so the candidate lists shrink as the intervals do, and the work
//! is about (pieces) × log(pieces) rather than the square of it. An interval with few candidates
//! is cut at their breaks (ends and minima) and integrated adaptively: exactly, the integrand is
//! unchanged by the pruning.

use super::profile::{coefficients, q_of, Kind, Piece};
use super::quad::{integrate, Integral};
use super::segment::Tol;
use crate::field::{Field, Part};
use crate::math;
use std::ops::Range;

/// An interval with at most this many candidates is integrated (more: halved again).
const FEW: usize = 8;
/// Halvings at most (intervals of 2⁻⁴⁰ are integrated whatever they hold).
const MAX_DEPTH: u32 = 40;
/// Candidates examined by the halvings at most, per piece (plus a constant): pieces that never
/// separate (the same unit twice) cannot make the recursion run away.
const WORK_PER_PIECE: usize = 32;
/// A final interval holding more candidates than this is integrated as a whole, without
/// cutting at each one's breaks.
const MANY: usize = 64;

/// One piece with its part, as the integrand needs it.
#[derive(Clone, Copy)]
struct Live<'f> {
    piece: Piece,
    part: &'f Part,
    /// Where the piece has its minimum.
    t_min: f64,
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
            let t = if a > 0.0 {
                math::clamp(-b / a, lo, hi)
            } else {
                lo
            };
            l.q(t).min(l.q(lo)).min(l.q(hi))
        }
        Kind::Ellipse { .. } => min,
    }
}

/// `[∫Ω dt, ∫T dt]` over `[0, 1]` (`T` skipped when `with_t` is false) from the pieces and their
/// minima, to `tol` on every interval (its absolute part in proportion to the interval).
pub fn integrate_max(
    field: &Field,
    pieces: &[Piece],
    minima: &[(f64, f64)],
    tol: Tol,
    with_t: bool,
    (breaks, stack, keys): (&mut Vec<f64>, &mut Vec<u32>, &mut Vec<u64>),
) -> [f64; 2] {
    let all: Vec<(Live, f64)> = pieces
        .iter()
        .zip(minima)
        .filter_map(|(p, m)| {
            let part = field.parts().get(p.part as usize)?;
            Some((
                Live {
                    piece: *p,
                    part,
                    t_min: m.0,
                },
                m.1,
            ))
        })
        .collect();
    let mut total = [0.0; 2];
    let mut w = Work {
        all: &all,
        budget: WORK_PER_PIECE * all.len() + 4096,
        tol,
        with_t,
        live: Vec::new(),
        breaks: std::mem::take(breaks),
        stack: std::mem::take(stack),
        keys: std::mem::take(keys),
    };
    w.stack.clear();
    w.stack.extend(0..all.len() as u32);
    w.interval(0..all.len(), 0.0, 1.0, 0, &mut total);
    // The buffers go back to the caller's scratch.
    *breaks = std::mem::take(&mut w.breaks);
    *stack = std::mem::take(&mut w.stack);
    *keys = std::mem::take(&mut w.keys);
    total
}

/// The recursion's shared state.
struct Work<'a, 'f> {
    all: &'a [(Live<'f>, f64)],
    /// Candidates the halvings may still examine.
    budget: usize,
    tol: Tol,
    with_t: bool,
    live: Vec<Live<'f>>,
    breaks: Vec<f64>,
    /// Candidate lists of the recursion, each level's on top of its parent's.
    stack: Vec<u32>,
    /// The sort keys of `breaks`.
    keys: Vec<u64>,
}

impl Work<'_, '_> {
    /// Adds the integrals over `[u, v]` to `total`; `cands` holds every piece that can be the
    /// envelope there.
    fn interval(&mut self, cands: Range<usize>, u: f64, v: f64, depth: u32, total: &mut [f64; 2]) {
        let sel = self.select(cands.clone(), u, v);
        self.budget = self.budget.saturating_sub(cands.len());
        if sel.len() > FEW && depth < MAX_DEPTH && self.budget > 0 {
            let m = 0.5 * (u + v);
            self.interval(sel.clone(), u, m, depth + 1, total);
            self.interval(sel.clone(), m, v, depth + 1, total);
            self.stack.truncate(sel.start);
            return;
        }
        // Cut at the candidates' breaks inside (u, v) (unless there are many), then integrate
        // each piece of it.
        self.breaks.clear();
        self.breaks.extend([u, v]);
        if sel.len() <= MANY {
            for k in sel.clone() {
                let i = self.stack.get(k).copied().unwrap_or(u32::MAX);
                if let Some((l, _)) = self.all.get(i as usize) {
                    self.breaks.extend([l.piece.t0, l.piece.t1, l.t_min]);
                }
            }
        }
        self.breaks.retain(|&t| t >= u && t <= v);
        crate::math::sort_f64_with(&mut self.breaks, &mut self.keys);
        self.breaks.dedup();
        let breaks = std::mem::take(&mut self.breaks);
        for w in breaks.windows(2) {
            let (a, b) = (w[0], w[1]);
            if b.partial_cmp(&a) != Some(std::cmp::Ordering::Greater) {
                continue;
            }
            let here = self.select(sel.clone(), a, b);
            self.live.clear();
            for k in here.clone() {
                let i = self.stack.get(k).copied().unwrap_or(u32::MAX);
                if let Some(e) = self.all.get(i as usize) {
                    self.live.push(e.0);
                }
            }
            self.stack.truncate(here.start);
            let (live, with_t) = (&self.live, self.with_t);
            // ∫Ω not wanted (a cost only): not computed.
            let with_omega = self.tol.abs[0] < f64::MAX;
            let mut f = |t: f64| {
                let mut q = f64::INFINITY;
                for l in live {
                    if t >= l.piece.t0 && t <= l.piece.t1 {
                        q = q.min(l.q(t));
                    }
                }
                [
                    if with_omega { math::exp(-q) } else { 0.0 },
                    if with_t { 1.0 / math::exp_m1(q) } else { 0.0 },
                ]
            };
            let abs = self.tol.abs.map(|x| (x * (b - a)).max(1e-15));
            let Integral { value, .. } = integrate(&mut f, &[a, b], self.tol.rel, abs);
            total[0] += value[0];
            total[1] += value[1];
        }
        self.breaks = breaks;
        self.stack.truncate(sel.start);
    }

    /// The candidates in `stack[cands]` that may be the envelope somewhere on `[u, v]`, pushed
    /// onto the stack; returns where they are (the caller truncates the stack after use).
    fn select(&mut self, cands: Range<usize>, u: f64, v: f64) -> Range<usize> {
        let all = self.all;
        let mut upper = f64::INFINITY;
        for k in cands.clone() {
            let i = self.stack.get(k).copied().unwrap_or(u32::MAX);
            if let Some((l, _)) = all.get(i as usize) {
                if let Kind::Linear { .. } = l.piece.kind {
                    if l.piece.t0 <= u && l.piece.t1 >= v {
                        upper = upper.min(l.q(u).max(l.q(v)));
                    }
                }
            }
        }
        let start = self.stack.len();
        for k in cands {
            let i = self.stack.get(k).copied().unwrap_or(u32::MAX);
            let keep = all.get(i as usize).is_some_and(|(l, min)| {
                l.piece.t1 >= u && l.piece.t0 <= v && lower_on(l, *min, u, v) <= upper
            });
            if keep {
                self.stack.push(i);
            }
        }
        start..self.stack.len()
    }
}
