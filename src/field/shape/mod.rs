//! The geometric shapes of units, each in its own local frame (metres or plane units).
//!
//! Every shape gives a displacement `g(x)` from its nearest restricted point; the unit's field
//! is `σ = exp(−q)`, `q = gᵀA⁻¹g` (format §3).

mod ellipse;
mod point;
mod polygon;
mod rect;
mod segment;

pub use ellipse::Ellipse;
pub use point::Point;
pub use polygon::Polygon;
pub use rect::Rect;
pub use segment::Segment;

use super::metric::Metric;
use crate::geo::Aabb;
use glam::DVec2;

/// One shape of a unit part.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    Point(Point),
    Segment(Segment),
    Rect(Rect),
    Ellipse(Ellipse),
    Polygon(Polygon),
}

impl Shape {
    /// `q = gᵀA⁻¹g` at local position `l`.
    #[inline]
    pub fn q(&self, l: DVec2, m: &Metric) -> f64 {
        match self {
            Shape::Point(s) => s.q(l, m),
            Shape::Segment(s) => s.q(l, m),
            Shape::Rect(s) => s.q(l, m),
            Shape::Ellipse(s) => s.q(l, m),
            Shape::Polygon(s) => s.q(l, m),
        }
    }

    /// `q` and its gradient with respect to the local position.
    #[inline]
    pub fn q_grad(&self, l: DVec2, m: &Metric) -> (f64, DVec2) {
        match self {
            Shape::Point(s) => s.q_grad(l, m),
            Shape::Segment(s) => s.q_grad(l, m),
            Shape::Rect(s) => s.q_grad(l, m),
            Shape::Ellipse(s) => s.q_grad(l, m),
            Shape::Polygon(s) => s.q_grad(l, m),
        }
    }

    /// Bounding box of the restricted set itself (where `g = 0`), local coordinates.
    #[inline]
    pub fn bounds(&self) -> Aabb {
        match self {
            Shape::Point(s) => s.bounds(),
            Shape::Segment(s) => s.bounds(),
            Shape::Rect(s) => s.bounds(),
            Shape::Ellipse(s) => s.bounds(),
            Shape::Polygon(s) => s.bounds,
        }
    }
}

#[cfg(test)]
mod tests;
