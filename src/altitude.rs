//! Altitude bands of units and the heights they are asked at (format §7.2).
//!
//! A band has a lower and an upper limit, each in metres with its own reference: above ground
//! (AGL), above mean sea level (AMSL) or above the WGS 84 ellipsoid. A height asked is metres
//! above ground, and optionally the ground's own height above mean sea level at that place.
//! With the ground known, AMSL and WGS 84 limits compare exactly against `height + ground` (the
//! geoid's separation from the ellipsoid is not applied: WGS 84 counts as AMSL); without it, a
//! limit that is not above ground holds at every height — a zone may restrict there, so it
//! counts (conservative).

/// What a limit's metres are measured from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reference {
    /// Above ground level (AGL).
    Ground,
    /// Above mean sea level (AMSL).
    MeanSea,
    /// Above the WGS 84 ellipsoid (compared as AMSL).
    Ellipsoid,
}

impl Reference {
    /// The name zone formats use: `"AGL"`, `"AMSL"`, `"WGS84"`.
    pub fn name(self) -> &'static str {
        match self {
            Reference::Ground => "AGL",
            Reference::MeanSea => "AMSL",
            Reference::Ellipsoid => "WGS84",
        }
    }
}

/// One limit of a band: metres (±∞: open) from its reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limit {
    pub metres: f64,
    pub reference: Reference,
}

/// A unit's altitude band, `lower ≤ h ≤ upper` (closed).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Band {
    pub lower: Limit,
    pub upper: Limit,
}

/// The height a field is asked at: metres above ground, and the ground's metres above mean
/// sea level there (`None`: unknown).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Height {
    pub above_ground: f64,
    pub ground: Option<f64>,
}

impl Height {
    /// A height above ground, the ground's own height unknown.
    pub fn above_ground(metres: f64) -> Height {
        Height {
            above_ground: metres,
            ground: None,
        }
    }
}

impl Band {
    /// `[lower, upper]` metres above ground (RGeoJSON's `properties.altitude`).
    pub fn above_ground(lower: f64, upper: f64) -> Band {
        let limit = |metres| Limit {
            metres,
            reference: Reference::Ground,
        };
        Band {
            lower: limit(lower),
            upper: limit(upper),
        }
    }

    /// Whether the band holds at height `h` (see the module notes for AMSL without ground).
    pub fn contains(&self, h: Height) -> bool {
        let height = |limit: &Limit| match (limit.reference, h.ground) {
            (Reference::Ground, _) => Some(h.above_ground),
            (_, Some(g)) => Some(h.above_ground + g),
            (_, None) => None,
        };
        let lower_ok = height(&self.lower).is_none_or(|x| self.lower.metres <= x);
        let upper_ok = height(&self.upper).is_none_or(|x| x <= self.upper.metres);
        lower_ok && upper_ok
    }
}

impl Band {
    /// The part `[fa, fb]` of a stretch whose height runs linearly from `za` to `zb` metres
    /// above ground (`ground`: the ground's height, for AMSL and WGS 84 limits) where the band
    /// holds, as fractions of the stretch in `[0, 1]`; `None` where it never does. A limit whose
    /// reference needs an unknown ground holds at every height, as in [`Band::contains`].
    pub fn span(&self, za: f64, zb: f64, ground: Option<f64>) -> Option<(f64, f64)> {
        let agl = |l: &Limit, open: f64| match (l.reference, ground) {
            (Reference::Ground, _) => l.metres,
            (_, Some(g)) => l.metres - g,
            (_, None) => open,
        };
        let (lo, hi) = (
            agl(&self.lower, f64::NEG_INFINITY),
            agl(&self.upper, f64::INFINITY),
        );
        let dz = zb - za;
        let (fa, fb) = if dz == 0.0 {
            if lo <= za && za <= hi {
                (0.0, 1.0)
            } else {
                return None;
            }
        } else {
            let (u, v) = ((lo - za) / dz, (hi - za) / dz);
            (u.min(v).max(0.0), u.max(v).min(1.0))
        };
        (fa <= fb).then_some((fa, fb))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn band(lo: (f64, Reference), hi: (f64, Reference)) -> Band {
        Band {
            lower: Limit {
                metres: lo.0,
                reference: lo.1,
            },
            upper: Limit {
                metres: hi.0,
                reference: hi.1,
            },
        }
    }

    #[test]
    fn above_ground_bands_ignore_the_ground() {
        let b = Band::above_ground(50.0, 150.0);
        assert!(b.contains(Height::above_ground(50.0)));
        assert!(b.contains(Height::above_ground(150.0)));
        assert!(!b.contains(Height::above_ground(49.9)));
        let on_a_hill = Height {
            above_ground: 40.0,
            ground: Some(1000.0),
        };
        assert!(!b.contains(on_a_hill));
    }

    #[test]
    fn mean_sea_limits_need_the_ground() {
        // 0 m AGL up to 600 m AMSL.
        let b = band((0.0, Reference::Ground), (600.0, Reference::MeanSea));
        let at = |above_ground, ground| Height {
            above_ground,
            ground,
        };
        assert!(b.contains(at(100.0, Some(500.0))));
        assert!(b.contains(at(100.0, Some(500.0))));
        assert!(!b.contains(at(100.1, Some(500.0))));
        // Unknown ground: the AMSL limit holds at every height, the AGL one still applies.
        assert!(b.contains(at(5000.0, None)));
        assert!(!b.contains(at(-1.0, None)));
        let e = band(
            (300.0, Reference::Ellipsoid),
            (f64::INFINITY, Reference::Ellipsoid),
        );
        assert!(e.contains(at(1.0, None)));
        assert!(!e.contains(at(1.0, Some(200.0))));
        assert!(e.contains(at(100.0, Some(200.0))));
    }

    #[test]
    fn spans_are_where_a_linear_height_is_in_the_band() {
        let b = Band::above_ground(50.0, 150.0);
        assert_eq!(b.span(0.0, 200.0, None), Some((0.25, 0.75)));
        assert_eq!(b.span(200.0, 0.0, None), Some((0.25, 0.75)));
        assert_eq!(b.span(100.0, 100.0, None), Some((0.0, 1.0)));
        assert_eq!(b.span(160.0, 160.0, None), None);
        assert_eq!(
            b.span(150.0, 250.0, None),
            Some((0.0, 0.0)),
            "touches at the start"
        );
        assert_eq!(b.span(0.0, 40.0, None), None);
        // An AMSL upper limit: known ground moves it; unknown ground opens it.
        let m = band((50.0, Reference::Ground), (600.0, Reference::MeanSea));
        assert_eq!(m.span(0.0, 200.0, Some(500.0)), Some((0.25, 0.5)));
        assert_eq!(m.span(0.0, 200.0, None), Some((0.25, 1.0)));
    }
}
