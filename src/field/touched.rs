//! Where the field changes between two instants: the units that switch on or off (their time
//! window, track window or expiry, format §7 and §8), as boxes, and the tiles boxes meet.

use super::{Field, Touched, NEAR_Q};
use crate::geo::Aabb;
use glam::DVec2;

/// [`Field::switched_between`] answers "everything" past this many boxes.
pub const MAX_SWITCHED_BOXES: usize = 256;

/// [`touched_tiles`] returns at most this many tiles (the first rows first).
pub const MAX_TOUCHED_TILES: usize = 4096;

impl Field {
    /// The boxes (σ ≥ e⁻⁸ extents, as [`Field::upsert`] reports them) of every unit, loaded or
    /// temporary, whose activity at `t0` differs from its activity at `t1` (seconds since the
    /// epoch; altitude bands are not considered). `None` when there would be more than `max`
    /// boxes: treat the whole field as changed.
    pub fn switched_between(&self, t0: f64, t1: f64, max: usize) -> Option<Touched> {
        let mut touched = Touched::default();
        for (u, info) in self.units.iter().enumerate() {
            if info.active(Some(t0), None) == info.active(Some(t1), None) {
                continue;
            }
            for p in self.unit_parts(u) {
                if touched.boxes.len() == max {
                    return None;
                }
                touched.boxes.push(p.reach(NEAR_Q));
            }
        }
        Some(touched)
    }
}

/// The Web Mercator tiles at zoom `z` (deeper than 30 reads as 30) that the lon/lat boxes
/// `[west, south, east, north]` meet, as `[x0, y0, x1, y1, …]`, each once, in row order
/// ([`Touched::tiles`]: positions beyond the world clamp to its edge tiles). Past
/// [`MAX_TOUCHED_TILES`] tiles only the first that many are returned, so a result of exactly
/// that many tiles may be incomplete: re-draw everything then.
pub fn touched_tiles(bounds: &[[f64; 4]], z: u32) -> Vec<u32> {
    let touched = Touched {
        boxes: bounds
            .iter()
            .map(|&[w, s, e, n]| Aabb {
                min: DVec2::new(w, s),
                max: DVec2::new(e, n),
            })
            .collect(),
    };
    touched
        .tiles(z, MAX_TOUCHED_TILES)
        .into_iter()
        .flat_map(|(x, y)| [x, y])
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn touched_tiles_flattens_the_tiles_of_the_boxes() {
        let boxes = [[-0.11, 0.09, -0.09, 0.11], [0.09, -0.11, 0.11, -0.09]];
        assert_eq!(touched_tiles(&boxes, 1), vec![0, 0, 1, 1]);
        assert_eq!(touched_tiles(&boxes, 10), vec![511, 511, 512, 512]);
        assert_eq!(touched_tiles(&boxes, 99), touched_tiles(&boxes, 30));
        let world = [[-180.0, -85.0, 180.0, 85.0]];
        assert_eq!(touched_tiles(&world, 20).len(), 2 * MAX_TOUCHED_TILES);
        assert!(touched_tiles(&[[f64::NAN, 0.0, f64::INFINITY, 1.0]], 3).len() <= 2 * 64);
    }
}
