//! Limits of a load (format §1): nesting depth, `maxBytes`, `maxFeatures`, `maxPositions`, and
//! options that cannot be used.

use super::bad_input::{deep_collections, issues_of};
use rgeofield::{load_bytes, load_str, LoadError, LoadOptions};

#[test]
fn deep_nesting_is_a_clear_error_not_a_crash() {
    for (what, text) in [
        (
            "arrays",
            format!("{}{}", "[".repeat(10_000), "]".repeat(10_000)),
        ),
        ("collections", deep_collections(10_000)),
    ] {
        let msg = load_str(&text, &LoadOptions::planar())
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("deep") || msg.contains("nest") || msg.contains("recursion"),
            "{what}: the message should say the input nests too deeply: {msg}"
        );
    }
}

#[test]
fn nesting_deeper_than_the_limit_is_an_issue_with_a_path() {
    // 40 levels: within the JSON parser's limit, beyond the default GeometryCollection limit.
    let issues = issues_of(&deep_collections(40), &LoadOptions::planar());
    assert_eq!(issues.len(), 1, "{issues:?}");
    assert!(issues[0].message.contains("nesting"), "{:?}", issues[0]);
    assert!(
        issues[0].path.starts_with("geometries[0]"),
        "{:?}",
        issues[0]
    );
    // …and a smaller `max_depth` applies too.
    let opts = LoadOptions {
        max_depth: 2,
        ..LoadOptions::planar()
    };
    assert!(load_str(&deep_collections(2), &opts).is_ok());
    assert!(matches!(
        load_str(&deep_collections(3), &opts),
        Err(LoadError::NothingLoaded(_))
    ));
}

#[test]
fn bad_options_are_errors() {
    let text = r#"{"type": "Point", "coordinates": [0, 0]}"#;
    let cases: Vec<(&str, LoadOptions, &str)> = vec![
        (
            "singular default",
            LoadOptions {
                default_repulsion: Some([[1.0, 1.0], [1.0, 1.0]]),
                ..LoadOptions::planar()
            },
            "defaultRepulsion",
        ),
        (
            "collection",
            LoadOptions {
                collection_repulsion: vec![("HOSPITALS".into(), [[1.0, 0.0], [0.5, 1.0]])],
                ..LoadOptions::planar()
            },
            "HOSPITALS",
        ),
        (
            "cutoff 1",
            LoadOptions {
                cutoff: 1.0,
                ..LoadOptions::planar()
            },
            "cutoff",
        ),
        (
            "cutoff NaN",
            LoadOptions {
                cutoff: f64::NAN,
                ..LoadOptions::planar()
            },
            "cutoff",
        ),
        (
            "cutoff negative",
            LoadOptions {
                cutoff: -0.5,
                ..LoadOptions::planar()
            },
            "cutoff",
        ),
    ];
    for (what, opts, needle) in cases {
        match load_str(text, &opts) {
            Err(e @ LoadError::BadOption(_)) => {
                assert!(e.to_string().contains(needle), "{what}: {e}")
            }
            other => panic!("{what}: expected BadOption, got {other:?}"),
        }
    }
}

#[test]
fn documents_past_max_bytes_or_max_features_are_refused_whole() {
    let point = r#"{"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [0, 0]}}"#;
    let doc = |n: usize| {
        format!(
            r#"{{"type": "FeatureCollection", "features": [{}]}}"#,
            vec![point; n].join(",")
        )
    };
    let small = LoadOptions {
        max_bytes: 1000,
        ..LoadOptions::planar()
    };
    assert!(load_str(&doc(5), &small).is_ok());
    for e in [
        load_str(&doc(20), &small).unwrap_err(),
        load_bytes(doc(20).as_bytes(), &small).unwrap_err(),
    ] {
        let m = e.to_string();
        assert!(
            matches!(e, LoadError::Limit(_)) && m.contains("maxBytes = 1000"),
            "{m}"
        );
    }
    let few = LoadOptions {
        max_features: 10,
        ..LoadOptions::planar()
    };
    assert_eq!(load_str(&doc(10), &few).unwrap().unit_count(), 10);
    let e = load_str(&doc(11), &few).unwrap_err();
    assert!(
        matches!(e, LoadError::Limit(_))
            && e.to_string()
                .contains("11 features, more than maxFeatures = 10"),
        "{e}"
    );
}

#[test]
fn a_feature_past_max_positions_is_rejected_the_others_load() {
    let line = |n: usize| {
        let c: Vec<String> = (0..n).map(|k| format!("[{k}, 0]")).collect();
        format!(
            r#"{{"type": "Feature", "properties": {{}}, "geometry": {{"type": "LineString", "coordinates": [{}]}}}}"#,
            c.join(",")
        )
    };
    let text = format!(
        r#"{{"type": "FeatureCollection", "features": [{}, {}, {}]}}"#,
        line(40),
        line(70),
        line(50)
    );
    let opts = LoadOptions {
        max_positions: 100,
        ..LoadOptions::planar()
    };
    let f = load_str(&text, &opts).unwrap();
    assert_eq!(f.unit_count(), 2);
    let issues = f.issues();
    assert_eq!(issues.len(), 1);
    assert_eq!(issues[0].path, "features[1].geometry");
    assert!(
        issues[0].message.contains("70 positions")
            && issues[0].message.contains("maxPositions = 100")
            && issues[0].message.contains("40 loaded before it"),
        "{}",
        issues[0].message
    );
}

#[test]
fn a_million_position_line_is_refused_by_default_without_building_it() {
    let mut text = String::from(r#"{"type": "LineString", "coordinates": ["#);
    for k in 0..1_000_001 {
        if k > 0 {
            text.push(',');
        }
        text.push_str("[1,2]");
    }
    text.push_str("]}");
    match load_str(&text, &LoadOptions::planar()) {
        Err(LoadError::NothingLoaded(issues)) => {
            assert!(
                issues[0].message.contains("1000001 positions"),
                "{:?}",
                issues
            )
        }
        other => panic!("expected the line to be rejected, got {other:?}"),
    }
}
