//! Point unit: `g = x − x̂`.

use super::super::metric::Metric;
use crate::geo::Aabb;
use glam::DVec2;

#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    pub c: DVec2,
}

impl Point {
    #[inline]
    pub fn q(&self, l: DVec2, m: &Metric) -> f64 {
        m.q(l - self.c)
    }

    /// `q` and `∇q = 2 A⁻¹ g`.
    #[inline]
    pub fn q_grad(&self, l: DVec2, m: &Metric) -> (f64, DVec2) {
        let g = l - self.c;
        (m.q(g), 2.0 * m.apply(g))
    }

    #[inline]
    pub fn bounds(&self) -> Aabb {
        Aabb::point(self.c)
    }
}
