//! A route's profile: Ω sampled at evenly spaced distances along it, in the field the check
//! measures it in (format §5, §7).

use super::check::{validate_positions, When};
use super::error::RouteError;
use super::segment::seg_length;
use crate::field::Field;
use crate::math;
use glam::DVec2;

/// Fewest and most samples of a profile.
pub const PROFILE_SAMPLES: std::ops::RangeInclusive<usize> = 2..=10_000;

/// Ω at `distance[i]` along a route (metres in `lonlat`, plane units in `planar`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RouteProfile {
    pub distance: Vec<f64>,
    pub value: Vec<f64>,
}

/// A number of profile samples: an integer in [`PROFILE_SAMPLES`].
pub fn profile_samples(n: f64) -> Result<usize, RouteError> {
    let (lo, hi) = (*PROFILE_SAMPLES.start(), *PROFILE_SAMPLES.end());
    if n.fract() == 0.0 && n >= lo as f64 && n <= hi as f64 {
        Ok(n as usize)
    } else {
        Err(RouteError::BadOption(format!(
            "profile must be an integer in [{lo}, {hi}], found {}",
            crate::math::num(n)
        )))
    }
}

impl Field {
    /// `n` samples of Ω evenly spaced along the polyline `positions`, from its start to its
    /// end. Distances add up segment by segment as [`Field::check_route`] measures its
    /// `length` (each segment in the east–north frame at its midpoint); a position on a segment
    /// is linear in input coordinates. The value is Ω in the field of `when` and `alt`: at one
    /// instant, the field at that instant; flown, the units active at the instant the drone
    /// is there (`departure + distance / speed`).
    pub fn route_profile(
        &self,
        positions: &[DVec2],
        n: usize,
        when: When,
        alt: Option<crate::altitude::Height>,
    ) -> Result<RouteProfile, RouteError> {
        if positions.len() < 2 {
            return Err(RouteError::TooFewPositions(positions.len()));
        }
        validate_positions(self.mode(), positions)?;
        profile_samples(n as f64)?;
        super::validate_when(when, alt)?;
        let lengths = cumulative(self, positions);
        let total = lengths.last().copied().unwrap_or(0.0);
        if let When::Flown(t) = when {
            super::flight_ends(t, total)?;
        }
        // As the check: flown through a field that changes, the units active at each instant;
        // otherwise one snapshot (none when every unit counts).
        let flown = match when {
            When::Flown(t) if self.is_time_dependent() => Some(t),
            _ => None,
        };
        let t = match when {
            When::Fixed(t) => t,
            When::Flown(_) => None,
        };
        let snapshot = (flown.is_none() && (t.is_some() || alt.is_some())).then(|| self.at(t, alt));
        let snap = snapshot.as_ref().unwrap_or(self);
        let mut near = Vec::new();
        let mut out = RouteProfile::default();
        let mut segment = 0;
        for i in 0..n {
            let d = total * i as f64 / (n - 1) as f64;
            // The segment holding `d`: the first whose end is beyond it (or the last).
            while segment + 2 < positions.len() && lengths.get(segment + 1).is_some_and(|&e| e <= d)
            {
                segment += 1;
            }
            let p = point_at(positions, &lengths, segment, d);
            let value = match flown {
                Some(timing) => {
                    let at = timing.departure + d / timing.speed;
                    self.near_segment(p, p, &mut near);
                    self.local(&near, |u| u.active(Some(at), alt)).0.value_at(p)
                }
                None => snap.value_at(p),
            };
            out.distance.push(d);
            out.value.push(value);
        }
        Ok(out)
    }
}

/// The position at distance `d` on segment `segment`, whose end is at `lengths[segment + 1]`
/// (`lengths[0]` = 0).
fn point_at(positions: &[DVec2], lengths: &[f64], segment: usize, d: f64) -> DVec2 {
    let (Some(&a), Some(&b)) = (positions.get(segment), positions.get(segment + 1)) else {
        return positions.last().copied().unwrap_or_default();
    };
    let (s0, s1) = (
        lengths.get(segment).copied().unwrap_or(0.0),
        lengths.get(segment + 1).copied().unwrap_or(0.0),
    );
    let f = if s1 > s0 {
        math::clamp((d - s0) / (s1 - s0), 0.0, 1.0)
    } else {
        0.0
    };
    match f {
        0.0 => a,
        1.0 => b,
        f => a + (b - a) * f,
    }
}

