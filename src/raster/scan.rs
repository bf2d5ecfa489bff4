//! Scan conversion of unit parts into a row-major buffer of `q = −ln σ` (f32), keeping the
//! minimum per pixel (Ω = max σ = exp(−min q)).
//!
//! Along a row, every shape except the ellipse has a displacement `g` that is piecewise linear
//! in the column index `i` (points; segment ends and interiors; rectangle faces), so `q(i)` is a
//! quadratic on each piece: its vertex and the span where `q ≤ q_cut` are solved in closed form
//! and the inner loop is `a·(i − i₀)² + q_min`, which LLVM vectorises. Ellipses are evaluated
//! per pixel; polygon interiors are filled from their row crossings.

// `!(a <= b)` is deliberate throughout: a NaN bound must skip the span, not scan it.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::grid::PixelGrid;
use crate::field::shape::{Segment, Shape};
use crate::field::{Metric, Part};
use glam::DVec2;

/// Rows at most this many columns wide are evaluated whole instead of solving their span.
const NARROW: f64 = 24.0;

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

/// The row of one part being scanned: local coordinates of the row's pixels are
/// `(e0 + i·de, n)`; only columns in `[lo, hi]` are touched.
struct Row<'b> {
    buf: &'b mut [f32],
    e0: f64,
    de: f64,
    n: f64,
    lo: f64,
    hi: f64,
    q_cut: f64,
}

impl Row<'_> {
    /// `q(i) = (g0 + i·gd)ᵀ M (g0 + i·gd)` for `i ∈ [lo, hi] ∩ [self.lo, self.hi]`.
    ///
    /// Wide rows solve the span where `q < q_cut` (one square root); narrow ones (block
    /// rows) are evaluated whole, branch-free: writing a `q` above the cut is harmless, since
    /// every pixel already holds a value at or below it.
    #[inline]
    fn quad(&mut self, lo: f64, hi: f64, g0: DVec2, gd: DVec2, m: &Metric) {
        let (mut lo, mut hi) = (lo.max(self.lo), hi.min(self.hi));
        if !(lo <= hi) {
            return;
        }
        let a = m.q(gd);
        let b = g0.dot(m.apply(gd));
        let c = m.q(g0);
        let (i0, q_min) = if a > 0.0 {
            let i0 = -b / a;
            (i0, (c + b * i0).max(0.0))
        } else {
            (0.0, c)
        };
        if q_min >= self.q_cut {
            return;
        }
        if a > 0.0 && hi - lo > NARROW {
            let w = ((self.q_cut - q_min) / a).sqrt();
            lo = lo.max(i0 - w);
            hi = hi.min(i0 + w);
        }
        let (s, e) = (ceil(lo), floor(hi));
        if !(s <= e) {
            return;
        }
        let (s, e) = (s as usize, e as usize);
        let Some(span) = self.buf.get_mut(s..=e) else {
            return;
        };
        let (a, i0, q_min) = (a as f32, (i0 - s as f64) as f32, q_min as f32);
        // An i32 counter converts to f32 in SIMD lanes (usize → f32 does not vectorise).
        for (v, k) in span.iter_mut().zip(0i32..) {
            let d = k as f32 - i0;
            let q = a * d * d + q_min;
            *v = if q < *v { q } else { *v };
        }
    }

    /// A segment: end, interior and end pieces split where the projection parameter `t(i)`,
    /// linear in `i`, crosses 0 and 1.
    fn segment(&mut self, s: &Segment, m: &Metric) {
        let (d, inv) = (s.d, s.inv_len2);
        let step = DVec2::new(self.de, 0.0);
        let r0 = DVec2::new(self.e0 - s.a.x, self.n - s.a.y);
        let t0 = d.dot(r0) * inv;
        let dt = d.x * self.de * inv;
        let inner0 = r0 - d * t0;
        let inner_d = step - d * dt;
        let (inf, ninf) = (f64::INFINITY, f64::NEG_INFINITY);
        if dt == 0.0 {
            let g0 = if t0 <= 0.0 {
                r0
            } else if t0 >= 1.0 {
                r0 - d
            } else {
                inner0
            };
            let gd = if t0 > 0.0 && t0 < 1.0 { inner_d } else { step };
            self.quad(ninf, inf, g0, gd, m);
            return;
        }
        let (ia, ib) = (-t0 / dt, (1.0 - t0) / dt);
        let (first, second, left, right) = if dt > 0.0 {
            (ia, ib, r0, r0 - d)
        } else {
            (ib, ia, r0 - d, r0)
        };
        self.quad(ninf, first, left, step, m);
        self.quad(first, second, inner0, inner_d, m);
        self.quad(second, inf, right, step, m);
    }

    /// An axis-aligned rectangle `[min, max]`: left face, inside, right face.
    fn rect(&mut self, min: DVec2, max: DVec2, m: &Metric) {
        let gy = self.n - self.n.clamp(min.y, max.y);
        let step = DVec2::new(self.de, 0.0);
        let (il, ir) = ((min.x - self.e0) / self.de, (max.x - self.e0) / self.de);
        self.quad(
            f64::NEG_INFINITY,
            il,
            DVec2::new(self.e0 - min.x, gy),
            step,
            m,
        );
        self.quad(il, ir, DVec2::new(0.0, gy), DVec2::ZERO, m);
        self.quad(ir, f64::INFINITY, DVec2::new(self.e0 - max.x, gy), step, m);
    }

    /// Any shape, pixel by pixel (ellipses).
    fn exact(&mut self, shape: &Shape, m: &Metric) {
        let (s, e) = (self.lo.ceil().max(0.0), self.hi.floor());
        if !(s <= e) {
            return;
        }
        for i in s as usize..=e as usize {
            let l = DVec2::new(self.e0 + i as f64 * self.de, self.n);
            let q = shape.q(l, m);
            if let Some(v) = self.buf.get_mut(i) {
                if q < f64::from(*v) {
                    *v = q as f32;
                }
            }
        }
    }

    /// Pixels inside a polygon (even–odd, same crossing rule as `Polygon::contains`) get q = 0.
    fn fill_inside(&mut self, edges: &[Segment], xs: &mut Vec<f64>) {
        xs.clear();
        for e in edges {
            let (a, b) = (e.a, e.a + e.d);
            if (a.y > self.n) != (b.y > self.n) {
                xs.push(a.x + (self.n - a.y) / (b.y - a.y) * (b.x - a.x));
            }
        }
        xs.sort_unstable_by(f64::total_cmp);
        for pair in xs.chunks_exact(2) {
            // Inside where x0 ≤ e(i) < x1.
            let s = ((pair[0] - self.e0) / self.de)
                .ceil()
                .max(self.lo.ceil())
                .max(0.0);
            let mut e = ((pair[1] - self.e0) / self.de).ceil() - 1.0;
            e = e.min(self.hi.floor());
            if s <= e {
                if let Some(span) = self.buf.get_mut(s as usize..=e as usize) {
                    span.fill(0.0);
                }
            }
        }
    }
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

