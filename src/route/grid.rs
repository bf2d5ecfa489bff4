//! The planning grid: square cells over the start–goal box plus a margin, in the local frame of
//! the box centre (metres in `lonlat`, plane units in `planar`), with the cost `1 + λ·T(Ω)` at
//! every cell centre and a conservative *blocked* mask.
//!
//! Cell values under the max rule come from the scan layer, as the renderer's do (the minimum
//! `q` of every pixel centre, in `f32`, with block-bound pruning); under the union rule from a
//! row-wise scan in `f64`: along a row every part's `q` is the piecewise quadratic of
//! `profile.rs`, so the columns where it matters are solved in closed form. Parts are ignored
//! where `σ < 10⁻⁴` (the planner's cost then differs from the exact one by at most `λ·10⁻⁴` per
//! unit length; the final numbers come from the exact check).
//!
//! Blocked: a cell whose closed square meets `shape ⊕ box(E)`, where `E = {g : gᵀA⁻¹g ≤ q_lim}`
//! is the sub-level ellipse of the limit. Since `g(x) = x − p` for a point `p` of the shape,
//! `{q ≤ q_lim} ⊆ shape ⊕ E`, so a path that stays in free cells never reaches the limit —
//! even a restricted line thinner than a cell is seen.

// `!(a <= b)` is meant: it is also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::profile::{coefficients, profile, q_of, Kind, Line, Piece};
use crate::field::shape::{Segment, Shape};
use crate::field::{Field, Part};
use crate::geo::{Aabb, Frame};
use crate::math;
use crate::scan::{self, PixelGrid, ScanScratch};
use glam::DVec2;

/// Ω below this is ignored when filling the grid.
pub const PLAN_SIGMA_CUT: f64 = 1e-4;

/// The `q` past which a part of `field` changes no cell of a grid (max rule): its costs stop
/// at the fill's cut-off, and its blocked cells lie within `q_lim`.
pub fn cell_reach_q(field: &Field, q_lim: f64) -> f64 {
    fill_cut_q(field).max(q_lim)
}

/// The fill's cut-off: [`PLAN_SIGMA_CUT`], or the field's own where that is higher.
fn fill_cut_q(field: &Field) -> f64 {
    (-math::ln(PLAN_SIGMA_CUT)).min(field.cutoff_q())
}

/// The grid a plan searches (public for benchmarks and comparisons with other searches).
#[derive(Clone, Debug)]
pub struct PlanGrid {
    pub nx: usize,
    pub ny: usize,
    /// Cell size, local units.
    pub h: f64,
    /// Local position of the corner of cell (0, 0).
    pub lo: DVec2,
    /// Input coordinates ↔ local frame of the box centre.
    pub frame: Frame,
    /// `1 + λ·T(Ω)` at each cell centre (row-major, `j·nx + i`, j northwards).
    pub cost: Vec<f32>,
    pub blocked: Vec<bool>,
    /// Whether some blocked cell lies within two cells (Chebyshev) of the cell: elsewhere no
    /// move of the search can cross one. Conservative (clearing `blocked` later keeps it valid).
    pub near_blocked: Vec<bool>,
}

impl PlanGrid {
    /// Input position of the centre of cell `(i, j)`.
    pub fn centre(&self, i: usize, j: usize) -> DVec2 {
        let l = self.lo + (DVec2::new(i as f64, j as f64) + 0.5) * self.h;
        self.frame.to_input(l)
    }

    /// The cell holding input position `p` (clamped to the grid).
    pub fn cell_of(&self, p: DVec2) -> (usize, usize) {
        let c = (self.frame.to_local(p) - self.lo) / self.h;
        let clamp = |v: f64, n: usize| (v.floor().max(0.0) as usize).min(n - 1);
        (clamp(c.x, self.nx), clamp(c.y, self.ny))
    }

