//! Line-segment unit: `g = x − (x̂1 + t(x̂2 − x̂1))` with the Euclidean projection parameter
//! `t = clamp((x̂2−x̂1)·(x−x̂1)/‖x̂2−x̂1‖², 0, 1)`. A zero-length segment is a point.

use super::super::metric::Metric;
use crate::geo::Aabb;
use glam::DVec2;

#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    pub a: DVec2,
    /// `x̂2 − x̂1`.
    pub d: DVec2,
    /// `1/‖d‖²`, or 0 for a zero-length segment (so that `t = 0`).
    pub inv_len2: f64,
}

impl Segment {
    pub fn new(a: DVec2, b: DVec2) -> Segment {
        let d = b - a;
        let len2 = d.length_squared();
        Segment {
            a,
            d,
            inv_len2: if len2 > 0.0 { 1.0 / len2 } else { 0.0 },
        }
    }

    /// The projection parameter, clamped, and whether it was clamped.
    #[inline]
    fn t(&self, l: DVec2) -> (f64, bool) {
        let t = self.d.dot(l - self.a) * self.inv_len2;
        if t <= 0.0 {
            (0.0, true)
        } else if t >= 1.0 {
            (1.0, true)
        } else {
            (t, false)
        }
    }

    #[inline]
    pub fn displacement(&self, l: DVec2) -> DVec2 {
        let (t, _) = self.t(l);
        l - (self.a + t * self.d)
    }

    #[inline]
    pub fn q(&self, l: DVec2, m: &Metric) -> f64 {
        m.q(self.displacement(l))
    }

    /// `q` and `∇q = 2 Jᵀ A⁻¹ g` with `J = I − d dᵀ/‖d‖²` in the interior and `J = I` past the
    /// ends (the projection moves with x inside the segment, which matters for anisotropic A).
    #[inline]
    pub fn q_grad(&self, l: DVec2, m: &Metric) -> (f64, DVec2) {
        let (t, clamped) = self.t(l);
        let g = l - (self.a + t * self.d);
        let mg = m.apply(g);
        let grad = if clamped {
            2.0 * mg
        } else {
            2.0 * (mg - self.d * (self.d.dot(mg) * self.inv_len2))
        };
        (m.q(g), grad)
    }

    #[inline]
    pub fn bounds(&self) -> Aabb {
        Aabb::point(self.a).union(Aabb::point(self.a + self.d))
    }
}
