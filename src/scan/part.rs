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

use super::lanes::min_lanes;
use super::pixels::PixelGrid;
use crate::field::shape::{Ellipse, Segment, Shape};
use crate::field::{Metric, Part};
use crate::math;
use glam::DVec2;

/// `x.ceil()` for pixel positions (|x| < 2⁵³; ±∞ saturate), without a libm call natively.
#[inline]
pub(super) fn ceil(x: f64) -> f64 {
    let t = x as i64 as f64;
    if t < x {
        t + 1.0
    } else {
        t
    }
}

/// `x.floor()` for pixel positions, as [`ceil`].
#[inline]
pub(super) fn floor(x: f64) -> f64 {
    let t = x as i64 as f64;
    if t > x {
        t - 1.0
    } else {
        t
    }
}

/// The f32 kernel: `row[s + k] = min(row[s + k], a·(k − i0)² + q_min)`. (One copy for every
/// caller: the wasm is at its size budget.)
#[inline(never)]
fn splat(span: &mut [f32], a: f32, i0: f32, q_min: f32) {
    let d0 = -i0;
    min_lanes(span, |k| {
        let d = d0 + k;
        a * d * d + q_min
    });
}

/// A point's row: `row[i] = min(row[i], a·(i − i0)² + q_min)` over the four-aligned chunks of
/// the row that cover columns `s..=e` (the point's `q` is exact at every column, so the lanes
/// beyond the span only cost their evaluation; aligned chunks need no overlap, no scalar tail
/// and no span of their own). A row whose width is not a multiple of four ends with the exact
/// span instead.
#[inline(always)]
fn point_row(row: &mut [f32], s: u32, e: u32, a: f32, i0: f64, q_min: f32) {
    let (c0, c1) = (s as usize / 4, e as usize / 4);
    let Some(span) = row.as_chunks_mut::<4>().0.get_mut(c0..=c1) else {
        if let Some(span) = row.get_mut(s as usize..=e as usize) {
            splat(span, a, (i0 - f64::from(s)) as f32, q_min);
        }
        return;
    };
    let d0 = ((4 * c0) as f64 - i0) as f32;
    let mut k = [0.0f32, 1.0, 2.0, 3.0];
    for c in span {
        for (v, &k) in c.iter_mut().zip(&k) {
            let d = d0 + k;
            let q = a * d * d + q_min;
            *v = if q < *v { q } else { *v };
        }
        k = k.map(|k| k + 4.0);
    }
}

/// What one part's scan shares between rows: local column coordinates `e(i) = e0 + i·de`,
/// the columns it may touch `[lo, hi]`, the cut-off, and the metric's row constants.
pub(super) struct Scan<'m> {
    pub(super) e0: f64,
    pub(super) de: f64,
    /// `1/de`.
    pub(super) inv_de: f64,
    pub(super) lo: f64,
    pub(super) hi: f64,
    pub(super) cut: f64,
    /// `Metric::half·√cut`: how far (local units, per axis) from the shape `q ≤ cut` reaches.
    pub(super) reach: DVec2,
    pub(super) m: &'m Metric,
    /// `m00·de²`: the curvature in `i` of every piece whose `g` moves with `e` only.
    pub(super) a: f64,
    /// `m01/m00` and `m11 − m01²/m00` (`det(M)/m00`).
    pub(super) k1: f64,
    pub(super) dmin: f64,
}

impl Scan<'_> {
    /// `a·(i − i0)² + q_min` over `[lo, hi] ∩ [self.lo, self.hi]` of `row`.
    #[inline]
    fn vertex(&self, row: &mut [f32], lo: f64, hi: f64, a: f64, i0: f64, q_min: f64) {
        if q_min >= self.cut {
            return;
        }
        // The columns where q ≤ cut (all of them for a = 0: the half-width is then infinite).
        let half = ((self.cut - q_min) / a).sqrt();
        let lo = lo.max(self.lo).max(i0 - half);
        let hi = hi.min(self.hi).min(i0 + half);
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
    pub(super) fn point(&self, row: &mut [f32], lo: f64, hi: f64, cx: f64, ny: f64) {
        let i0 = -((self.e0 - cx) + self.k1 * ny) * self.inv_de;
        self.vertex(row, lo, hi, self.a, i0, self.dmin * ny * ny);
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
        // Only columns within the reach of the ellipse's box can have q ≤ cut.
        let ext = el.half + self.reach;
        if !((n - el.c.y).abs() <= ext.y) {
            return;
        }
        let (left, right) = (
            (el.c.x - ext.x - self.e0) * self.inv_de,
            (el.c.x + ext.x - self.e0) * self.inv_de,
        );
        let s = ceil(self.lo.max(0.0).max(left));
        let e = floor(self.hi.min(right));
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
        min_lanes(span, |k| {
            let r2 = ar * (k - ir) * (k - ir) + r_min;
            let vmv = aq * (k - iq) * (k - iq) + q_min;
            let f = 1.0 - 1.0 / r2.sqrt();
            let f = if f > 0.0 { f } else { 0.0 };
            f * f * vmv
        });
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
    fill_interior(part, grid, &region, buf, xs);
    scan_part_in(part, grid, q_cut, &region, buf);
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
        reach: m.half * q_cut.max(0.0).sqrt(),
        m,
        a: m.m00 * de * de,
        k1: m.k1,
        dmin: m.dmin,
    };
    Some((rows, scan))
}