    /// Builds the grid of `nx × ny` cells of size `h` from local corner `lo`.
    pub fn build(
        field: &Field,
        frame: Frame,
        lo: DVec2,
        (nx, ny, h): (usize, usize, f64),
        q_lim: f64,
        lambda: f64,
    ) -> PlanGrid {
        let mut g = PlanGrid {
            nx,
            ny,
            h,
            lo,
            frame,
            cost: Vec::new(),
            blocked: vec![false; nx * ny],
            near_blocked: Vec::new(),
        };
        if field.combine() == crate::Combine::Max {
            g.fill_max(field, q_lim, lambda);
        } else {
            let q = g.scan_q(field);
            g.cost = q.iter().map(|&q| cell_cost(q, lambda)).collect();
            // Where the combination (not a single unit) reaches the limit at a centre.
            for (b, &q) in g.blocked.iter_mut().zip(&q) {
                *b |= math::exp(-q) >= math::exp(-q_lim);
            }
        }
        g.block(field, q_lim);
        g.near_blocked = dilate(&g.blocked, nx, ny, 2);
        g
    }

    /// `Combine::Max`: costs from the scan of the renderer (the minimum `q` in `f32` with block-bound
    /// pruning); a centre whose `q` reaches the limit is blocked.
    fn fill_max(&mut self, field: &Field, q_lim: f64, lambda: f64) {
        let q_cut = fill_cut_q(field);
        let (x0, y0) = (self.centre(0, 0), self.centre(0, self.ny.saturating_sub(1)));
        // Pixel rows run from the top (north): row r is grid row ny − 1 − r.
        let pixels = PixelGrid {
            width: self.nx,
            x0: x0.x,
            dx: self.h / self.frame.scale.x,
            rows: (0..self.ny)
                .map(|r| y0.y - r as f64 * self.h / self.frame.scale.y)
                .collect(),
        };
        let mut q = Vec::new();
        scan::min_q_grid(field, &pixels, q_cut, &mut ScanScratch::default(), &mut q);
        let cut = q_cut as f32;
        // Conservative at the limit: f32 rounding never unblocks a centre.
        let q_block = (q_lim * (1.0 + 1e-6)) as f32;
        self.cost = vec![1.0; self.nx * self.ny];
        for (r, row) in q.chunks_exact(self.nx).enumerate() {
            let j = self.ny - 1 - r;
            let span = j * self.nx..(j + 1) * self.nx;
            let (Some(cost), Some(blocked)) =
                (self.cost.get_mut(span.clone()), self.blocked.get_mut(span))
            else {
                continue;
            };
            for ((c, b), &q) in cost.iter_mut().zip(blocked.iter_mut()).zip(row) {
                if q < cut {
                    *c = cell_cost(f64::from(q), lambda);
                    *b = q <= q_block;
                }
            }
        }
    }

    /// The grid of `k × k` blocks of this one (the last row and column of blocks may hang over
    /// the edge): each block's cost is the mean over its cells, and a block is blocked when
    /// any of its cells is.
    pub fn coarsen(&self, k: usize) -> PlanGrid {
        let k = k.max(1);
        let (nx, ny) = (self.nx.div_ceil(k), self.ny.div_ceil(k));
        let mut sum = vec![0.0f64; nx * ny];
        let mut count = vec![0u32; nx * ny];
        let mut blocked = vec![false; nx * ny];
        for (j, (cost, bl)) in self
            .cost
            .chunks_exact(self.nx)
            .zip(self.blocked.chunks_exact(self.nx))
            .enumerate()
        {
            let row = (j / k) * nx;
            for (i, (&c, &b)) in cost.iter().zip(bl).enumerate() {
                let cell = row + i / k;
                if let (Some(s), Some(n), Some(x)) = (
                    sum.get_mut(cell),
                    count.get_mut(cell),
                    blocked.get_mut(cell),
                ) {
                    *s += f64::from(c);
                    *n += 1;
                    *x |= b;
                }
            }
        }
        let cost = sum
            .iter()
            .zip(&count)
            .map(|(&s, &n)| (s / f64::from(n.max(1))) as f32)
            .collect();
        let near_blocked = dilate(&blocked, nx, ny, 2);
        PlanGrid {
            nx,
            ny,
            h: self.h * k as f64,
            lo: self.lo,
            frame: self.frame,
            cost,
            blocked,
            near_blocked,
        }
    }