/// A point part over `rows` and columns `[lo, hi]`, with every per-part constant hoisted out of
/// the row loop: along a row, `q(i) = a·(i − i₀)² + q_min` with `i₀` linear and `q_min`
/// quadratic in the row's northing.
#[allow(clippy::too_many_arguments)]
fn scan_point(
    part: &Part,
    c: DVec2,
    grid: &PixelGrid,
    q_cut: f64,
    rows: std::ops::Range<usize>,
    lo: f64,
    hi: f64,
    buf: &mut [f32],
) {
    let m = &part.metric;
    let (o, sc) = (part.frame.origin, part.frame.scale);
    let de = sc.x * grid.dx;
    let a = m.m00 * de * de;
    let ex0 = sc.x * (grid.x0 - o.x) - c.x;
    let (k1, dmin, inv_de) = (m.m01 / m.m00, m.m11 - m.m01 * m.m01 / m.m00, 1.0 / de);
    let w = grid.width;
    let wide = hi - lo > NARROW;
    for j in rows {
        let Some(&y) = grid.rows.get(j) else { continue };
        let ny = sc.y * (y - o.y) - c.y;
        let q_min = (dmin * ny * ny).max(0.0);
        if q_min >= q_cut {
            continue;
        }
        let i0 = -(ex0 + k1 * ny) * inv_de;
        let (s, e) = if wide {
            let half = ((q_cut - q_min) / a).sqrt();
            (ceil(lo.max(i0 - half)), floor(hi.min(i0 + half)))
        } else {
            (ceil(lo), floor(hi))
        };
        if !(s <= e) {
            continue;
        }
        let (s, e) = (s as usize, e as usize);
        let Some(span) = buf.get_mut(j * w + s..=j * w + e) else {
            continue;
        };
        let (a, i0, q_min) = (a as f32, (i0 - s as f64) as f32, q_min as f32);
        for (v, k) in span.iter_mut().zip(0i32..) {
            let d = k as f32 - i0;
            let q = a * d * d + q_min;
            *v = if q < *v { q } else { *v };
        }
    }
}

/// A rectangle of pixels: rows and columns (half-open).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Region {
    pub rows: std::ops::Range<usize>,
    pub cols: std::ops::Range<usize>,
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
    if region.cols.is_empty() {
        return;
    }
    let reach = part.reach(q_cut);
    let w = grid.width;
    let lo = ((reach.min.x - grid.x0) / grid.dx)
        .ceil()
        .max(region.cols.start as f64);
    let hi = ((reach.max.x - grid.x0) / grid.dx)
        .floor()
        .min(region.cols.end as f64 - 1.0);
    if !(lo <= hi) {
        return;
    }
    let (o, sc) = (part.frame.origin, part.frame.scale);
    let e0 = sc.x * (grid.x0 - o.x);
    let de = sc.x * grid.dx;
    let m = &part.metric;
    // Rows of the region whose centre is within the reach (searched in the region only).
    let Some(region_rows) = grid.rows.get(region.rows.clone()) else {
        return;
    };
    let first = region_rows.partition_point(|&y| y > reach.max.y);
    let last = region_rows.partition_point(|&y| y >= reach.min.y);
    let rows = region.rows.start + first..region.rows.start + last.max(first);
    if let Shape::Point(p) = &part.shape {
        scan_point(part, p.c, grid, q_cut, rows, lo, hi, buf);
        return;
    }
    for j in rows {
        let (Some(&y), Some(buf)) = (grid.rows.get(j), buf.get_mut(j * w..(j + 1) * w)) else {
            continue;
        };
        let mut row = Row {
            buf,
            e0,
            de,
            n: sc.y * (y - o.y),
            lo,
            hi,
            q_cut,
        };
        match &part.shape {
            Shape::Point(_) => {} // scanned by `scan_point` above
            Shape::Segment(s) => row.segment(s, m),
            Shape::Rect(r) => row.rect(r.min, r.max, m),
            Shape::Ellipse(_) => row.exact(&part.shape, m),
            Shape::Polygon(p) => {
                row.fill_inside(&p.edges, xs);
                for e in &p.edges {
                    row.segment(e, m);
                }
            }
        }
    }
}
