//! Rectangle unit (axis-aligned in the unit's frame):
//! `g = sign(x − x̂1) ⊙ ½(|x − x̂1| + |x − x̂2| − |x̂1 − x̂2|)`, which equals
//! `x − clamp(x, min, max)` per axis, whatever the corner order.

use super::super::metric::Metric;
use crate::geo::Aabb;
use glam::DVec2;

#[derive(Clone, Debug, PartialEq)]
pub struct Rect {
    pub min: DVec2,
    pub max: DVec2,
}

impl Rect {
    /// From two opposite corners in any order.
    pub fn new(p: DVec2, q: DVec2) -> Rect {
        Rect {
            min: p.min(q),
            max: p.max(q),
        }
    }

    #[inline]
    pub fn displacement(&self, l: DVec2) -> DVec2 {
        l - l.clamp(self.min, self.max)
    }

    #[inline]
    pub fn q(&self, l: DVec2, m: &Metric) -> f64 {
        m.q(self.displacement(l))
    }

    /// `q` and `∇q = 2 J A⁻¹ g`, `J = diag(outside along x, outside along y)`.
    #[inline]
    pub fn q_grad(&self, l: DVec2, m: &Metric) -> (f64, DVec2) {
        let g = self.displacement(l);
        let mg = m.apply(g);
        let jx = if g.x != 0.0 { 1.0 } else { 0.0 };
        let jy = if g.y != 0.0 { 1.0 } else { 0.0 };
        (m.q(g), 2.0 * DVec2::new(jx * mg.x, jy * mg.y))
    }

    #[inline]
    pub fn bounds(&self) -> Aabb {
        Aabb {
            min: self.min,
            max: self.max,
        }
    }
}
