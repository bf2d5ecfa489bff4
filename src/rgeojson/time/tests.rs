//! Tests of the `properties.time` grammar.

use super::*;
use serde_json::json;

const MON_2026_12_14: f64 = 1_797_206_400.0; // 2026-12-14T00:00:00Z, a Monday
const H: f64 = 3600.0;

fn time_err(v: Value) -> (String, String) {
    match parse_time(&v) {
        Ok(w) => panic!("{v} parsed as {w:?}"),
        Err(e) => e,
    }
}

#[test]
fn windows_and_schedules_read_as_their_instants() {
    let w = parse_time(&json!({"start": "2026-12-14T09:00:00Z", "end": "2026-12-14T17:00:00Z"}))
        .unwrap();
    let (s, e) = (MON_2026_12_14 + 9.0 * H, MON_2026_12_14 + 17.0 * H);
    assert_eq!((w.start, w.end, w.weekly.clone()), (Some(s), Some(e), None));
    let from = parse_time(&json!({"start": "2026-12-14T09:00:00Z"})).unwrap();
    assert_eq!((from.start, from.end), (Some(s), None));
    let w = parse_time(&json!({"weekly": {"days": ["Fri"], "start": "22:00", "end": "02:00"}}))
        .unwrap();
    let fri_22_to_02 = Weekly {
        days: 0b1_0000,
        start: 79_200,
        end: 7200,
        offset: 0,
        zone: None,
    };
    assert_eq!(
        w,
        TimeWindow {
            start: None,
            end: None,
            weekly: Some(fri_22_to_02)
        }
    );
    let w = parse_time(
        &json!({"weekly": {"days": ["Mon"], "start": "09:00", "end": "17:00",
                                          "utcOffset": "-05:30"}}),
    )
    .unwrap();
    assert_eq!(w.weekly.map(|w| w.offset), Some(-19_800));
}

#[test]
fn parse_time_errors_name_the_member() {
    let (p, m) = time_err(json!({"start": "2026-12-14T09:00:00Z", "until": "x"}));
    assert_eq!(p, "time.until");
    assert!(m.contains("unknown member \"until\""), "{m}");
    let (p, m) = time_err(json!({"weekly": {"days": "daily", "start": "09:00",
                                            "end": "10:00", "tz": "Europe/Paris"}}));
    assert_eq!(p, "time.weekly.tz");
    assert!(
        m.contains("unknown member \"tz\"") && m.contains("utcOffset"),
        "{m}"
    );
    let (p, m) = time_err(json!({"start": "2026-12-14T10:00:00Z", "end": "2026-12-14T09:00:00Z"}));
    assert_eq!(p, "time.end");
    assert!(m.contains("before start \"2026-12-14T10:00:00Z\""), "{m}");
    let (p, m) =
        time_err(json!({"start": "2026-12-14T10:00:00Z", "end": "2026-12-14T12:00:00+02:00"}));
    assert_eq!(p, "time.end");
    assert!(m.contains("same instant"), "{m}");
    let (p, m) = time_err(json!({"start": "tomorrow"}));
    assert_eq!(p, "time.start");
    assert!(
        m.contains("found \"tomorrow\"") && m.contains("2026-12-14T09:00:00Z"),
        "{m}"
    );
    let (p, m) = time_err(json!({"end": 1797206400}));
    assert_eq!(p, "time.end");
    assert!(m.contains("found 1797206400"), "{m}");
    let (p, m) = time_err(json!({}));
    assert_eq!(p, "time");
    assert!(m.contains("empty object"), "{m}");
    let (p, m) = time_err(json!("2026-12-14T09:00:00Z"));
    assert_eq!(p, "time");
    assert!(
        m.contains("expected an object") && m.contains("found \"2026"),
        "{m}"
    );
    let (p, m) = time_err(json!({"weekly": ["Mon"]}));
    assert_eq!(p, "time.weekly");
    assert!(m.contains("found an array"), "{m}");
    let (p, m) = time_err(json!({"weekly": {"days": "daily", "start": "09:00"}}));
    assert_eq!(p, "time.weekly.end");
    assert!(m.contains("missing"), "{m}");
    let (p, _) = time_err(json!({"weekly": {"start": "09:00", "end": "10:00"}}));
    assert_eq!(p, "time.weekly.days");
}