    /// The cells of this grid within `r` blocks (Chebyshev) of the blocks of `coarse` (made
    /// by [`PlanGrid::coarsen`] with `k`) on `path`.
    pub fn corridor(&self, coarse: &PlanGrid, k: usize, path: &[usize], r: usize) -> Vec<bool> {
        let mut on = vec![false; coarse.nx * coarse.ny];
        for &c in path {
            if let Some(b) = on.get_mut(c) {
                *b = true;
            }
        }
        let near = dilate(&on, coarse.nx, coarse.ny, r);
        let k = k.max(1);
        let mut out = vec![false; self.nx * self.ny];
        for (j, row) in out.chunks_exact_mut(self.nx).enumerate() {
            let Some(src) = near.get((j / k) * coarse.nx..(j / k + 1) * coarse.nx) else {
                continue;
            };
            for (i, v) in row.iter_mut().enumerate() {
                *v = src.get(i / k).copied().unwrap_or(false);
            }
        }
        out
    }

    /// The grid's box in input coordinates (cell corners).
    fn input_box(&self) -> Aabb {
        let hi = self.lo + DVec2::new(self.nx as f64, self.ny as f64) * self.h;
        self.frame.box_to_input(Aabb {
            min: self.lo,
            max: hi,
        })
    }

    /// Candidate parts for `q_cut` (their cut-off box meets the grid).
    fn candidates(&self, field: &Field, q_cut: f64) -> Vec<u32> {
        let b = self.input_box();
        let mut c = Vec::new();
        field.index().query_box(b, &mut c);
        c.retain(|&i| {
            field
                .parts()
                .get(i as usize)
                .is_some_and(|p| p.reach(q_cut).intersects(b))
        });
        if field.combine() == crate::Combine::Union {
            // The union fill takes each unit's parts together: in part order (a unit's parts
            // are contiguous), not in the index's order, which can split a unit in two.
            let mut keys: Vec<u64> = c.iter().map(|&i| u64::from(i)).collect();
            math::sort_u64(&mut keys);
            c = keys.into_iter().map(|k| k as u32).collect();
        }
        c
    }

    /// Minimum `q` at every cell centre (∞ where no part reaches `σ ≥ PLAN_SIGMA_CUT`).
    /// Union fields are filled from the per-unit values (`1 − ∏(1 − σ)` as an equivalent q).
    fn scan_q(&self, field: &Field) -> Vec<f64> {
        let q_cut = fill_cut_q(field);
        let n = self.nx * self.ny;
        let union = field.combine() == crate::Combine::Union;
        // Max: running minimum of q. Union: running sum of ln(1 − σ) per cell, per unit min q
        // first (units are contiguous in part order).
        let mut acc = vec![if union { 0.0 } else { f64::INFINITY }; n];
        let mut unit_q = vec![f64::INFINITY; if union { n } else { 0 }];
        let mut touched: Vec<usize> = Vec::new();
        let cands = self.candidates(field, q_cut);
        let mut pieces = Vec::new();
        let mut last_unit = None;
        for &pi in &cands {
            let Some(part) = field.parts().get(pi as usize) else {
                continue;
            };
            if union && last_unit != Some(part.unit) {
                flush_union(&mut acc, &mut unit_q, &mut touched);
                last_unit = Some(part.unit);
            }
            let target = if union { &mut unit_q } else { &mut acc };
            self.scan_part(
                part,
                pi,
                q_cut,
                target,
                &mut pieces,
                union.then_some(&mut touched),
            );
        }
        if union {
            flush_union(&mut acc, &mut unit_q, &mut touched);
            // Ω = −expm1(L) ⇒ q with exp(−q) = Ω: q = −ln(−expm1(L)).
            for v in &mut acc {
                *v = if *v == 0.0 {
                    f64::INFINITY
                } else {
                    -math::ln(-math::exp_m1(*v))
                };
            }
        }
        acc
    }

