//! Scan conversion of unit parts into a row-major buffer of `q = −ln σ` (f32), keeping the
//! minimum per pixel (Ω = max σ = exp(−min q)).
//!
//! Along a row, every shape except the ellipse has a displacement `g` that is piecewise linear
//! in the column index `i` (points; segment ends and interiors; rectangle faces), so `q(i)` is a
//! quadratic `a·(i − i₀)² + q_min` on each piece, with `i₀` and `q_min` solved in closed form
//! from per-part constants and the row's northing. The inner loop is that quadratic in f32,
//! which LLVM vectorises. Ellipses evaluate `(1 − 1/r)²·vᵀMv` per pixel from two such
//! quadratics (also vectorised); polygon interiors are filled from their row crossings.

// `!(a <= b)` is deliberate throughout: a NaN bound must skip the span, not scan it.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::pixels::PixelGrid;
use crate::field::shape::{Ellipse, Segment, Shape};
use crate::field::{Metric, Part};
use crate::math;
use glam::DVec2;

/// Rows at most this many columns wide are evaluated whole instead of solving their span:
/// writing a `q` above the cut is harmless, every pixel already holds one at or below it.
const NARROW: f64 = 96.0;

/// `x.ceil()` for pixel positions (|x| < 2⁵³; ±∞ saturate), without a libm call natively.
#[inline]
fn ceil(x: f64) -> f64 {
    let t = x as i64 as f64;
    if t < x {
        t + 1.0
    } else {
        t
    }
}

/// `x.floor()` for pixel positions, as [`ceil`].
#[inline]
fn floor(x: f64) -> f64 {
    let t = x as i64 as f64;
    if t > x {
        t - 1.0
    } else {
        t
    }
}

/// The f32 kernel: `row[s + k] = min(row[s + k], a·(k − i0)² + q_min)`.
#[inline]
fn splat(span: &mut [f32], a: f32, i0: f32, q_min: f32) {
    // Four lanes at a time with a lane offset vector (what f32x4 does), then the tail.
    let mut chunks = span.chunks_exact_mut(4);
    let mut d0 = -i0;
    for c in &mut chunks {
        let d = [d0, d0 + 1.0, d0 + 2.0, d0 + 3.0];
        for (v, d) in c.iter_mut().zip(d) {
            let q = a * d * d + q_min;
            *v = if q < *v { q } else { *v };
        }
        d0 += 4.0;
    }
    for (v, k) in chunks.into_remainder().iter_mut().zip(0i32..) {
        let d = d0 + k as f32;
        let q = a * d * d + q_min;
        *v = if q < *v { q } else { *v };
    }
}

/// What one part's scan shares between rows: local column coordinates `e(i) = e0 + i·de`,
/// the columns it may touch `[lo, hi]`, the cut-off, and the metric's row constants.
struct Scan<'m> {
    e0: f64,
    de: f64,
    /// `1/de`.
    inv_de: f64,
    lo: f64,
    hi: f64,
    cut: f64,
    m: &'m Metric,
    /// `m00·de²`: the curvature in `i` of every piece whose `g` moves with `e` only.
    a: f64,
    /// `m01/m00` and `m11 − m01²/m00` (`det(M)/m00`).
    k1: f64,
    dmin: f64,
}

