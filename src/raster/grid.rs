//! Pixel geometry: where the centre of every pixel is, in input coordinates.
//!
//! Columns are evenly spaced in x (longitude is linear in Web Mercator x); rows carry their own
//! y (latitude is not linear in Mercator y), listed from the top (north) down.

use super::RenderError;
use crate::geo::Aabb;
use crate::math;
use std::f64::consts::PI;

/// Largest tile or image side accepted, in pixels: a 4096² image is 64 MiB of RGBA plus as much
/// scratch, already a lot for a page's wasm memory (tiles are 256–768 px).
pub const MAX_SIZE: usize = 4096;
/// Deepest zoom level accepted.
pub const MAX_ZOOM: u32 = 30;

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

pub(super) fn check_size(w: usize, h: usize) -> Result<(), RenderError> {
    if w == 0 || h == 0 || w > MAX_SIZE || h > MAX_SIZE {
        return Err(RenderError::Size {
            width: w,
            height: h,
        });
    }
    Ok(())
}

/// Latitude (degrees) of Web Mercator y ∈ [0, 1] (0 at the top).
pub fn mercator_lat(v: f64) -> f64 {
    math::atan(math::sinh(PI * (1.0 - 2.0 * v))).to_degrees()
}

/// Web Mercator y ∈ [0, 1] of a latitude in degrees.
pub fn mercator_y(lat: f64) -> f64 {
    let s = math::sin(lat.to_radians());
    0.5 - math::ln((1.0 + s) / (1.0 - s)) / (4.0 * PI)
}

impl PixelGrid {
    /// Tile `z/x/y` (Leaflet's and OSM's numbering, y down) of `size × size` pixels, in
    /// longitude/latitude.
    pub fn tile(z: u32, x: u32, y: u32, size: usize) -> Result<PixelGrid, RenderError> {
        check_size(size, size)?;
        if z > MAX_ZOOM {
            return Err(RenderError::Zoom(z));
        }
        let n = 1u64 << z;
        if u64::from(x) >= n || u64::from(y) >= n {
            return Err(RenderError::NoSuchTile { z, x, y });
        }
        let world = (n as f64) * size as f64;
        let dx = 360.0 / world;
        let rows = (0..size)
            .map(|j| mercator_lat((f64::from(y) * size as f64 + j as f64 + 0.5) / world))
            .collect();
        Ok(PixelGrid {
            width: size,
            x0: -180.0 + (f64::from(x) * size as f64 + 0.5) * dx,
            dx,
            rows,
        })
    }

    /// The rectangle `bounds` as a `width × height` image, north (max y) up, each pixel an
    /// equal share of the rectangle.
    pub fn area(bounds: Aabb, width: usize, height: usize) -> Result<PixelGrid, RenderError> {
        check_size(width, height)?;
        let s = bounds.size();
        if !(s.x > 0.0 && s.y > 0.0 && s.x.is_finite() && s.y.is_finite()) {
            return Err(RenderError::Area(bounds));
        }
        let dx = s.x / width as f64;
        let dy = s.y / height as f64;
        Ok(PixelGrid {
            width,
            x0: bounds.min.x + 0.5 * dx,
            dx,
            rows: (0..height)
                .map(|j| bounds.max.y - (j as f64 + 0.5) * dy)
                .collect(),
        })
    }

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
    fn z0_tile_spans_the_world() {
        let g = PixelGrid::tile(0, 0, 0, 256).unwrap();
        assert!((g.x0 - (-180.0 + 360.0 / 512.0)).abs() < 1e-12);
        assert!((g.rows[128] - mercator_lat(128.5 / 256.0)).abs() < 1e-12);
        // The top row's centre is half a pixel below the edge of the world (85.0511°).
        assert!(g.rows[0] < 85.0511 && g.rows[0] > 84.99, "{}", g.rows[0]);
    }

    #[test]
    fn mercator_round_trip() {
        for lat in [-85.0, -40.0, 0.0, 12.5, 40.4, 85.0] {
            assert!((mercator_lat(mercator_y(lat)) - lat).abs() < 1e-9);
        }
    }

    #[test]
    fn rejects_bad_tiles() {
        assert!(PixelGrid::tile(2, 4, 0, 256)
            .unwrap_err()
            .to_string()
            .contains("does not exist"));
        assert!(PixelGrid::tile(31, 0, 0, 256).is_err());
        assert!(PixelGrid::tile(1, 0, 0, 0).is_err());
        assert!(PixelGrid::tile(1, 0, 0, MAX_SIZE + 1)
            .unwrap_err()
            .to_string()
            .contains("outside"));
    }

    #[test]
    fn rows_between_selects_by_centre() {
        let g = PixelGrid::area(
            Aabb {
                min: glam::DVec2::ZERO,
                max: glam::DVec2::splat(10.0),
            },
            10,
            10,
        )
        .unwrap();
        assert_eq!(g.rows_between(2.0, 5.0), 5..8); // centres 4.5, 3.5, 2.5
        assert_eq!(g.rows_between(20.0, 30.0), 0..0);
    }
}
