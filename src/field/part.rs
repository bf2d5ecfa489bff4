//! A unit part: one shape in its own local frame with its repulsion matrix.

use super::metric::Metric;
use super::shape::Shape;
use crate::geo::{Aabb, Frame};
use glam::DVec2;

/// One evaluable piece of a unit (a point, a segment, a rectangle, an ellipse or a polygon).
#[derive(Clone, Debug, PartialEq)]
pub struct Part {
    /// Input coordinates → local metres (or plane units).
    pub frame: Frame,
    /// The shape in local coordinates.
    pub shape: Shape,
    pub metric: Metric,
    /// Index of the unit (loaded feature) this part belongs to.
    pub unit: u32,
    /// Bounding box of the restricted set in input coordinates.
    pub bounds: Aabb,
    /// Growth of the box per unit of `√q`, in input coordinates (`half / scale`).
    pub grow: DVec2,
}

impl Part {
    /// A part of unit 0 (the loader sets the unit), with its culling box precomputed.
    pub fn new(frame: Frame, shape: Shape, metric: Metric) -> Part {
        let bounds = frame.box_to_input(shape.bounds());
        let grow = metric.half / frame.scale;
        Part {
            frame,
            shape,
            metric,
            unit: 0,
            bounds,
            grow,
        }
    }

    /// False for the slot of a removed temporary part (see `Field::remove`).
    #[inline]
    pub fn is_live(&self) -> bool {
        self.unit != super::live::DEAD
    }

    /// `q = gᵀA⁻¹g` at input position `x`.
    #[inline]
    pub fn q_at(&self, x: DVec2) -> f64 {
        self.shape.q(self.frame.to_local(x), &self.metric)
    }

    /// `q` and `∂q/∂x` with respect to input coordinates (degrees or plane units).
    #[inline]
    pub fn q_grad_at(&self, x: DVec2) -> (f64, DVec2) {
        let (q, g) = self.shape.q_grad(self.frame.to_local(x), &self.metric);
        (q, g * self.frame.scale)
    }

    /// A lower bound of `q` at input position `x` from the culling box alone (no frame
    /// transform): outside `reach(Q)` the part has `q > Q`.
    #[inline]
    pub fn q_lower_bound(&self, x: DVec2) -> f64 {
        let d = (self.bounds.min - x)
            .max(x - self.bounds.max)
            .max(DVec2::ZERO)
            / self.grow;
        let m = d.max_element();
        m * m
    }

    /// The box, in input coordinates, outside which `q > q_cut` (so σ < e^(−q_cut)).
    pub fn reach(&self, q_cut: f64) -> Aabb {
        self.bounds.grow(self.grow * q_cut.max(0.0).sqrt())
    }
}
