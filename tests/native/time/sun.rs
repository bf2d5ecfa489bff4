//! Sunrise, sunset and civil twilight against published almanac times (format §9.5).

use super::almanac::{errors_minutes, ALMANAC};

/// Within a minute of the almanac, beyond its own rounding to the minute (±0.5 min).
#[test]
fn within_a_minute_of_the_almanac() {
    for (entry, error) in ALMANAC.iter().zip(errors_minutes()) {
        assert!(
            error.abs() <= 1.5,
            "{} {} {:?}: {error:.2} min off the almanac",
            entry.0,
            entry.3,
            entry.4
        );
    }
}
