//! Repeated keys (format §1.8): the last value is kept; in a member that defines the
//! restriction the feature is rejected with the key's path, elsewhere it loads with a warning;
//! the document is refused only when it is not JSON.

use crate::field::units::{assert_same_field, grid, planar};
use rgeofield::{load_str, Field, LoadError, LoadOptions, Severity, RESTRICTION_MEMBERS};

fn load(text: &str) -> Field {
    load_str(text, &LoadOptions::planar()).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// Three features; the second one is `middle`.
fn three(middle: &str) -> String {
    format!(
        r#"{{"type": "FeatureCollection", "features": [
        {{"type": "Feature", "properties": {{}}, "geometry": {{"type": "Point", "coordinates": [0, 0]}}}},
        {middle},
        {{"type": "Feature", "properties": {{}}, "geometry": {{"type": "Point", "coordinates": [9, 9]}}}}]}}"#
    )
}

#[test]
fn a_repeated_property_keeps_the_feature_with_a_warning_and_the_last_value() {
    let f = load(&three(
        r#"{"type": "Feature", "properties": {"name": "a", "name": "b", "name": "c"},
            "geometry": {"type": "Point", "coordinates": [5, 5]}}"#,
    ));
    assert_eq!(f.unit_count(), 3);
    assert_eq!(f.issues().len(), 1, "{:?}", f.issues());
    let w = &f.issues()[0];
    assert_eq!(w.severity, Severity::Warning);
    assert_eq!(w.path, "features[1].properties.name");
    assert!(
        w.message.contains("3 times") && w.message.contains("last value"),
        "{w}"
    );
    // Where: the three keys are on the third line of the document.
    assert!(
        w.message.contains("(line 3:44, line 3:57, line 3:70)"),
        "{w}"
    );
    assert_eq!(f.units()[1].properties["name"], "c");
    assert_eq!(f.collection_counts()[0].rejected, 0);
}

#[test]
fn a_repeat_in_a_restriction_member_rejects_that_feature_only() {
    let cases = [
        (
            r#"{"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [0, 0]},
                "geometry": {"type": "Point", "coordinates": [5, 5]}}"#,
            "features[1].geometry",
        ),
        (
            r#"{"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [5, 5],
                "coordinates": [6, 6]}}"#,
            "features[1].geometry.coordinates",
        ),
        (
            r#"{"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [5, 5],
                "repulsion": [[1, 0], [0, 1]], "repulsion": [[9, 0], [0, 9]]}}"#,
            "features[1].geometry.repulsion",
        ),
        (
            r#"{"type": "Feature", "properties": {"altitude": {"lower": 0, "lower": 50}},
                "geometry": {"type": "Point", "coordinates": [5, 5]}}"#,
            "features[1].properties.altitude.lower",
        ),
        (
            r#"{"type": "Feature", "properties": {"time": {"start": "2026-01-01T00:00:00Z"}, "time": null},
                "geometry": {"type": "Point", "coordinates": [5, 5]}}"#,
            "features[1].properties.time",
        ),
        (
            r#"{"type": "Feature", "properties": {"time": null}, "properties": {},
                "geometry": {"type": "Point", "coordinates": [5, 5]}}"#,
            "features[1].properties",
        ),
        (
            r#"{"type": "Feature", "properties": {}, "geometry": {"type": "GeometryCollection",
                "geometries": [{"type": "Ellipse", "coordinates": [5, 5], "shape": [[1, 0], [0, 1]],
                "shape": [[2, 0], [0, 2]]}]}}"#,
            "features[1].geometry.geometries[0].shape",
        ),
    ];
    for (middle, path) in cases {
        let f = load(&three(middle));
        assert_eq!(f.unit_count(), 2, "{path}: the others load");
        assert_eq!(f.issues().len(), 1, "{path}: {:?}", f.issues());
        let e = &f.issues()[0];
        assert_eq!((e.severity, e.path.as_str()), (Severity::Error, path));
        assert!(e.message.contains("defines the restriction"), "{e}");
        let c = &f.collection_counts()[0];
        assert_eq!(
            (c.loaded, c.rejected),
            (2, 1),
            "received = loaded + rejected"
        );
    }
    for member in [
        "type",
        "geometry",
        "coordinates",
        "repulsion",
        "shape",
        "time",
        "altitude",
    ] {
        assert!(RESTRICTION_MEMBERS.contains(&member), "{member}");
    }
}

#[test]
fn a_repeat_in_a_foreign_member_or_the_container_is_a_warning() {
    let f = load(
        r#"{"type": "FeatureCollection", "name": "x", "name": "y", "features": [
        {"type": "Feature", "properties": {}, "source": 1, "source": 2,
         "geometry": {"type": "Point", "coordinates": [0, 0]}}]}"#,
    );
    assert_eq!(f.unit_count(), 1);
    let found: Vec<(&str, Severity)> = f
        .issues()
        .iter()
        .map(|i| (i.path.as_str(), i.severity))
        .collect();
    assert_eq!(
        found,
        [
            ("name", Severity::Warning),
            ("features[0].source", Severity::Warning)
        ]
    );
    // The field is the one of the same document without the repeats.
    let g = planar(r#"{"type": "Point", "coordinates": [0, 0]}"#);
    assert_same_field(&f, &g, &grid(-2.0, 2.0, -2.0, 2.0, 10), "foreign member");
}

#[test]
fn only_text_that_is_not_json_refuses_the_document() {
    // Every feature repeats its geometry: nothing loads, and the issues say why.
    let text = r#"[{"type": "Point", "coordinates": [0, 0], "coordinates": [1, 1]}]"#;
    match load_str(text, &LoadOptions::planar()) {
        Err(LoadError::NothingLoaded(issues)) => {
            assert_eq!(issues.len(), 1);
            assert_eq!(issues[0].path, "[0].coordinates");
        }
        other => panic!("expected nothing-loaded, got {other:?}"),
    }
    assert!(matches!(
        load_str(
            r#"{"type": "Point", "coordinates": [0, 0],}"#,
            &LoadOptions::planar()
        ),
        Err(LoadError::NotJson(_))
    ));
}

#[test]
fn an_upsert_judges_repeats_as_a_load_does() {
    let mut f = load(r#"{"type": "Point", "coordinates": [0, 0]}"#);
    let ok = r#"{"type": "Feature", "properties": {"n": 1, "n": 2}, "geometry": {"type": "Point", "coordinates": [3, 3]}}"#;
    f.upsert_text("a", ok, None).unwrap();
    assert_eq!(f.units().last().unwrap().properties["n"], 2);
    let bad = r#"{"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [3, 3], "coordinates": [4, 4]}}"#;
    let e = f.upsert_text("b", bad, None).unwrap_err();
    assert_eq!(e.path, "upsert[\"b\"].geometry.coordinates");
}
