//! Where a part can still matter: conservative tests of a part's reach `{q ≤ U}` against a box
//! of pixel centres, tighter than the grown bounding box for segments and polygon edges.
//!
//! `q(g) = gᵀ A⁻¹ g ≤ U` implies `|gx| ≤ √(A11·U)` and `|gy| ≤ √(A22·U)` (`Metric::half·√U`),
//! and `g` is the displacement to the nearest point of the shape; so a pixel with `q ≤ U` lies
//! within that box around some point of the shape. A segment can reach a box only if it meets
//! the box grown by those half-extents (Minkowski sum), which the slab test decides.

use crate::field::shape::{Segment, Shape};
use crate::field::Part;
use crate::geo::Aabb;
use glam::DVec2;

/// Relative slack on the reach, so that rounding never drops a part exactly at its reach.
const SLACK: f64 = 1e-9;

/// Whether segment `s` meets the box `[lo, hi]` grown by `r` on each axis (local units).
#[inline]
pub fn segment_meets(s: &Segment, lo: DVec2, hi: DVec2, r: DVec2) -> bool {
    let r = r * (1.0 + SLACK);
    let (lo, hi) = (lo - r, hi + r);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (a, d, l, h) in [(s.a.x, s.d.x, lo.x, hi.x), (s.a.y, s.d.y, lo.y, hi.y)] {
        if d == 0.0 {
            if a < l || a > h {
                return false;
            }
        } else {
            let (u, v) = ((l - a) / d, (h - a) / d);
            t0 = t0.max(u.min(v));
            t1 = t1.min(u.max(v));
        }
    }
    // (NaN bounds compare false: the part is kept.)
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    let kept = !(t0 > t1);
    kept
}

/// Whether `p` can have `q ≤ u` (`root = √u`) at some point of `area` (input coordinates).
pub fn part_meets(p: &Part, area: Aabb, root: f64) -> bool {
    if !p.bounds.grow(p.grow * root).intersects(area) {
        return false;
    }
    let edges: &[Segment] = match &p.shape {
        Shape::Segment(s) => std::slice::from_ref(s),
        Shape::Polygon(poly) => &poly.edges,
        _ => return true,
    };
    let (o, sc) = (p.frame.origin, p.frame.scale);
    let (lo, hi) = (sc * (area.min - o), sc * (area.max - o));
    let r = p.metric.half * root;
    // A polygon's inside is filled beforehand: outside it, its q is that of its nearest edge.
    edges.iter().any(|e| segment_meets(e, lo, hi, r))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::Metric;

    /// Brute force: the segment's q at every point of a fine grid over the box reaches ≤ u
    /// only where the test says the box is reachable.
    #[test]
    fn segment_test_never_drops_a_reachable_box() {
        let m = Metric::new([[4.0, 1.0], [1.0, 2.0]]).unwrap_or_else(|e| panic!("{e}"));
        let segs = [
            Segment::new(DVec2::new(0.0, 0.0), DVec2::new(10.0, 7.0)),
            Segment::new(DVec2::new(3.0, -2.0), DVec2::new(3.0, 5.0)),
            Segment::new(DVec2::new(-4.0, 1.0), DVec2::new(6.0, 1.0)),
            Segment::new(DVec2::new(2.0, 2.0), DVec2::new(2.0, 2.0)),
        ];
        let mut dropped_far = 0;
        for s in &segs {
            for bx in -8..12 {
                for by in -8..10 {
                    let lo = DVec2::new(f64::from(bx), f64::from(by));
                    let hi = lo + DVec2::new(1.5, 0.75);
                    for u in [0.3, 1.0, 4.0] {
                        let r = m.half * f64::sqrt(u);
                        let meets = segment_meets(s, lo, hi, r);
                        let min_q = (0..=30)
                            .flat_map(|i| (0..=30).map(move |j| (i, j)))
                            .map(|(i, j)| {
                                let x =
                                    lo + (hi - lo) * DVec2::new(f64::from(i), f64::from(j)) / 30.0;
                                s.q(x, &m)
                            })
                            .fold(f64::INFINITY, f64::min);
                        assert!(meets || min_q > u, "{s:?} {lo} {u}: q {min_q}");
                        dropped_far += usize::from(!meets);
                    }
                }
            }
        }
        // The test prunes: most far boxes are out.
        assert!(dropped_far > 1000, "{dropped_far}");
    }
}
