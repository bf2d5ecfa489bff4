//! The repulsion matrix A of a unit and the quadratic form `q(g) = gᵀ A⁻¹ g`.

use glam::{DMat2, DVec2};

pub use crate::math::num;

/// A validated repulsion matrix: symmetric positive definite, stored with its inverse.
///
/// Units: m² in `lonlat` mode, plane units² in `planar` mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Metric {
    /// A⁻¹ coefficients: `q = m00·x² + 2·m01·x·y + m11·y²`.
    pub m00: f64,
    pub m01: f64,
    pub m11: f64,
    /// `(√A11, √A22)`: the half-extents of `{g : q(g) ≤ 1}` along x and y.
    pub half: DVec2,
    /// `m01/m00` and `m11 − m01²/m00` (= 1/A11): along a line of constant y the vertex of `q`
    /// in x is at `−k1·y` and its minimum is `dmin·y²` (the renderer's row constants).
    pub k1: f64,
    pub dmin: f64,
}

impl Metric {
    /// Validates `A = [[a11, a12], [a21, a22]]` (row-major) as format §3 states: every entry
    /// finite, symmetric to within 1e-9 of its largest entry, positive definite.
    pub fn new(a: [[f64; 2]; 2]) -> Result<Metric, String> {
        let [[a11, a12], [a21, a22]] = a;
        if ![a11, a12, a21, a22].iter().all(|v| v.is_finite()) {
            return Err("repulsion entries must be finite numbers".into());
        }
        let scale = a11.abs().max(a12.abs()).max(a21.abs()).max(a22.abs());
        if (a12 - a21).abs() > 1e-9 * scale {
            return Err(format!(
                "repulsion must be symmetric, but a12 = {} and a21 = {}",
                num(a12),
                num(a21)
            ));
        }
        let b = 0.5 * (a12 + a21);
        let det = a11 * a22 - b * b;
        // Judged on A / max|aij| so that the test does not depend on units (or underflow).
        let (n11, n22, nb) = (a11 / scale, a22 / scale, b / scale);
        let ndet = n11 * n22 - nb * nb;
        // The matrix as the messages show it: written out only for a message (a load reads one
        // repulsion per feature, nearly all of them valid).
        let shown = || {
            format!(
                "[[{}, {}], [{}, {}]]",
                num(a11),
                num(a12),
                num(a21),
                num(a22)
            )
        };
        if scale == 0.0 || ndet.abs() <= 1e-12 {
            return Err(format!(
                "repulsion {} is singular (determinant {})",
                shown(),
                num(det)
            ));
        }
        if a11 <= 0.0 || ndet < 0.0 {
            return Err(format!(
                "repulsion {} is not positive definite (it needs a11 > 0 and a determinant > 0, found {})",
                shown(),
                num(det)
            ));
        }
        if !(det.is_normal() && (a22 / det).is_finite() && (a11 / det).is_finite()) {
            return Err(format!(
                "repulsion {} is too small or too large to invert in double precision",
                shown()
            ));
        }
        let (m00, m01, m11) = (a22 / det, -b / det, a11 / det);
        Ok(Metric {
            m00,
            m01,
            m11,
            half: DVec2::new(a11.sqrt(), a22.sqrt()),
            k1: m01 / m00,
            dmin: m11 - m01 * m01 / m00,
        })
    }

    /// `A = s²·I`: an isotropic kernel of length `s`.
    pub fn isotropic(s: f64) -> Result<Metric, String> {
        Metric::new([[s * s, 0.0], [0.0, s * s]])
    }

    /// `gᵀ A⁻¹ g`, never negative and never NaN (+∞ where the terms overflow).
    #[inline]
    pub fn q(&self, g: DVec2) -> f64 {
        let q = self.m00 * g.x * g.x + 2.0 * self.m01 * g.x * g.y + self.m11 * g.y * g.y;
        if q >= 0.0 {
            q
        } else if q.is_nan() {
            f64::INFINITY
        } else {
            0.0
        }
    }

    /// `A⁻¹ g`.
    #[inline]
    pub fn apply(&self, g: DVec2) -> DVec2 {
        DVec2::new(
            self.m00 * g.x + self.m01 * g.y,
            self.m01 * g.x + self.m11 * g.y,
        )
    }

    /// A⁻¹ as a matrix.
    pub fn inverse(&self) -> DMat2 {
        DMat2::from_cols(
            DVec2::new(self.m00, self.m01),
            DVec2::new(self.m01, self.m11),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_of_anisotropic() {
        let m = Metric::new([[4.0, 1.0], [1.0, 3.0]]).unwrap();
        let a = DMat2::from_cols(DVec2::new(4.0, 1.0), DVec2::new(1.0, 3.0));
        let id = a * m.inverse();
        assert!((id.x_axis - DVec2::X).length() < 1e-12);
        assert!((id.y_axis - DVec2::Y).length() < 1e-12);
        assert_eq!(m.half, DVec2::new(2.0, 3f64.sqrt()));
    }

    #[test]
    fn rejects_bad_matrices() {
        assert!(Metric::new([[1.0, 2.0], [2.0, 4.0]])
            .unwrap_err()
            .contains("singular"));
        assert!(Metric::new([[1.0, 0.5], [0.4, 1.0]])
            .unwrap_err()
            .contains("symmetric"));
        assert!(Metric::new([[1.0, 2.0], [2.0, 1.0]])
            .unwrap_err()
            .contains("positive definite"));
        assert!(Metric::new([[-1.0, 0.0], [0.0, -1.0]])
            .unwrap_err()
            .contains("positive definite"));
        assert!(Metric::new([[f64::NAN, 0.0], [0.0, 1.0]])
            .unwrap_err()
            .contains("finite"));
        assert!(Metric::new([[0.0, 0.0], [0.0, 0.0]])
            .unwrap_err()
            .contains("singular"));
    }
}