impl Scan<'_> {
    /// `a·(i − i0)² + q_min` over `[lo, hi] ∩ [self.lo, self.hi]` of `row`.
    #[inline]
    fn vertex(&self, row: &mut [f32], lo: f64, hi: f64, a: f64, i0: f64, q_min: f64) {
        if q_min >= self.cut {
            return;
        }
        let (mut lo, mut hi) = (lo.max(self.lo), hi.min(self.hi));
        if a > 0.0 && hi - lo > NARROW {
            let half = ((self.cut - q_min) / a).sqrt();
            lo = lo.max(i0 - half);
            hi = hi.min(i0 + half);
        }
        let (s, e) = (ceil(lo), floor(hi));
        if !(s <= e) {
            return;
        }
        if let Some(span) = row.get_mut(s as usize..=e as usize) {
            splat(span, a as f32, (i0 - s) as f32, q_min.max(0.0) as f32);
        }
    }

    /// A piece with `g = (e(i) − cx, ny)`: a point at `(cx, ·)` seen from a row `ny` away.
    #[inline]
    fn point(&self, row: &mut [f32], lo: f64, hi: f64, cx: f64, ny: f64) {
        let i0 = -((self.e0 - cx) + self.k1 * ny) * self.inv_de;
        self.vertex(row, lo, hi, self.a, i0, self.dmin * ny * ny);
    }

    /// A point part over `rows`: the hot case, with nothing but the row's vertex and minimum
    /// computed per row (`row_cuts` indexed from `first_row`).
    #[allow(clippy::too_many_arguments)]
    fn point_rows(
        &mut self,
        grid: &PixelGrid,
        rows: std::ops::Range<usize>,
        first_row: usize,
        row_cuts: Option<&[f32]>,
        (o, sc): (DVec2, DVec2),
        c: DVec2,
        buf: &mut [f32],
    ) {
        let w = grid.width;
        let (lo, hi) = (self.lo, self.hi);
        let wide = hi - lo > NARROW;
        let (Some(ys), Some(lines)) = (
            grid.rows.get(rows.clone()),
            buf.get_mut(rows.start * w..rows.end * w),
        ) else {
            return;
        };
        let ex = self.e0 - c.x;
        for ((k, &y), row) in (rows.start - first_row..)
            .zip(ys)
            .zip(lines.chunks_exact_mut(w))
        {
            let cut = row_cuts
                .and_then(|r| r.get(k))
                .map_or(self.cut, |&u| f64::from(u));
            let ny = sc.y * (y - o.y) - c.y;
            let q_min = self.dmin * ny * ny;
            if q_min >= cut {
                continue;
            }
            let i0 = -(ex + self.k1 * ny) * self.inv_de;
            let (s, e) = if wide {
                let half = ((cut - q_min) / self.a).sqrt();
                (ceil(lo.max(i0 - half)), floor(hi.min(i0 + half)))
            } else {
                (lo, hi)
            };
            if s <= e {
                if let Some(span) = row.get_mut(s as usize..=e as usize) {
                    splat(span, self.a as f32, (i0 - s) as f32, q_min.max(0.0) as f32);
                }
            }
        }
    }

    /// A segment: end, interior and end pieces, split where the projection parameter
    /// `t(i) = t0 + i·dt` crosses 0 and 1. In the interior `g = s·ν` (ν the unit normal,
    /// `s` linear in `i`), so `q = κ·s²` with `κ = νᵀMν` and its minimum 0 where `s = 0`.
    fn segment(&self, row: &mut [f32], seg: &Segment, n: f64) {
        let (a, d, inv) = (seg.a, seg.d, seg.inv_len2);
        let b = a + d;
        let r0 = DVec2::new(self.e0 - a.x, n - a.y);
        let t0 = d.dot(r0) * inv;
        let dt = d.x * self.de * inv;
        let (inf, ninf) = (f64::INFINITY, f64::NEG_INFINITY);
        let interior = |lo: f64, hi: f64, row: &mut [f32]| {
            let nu = DVec2::new(-d.y, d.x) * inv.sqrt();
            let kappa = self.m.q(nu);
            let (s0, sd) = (nu.dot(r0), nu.x * self.de);
            if sd != 0.0 {
                self.vertex(row, lo, hi, kappa * sd * sd, -s0 / sd, 0.0);
            } else {
                self.vertex(row, lo, hi, 0.0, 0.0, kappa * s0 * s0);
            }
        };
        if dt == 0.0 {
            if inv == 0.0 || t0 <= 0.0 {
                self.point(row, ninf, inf, a.x, n - a.y);
            } else if t0 >= 1.0 {
                self.point(row, ninf, inf, b.x, n - b.y);
            } else {
                interior(ninf, inf, row);
            }
            return;
        }
        let (ia, ib) = (-t0 / dt, (1.0 - t0) / dt);
        let ((first, p), (second, q)) = if dt > 0.0 {
            ((ia, a), (ib, b))
        } else {
            ((ib, b), (ia, a))
        };
        self.point(row, ninf, first, p.x, n - p.y);
        interior(first, second, row);
        self.point(row, second, inf, q.x, n - q.y);
    }

    /// An axis-aligned rectangle `[min, max]`: left face, inside, right face.
    fn rect(&self, row: &mut [f32], min: DVec2, max: DVec2, n: f64) {
        let gy = n - math::clamp(n, min.y, max.y);
        let (il, ir) = (
            (min.x - self.e0) * self.inv_de,
            (max.x - self.e0) * self.inv_de,
        );
        self.point(row, f64::NEG_INFINITY, il, min.x, gy);
        self.vertex(row, il, ir, 0.0, 0.0, self.m.m11 * gy * gy);
        self.point(row, ir, f64::INFINITY, max.x, gy);
    }

    /// An ellipse: `q = max(1 − 1/r, 0)²·vᵀMv` with `r² = ‖B⁻¹v‖²` and `vᵀMv` both quadratics
    /// in `i`, written in vertex form so that f32 loses nothing to cancellation.
    fn ellipse(&self, row: &mut [f32], el: &Ellipse, n: f64) {
        let (s, e) = (ceil(self.lo.max(0.0)), floor(self.hi));
        if !(s <= e) {
            return;
        }
        let v0 = DVec2::new(self.e0 + s * self.de - el.c.x, n - el.c.y);
        let (w0, wd) = (el.b_inv * v0, el.b_inv * DVec2::new(self.de, 0.0));
        let ar = wd.length_squared();
        let ir = if ar > 0.0 { -w0.dot(wd) / ar } else { 0.0 };
        let r_min = (w0 + ir * wd).length_squared();
        let iq = -(v0.x + self.k1 * v0.y) * self.inv_de;
        let q_min = self.dmin * v0.y * v0.y;
        let Some(span) = row.get_mut(s as usize..=e as usize) else {
            return;
        };
        let (ar, ir, r_min) = (ar as f32, ir as f32, r_min as f32);
        let (aq, iq, q_min) = (self.a as f32, iq as f32, q_min.max(0.0) as f32);
        for (v, k) in span.iter_mut().zip(0i32..) {
            let k = k as f32;
            let r2 = ar * (k - ir) * (k - ir) + r_min;
            let vmv = aq * (k - iq) * (k - iq) + q_min;
            let f = 1.0 - 1.0 / r2.sqrt();
            let f = if f > 0.0 { f } else { 0.0 };
            let q = f * f * vmv;
            *v = if q < *v { q } else { *v };
        }
    }

    /// Pixels inside a polygon (even–odd, same crossing rule as `Polygon::contains`) get q = 0.
    fn fill_inside(&self, row: &mut [f32], edges: &[Segment], n: f64, xs: &mut Vec<f64>) {
        xs.clear();
        for e in edges {
            let (a, b) = (e.a, e.a + e.d);
            if (a.y > n) != (b.y > n) {
                xs.push(a.x + (n - a.y) / (b.y - a.y) * (b.x - a.x));
            }
        }
        crate::math::sort_f64(xs);
        for pair in xs.chunks_exact(2) {
            // Inside where x0 ≤ e(i) < x1.
            let s = ceil((pair[0] - self.e0) / self.de)
                .max(ceil(self.lo))
                .max(0.0);
            let e = (ceil((pair[1] - self.e0) / self.de) - 1.0).min(floor(self.hi));
            if s <= e {
                if let Some(span) = row.get_mut(s as usize..=e as usize) {
                    span.fill(0.0);
                }
            }
        }
    }
}

