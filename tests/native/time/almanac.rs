//! Published sunrise, sunset and civil-twilight times, and the error of `sun_event` against
//! them (shared by the native tests and `benches/zones.rs`).
//!
//! Sources: the U.S. Naval Observatory's "Complete Sun and Moon Data for One Day" for
//! Washington, DC (W 77.0°, N 38.9°) and Cape May, NJ (W 74.9°, N 38.9°) on 20 March 2002,
//! Eastern Standard Time, as quoted by Steve Kluge, "Resources for GeoScience Education"
//! (stevekluge.com/astronomy/equinoxsunrise.html); Washington, DC on 13 January and 12 February
//! 2025, EST, as published by Skyline News (skylinenews.world, "the daily periods of sunlight
//! continue to lengthen"; its "twilight" there is not civil twilight, so only its sunrise and
//! sunset are used).

use rgeofield::time::parse_rfc3339;
use rgeofield::time::sun::{sun_event, SunEvent};

/// One published time: place, longitude, latitude, local date, the event, local clock time
/// (hours, minutes), UTC offset (hours).
pub type Entry = (
    &'static str,
    f64,
    f64,
    &'static str,
    SunEvent,
    (u32, u32),
    f64,
);

use SunEvent::{CivilDawn, CivilDusk, Sunrise, Sunset};

pub const ALMANAC: &[Entry] = &[
    (
        "Washington",
        -77.0,
        38.9,
        "2002-03-20",
        CivilDawn,
        (5, 45),
        -5.0,
    ),
    (
        "Washington",
        -77.0,
        38.9,
        "2002-03-20",
        Sunrise,
        (6, 12),
        -5.0,
    ),
    (
        "Washington",
        -77.0,
        38.9,
        "2002-03-20",
        Sunset,
        (18, 21),
        -5.0,
    ),
    (
        "Washington",
        -77.0,
        38.9,
        "2002-03-20",
        CivilDusk,
        (18, 47),
        -5.0,
    ),
    (
        "Cape May",
        -74.9,
        38.9,
        "2002-03-20",
        CivilDawn,
        (5, 37),
        -5.0,
    ),
    ("Cape May", -74.9, 38.9, "2002-03-20", Sunrise, (6, 4), -5.0),
    (
        "Cape May",
        -74.9,
        38.9,
        "2002-03-20",
        Sunset,
        (18, 12),
        -5.0,
    ),
    (
        "Cape May",
        -74.9,
        38.9,
        "2002-03-20",
        CivilDusk,
        (18, 39),
        -5.0,
    ),
    (
        "Washington",
        -77.0365,
        38.8951,
        "2025-01-13",
        Sunrise,
        (7, 26),
        -5.0,
    ),
    (
        "Washington",
        -77.0365,
        38.8951,
        "2025-01-13",
        Sunset,
        (17, 8),
        -5.0,
    ),
    (
        "Washington",
        -77.0365,
        38.8951,
        "2025-02-12",
        Sunrise,
        (7, 3),
        -5.0,
    ),
    (
        "Washington",
        -77.0365,
        38.8951,
        "2025-02-12",
        Sunset,
        (17, 43),
        -5.0,
    ),
];

/// For each entry, `computed − published` in minutes (NaN when no event was computed).
pub fn errors_minutes() -> Vec<f64> {
    ALMANAC
        .iter()
        .map(|&(_, lon, lat, date, event, (h, m), offset)| {
            let midnight = parse_rfc3339(&format!("{date}T00:00:00Z")).unwrap_or(f64::NAN);
            let day = (midnight / 86_400.0).round() as i64;
            let published = midnight + f64::from(h * 3600 + m * 60) - offset * 3600.0;
            let computed = sun_event(day, lon, lat, event).unwrap_or(f64::NAN);
            (computed - published) / 60.0
        })
        .collect()
}
