//! Weekly schedules in a named time zone (`timeZone`, format §7.1) across daylight-saving
//! changes, with hand-written tables of offsets (what the JavaScript side reads from `Intl`):
//! the README's stadium on both sides of the US fall-back of 1 November 2026, Zurich around
//! 29 March and 25 October 2026, and the conservative rule where no table says.

use rgeofield::time::{parse_rfc3339, ZoneTable};
use rgeofield::{load_str, DVec2, Field, LoadOptions};

const INDIANAPOLIS: &str = "America/Indiana/Indianapolis";
const ZURICH: &str = "Europe/Zurich";
const H: i32 = 3600;

fn t(s: &str) -> f64 {
    parse_rfc3339(s).unwrap()
}

/// America/Indiana/Indianapolis from 1 August 2026 to 1 February 2027: EDT (−4 h), EST (−5 h)
/// from 1 November 06:00 UTC (02:00 EDT, when the clocks go back to 01:00).
fn indianapolis() -> ZoneTable {
    let fall = t("2026-11-01T06:00:00Z");
    ZoneTable::new(&[
        (t("2026-08-01T00:00:00Z"), fall, -4 * H),
        (fall, t("2027-02-01T00:00:00Z"), -5 * H),
    ])
    .unwrap()
}

/// Europe/Zurich in 2026: CET (+1 h), CEST (+2 h) from 29 March 01:00 UTC, CET from 25 October
/// 01:00 UTC.
fn zurich() -> ZoneTable {
    let (spring, fall) = (t("2026-03-29T01:00:00Z"), t("2026-10-25T01:00:00Z"));
    ZoneTable::new(&[
        (t("2026-01-01T00:00:00Z"), spring, H),
        (spring, fall, 2 * H),
        (fall, t("2027-01-01T00:00:00Z"), H),
    ])
    .unwrap()
}

/// The stadium example of README.md, "Time windows and altitude" (its first JSON block).
fn readme_stadium() -> String {
    let readme = include_str!("../../../README.md");
    let section = readme
        .split("### Time windows and altitude")
        .nth(1)
        .expect("README.md has the section");
    let block = section.split("```json").nth(1).expect("a JSON block");
    block.split("```").next().unwrap().to_string()
}

fn with_zones(tables: Vec<(&str, ZoneTable)>) -> LoadOptions {
    LoadOptions {
        time_zones: tables
            .into_iter()
            .map(|(n, z)| (n.to_string(), z))
            .collect(),
        ..LoadOptions::default()
    }
}

fn active(f: &Field, when: &str) -> bool {
    f.at(Some(t(when)), None).unit_count() == 1
}

/// The README's claims, exactly: Saturdays 10:00 to 02:00 Lafayette time — 31 October 14:00 to
/// 1 November 07:00 UTC (10:00 EDT to 02:00 EST: an hour longer, the clocks go back in between),
/// 7 November 15:00 to 8 November 07:00 UTC (EST).
const README_CLAIMS: [(&str, bool); 8] = [
    ("2026-10-31T13:59:59Z", false),
    ("2026-10-31T14:00:00Z", true),
    ("2026-11-01T06:59:59Z", true),
    ("2026-11-01T07:00:00Z", false),
    ("2026-11-07T14:59:59Z", false),
    ("2026-11-07T15:00:00Z", true),
    ("2026-11-08T06:59:59Z", true),
    ("2026-11-08T07:00:00Z", false),
];

#[test]
fn the_readme_stadium_is_right_on_both_sides_of_the_fall_back() {
    let doc = readme_stadium();
    let f = load_str(&doc, &with_zones(vec![(INDIANAPOLIS, indianapolis())])).unwrap();
    assert_eq!(f.time_zones(), [INDIANAPOLIS]);
    assert!(f.issues().is_empty(), "a table was given: no warning");
    assert!(f
        .unresolved_time_zones(t("2026-10-01T00:00:00Z"), t("2026-12-31T00:00:00Z"))
        .is_empty());
    for (when, expected) in README_CLAIMS {
        assert_eq!(active(&f, when), expected, "{when}");
    }
    // In the field drawn: the restriction is there on the map exactly then.
    let inside = DVec2::new(-86.915, 40.4355);
    assert_eq!(
        f.at(Some(t("2026-11-07T15:00:00Z")), None).value_at(inside),
        1.0
    );
    assert_eq!(
        f.at(Some(t("2026-11-07T14:59:59Z")), None).value_at(inside),
        0.0
    );
    // What the example said before, a fixed −04:00, is an hour off after the change.
    let fixed = doc.replace(
        &format!("\"timeZone\": \"{INDIANAPOLIS}\""),
        "\"utcOffset\": \"-04:00\"",
    );
    assert_ne!(fixed, doc);
    let fixed = load_str(&fixed, &LoadOptions::default()).unwrap();
    assert!(
        active(&fixed, "2026-11-07T14:30:00Z"),
        "09:30 EST counted as 10:30"
    );
    assert!(
        !active(&fixed, "2026-11-08T06:30:00Z"),
        "01:30 EST counted as 02:30"
    );
    assert!(!active(&f, "2026-11-07T14:30:00Z"));
    assert!(active(&f, "2026-11-08T06:30:00Z"));
}