    /// Lowers `q[cell]` to the part's `q` where it is below `q_cut`, row by row.
    fn scan_part(
        &self,
        part: &Part,
        pi: u32,
        q_cut: f64,
        q: &mut [f64],
        pieces: &mut Vec<Piece>,
        mut touched: Option<&mut Vec<usize>>,
    ) {
        let reach = self.frame_box(part.reach(q_cut));
        let (j0, j1) = self.index_range(reach.min.y, reach.max.y, self.lo.y, self.ny);
        let (i0, i1) = self.index_range(reach.min.x, reach.max.x, self.lo.x, self.nx);
        if i0 > i1 || j0 > j1 {
            return;
        }
        let step = DVec2::new(self.h / self.frame.scale.x, 0.0);
        for j in j0..=j1 {
            pieces.clear();
            let p0 = self.centre(0, j);
            profile(
                part,
                pi,
                Line::in_part(part, p0, step, i0 as f64, i1 as f64),
                pieces,
            );
            let Some(row) = q.get_mut(j * self.nx..(j + 1) * self.nx) else {
                continue;
            };
            for p in pieces.iter() {
                fill_piece(
                    part,
                    p,
                    q_cut,
                    row,
                    touched.as_deref_mut().map(|t| (t, j * self.nx)),
                );
            }
        }
    }

    /// Input box → local box of this grid.
    fn frame_box(&self, b: Aabb) -> Aabb {
        Aabb {
            min: self.frame.to_local(b.min),
            max: self.frame.to_local(b.max),
        }
    }

    /// Cell indices whose centres lie in local `[lo, hi]` along one axis whose first cell
    /// corner is at `origin` (empty when the first exceeds the second).
    fn index_range(&self, lo: f64, hi: f64, origin: f64, n: usize) -> (usize, usize) {
        let a = ((lo - origin) / self.h - 0.5).ceil().max(0.0);
        let b = ((hi - origin) / self.h - 0.5).floor().min(n as f64 - 1.0);
        if a > b || a.is_nan() || b.is_nan() {
            (1, 0)
        } else {
            (a as usize, b as usize)
        }
    }
}

/// `mask` dilated by `r` cells in both axes (a square of side `2r + 1`), row-major `nx × ny`.
/// Each run of set cells in a row sets its span, widened by `r`, in the `2r + 1` rows round
/// it: the work follows the runs, not the grid (blocked cells are few and clustered).
fn dilate(mask: &[bool], nx: usize, ny: usize, r: usize) -> Vec<bool> {
    let mut out = vec![false; mask.len()];
    for (j, row) in mask.chunks_exact(nx.max(1)).enumerate() {
        let rows = j.saturating_sub(r)..(j + r + 1).min(ny);
        let mut i = 0;
        while let Some(a) = row.get(i..).and_then(|s| s.iter().position(|&b| b)) {
            let a = i + a;
            let b = row
                .get(a..)
                .and_then(|s| s.iter().position(|&b| !b))
                .map_or(nx, |n| a + n);
            let span = a.saturating_sub(r)..(b + r).min(nx);
            for k in rows.clone() {
                if let Some(d) = out.get_mut(k * nx + span.start..k * nx + span.end) {
                    d.fill(true);
                }
            }
            i = b;
        }
    }
    out
}

/// `1 + λ·T(Ω)` from `q`: `1 + λ·Ω/(1 − Ω) = 1 + λ/expm1(q)`.
fn cell_cost(q: f64, lambda: f64) -> f32 {
    let t = if q > 0.0 {
        1.0 / math::exp_m1(q)
    } else {
        f64::INFINITY
    };
    (1.0 + lambda * t) as f32
}

