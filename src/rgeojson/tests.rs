//! Unit tests of the reading stages: value readers, containers, the JSON error hint, defaults.

use super::*;
use crate::field::Metric;
use crate::geo::CoordMode;
use path::Path;
use serde_json::json;

fn root() -> Path<'static> {
    Path::root("f")
}

#[test]
fn describe_names_values_briefly() {
    assert_eq!(describe(&json!(null)), "null");
    assert_eq!(describe(&json!(true)), "true");
    assert_eq!(describe(&json!(2.5)), "the number 2.5");
    assert_eq!(describe(&json!("ab")), "a string \"ab\"");
    assert_eq!(describe(&json!([1, 2, 3])), "an array of 3");
    assert_eq!(describe(&json!({})), "an object");
    let long = describe(&json!("é".repeat(40)));
    assert_eq!(long, format!("a string \"{}…\"", "é".repeat(24)));
}

#[test]
fn number_accepts_only_finite_numbers() {
    let p = root();
    assert_eq!(read::number(&json!(-3.5), &p), Ok(-3.5));
    assert_eq!(read::number(&json!(7), &p), Ok(7.0));
    let null = read::number(&json!(null), &p).unwrap_err();
    assert_eq!(null.path, "f");
    assert!(null.message.contains("NaN"), "{}", null.message);
    assert!(read::number(&json!("1"), &p)
        .unwrap_err()
        .message
        .contains("a string \"1\""));
}

#[test]
fn position_takes_two_or_three_numbers() {
    let p = root();
    let planar = CoordMode::Planar;
    assert_eq!(
        read::position(&json!([1, 2]), &p, planar),
        Ok(glam::DVec2::new(1.0, 2.0))
    );
    assert_eq!(
        read::position(&json!([1, 2, 3]), &p, planar),
        Ok(glam::DVec2::new(1.0, 2.0))
    );
    for bad in [json!([]), json!([1]), json!([1, 2, 3, 4]), json!(5)] {
        assert!(read::position(&bad, &p, planar).is_err(), "{bad}");
    }
    let e = read::position(&json!([1, "x"]), &p, planar).unwrap_err();
    assert_eq!(e.path, "f[1]");
}

#[test]
fn lonlat_ranges_are_inclusive() {
    let p = root();
    let ll = CoordMode::LonLat;
    for ok in [json!([180, 85.06]), json!([-180, -85.06]), json!([0, 0])] {
        assert!(read::position(&ok, &p, ll).is_ok(), "{ok}");
    }
    for bad in [
        json!([180.000001, 0]),
        json!([-181, 0]),
        json!([0, 85.07]),
        json!([0, -90]),
    ] {
        let e = read::position(&bad, &p, ll).unwrap_err();
        assert!(e.message.contains("planar"), "{bad}: {}", e.message);
    }
    assert!(read::position(&json!([1000, 1000]), &p, CoordMode::Planar).is_ok());
}

#[test]
fn matrix_is_row_major() {
    let p = root();
    assert_eq!(
        read::matrix(&json!([[1, 2], [3, 4]]), &p, "shape"),
        Ok([[1.0, 2.0], [3.0, 4.0]])
    );
    let e = read::matrix(&json!([[1, 2], [3]]), &p, "shape").unwrap_err();
    assert_eq!(e.path, "f[1]");
    assert!(e.message.contains("row 1 has 1 entries"), "{}", e.message);
    assert!(read::matrix(&json!([1, 2, 3, 4]), &p, "shape").is_err());
    assert!(read::is_matrix(&json!([[1, 0], [0, 1]])));
    assert!(!read::is_matrix(&json!([[[1, 0], [0, 1]]])));
}

#[test]
fn containers_name_their_features_by_path() {
    let mut fc = json!({"type": "FeatureCollection", "features": [{}, {}]});
    let c = container::contents(&mut fc).unwrap();
    let paths: Vec<&str> = c.candidates.iter().map(|c| c.path.as_str()).collect();
    assert_eq!(paths, ["features[0]", "features[1]"]);

    let mut arr = json!([{"type": "Point"}, {"type": "FeatureCollection", "features": [{}]}, {"type": "FeatureCollection"}]);
    let c = container::contents(&mut arr).unwrap();
    let paths: Vec<&str> = c.candidates.iter().map(|c| c.path.as_str()).collect();
    assert_eq!(paths, ["[0]", "[1].features[0]"]);
    assert_eq!(
        c.issues.len(),
        1,
        "the collection without features is reported"
    );
    assert_eq!(c.issues[0].0.path, "[2]");

    let mut backend = json!({"location": {}, "dbs": {"HOSPITALS": [{}, {}], "X": 3}});
    let c = container::contents(&mut backend).unwrap();
    assert_eq!(c.candidates.len(), 2);
    assert!(c
        .candidates
        .iter()
        .all(|c| c.collection.as_deref() == Some("HOSPITALS")));
    assert_eq!(c.candidates[1].path, "dbs.HOSPITALS[1]");
    assert_eq!(c.issues[0].0.path, "dbs.X");
    assert_eq!(c.issues[0].1.as_deref(), Some("X"));
}

#[test]
fn json_errors_hint_at_nan_only_when_it_is_there() {
    for text in ["[NaN]", "[1, Infinity]", "[-Infinity]", "{\"a\":\n  NaN}"] {
        let e = load_str(text, &LoadOptions::planar())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("NaN and Infinity are not JSON numbers"),
            "{text}: {e}"
        );
    }
    let e = load_str("[1, 2", &LoadOptions::planar())
        .unwrap_err()
        .to_string();
    assert!(!e.contains("NaN"), "{e}");
}

#[test]
fn default_kernels_are_250_m_and_identity() {
    let ll = LoadOptions::default().default_metric().unwrap();
    assert_eq!(
        (ll.m00, ll.m01, ll.m11),
        (1.0 / 62_500.0, 0.0, 1.0 / 62_500.0)
    );
    let pl = LoadOptions::planar().default_metric().unwrap();
    assert_eq!((pl.m00, pl.m01, pl.m11), (1.0, 0.0, 1.0));
    let custom = LoadOptions {
        default_repulsion: Some([[4.0, 0.0], [0.0, 9.0]]),
        ..LoadOptions::planar()
    };
    let m = custom.default_metric().unwrap();
    assert_eq!((m.m00, m.m11), (0.25, 1.0 / 9.0));
}

#[test]
fn geometry_types_are_distinct() {
    let mut t = GEOMETRY_TYPES.to_vec();
    t.sort_unstable();
    t.dedup();
    assert_eq!(t.len(), GEOMETRY_TYPES.len());
}

#[test]
fn reader_gives_every_part_of_a_unit() {
    let reader = geometry::Reader {
        mode: CoordMode::Planar,
        max_depth: 4,
    };
    let v = json!({"type": "GeometryCollection", "geometries": [
        {"type": "MultiPoint", "coordinates": [[0, 0], [1, 1]]},
        {"type": "LineString", "coordinates": [[0, 0], [1, 0], [1, 1]]},
        {"type": "MultiPolygon", "coordinates": [[[[0, 0], [1, 0], [0, 1]]], [[[5, 5], [6, 5], [5, 6]]]]}]});
    let mut parts = Vec::new();
    let inherited = Metric::isotropic(1.0).unwrap();
    reader
        .geometry(
            &v,
            &Path::root(""),
            inherited,
            0,
            &mut parts,
            &mut Vec::new(),
        )
        .unwrap();
    assert_eq!(
        parts.len(),
        2 + 2 + 2,
        "two points, two segments, two polygons"
    );
}