#[test]
fn days_parsing() {
    let days = |d: Value| {
        parse_time(&json!({"weekly": {"days": d, "start": "09:00", "end": "17:00"}}))
            .map(|w| w.weekly.map(|w| w.days))
    };
    assert_eq!(days(json!("daily")), Ok(Some(0x7f)));
    assert_eq!(days(json!("DAILY")), Ok(Some(0x7f)));
    assert_eq!(days(json!(["daily"])), Ok(Some(0x7f)));
    assert_eq!(days(json!(["Mon"])), Ok(Some(0b1)));
    assert_eq!(days(json!(["Sun"])), Ok(Some(0b100_0000)));
    assert_eq!(days(json!("friday")), Ok(Some(0b1_0000)));
    assert_eq!(
        days(json!([
            "Monday", "tUeSdAy", "WED", "thursday", "Fri", "saturday", "SUNDAY"
        ])),
        Ok(Some(0x7f))
    );
    assert_eq!(days(json!(["sat", "Sun", "sat"])), Ok(Some(0b110_0000)));
    let (p, m) = days(json!(["Mon", "Tue", "Funday"])).unwrap_err();
    assert_eq!(p, "time.weekly.days[2]");
    assert!(
        m.contains("found \"Funday\"") && m.contains("\"Mon\""),
        "{m}"
    );
    let (p, m) = days(json!(["Mon", 3])).unwrap_err();
    assert_eq!(p, "time.weekly.days[1]");
    assert!(m.contains("found 3"), "{m}");
    let (p, m) = days(json!([])).unwrap_err();
    assert_eq!(p, "time.weekly.days");
    assert!(m.contains("empty"), "{m}");
    let (p, m) = days(json!("weekdays")).unwrap_err();
    assert_eq!(p, "time.weekly.days");
    assert!(m.contains("found \"weekdays\""), "{m}");
    let (p, _) = days(json!({"Mon": true})).unwrap_err();
    assert_eq!(p, "time.weekly.days");
}

#[test]
fn clock_and_offset_parsing() {
    let w = |start: &str, end: &str, off: Option<&str>| {
        let mut weekly = json!({"days": "daily", "start": start, "end": end});
        if let Some(o) = off {
            weekly["utcOffset"] = json!(o);
        }
        parse_time(&json!({ "weekly": weekly })).map(|w| w.weekly)
    };
    let get = |start: &str, end: &str, off: Option<&str>| {
        w(start, end, off)
            .unwrap()
            .map(|w| (w.start, w.end, w.offset))
    };
    assert_eq!(get("09:30", "17:00:30", None), Some((34_200, 61_230, 0)));
    assert_eq!(get("00:00", "24:00", Some("Z")), Some((0, 86_400, 0)));
    assert_eq!(
        get("22:00", "24:00:00", Some("z")),
        Some((79_200, 86_400, 0))
    );
    assert_eq!(
        get("22:00", "02:00", Some("+02:00")),
        Some((79_200, 7200, 7200))
    );
    assert_eq!(
        get("23:59:59", "00:00", Some("-05:30")),
        Some((86_399, 0, -19_800))
    );
    let (p, m) = w("24:00", "10:00", None).unwrap_err();
    assert_eq!(p, "time.weekly.start");
    assert!(m.contains("only allowed as the end"), "{m}");
    let (p, m) = w("09:00", "25:00", None).unwrap_err();
    assert_eq!(p, "time.weekly.end");
    assert!(m.contains("\"25:00\" is out of range"), "{m}");
    let (p, m) = w("9:00", "10:00", None).unwrap_err();
    assert_eq!(p, "time.weekly.start");
    assert!(
        m.contains("\"HH:MM\"") && m.contains("found \"9:00\""),
        "{m}"
    );
    for bad in [
        "09:60", "09:00:60", "09-00", "09:00:0", "24:01", "0900", "09:00 ",
    ] {
        assert_eq!(
            w("08:00", bad, None).unwrap_err().0,
            "time.weekly.end",
            "{bad}"
        );
    }
    let (p, m) = w("09:00", "09:00:00", None).unwrap_err();
    assert_eq!(p, "time.weekly.end");
    assert!(
        m.contains("same time of day") && m.contains("\"24:00\""),
        "{m}"
    );
    assert_eq!(w("00:00", "00:00", None).unwrap_err().0, "time.weekly.end");
    for bad in [
        "+2",
        "+02",
        "02:00",
        "+24:00",
        "+02:60",
        "UTC",
        "+02:00:00",
        "+0200",
    ] {
        let (p, m) = w("09:00", "10:00", Some(bad)).unwrap_err();
        assert_eq!(p, "time.weekly.utcOffset", "{bad}");
        assert!(m.contains(&format!("\"{bad}\"")), "{bad}: {m}");
    }
}