/// Lowers `row[i]` to the piece's `q` for the columns of the piece where `q < q_cut`. With
/// `touched`, the cells written are recorded (union accumulation).
fn fill_piece(
    part: &Part,
    p: &Piece,
    q_cut: f64,
    row: &mut [f64],
    mut touched: Option<(&mut Vec<usize>, usize)>,
) {
    let (mut lo, mut hi) = (p.t0.ceil(), p.t1.floor());
    let m = &part.metric;
    if let Kind::Linear { g0, gd } = p.kind {
        let (a, b, _) = coefficients(g0, gd, m);
        if a > 0.0 {
            let tv = -b / a;
            let qv = m.q(g0 + gd * tv);
            if qv >= q_cut {
                return;
            }
            let w = ((q_cut - qv) / a).sqrt();
            lo = lo.max((tv - w).ceil());
            hi = hi.min((tv + w).floor());
        }
    }
    if !(lo <= hi) || hi < 0.0 {
        return;
    }
    let (s, e) = (lo.max(0.0) as usize, hi as usize);
    let Some(span) = row.get_mut(s..=e.min(row.len().saturating_sub(1))) else {
        return;
    };
    for (k, v) in span.iter_mut().enumerate() {
        let q = q_of(&p.kind, (s + k) as f64, &part.shape, m);
        if q < *v {
            if *v == f64::INFINITY {
                if let Some((t, base)) = touched.as_mut() {
                    t.push(*base + s + k);
                }
            }
            *v = q;
        }
    }
}

/// Adds the finished unit's `ln(1 − σ)` to `acc` at the cells it touched and resets them.
fn flush_union(acc: &mut [f64], unit_q: &mut [f64], touched: &mut Vec<usize>) {
    for &c in touched.iter() {
        if let (Some(a), Some(q)) = (acc.get_mut(c), unit_q.get_mut(c)) {
            *a += math::ln_1p(-math::exp(-*q));
            *q = f64::INFINITY;
        }
    }
    touched.clear();
}

/// Whether the closed box `b` meets the shape (all in the part's local frame).
fn box_meets_shape(b: Aabb, shape: &Shape) -> bool {
    let seg = |s: &Segment| b.meets_segment(s.a, s.d);
    match shape {
        Shape::Point(p) => b.contains(p.c),
        Shape::Segment(s) => seg(s),
        Shape::Rect(r) => b.intersects(Aabb {
            min: r.min,
            max: r.max,
        }),
        Shape::Ellipse(e) => {
            // In B⁻¹ coordinates the ellipse is the unit disc and the box a parallelogram.
            if !b.intersects(e.bounds()) {
                return false;
            }
            let c = [
                b.min,
                DVec2::new(b.max.x, b.min.y),
                b.max,
                DVec2::new(b.min.x, b.max.y),
            ]
            .map(|p| e.b_inv * (p - e.c));
            let inside = (0..4).all(|k| {
                let (p, q) = (c[k], c[(k + 1) % 4]);
                (q - p).perp_dot(-p) >= 0.0
            }) || (0..4).all(|k| {
                let (p, q) = (c[k], c[(k + 1) % 4]);
                (q - p).perp_dot(-p) <= 0.0
            });
            inside
                || (0..4).any(|k| {
                    let (p, q) = (c[k], c[(k + 1) % 4]);
                    let d = q - p;
                    let t = if d.length_squared() > 0.0 {
                        math::clamp(-p.dot(d) / d.length_squared(), 0.0, 1.0)
                    } else {
                        0.0
                    };
                    (p + d * t).length_squared() <= 1.0
                })
        }
        Shape::Polygon(p) => p.edges.iter().any(seg) || p.contains(b.centre()),
    }
}

