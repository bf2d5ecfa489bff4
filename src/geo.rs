//! Coordinate modes and local frames.
//!
//! In [`CoordMode::LonLat`] every unit part is evaluated in a local east–north frame at the centre
//! of its bounding box: `Δe = R·cos φr·(λ − λr)·π/180`, `Δn = R·(φ − φr)·π/180` (metres), with
//! R = [`EARTH_RADIUS`]. In [`CoordMode::Planar`] positions are used as they are.
//!
//! Web Mercator (tiles of `lonlat` fields) maps a latitude to `y ∈ [0, 1]`, 0 at the top.

use crate::math;
use glam::DVec2;
use std::f64::consts::PI;

/// Sphere radius of the local frames and of Web Mercator, in metres (WGS 84 semi-major axis).
pub const EARTH_RADIUS: f64 = 6_378_137.0;
/// Largest accepted |latitude| in degrees (Web Mercator's useful range).
pub const MAX_LATITUDE: f64 = 85.06;
/// Largest magnitude of a plane coordinate (`planar` mode): distances and their squares stay
/// far from overflow (the squares of differences below 4·10²⁴).
pub const MAX_PLANAR: f64 = 1e12;
/// Metres per degree of latitude (and of longitude at the equator) on the sphere.
pub const METRES_PER_DEGREE: f64 = EARTH_RADIUS * std::f64::consts::PI / 180.0;

/// How positions and matrices are read.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CoordMode {
    /// `[longitude, latitude]` in degrees; repulsion in m², shape in m.
    #[default]
    LonLat,
    /// Plane coordinates; repulsion and shape in the same units.
    Planar,
}

impl CoordMode {
    /// Parses `"lonlat"` or `"planar"` (as `FromStr` does, in `rgeojson/options.rs`).
    pub fn parse(name: &str) -> Option<CoordMode> {
        name.parse().ok()
    }

    /// Metres (or plane units) per input unit along x and y at position `p`.
    pub fn units_per_input(self, p: DVec2) -> DVec2 {
        match self {
            CoordMode::LonLat => DVec2::new(
                METRES_PER_DEGREE * math::cos(p.y.to_radians()),
                METRES_PER_DEGREE,
            ),
            CoordMode::Planar => DVec2::ONE,
        }
    }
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

/// The Web Mercator tile `(x, y)` at zoom `z` (0–30; Leaflet's and OSM's numbering, y down)
/// holding `[longitude, latitude]` `p`, clamped to the world's tiles.
pub fn mercator_tile(p: DVec2, z: u32) -> (u32, u32) {
    let n = 1u32 << z.min(30);
    let x = (p.x + 180.0) / 360.0 * f64::from(n);
    let y = mercator_y(p.y) * f64::from(n);
    let c = |v: f64| (v.floor().max(0.0) as u32).min(n - 1);
    (c(x), c(y))
}

/// An axis-aligned box `[min, max]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    pub min: DVec2,
    pub max: DVec2,
}

impl Aabb {
    /// The box of one point.
    pub fn point(p: DVec2) -> Aabb {
        Aabb { min: p, max: p }
    }

    /// The smallest box holding every point (`None` when there is none).
    pub fn of_points(points: impl IntoIterator<Item = DVec2>) -> Option<Aabb> {
        let mut it = points.into_iter();
        let first = it.next()?;
        Some(it.fold(Aabb::point(first), |b, p| b.union(Aabb::point(p))))
    }

    pub fn union(self, o: Aabb) -> Aabb {
        Aabb {
            min: self.min.min(o.min),
            max: self.max.max(o.max),
        }
    }

    pub fn centre(self) -> DVec2 {
        (self.min + self.max) * 0.5
    }

    pub fn size(self) -> DVec2 {
        self.max - self.min
    }

    /// The box grown by `d` on each side along each axis.
    pub fn grow(self, d: DVec2) -> Aabb {
        Aabb {
            min: self.min - d,
            max: self.max + d,
        }
    }

    #[inline]
    pub fn contains(self, p: DVec2) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }

    pub fn intersects(self, o: Aabb) -> bool {
        self.min.x <= o.max.x
            && o.min.x <= self.max.x
            && self.min.y <= o.max.y
            && o.min.y <= self.max.y
    }

    /// Whether the closed box meets the segment `a + t·d`, `t ∈ [0, 1]` (slab clipping).
    pub fn meets_segment(self, a: DVec2, d: DVec2) -> bool {
        self.segment_span(a, d).is_some()
    }

    /// The `t ∈ [0, 1]` from where the segment `a + t·d` enters the closed box to where it
    /// leaves it (slab clipping); `None` when it misses the box.
    pub fn segment_span(self, a: DVec2, d: DVec2) -> Option<(f64, f64)> {
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for (p, dp, lo, hi) in [
            (a.x, d.x, self.min.x, self.max.x),
            (a.y, d.y, self.min.y, self.max.y),
        ] {
            if dp == 0.0 {
                if p < lo || p > hi {
                    return None;
                }
            } else {
                let (u, v) = ((lo - p) / dp, (hi - p) / dp);
                t0 = t0.max(u.min(v));
                t1 = t1.min(u.max(v));
            }
        }
        (t0 <= t1).then_some((t0, t1))
    }
}

/// The affine map from input coordinates to a part's local frame:
/// `local = (p − origin) ⊙ scale`, with `scale > 0` on both axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    pub origin: DVec2,
    pub scale: DVec2,
}

impl Frame {
    /// The frame of a part whose bounding box (in input coordinates) has centre `centre`.
    pub fn at(mode: CoordMode, centre: DVec2) -> Frame {
        Frame {
            origin: centre,
            scale: mode.units_per_input(centre),
        }
    }

    #[inline]
    pub fn to_local(&self, p: DVec2) -> DVec2 {
        (p - self.origin) * self.scale
    }

    #[inline]
    pub fn to_input(&self, l: DVec2) -> DVec2 {
        l / self.scale + self.origin
    }

    /// A local box mapped to input coordinates (exact: the map is axis-aligned and increasing).
    pub fn box_to_input(&self, b: Aabb) -> Aabb {
        Aabb {
            min: self.to_input(b.min),
            max: self.to_input(b.max),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lonlat_frame_metres() {
        let f = Frame::at(CoordMode::LonLat, DVec2::new(-86.9, 40.0));
        let l = f.to_local(DVec2::new(-86.9, 41.0));
        assert!((l.y - METRES_PER_DEGREE).abs() < 1e-6);
        let e = f.to_local(DVec2::new(-85.9, 40.0));
        assert!((e.x - METRES_PER_DEGREE * 40f64.to_radians().cos()).abs() < 1e-6);
        let back = f.to_input(e);
        assert!((back - DVec2::new(-85.9, 40.0)).length() < 1e-12);
    }

    #[test]
    fn mercator_round_trip() {
        for lat in [-85.0, -40.0, 0.0, 12.5, 40.4, 85.0] {
            assert!((mercator_lat(mercator_y(lat)) - lat).abs() < 1e-9);
        }
        assert_eq!(mercator_tile(DVec2::new(0.1, -0.1), 1), (1, 1));
        assert_eq!(mercator_tile(DVec2::new(180.0, 89.0), 2), (3, 0), "clamped");
    }

    #[test]
    fn planar_frame_is_a_shift() {
        let f = Frame::at(CoordMode::Planar, DVec2::new(3.0, 4.0));
        assert_eq!(f.to_local(DVec2::new(5.0, 5.0)), DVec2::new(2.0, 1.0));
    }
}