/// A rectangle of pixels: rows and columns (half-open).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Region {
    pub rows: std::ops::Range<usize>,
    pub cols: std::ops::Range<usize>,
}

/// Scans `part` into `buf` (row-major, `grid.width` per row), lowering `q` where the part's
/// `q < q_cut`. `xs` is scratch space.
pub fn scan_part(part: &Part, grid: &PixelGrid, q_cut: f64, buf: &mut [f32], xs: &mut Vec<f64>) {
    let region = Region {
        rows: 0..grid.height(),
        cols: 0..grid.width,
    };
    scan_part_in(part, grid, q_cut, &region, buf, xs);
}

/// The rows of `region` within the part's reach at `q_cut` and the scan constants, or `None`
/// when the part cannot touch the region.
fn prepare<'p>(
    part: &'p Part,
    grid: &PixelGrid,
    q_cut: f64,
    region: &Region,
) -> Option<(std::ops::Range<usize>, Scan<'p>)> {
    if region.cols.is_empty() {
        return None;
    }
    let reach = part.reach(q_cut);
    let inv_dx = 1.0 / grid.dx;
    let lo = ceil((reach.min.x - grid.x0) * inv_dx).max(region.cols.start as f64);
    let hi = floor((reach.max.x - grid.x0) * inv_dx).min(region.cols.end as f64 - 1.0);
    if !(lo <= hi) {
        return None;
    }
    // Rows of the region whose centre is within the reach (searched in the region only).
    let region_rows = grid.rows.get(region.rows.clone())?;
    let first = region_rows.partition_point(|&y| y > reach.max.y);
    let last = region_rows.partition_point(|&y| y >= reach.min.y);
    let rows = region.rows.start + first..region.rows.start + last.max(first);
    let (o, sc) = (part.frame.origin, part.frame.scale);
    let m = &part.metric;
    let de = sc.x * grid.dx;
    let scan = Scan {
        e0: sc.x * (grid.x0 - o.x),
        de,
        inv_de: inv_dx / sc.x,
        lo,
        hi,
        cut: q_cut,
        m,
        a: m.m00 * de * de,
        k1: m.k1,
        dmin: m.dmin,
    };
    Some((rows, scan))
}