/// Running sums of the segment lengths, from 0: `[0, l0, l0 + l1, …]`.
fn cumulative(field: &Field, positions: &[DVec2]) -> Vec<f64> {
    let mut acc = 0.0;
    let mut out = vec![0.0];
    for w in positions.windows(2) {
        acc += seg_length(field, w[0], w[1]);
        out.push(acc);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::route::{CheckOptions, Timing};
    use crate::{load_str, LoadOptions};

    /// A point at x = 50 active 100 s after the epoch for 20 s, and one at x = 150 always.
    fn field() -> Field {
        let doc = r#"{"type": "FeatureCollection", "features": [
          {"type": "Feature", "properties": {"time": {"start": "1970-01-01T00:01:40Z",
                                                      "end": "1970-01-01T00:02:00Z"}},
           "geometry": {"type": "Point", "coordinates": [50, 0], "repulsion": [[25, 0], [0, 25]]}},
          {"type": "Feature", "properties": {},
           "geometry": {"type": "Point", "coordinates": [150, 3], "repulsion": [[25, 0], [0, 25]]}}
        ]}"#;
        load_str(doc, &LoadOptions::planar()).unwrap()
    }

    const ROUTE: [DVec2; 3] = [
        DVec2::new(0.0, 0.0),
        DVec2::new(100.0, 0.0),
        DVec2::new(200.0, 0.0),
    ];

    #[test]
    fn samples_are_evenly_spaced_and_measured_as_the_check() {
        let f = field();
        let p = f.route_profile(&ROUTE, 5, When::Fixed(None), None).unwrap();
        assert_eq!(p.distance, vec![0.0, 50.0, 100.0, 150.0, 200.0]);
        let length = f
            .check_route(&ROUTE, &CheckOptions::default())
            .unwrap()
            .length;
        assert_eq!(p.distance.last(), Some(&length));
        let xs = [0.0, 50.0, 100.0, 150.0, 200.0];
        let expected: Vec<f64> = xs.iter().map(|&x| f.value_at(DVec2::new(x, 0.0))).collect();
        assert_eq!(p.value, expected);
        assert_eq!(p.value[1], 1.0);
        assert!((p.value[3] - (-9f64 / 25.0).exp()).abs() < 1e-12);
    }

    #[test]
    fn at_an_instant_the_snapshot_and_flown_the_instant_there() {
        let f = field();
        let before = f
            .route_profile(&ROUTE, 5, When::Fixed(Some(0.0)), None)
            .unwrap();
        let snap = f.at(Some(0.0), None);
        let expected: Vec<f64> = [0.0, 50.0, 100.0, 150.0, 200.0]
            .iter()
            .map(|&x| snap.value_at(DVec2::new(x, 0.0)))
            .collect();
        assert_eq!(before.value, expected);
        assert!(before.value[1] < 1e-12, "inactive at t = 0");
        // At 1 m/s from t = 60 the drone is at x = 50 at t = 110: inside the window.
        let flight = |departure| {
            When::Flown(Timing {
                departure,
                speed: 1.0,
            })
        };
        let on = f.route_profile(&ROUTE, 5, flight(60.0), None).unwrap();
        assert_eq!(on.value[1], 1.0);
        assert_eq!(on.value[3], f.value_at(DVec2::new(150.0, 0.0)));
        // From t = 0 it is there at t = 50: before the window.
        let off = f.route_profile(&ROUTE, 5, flight(0.0), None).unwrap();
        assert!(off.value[1] < 1e-12);
        assert_eq!(off.value[3], on.value[3]);
    }

    #[test]
    fn sample_counts_and_routes_are_checked() {
        let f = field();
        assert_eq!(profile_samples(2.0), Ok(2));
        assert_eq!(profile_samples(10_000.0), Ok(10_000));
        for bad in [1.0, 10_001.0, 2.5, f64::NAN, f64::INFINITY] {
            let e = profile_samples(bad).unwrap_err();
            assert!(
                e.to_string()
                    .contains("profile must be an integer in [2, 10000]"),
                "{e}"
            );
        }
        let one = [DVec2::ZERO];
        assert_eq!(
            f.route_profile(&one, 3, When::Fixed(None), None),
            Err(RouteError::TooFewPositions(1))
        );
        assert!(f.route_profile(&ROUTE, 1, When::Fixed(None), None).is_err());
        // A zero-length route: every sample at its start.
        let still = [DVec2::new(50.0, 0.0), DVec2::new(50.0, 0.0)];
        let p = f.route_profile(&still, 3, When::Fixed(None), None).unwrap();
        assert_eq!(p.distance, vec![0.0; 3]);
        assert_eq!(p.value, vec![f.value_at(still[0]); 3]);
    }
}
