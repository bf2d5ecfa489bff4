//! Pixel geometry: where the centre of every pixel is, in input coordinates.
//!
//! Columns are evenly spaced in x (longitude is linear in Web Mercator x); rows carry their own
//! y (latitude is not linear in Mercator y), listed from the top (north) down. Images of tiles
//! and areas are made by the renderer (`raster`); the planner lays its cells out as one too.

use crate::geo::Aabb;

/// The pixel centres of an image.
#[derive(Clone, Debug, PartialEq)]
pub struct PixelGrid {
    pub width: usize,
    /// x of the centre of column 0, and the step between columns (> 0).
    pub x0: f64,
    pub dx: f64,
    /// y of the centre of each row, from the top; strictly decreasing.
    pub rows: Vec<f64>,
}

impl PixelGrid {
    pub fn height(&self) -> usize {
        self.rows.len()
    }

    /// x of the centre of column `i`.
    #[inline]
    pub fn x(&self, i: usize) -> f64 {
        self.x0 + i as f64 * self.dx
    }

    /// The box of all pixel centres.
    pub fn centres(&self) -> Aabb {
        let top = self.rows.first().copied().unwrap_or(0.0);
        let bottom = self.rows.last().copied().unwrap_or(0.0);
        Aabb {
            min: glam::DVec2::new(self.x0, bottom),
            max: glam::DVec2::new(self.x(self.width.saturating_sub(1)), top),
        }
    }

    /// Rows whose centre y lies in `[lo, hi]`.
    pub fn rows_between(&self, lo: f64, hi: f64) -> std::ops::Range<usize> {
        let start = self.rows.partition_point(|&y| y > hi);
        let end = self.rows.partition_point(|&y| y >= lo);
        start..end.max(start)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_between_selects_by_centre() {
        let g = PixelGrid {
            width: 10,
            x0: 0.5,
            dx: 1.0,
            rows: (0..10).map(|j| 9.5 - j as f64).collect(),
        };
        assert_eq!(g.rows_between(2.0, 5.0), 5..8); // centres 4.5, 3.5, 2.5
        assert_eq!(g.rows_between(20.0, 30.0), 0..0);
        assert_eq!(
            g.centres(),
            Aabb {
                min: glam::DVec2::new(0.5, 0.5),
                max: glam::DVec2::new(9.5, 9.5)
            }
        );
    }
}
