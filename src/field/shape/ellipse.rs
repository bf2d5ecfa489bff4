//! Ellipse unit with boundary `{ x̂ + B·u : |u| = 1 }`:
//! `g = max(1 − 1/‖B⁻¹(x − x̂)‖, 0)·(x − x̂)`, and `g = 0` at the centre.

use super::super::metric::{num, Metric};
use crate::geo::Aabb;
use glam::{DMat2, DVec2};

#[derive(Clone, Debug, PartialEq)]
pub struct Ellipse {
    pub c: DVec2,
    /// B⁻¹ (B need not be symmetric).
    pub b_inv: DMat2,
    /// Half-extents of the ellipse along x and y: `√((BBᵀ)ii)`.
    pub half: DVec2,
}

impl Ellipse {
    /// Validates that B is finite and invertible.
    pub fn new(c: DVec2, b: [[f64; 2]; 2]) -> Result<Ellipse, String> {
        let [[b11, b12], [b21, b22]] = b;
        if ![b11, b12, b21, b22].iter().all(|v| v.is_finite()) {
            return Err("shape entries must be finite numbers".into());
        }
        let scale = b11.abs().max(b12.abs()).max(b21.abs()).max(b22.abs());
        let det = b11 * b22 - b12 * b21;
        let ndet = (b11 / scale) * (b22 / scale) - (b12 / scale) * (b21 / scale);
        if scale == 0.0 || ndet.abs() <= 1e-12 || !det.is_normal() {
            return Err(format!(
                "shape [[{}, {}], [{}, {}]] is singular (determinant {}): the ellipse has no area",
                num(b11),
                num(b12),
                num(b21),
                num(b22),
                num(det)
            ));
        }
        // glam matrices are column-major: columns are (b11, b21) and (b12, b22).
        let m = DMat2::from_cols(DVec2::new(b11, b21), DVec2::new(b12, b22));
        Ok(Ellipse {
            c,
            b_inv: m.inverse(),
            half: DVec2::new(crate::math::hypot(b11, b12), crate::math::hypot(b21, b22)),
        })
    }

    #[inline]
    pub fn displacement(&self, l: DVec2) -> DVec2 {
        let v = l - self.c;
        let r = (self.b_inv * v).length();
        if r <= 1.0 {
            DVec2::ZERO
        } else {
            (1.0 - 1.0 / r) * v
        }
    }

    #[inline]
    pub fn q(&self, l: DVec2, m: &Metric) -> f64 {
        m.q(self.displacement(l))
    }

    /// `q` and `∇q = 2 Jᵀ A⁻¹ g` with `g = s·v`, `s = 1 − 1/r`, `r = ‖B⁻¹v‖`:
    /// `J = s I + v ∇sᵀ`, `∇s = B⁻ᵀB⁻¹v / r³`.
    #[inline]
    pub fn q_grad(&self, l: DVec2, m: &Metric) -> (f64, DVec2) {
        let v = l - self.c;
        let w = self.b_inv * v;
        let r = w.length();
        if r <= 1.0 {
            return (0.0, DVec2::ZERO);
        }
        let s = 1.0 - 1.0 / r;
        let g = s * v;
        let mg = m.apply(g);
        let grad_s = self.b_inv.transpose() * w / (r * r * r);
        (m.q(g), 2.0 * (s * mg + grad_s * v.dot(mg)))
    }

    #[inline]
    pub fn bounds(&self) -> Aabb {
        Aabb {
            min: self.c - self.half,
            max: self.c + self.half,
        }
    }
}
