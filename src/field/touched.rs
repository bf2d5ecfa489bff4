//! Where the field changes between two instants: the units that switch on or off (their time
//! window, track window or expiry, format §7 and §8), as boxes, and the tiles boxes meet.

use super::{Field, Touched, NEAR_Q};
use crate::geo::Aabb;
use glam::DVec2;

/// [`Field::switched_between`] answers "everything" past this many boxes.
pub const MAX_SWITCHED_BOXES: usize = 256;

/// [`touched_tiles`] lists at most this many tiles (more: it answers "every tile").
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
/// ([`Touched::tiles`]: positions beyond the world clamp to its edge tiles). `None` when they
/// meet more than [`MAX_TOUCHED_TILES`] tiles: treat every tile as touched then.
pub fn touched_tiles(bounds: &[[f64; 4]], z: u32) -> Option<Vec<u32>> {
    let touched = Touched {
        boxes: bounds
            .iter()
            .map(|&[w, s, e, n]| Aabb {
                min: DVec2::new(w, s),
                max: DVec2::new(e, n),
            })
            .collect(),
    };
    let tiles = touched.tiles(z, MAX_TOUCHED_TILES + 1);
    if tiles.len() > MAX_TOUCHED_TILES {
        return None;
    }
    Some(tiles.into_iter().flat_map(|(x, y)| [x, y]).collect())
}

impl Field {
    /// The first and the last instant (seconds since the epoch) at which a loaded unit's time
    /// window (or zone period) begins or ends: the span in which the loaded data changes with time (outside it,
    /// only weekly schedules still switch units on and off). Temporary units (tracks, expiries)
    /// come and go with their agents and are left out. `None` when no loaded unit has a bounded
    /// window.
    pub fn time_span(&self) -> Option<(f64, f64)> {
        let mut span: Option<(f64, f64)> = None;
        for activity in self.loaded_units().iter().filter_map(|u| u.time.as_ref()) {
            for t in activity.bounds().into_iter().filter(|t| t.is_finite()) {
                span = Some(span.map_or((t, t), |(lo, hi)| (lo.min(t), hi.max(t))));
            }
        }
        span
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn touched_tiles_flattens_the_tiles_of_the_boxes() {
        let boxes = [[-0.11, 0.09, -0.09, 0.11], [0.09, -0.11, 0.11, -0.09]];
        assert_eq!(touched_tiles(&boxes, 1), Some(vec![0, 0, 1, 1]));
        assert_eq!(touched_tiles(&boxes, 10), Some(vec![511, 511, 512, 512]));
        assert_eq!(touched_tiles(&boxes, 99), touched_tiles(&boxes, 30));
        // 64 × 64 tiles at z6 is exactly the cap; at z7 the world is past it.
        let world = [[-180.0, -85.0, 180.0, 85.0]];
        assert_eq!(
            touched_tiles(&world, 6).map(|t| t.len()),
            Some(2 * MAX_TOUCHED_TILES)
        );
        assert_eq!(touched_tiles(&world, 7), None);
        assert!(touched_tiles(&[[f64::NAN, 0.0, f64::INFINITY, 1.0]], 3)
            .is_some_and(|t| t.len() <= 2 * 64));
    }
}