/// [`scan_part`] restricted to the pixels of `region`.
pub fn scan_part_in(
    part: &Part,
    grid: &PixelGrid,
    q_cut: f64,
    region: &Region,
    buf: &mut [f32],
    xs: &mut Vec<f64>,
) {
    scan_part_rows(part, grid, q_cut, None, region, buf, xs);
}

/// [`scan_part_in`] with a cut-off per row of the region (`row_cuts[j − region.rows.start]`,
/// each at most `q_cut`): a row is skipped where the part's minimum on it is above its cut.
pub fn scan_part_rows(
    part: &Part,
    grid: &PixelGrid,
    q_cut: f64,
    row_cuts: Option<&[f32]>,
    region: &Region,
    buf: &mut [f32],
    xs: &mut Vec<f64>,
) {
    let Some((rows, mut scan)) = prepare(part, grid, q_cut, region) else {
        return;
    };
    let (o, sc, m) = (part.frame.origin, part.frame.scale, &part.metric);
    let w = grid.width;
    if let Shape::Point(p) = &part.shape {
        scan.point_rows(grid, rows, region.rows.start, row_cuts, (o, sc), p.c, buf);
        return;
    }
    // The reach in local units along each axis, and the local x of the columns scanned.
    let reach_local = m.half * q_cut.max(0.0).sqrt();
    let (e_lo, e_hi) = (scan.e0 + scan.lo * scan.de, scan.e0 + scan.hi * scan.de);
    for j in rows {
        let (Some(&y), Some(row)) = (grid.rows.get(j), buf.get_mut(j * w..(j + 1) * w)) else {
            continue;
        };
        if let Some(cut) = row_cuts.and_then(|c| c.get(j - region.rows.start)) {
            scan.cut = f64::from(*cut);
        }
        let n = sc.y * (y - o.y);
        match &part.shape {
            Shape::Point(_) => {} // `point_rows` above
            Shape::Segment(s) => scan.segment(row, s, n),
            Shape::Rect(r) => scan.rect(row, r.min, r.max, n),
            Shape::Ellipse(e) => scan.ellipse(row, e, n),
            Shape::Polygon(p) => {
                scan.fill_inside(row, &p.edges, n, xs);
                for e in &p.edges {
                    // Edges whose reach misses this row's columns are skipped.
                    let (a, b) = (e.a, e.a + e.d);
                    let gy = n - math::clamp(n, a.y.min(b.y), a.y.max(b.y));
                    let gx = (a.x.min(b.x) - e_hi).max(e_lo - a.x.max(b.x)).max(0.0);
                    if gy.abs() <= reach_local.y && gx <= reach_local.x {
                        scan.segment(row, e, n);
                    }
                }
            }
        }
    }
}

/// Sets `q = 0` on the pixels of `region` inside the part's area (rectangles and polygons;
/// other shapes are left alone): cheap, and it lets block bounds drop to 0 inside large areas.
pub fn fill_interior(
    part: &Part,
    grid: &PixelGrid,
    region: &Region,
    buf: &mut [f32],
    xs: &mut Vec<f64>,
) {
    let Some((rows, scan)) = prepare(part, grid, 0.0, region) else {
        return;
    };
    let (o, sc) = (part.frame.origin, part.frame.scale);
    let w = grid.width;
    for j in rows {
        let (Some(&y), Some(row)) = (grid.rows.get(j), buf.get_mut(j * w..(j + 1) * w)) else {
            continue;
        };
        let n = sc.y * (y - o.y);
        match &part.shape {
            Shape::Rect(r) if (r.min.y..=r.max.y).contains(&n) => {
                let s = ceil((r.min.x - scan.e0) / scan.de).max(scan.lo);
                let e = floor((r.max.x - scan.e0) / scan.de).min(scan.hi);
                if s <= e {
                    if let Some(span) = row.get_mut(s as usize..=e as usize) {
                        span.fill(0.0);
                    }
                }
            }
            Shape::Polygon(p) => scan.fill_inside(row, &p.edges, n, xs),
            _ => {}
        }
    }
}
