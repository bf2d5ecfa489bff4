//! `time.weekly.timeZone`: the IANA name of the zone a weekly schedule's local time is in, beside
//! `utcOffset` (one or the other; format §7.1). Only the name is read here: the zone's offsets
//! come later, from the JavaScript side (`crate::time::ZoneTable`).

use super::found;
use crate::error::Issue;
use crate::field::UnitInfo;
use crate::time::{Zone, ZoneTable};
use serde_json::{Map, Value};

/// The longest name accepted (IANA names are at most about 30 characters).
const MAX_NAME: usize = 64;

/// The zone of `weekly` (its members `map`), if it names one; an issue when it is not a name,
/// or when `utcOffset` is given too.
pub(super) fn parse_zone(map: &Map<String, Value>) -> Result<Option<Zone>, (String, String)> {
    let path = "time.weekly.timeZone";
    let Some(v) = map.get("timeZone") else {
        return Ok(None);
    };
    if map.contains_key("utcOffset") {
        return Err((
            path.to_owned(),
            "give \"utcOffset\" (a fixed offset) or \"timeZone\" (a zone whose offsets follow its \
             daylight-saving changes), not both"
                .to_owned(),
        ));
    }
    match v {
        Value::String(name) if is_zone_name(name) => Ok(Some(Zone::named(name))),
        other => Err((
            path.to_owned(),
            format!(
                "expected an IANA time-zone name such as \"Europe/Zurich\" or \
                 \"America/Indiana/Indianapolis\", found {}",
                found(other)
            ),
        )),
    }
}

/// One warning per zone the loaded `units` name and `tables` (the load's) leave without a table,
/// at the first feature naming it: its schedules count as active until the field gets one.
pub(crate) fn missing_tables(units: &[UnitInfo], tables: &[(String, ZoneTable)]) -> Vec<Issue> {
    let mut missing: Vec<(&str, &str, usize)> = Vec::new(); // zone, first path, features
    for u in units {
        let Some(zone) = u.time.as_ref().and_then(|t| t.zone()) else {
            continue;
        };
        if tables.iter().any(|(n, _)| **n == *zone.name) {
            continue;
        }
        match missing.iter_mut().find(|m| m.0 == &*zone.name) {
            Some(m) => m.2 += 1,
            None => missing.push((&zone.name, &u.path, 1)),
        }
    }
    missing
        .into_iter()
        .map(|(zone, path, n)| {
            let dot = if path.is_empty() { "" } else { "." };
            Issue::warning(
                format!("{path}{dot}properties.time.weekly.timeZone"),
                format!(
                    "no UTC offsets were given for the time zone \"{zone}\" ({n} feature(s) \
                     name it): their weekly schedules count as active at every instant until \
                     the field gets its table (field.setTimeZones, or resolveTimeZones of \
                     rgeofield/timezones, which reads it from Intl)"
                ),
            )
        })
        .collect()
}

/// Whether `name` is written as an IANA zone name: parts of ASCII letters, digits, `_`, `-`, `+`
/// and `.` (not `.` or `..` alone) joined by `/`, at most 64 characters. Whether the zone exists
/// is `Intl`'s to say.
fn is_zone_name(name: &str) -> bool {
    let part = |p: &str| {
        !p.is_empty()
            && p != "."
            && p != ".."
            && p.bytes()
                .all(|b| b.is_ascii_alphanumeric() || matches!(b, b'_' | b'-' | b'+' | b'.'))
    };
    name.len() <= MAX_NAME && name.split('/').all(part)
}

#[cfg(test)]
mod tests {
    use super::super::parse_time;
    use serde_json::json;

    #[test]
    fn a_zone_name_or_an_offset_not_both() {
        let w = parse_time(
            &json!({"weekly": {"days": "Sat", "start": "10:00", "end": "02:00",
                                              "timeZone": "America/Indiana/Indianapolis"}}),
        )
        .unwrap();
        let zone = w.zone().unwrap();
        assert_eq!(&*zone.name, "America/Indiana/Indianapolis");
        assert!(zone.table.is_none());
        for name in ["UTC", "Etc/GMT+5", "America/Port-au-Prince", "EST5EDT"] {
            let w = json!({"weekly": {"days": "Mon", "start": "10:00", "end": "12:00",
                                      "timeZone": name}});
            assert!(parse_time(&w).is_ok(), "{name}");
        }
        let issue = |w: serde_json::Value| parse_time(&json!({ "weekly": w })).unwrap_err();
        let (path, message) = issue(json!({"days": "Mon", "start": "10:00", "end": "12:00",
                                           "timeZone": "Europe/Zurich", "utcOffset": "+01:00"}));
        assert_eq!(path, "time.weekly.timeZone");
        assert!(message.contains("not both"), "{message}");
        for bad in [
            "",
            "Europe/",
            "/Zurich",
            "Europe//Zurich",
            "Europe/../Zurich",
            "Zürich",
        ] {
            let (path, message) =
                issue(json!({"days": "Mon", "start": "10:00", "end": "12:00", "timeZone": bad}));
            assert_eq!(path, "time.weekly.timeZone");
            assert!(
                message.contains("expected an IANA time-zone name"),
                "{message}"
            );
        }
        let (_, message) =
            issue(json!({"days": "Mon", "start": "10:00", "end": "12:00", "timeZone": 1}));
        assert!(message.ends_with("found 1"), "{message}");
    }
}