/// [`scan_part`] restricted to the pixels of `region`, without the inside of polygons (which
/// [`fill_interior`] sets).
pub fn scan_part_in(part: &Part, grid: &PixelGrid, q_cut: f64, region: &Region, buf: &mut [f32]) {
    scan_part_rows(part, grid, q_cut, None, region, buf);
}

/// [`scan_part_in`] with a cut-off per row of the region (`row_cuts[j − region.rows.start]`,
/// each at most `q_cut`): a row is skipped where the part's minimum on it is above its cut.
/// (Not inlined: one copy for its callers, as the wasm is at its size budget.)
#[inline(never)]
pub fn scan_part_rows(
    part: &Part,
    grid: &PixelGrid,
    q_cut: f64,
    row_cuts: Option<&[f32]>,
    region: &Region,
    buf: &mut [f32],
) {
    if let Shape::Point(p) = &part.shape {
        point_rows(part, p.c, grid, q_cut, row_cuts, region, buf);
        return;
    }
    let Some((rows, mut scan)) = prepare(part, grid, q_cut, region) else {
        return;
    };
    let (o, sc, m) = (part.frame.origin, part.frame.scale, &part.metric);
    let w = grid.width;
    for j in rows {
        let (Some(&y), Some(row)) = (grid.rows.get(j), buf.get_mut(j * w..(j + 1) * w)) else {
            continue;
        };
        if let Some(cut) = row_cuts.and_then(|c| c.get(j - region.rows.start)) {
            scan.cut = f64::from(*cut);
            scan.reach = m.half * scan.cut.max(0.0).sqrt();
        }
        let n = sc.y * (y - o.y);
        match &part.shape {
            Shape::Point(_) => {} // `point_rows` above
            Shape::Segment(s) => scan.segment(row, s, n),
            Shape::Rect(r) => scan.rect(row, r.min, r.max, n),
            Shape::Ellipse(e) => scan.ellipse(row, e, n),
            Shape::Polygon(p) => {
                // The inside is filled beforehand (`fill_interior`); here only the edges.
                for e in &p.edges {
                    scan.segment(row, e, n);
                }
            }
        }
    }
}

/// A point part (local centre `c`) over `region`: the hot case, without [`prepare`]: per row
/// only the vertex and the minimum of the row's quadratic and the span where it is below the
/// row's cut (`row_cuts` indexed from the region's first row, each at most `q_cut`).
fn point_rows(
    part: &Part,
    c: DVec2,
    grid: &PixelGrid,
    q_cut: f64,
    row_cuts: Option<&[f32]>,
    region: &Region,
    buf: &mut [f32],
) {
    let w = grid.width;
    let (o, sc, m) = (part.frame.origin, part.frame.scale, &part.metric);
    let (Some(ys), Some(lines)) = (
        grid.rows.get(region.rows.clone()),
        buf.get_mut(region.rows.start * w..region.rows.end * w),
    ) else {
        return;
    };
    if region.cols.is_empty() || !(q_cut > 0.0) {
        return;
    }
    let (lo, hi) = (region.cols.start as f64, (region.cols.end - 1) as f64);
    let de = sc.x * grid.dx;
    let inv_de = 1.0 / de;
    let ex = sc.x * (grid.x0 - o.x) - c.x;
    let a = m.m00 * de * de;
    let inv_a = 1.0 / a;
    // Rows whose centre is within the reach in y at `q_cut` (north to south; with a slack, so
    // that rounding never drops a row at the reach).
    let reach = (m.half.y * q_cut.sqrt() / sc.y).abs() * (1.0 + 1e-9);
    let centre = o.y + c.y / sc.y;
    let (top, bottom) = (centre + reach, centre - reach);
    let a32 = a as f32;
    let cuts = row_cuts.unwrap_or(&[]);
    for (k, &y) in ys.iter().enumerate() {
        if y > top {
            continue;
        }
        if y < bottom {
            break;
        }
        let cut = cuts.get(k).map_or(q_cut, |&u| f64::from(u));
        let ny = sc.y * (y - o.y) - c.y;
        let q_min = m.dmin * ny * ny;
        if !(q_min < cut) {
            continue;
        }
        let i0 = -(ex + m.k1 * ny) * inv_de;
        let half = ((cut - q_min) * inv_a).sqrt();
        // Plain selects, not `f64::max` (its NaN rule costs instructions natively); a NaN
        // vertex keeps the region's columns and lowers nothing.
        let (l, r) = (i0 - half, i0 + half);
        let (s, e) = (if l > lo { l } else { lo }, if r < hi { r } else { hi });
        if s <= e {
            if let Some(row) = lines.get_mut(k * w..(k + 1) * w) {
                // (`lo ≥ 0`: truncation is the floor.)
                point_row(row, s as u32, e as u32, a32, i0, q_min as f32);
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
