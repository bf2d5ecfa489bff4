//! The images a caller may ask for: Web Mercator tiles and rectangles, as pixel grids
//! ([`PixelGrid`], whose geometry the scan layer owns), within the size and zoom limits.

use super::RenderError;
use crate::geo::{mercator_lat, Aabb};
use crate::scan::PixelGrid;

/// Largest tile or image side accepted, in pixels: a 4096² image is 64 MiB of RGBA plus as much
/// scratch, already a lot for a page's wasm memory (tiles are 256–768 px).
pub const MAX_SIZE: usize = 4096;
/// Deepest zoom level accepted.
pub const MAX_ZOOM: u32 = 30;

pub(super) fn check_size(w: usize, h: usize) -> Result<(), RenderError> {
    if w == 0 || h == 0 || w > MAX_SIZE || h > MAX_SIZE {
        return Err(RenderError::Size {
            width: w,
            height: h,
        });
    }
    Ok(())
}

// The grids of requests, checked against the limits above.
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
}