impl PlanGrid {
    /// Marks the cells whose square meets `shape ⊕ box(E)` of some part.
    fn block(&mut self, field: &Field, q_lim: f64) {
        let reach_q = q_lim.max(0.0);
        let cands = self.candidates(field, reach_q);
        let grow_l = 0.5 * self.h;
        for &pi in &cands {
            let Some(part) = field.parts().get(pi as usize) else {
                continue;
            };
            let e_half = part.metric.half * reach_q.sqrt();
            let b = self.frame_box(part.reach(reach_q));
            let (j0, j1) = self.index_range(b.min.y - grow_l, b.max.y + grow_l, self.lo.y, self.ny);
            let (i0, i1) = self.index_range(b.min.x - grow_l, b.max.x + grow_l, self.lo.x, self.nx);
            if i0 > i1 || j0 > j1 {
                continue;
            }
            for j in j0..=j1 {
                for i in i0..=i1 {
                    let l = self.lo + DVec2::new(i as f64, j as f64) * self.h;
                    let cell = Aabb {
                        min: self.frame.to_input(l),
                        max: self.frame.to_input(l + DVec2::splat(self.h)),
                    };
                    let local = Aabb {
                        min: part.frame.to_local(cell.min) - e_half,
                        max: part.frame.to_local(cell.max) + e_half,
                    };
                    if box_meets_shape(local, &part.shape) {
                        if let Some(c) = self.blocked.get_mut(j * self.nx + i) {
                            *c = true;
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dilation_matches_brute_force() {
        let (nx, ny) = (23, 17);
        let mut state = 99u64;
        let mask: Vec<bool> = (0..nx * ny)
            .map(|_| {
                state = state
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1);
                state >> 60 == 0
            })
            .collect();
        // Runs as well as single cells, at the edges too.
        let runs: Vec<bool> = (0..nx * ny)
            .map(|c| (c % nx < 4 && c / nx % 5 == 0) || (c % 7 < 3 && c % 3 == 0) || c % nx > 19)
            .collect();
        assert!(mask.contains(&true));
        for (mask, r) in [&mask, &runs]
            .into_iter()
            .flat_map(|m| [0, 1, 2, 3].map(|r| (m, r)))
        {
            let d = dilate(mask, nx, ny, r);
            for j in 0..ny {
                for i in 0..nx {
                    let brute = (j.saturating_sub(r)..=(j + r).min(ny - 1)).any(|v| {
                        (i.saturating_sub(r)..=(i + r).min(nx - 1)).any(|u| mask[v * nx + u])
                    });
                    assert_eq!(d[j * nx + i], brute, "r {r} at ({i}, {j})");
                }
            }
        }
        assert!(!dilate(&[false; 12], 4, 3, 2).contains(&true));
    }

    fn grid(nx: usize, ny: usize) -> PlanGrid {
        PlanGrid {
            nx,
            ny,
            h: 1.0,
            lo: DVec2::ZERO,
            frame: Frame::at(crate::CoordMode::Planar, DVec2::ZERO),
            cost: vec![1.0; nx * ny],
            blocked: vec![false; nx * ny],
            near_blocked: vec![false; nx * ny],
        }
    }

    #[test]
    fn coarsening_averages_costs_and_keeps_every_blocked_cell() {
        let mut g = grid(5, 3);
        g.cost[1] = 3.0; // block (0, 0) of the 2 × 2 blocks: 1, 3, 1, 1
        g.blocked[4] = true; // block (2, 0)
        let c = g.coarsen(2);
        assert_eq!((c.nx, c.ny, c.h), (3, 2, 2.0));
        assert_eq!(c.cost[0], 1.5);
        assert_eq!(c.blocked, vec![false, false, true, false, false, false]);
        let corridor = g.corridor(&c, 2, &[0], 0);
        let expect: Vec<bool> = (0..15).map(|k| k % 5 < 2 && k / 5 < 2).collect();
        assert_eq!(corridor, expect);
    }
}
