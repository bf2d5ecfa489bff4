//! Sunrise, sunset and civil twilight at a place (format §9.5): NOAA's solar calculator
//! (Jean Meeus's low-precision formulas, as in NOAA's "General Solar Position Calculations"
//! and its sunrise/sunset spreadsheet), accurate to about a minute within ±72° of latitude.
//!
//! Sunrise and sunset are when the Sun's upper edge meets an unobstructed horizon, with the
//! standard atmospheric refraction (zenith 90.833°); civil twilight begins in the morning and
//! ends in the evening when the Sun's centre is 6° below the horizon (zenith 96°).

use crate::math::{acos, asin, cos, sin, tan};
use std::f64::consts::PI;

/// A solar event of a day (ED-318's `startEvent` / `endEvent` names in brackets).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SunEvent {
    /// Begin of morning civil twilight (`BMCT`).
    CivilDawn,
    /// Sunrise (`SR`).
    Sunrise,
    /// Sunset (`SS`).
    Sunset,
    /// End of evening civil twilight (`EECT`).
    CivilDusk,
}

impl SunEvent {
    /// The event of an ED-318 name: `BMCT`, `SR`, `SS`, `EECT`.
    pub fn from_name(name: &str) -> Option<SunEvent> {
        match name {
            "BMCT" => Some(SunEvent::CivilDawn),
            "SR" => Some(SunEvent::Sunrise),
            "SS" => Some(SunEvent::Sunset),
            "EECT" => Some(SunEvent::CivilDusk),
            _ => None,
        }
    }

    /// The Sun's zenith angle at the event, degrees.
    fn zenith(self) -> f64 {
        match self {
            SunEvent::Sunrise | SunEvent::Sunset => 90.833,
            SunEvent::CivilDawn | SunEvent::CivilDusk => 96.0,
        }
    }

    /// Before solar noon (dawn, sunrise) or after (sunset, dusk).
    fn morning(self) -> bool {
        matches!(self, SunEvent::CivilDawn | SunEvent::Sunrise)
    }
}

fn rad(deg: f64) -> f64 {
    deg * PI / 180.0
}

fn deg(rad: f64) -> f64 {
    rad * 180.0 / PI
}

/// The Sun's declination (radians) and the equation of time (minutes) at `t` seconds since
/// the epoch.
fn declination_and_equation_of_time(t: f64) -> (f64, f64) {
    let jd = t / 86_400.0 + 2_440_587.5;
    let c = (jd - 2_451_545.0) / 36_525.0; // Julian centuries since J2000.0
    let l0 = (280.466_46 + c * (36_000.769_83 + c * 0.000_303_2)).rem_euclid(360.0);
    let m = 357.529_11 + c * (35_999.050_29 - 0.000_153_7 * c);
    let e = 0.016_708_634 - c * (0.000_042_037 + 0.000_000_126_7 * c);
    let centre = sin(rad(m)) * (1.914_602 - c * (0.004_817 + 0.000_014 * c))
        + sin(rad(2.0 * m)) * (0.019_993 - 0.000_101 * c)
        + sin(rad(3.0 * m)) * 0.000_289;
    let omega = 125.04 - 1_934.136 * c;
    let lambda = l0 + centre - 0.005_69 - 0.004_78 * sin(rad(omega));
    let eps0 =
        23.0 + (26.0 + (21.448 - c * (46.815 + c * (0.000_59 - c * 0.001_813))) / 60.0) / 60.0;
    let eps = rad(eps0 + 0.002_56 * cos(rad(omega)));
    let decl = asin(sin(eps) * sin(rad(lambda)));
    let y = tan(eps / 2.0).powi(2);
    let (l0, m) = (rad(l0), rad(m));
    let eot = y * sin(2.0 * l0) - 2.0 * e * sin(m) + 4.0 * e * y * sin(m) * cos(2.0 * l0)
        - 0.5 * y * y * sin(4.0 * l0)
        - 1.25 * e * e * sin(2.0 * m);
    (decl, 4.0 * deg(eot))
}

/// The event's instant (seconds since the epoch) on the day whose local solar noon falls on
/// civil day `day` (days since 1970-01-01) at longitude `lon`, latitude `lat` (degrees, east
/// and north positive); `None` when the Sun does not reach the event's zenith that day (polar
/// day or night).
pub fn sun_event(day: i64, lon: f64, lat: f64, event: SunEvent) -> Option<f64> {
    let midnight = day as f64 * 86_400.0;
    // Start from local solar noon, then evaluate the Sun at the event itself twice.
    let mut t = midnight + (720.0 - 4.0 * lon) * 60.0;
    for _ in 0..3 {
        let (decl, eot) = declination_and_equation_of_time(t);
        let phi = rad(lat);
        let cos_ha = cos(rad(event.zenith())) / (cos(phi) * cos(decl)) - tan(phi) * tan(decl);
        if !(-1.0..=1.0).contains(&cos_ha) {
            return None;
        }
        let ha = deg(acos(cos_ha));
        let noon = 720.0 - 4.0 * lon - eot; // minutes after UTC midnight
        let minutes = if event.morning() {
            noon - 4.0 * ha
        } else {
            noon + 4.0 * ha
        };
        t = midnight + minutes * 60.0;
    }
    Some(t)
}

#[cfg(test)]
mod tests {
    use super::super::civil::days_from_civil;
    use super::*;

    #[test]
    fn polar_night_and_day_have_no_sunrise() {
        let day = days_from_civil(2025, 12, 21);
        assert_eq!(sun_event(day, 15.6, 78.2, SunEvent::Sunrise), None); // Longyearbyen
        let day = days_from_civil(2025, 6, 21);
        assert_eq!(sun_event(day, 15.6, 78.2, SunEvent::Sunset), None);
        assert!(sun_event(day, 2.35, 48.85, SunEvent::Sunset).is_some()); // Paris
    }

    #[test]
    fn names_are_ed318s() {
        assert_eq!(SunEvent::from_name("SR"), Some(SunEvent::Sunrise));
        assert_eq!(SunEvent::from_name("EECT"), Some(SunEvent::CivilDusk));
        assert_eq!(SunEvent::from_name("sunrise"), None);
    }
}