#[test]
fn without_a_table_the_schedule_counts_as_active_and_the_field_says_so() {
    let f = load_str(&readme_stadium(), &LoadOptions::default()).unwrap();
    let tuesday = t("2026-11-03T17:00:00Z");
    assert_eq!(f.time_zones(), [INDIANAPOLIS]);
    assert_eq!(f.unresolved_time_zones(tuesday, tuesday), [INDIANAPOLIS]);
    assert!(active(&f, "2026-11-03T17:00:00Z"), "unknown is never free");
    // The load says so: one warning for the zone, the feature loaded.
    let warnings: Vec<_> = f.issues().iter().filter(|i| !i.is_error()).collect();
    assert_eq!(warnings.len(), 1, "{:?}", f.issues());
    assert_eq!(warnings[0].path, "properties.time.weekly.timeZone");
    assert!(warnings[0]
        .message
        .contains("\"America/Indiana/Indianapolis\" (1 feature(s)"));
    assert!(warnings[0].message.contains("count as active"));
    let feature = |zone: &str| {
        format!(
            r#"{{"type": "Feature", "properties": {{"time": {{"weekly": {{"days": "Sat",
                "start": "10:00", "end": "02:00", "timeZone": "{zone}"}}}}}},
                "geometry": {{"type": "Point", "coordinates": [0, 0]}}}}"#
        )
    };
    let doc = format!(
        r#"{{"type": "FeatureCollection", "features": [{}, {}, {}]}}"#,
        feature(ZURICH),
        feature(INDIANAPOLIS),
        feature(ZURICH)
    );
    let two = load_str(&doc, &with_zones(vec![(INDIANAPOLIS, indianapolis())])).unwrap();
    let issues: Vec<(&str, bool)> = two
        .issues()
        .iter()
        .map(|i| (&*i.path, i.is_error()))
        .collect();
    assert_eq!(
        issues,
        [("features[0].properties.time.weekly.timeZone", false)]
    );
    assert!(two.issues()[0]
        .message
        .contains("\"Europe/Zurich\" (2 feature(s)"));
    assert!(!active(&f, "2027-01-02T17:00:00Z"), "time.end still holds");
    // A table given later resolves it, and leaves the instants a week from its ends unknown.
    let mut f = f;
    f.set_time_zones(vec![(INDIANAPOLIS.to_string(), indianapolis())]);
    assert!(f.unresolved_time_zones(tuesday, tuesday).is_empty());
    assert!(!active(&f, "2026-11-03T17:00:00Z"));
    let late = t("2027-01-30T17:00:00Z"); // a Saturday, 12:00 EST, two days before the table ends
    assert_eq!(f.unresolved_time_zones(tuesday, late), [INDIANAPOLIS]);
    // time.end is 31 December: the window itself ends the unit, known or not.
    assert!(!active(&f, "2027-01-30T17:00:00Z"));
}

#[test]
fn zurich_across_the_spring_and_autumn_changes() {
    let doc = |weekly: &str| {
        format!(
            r#"{{"type": "Feature", "properties": {{"time": {{"weekly": {weekly}}}}},
                "geometry": {{"type": "Point", "coordinates": [8.54, 47.37]}}}}"#
        )
    };
    let options = with_zones(vec![(ZURICH, zurich())]);
    // Working days 08:00–18:00 local: 07:00 UTC in winter, 06:00 UTC in summer.
    let office = load_str(
        &doc(r#"{"days": ["Mon", "Tue", "Wed", "Thu", "Fri"], "start": "08:00", "end": "18:00", "timeZone": "Europe/Zurich"}"#),
        &options,
    )
    .unwrap();
    for (when, expected) in [
        ("2026-03-27T06:59:59Z", false), // Fri 07:59:59 CET
        ("2026-03-27T07:00:00Z", true),
        ("2026-03-27T16:59:59Z", true),
        ("2026-03-27T17:00:00Z", false),
        ("2026-03-30T05:59:59Z", false), // Mon 07:59:59 CEST
        ("2026-03-30T06:00:00Z", true),
        ("2026-03-30T16:00:00Z", false), // 18:00 CEST
        ("2026-10-23T06:00:00Z", true),  // Fri 08:00 CEST
        ("2026-10-26T06:30:00Z", false), // Mon 07:30 CET
        ("2026-10-26T07:00:00Z", true),
        ("2026-10-26T16:59:59Z", true),
    ] {
        assert_eq!(active(&office, when), expected, "office {when}");
    }
    // Saturday nights 22:00–04:00 across the changes: five hours in March, seven in October.
    let night = load_str(
        &doc(r#"{"days": "Sat", "start": "22:00", "end": "04:00", "timeZone": "Europe/Zurich"}"#),
        &options,
    )
    .unwrap();
    for (when, expected) in [
        ("2026-03-28T20:59:59Z", false),
        ("2026-03-28T21:00:00Z", true), // 22:00 CET
        ("2026-03-29T01:59:59Z", true), // 03:59:59 CEST
        ("2026-03-29T02:00:00Z", false),
        ("2026-10-24T19:59:59Z", false),
        ("2026-10-24T20:00:00Z", true), // 22:00 CEST
        ("2026-10-25T02:59:59Z", true), // 03:59:59 CET
        ("2026-10-25T03:00:00Z", false),
    ] {
        assert_eq!(active(&night, when), expected, "night {when}");
    }
    let changes = night.changes_between(t("2026-10-24T00:00:00Z"), t("2026-10-26T00:00:00Z"), 10);
    assert_eq!(
        changes,
        [t("2026-10-24T20:00:00Z"), t("2026-10-25T03:00:00Z")]
    );
    let switched = night.switched_between(t("2026-10-24T19:00:00Z"), t("2026-10-25T02:30:00Z"), 10);
    assert_eq!(switched.map(|s| s.boxes.len()), Some(1));
}

#[test]
fn temporary_units_take_the_tables_the_field_holds() {
    let base = r#"{"type": "Feature", "properties": {},
                   "geometry": {"type": "Point", "coordinates": [8.5, 47.4]}}"#;
    let mut f = load_str(base, &LoadOptions::default()).unwrap();
    assert!(f.time_zones().is_empty());
    f.set_time_zones(vec![(ZURICH.to_string(), zurich())]);
    let feature = r#"{"type": "Feature", "properties": {"time": {"weekly":
        {"days": "Sat", "start": "22:00", "end": "04:00", "timeZone": "Europe/Zurich"}}},
        "geometry": {"type": "Point", "coordinates": [8.54, 47.37]}}"#;
    f.upsert_text("night", feature, None).unwrap();
    assert_eq!(f.time_zones(), [ZURICH]);
    let count = |when: &str| f.at(Some(t(when)), None).unit_count();
    assert_eq!(count("2026-10-25T02:59:59Z"), 2);
    assert_eq!(count("2026-10-25T03:00:00Z"), 1);
    // A snapshot keeps the tables for its own temporary units.
    let mut snap = f.at(Some(t("2026-10-25T02:00:00Z")), None);
    snap.upsert_text("again", feature, None).unwrap();
    assert!(snap
        .unresolved_time_zones(t("2026-10-25T02:00:00Z"), t("2026-10-25T02:00:00Z"))
        .is_empty());
}

#[test]
fn tables_of_the_load_option_are_checked() {
    use rgeofield::LoadInput;
    let input = LoadInput {
        time_zones: vec![(
            ZURICH.to_string(),
            vec![[0.0, 1000.0, 60.0], [2000.0, 3000.0, 120.0]],
        )],
        ..LoadInput::default()
    };
    let e = input.resolve().unwrap_err();
    assert_eq!(e.kind(), "option");
    assert_eq!(
        e.to_string(),
        "invalid option timeZones: Europe/Zurich: interval 1: it does not start where \
         the interval before it ends (they must follow each other)"
    );
    let input = LoadInput {
        time_zones: vec![(ZURICH.to_string(), vec![[0.0, 3.6e6, 60.0]])],
        ..LoadInput::default()
    };
    let o = input.resolve().unwrap();
    assert_eq!(o.time_zones[0].1.span(), (0.0, 3600.0));
    assert_eq!(o.time_zones[0].1.offset_at(0.0), Some(3600));
}
