//! Bad input: every rejection says where (JSON path) and why, the rest still loads, and whole
//! documents that cannot be used fail with one [`LoadError`] whose message a person can act on.

use rgeofield::{load_bytes, load_str, CoordMode, Issue, LoadError, LoadOptions};

/// The issues of a load, whether some features loaded or none did.
fn issues_of(text: &str, opts: &LoadOptions) -> Vec<Issue> {
    match load_str(text, opts) {
        Ok(f) => f.issues().to_vec(),
        Err(LoadError::NothingLoaded(issues)) => issues,
        Err(e) => panic!("expected per-feature issues, got a document error: {e}\n{text}"),
    }
}

/// A FeatureCollection holding one feature with `geometry`.
fn one(geometry: &str) -> String {
    format!(
        r#"{{"type": "FeatureCollection", "features": [{{"type": "Feature", "properties": {{}}, "geometry": {geometry}}}]}}"#
    )
}

/// (what, geometry, coordinate mode, expected issue path, substrings of the message).
type IssueCase = (
    &'static str,
    &'static str,
    CoordMode,
    &'static str,
    &'static [&'static str],
);

const P: CoordMode = CoordMode::Planar;
const L: CoordMode = CoordMode::LonLat;
const G: &str = "features[0].geometry";

const ISSUE_CASES: &[IssueCase] = &[
    (
        "unknown type",
        r#"{"type": "Circle", "coordinates": [0, 0]}"#,
        P,
        "features[0].geometry.type",
        &["unknown geometry type \"Circle\"", "Point"],
    ),
    (
        "type not a string",
        r#"{"type": 7, "coordinates": [0, 0]}"#,
        P,
        "features[0].geometry.type",
        &["must be a string", "7"],
    ),
    (
        "no type",
        r#"{"coordinates": [0, 0]}"#,
        P,
        G,
        &["no \"type\""],
    ),
    (
        "geometry not an object",
        "5",
        P,
        G,
        &["expected a geometry object", "5"],
    ),
    ("null geometry", "null", P, G, &["null"]),
    (
        "missing coordinates",
        r#"{"type": "Point"}"#,
        P,
        G,
        &["Point has no \"coordinates\""],
    ),
    (
        "position of 1 number",
        r#"{"type": "Point", "coordinates": [1]}"#,
        P,
        "features[0].geometry.coordinates",
        &["2 or 3 numbers", "found 1"],
    ),
    (
        "position of 4 numbers",
        r#"{"type": "Point", "coordinates": [1, 2, 3, 4]}"#,
        P,
        "features[0].geometry.coordinates",
        &["2 or 3 numbers", "found 4"],
    ),
    (
        "ragged line",
        r#"{"type": "LineString", "coordinates": [[0, 0], [1], [2, 2]]}"#,
        P,
        "features[0].geometry.coordinates[1]",
        &["2 or 3 numbers"],
    ),
    (
        "ragged multiline",
        r#"{"type": "MultiLineString", "coordinates": [[[0, 0], [1, 1]], [[2, 2], [3, 3, 3, 3]]]}"#,
        P,
        "features[0].geometry.coordinates[1][1]",
        &["2 or 3 numbers"],
    ),
    (
        "position not an array",
        r#"{"type": "LineString", "coordinates": [[0, 0], 5]}"#,
        P,
        "features[0].geometry.coordinates[1]",
        &["position", "the number 5"],
    ),
    (
        "line of one position",
        r#"{"type": "LineString", "coordinates": [[0, 0]]}"#,
        P,
        "features[0].geometry.coordinates",
        &["at least 2 positions", "found 1"],
    ),
    (
        "rectangle of three corners",
        r#"{"type": "Rectangle", "coordinates": [[0, 0], [1, 1], [2, 2]]}"#,
        P,
        "features[0].geometry.coordinates",
        &["exactly 2 positions", "found 3"],
    ),
    (
        "empty multipoint",
        r#"{"type": "MultiPoint", "coordinates": []}"#,
        P,
        "features[0].geometry.coordinates",
        &["at least 1 position"],
    ),
    (
        "empty multipolygon",
        r#"{"type": "MultiPolygon", "coordinates": []}"#,
        P,
        "features[0].geometry.coordinates",
        &["empty"],
    ),
    (
        "degenerate ring",
        r#"{"type": "Polygon", "coordinates": [[[0, 0], [1, 1], [0, 0], [1, 1]]]}"#,
        P,
        "features[0].geometry.coordinates[0]",
        &["3 distinct positions", "found 2"],
    ),
    (
        "repulsion row of 3",
        r#"{"type": "Point", "coordinates": [0, 0], "repulsion": [[1, 0, 0], [0, 1]]}"#,
        P,
        "features[0].geometry.repulsion[0]",
        &["row 0 has 3 entries"],
    ),
    (
        "repulsion of 3 rows",
        r#"{"type": "Point", "coordinates": [0, 0], "repulsion": [[1, 0], [0, 1], [0, 0]]}"#,
        P,
        "features[0].geometry.repulsion",
        &["2×2 matrix"],
    ),
    (
        "repulsion a number",
        r#"{"type": "Point", "coordinates": [0, 0], "repulsion": 25}"#,
        P,
        "features[0].geometry.repulsion",
        &["2×2 matrix", "the number 25"],
    ),
    (
        "string as coordinate",
        r#"{"type": "Point", "coordinates": ["100", 0]}"#,
        P,
        "features[0].geometry.coordinates[0]",
        &["expected a number", "string \"100\""],
    ),
    (
        "string as altitude",
        r#"{"type": "Point", "coordinates": [100, 0, "high"]}"#,
        P,
        "features[0].geometry.coordinates[2]",
        &["expected a number"],
    ),
    (
        "null as coordinate",
        r#"{"type": "Point", "coordinates": [0, null]}"#,
        P,
        "features[0].geometry.coordinates[1]",
        &["finite number", "null", "NaN"],
    ),
    (
        "string in repulsion",
        r#"{"type": "Point", "coordinates": [0, 0], "repulsion": [[1, "0"], [0, 1]]}"#,
        P,
        "features[0].geometry.repulsion[0][1]",
        &["expected a number"],
    ),
    (
        "null in shape",
        r#"{"type": "Ellipse", "coordinates": [0, 0], "shape": [[1, 0], [null, 1]]}"#,
        P,
        "features[0].geometry.shape[1][0]",
        &["null"],
    ),
    (
        "singular A",
        r#"{"type": "Point", "coordinates": [0, 0], "repulsion": [[1, 2], [2, 4]]}"#,
        P,
        "features[0].geometry.repulsion",
        &["singular"],
    ),
    (
        "zero A",
        r#"{"type": "Point", "coordinates": [0, 0], "repulsion": [[0, 0], [0, 0]]}"#,
        P,
        "features[0].geometry.repulsion",
        &["singular"],
    ),
    (
        "non-symmetric A",
        r#"{"type": "Point", "coordinates": [0, 0], "repulsion": [[1, 0.5], [0.4, 1]]}"#,
        P,
        "features[0].geometry.repulsion",
        &["symmetric", "0.5", "0.4"],
    ),
    (
        "indefinite A",
        r#"{"type": "Point", "coordinates": [0, 0], "repulsion": [[1, 2], [2, 1]]}"#,
        P,
        "features[0].geometry.repulsion",
        &["positive definite"],
    ),
    (
        "negative definite A",
        r#"{"type": "Point", "coordinates": [0, 0], "repulsion": [[-1, 0], [0, -1]]}"#,
        P,
        "features[0].geometry.repulsion",
        &["positive definite"],
    ),
    (
        "bad A on a collection",
        r#"{"type": "GeometryCollection", "repulsion": [[1, 2], [2, 1]], "geometries": [{"type": "Point", "coordinates": [0, 0]}]}"#,
        P,
        "features[0].geometry.repulsion",
        &["positive definite"],
    ),
    (
        "singular B",
        r#"{"type": "Ellipse", "coordinates": [0, 0], "shape": [[1, 2], [2, 4]]}"#,
        P,
        "features[0].geometry.shape",
        &["singular"],
    ),
    (
        "singular B of a multiellipse",
        r#"{"type": "MultiEllipse", "coordinates": [[0, 0], [5, 5]], "shape": [[[1, 0], [0, 1]], [[0, 0], [0, 0]]]}"#,
        P,
        "features[0].geometry.shape[1]",
        &["singular"],
    ),
    (
        "ellipse without shape",
        r#"{"type": "Ellipse", "coordinates": [0, 0]}"#,
        P,
        G,
        &["\"shape\""],
    ),
    (
        "shape count mismatch",
        r#"{"type": "MultiEllipse", "coordinates": [[0, 0], [5, 5]], "shape": [[[1, 0], [0, 1]]]}"#,
        P,
        "features[0].geometry.shape",
        &["2 centres", "1 shape"],
    ),
    (
        "longitude out of range",
        r#"{"type": "Point", "coordinates": [200, 40]}"#,
        L,
        "features[0].geometry.coordinates",
        &["longitude 200", "planar"],
    ),
    (
        "latitude out of range",
        r#"{"type": "Point", "coordinates": [10, 89]}"#,
        L,
        "features[0].geometry.coordinates",
        &["latitude 89", "planar"],
    ),
    (
        "latitude out of range in a polygon",
        r#"{"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, -86], [0, 0]]]}"#,
        L,
        "features[0].geometry.coordinates[0][2]",
        &["latitude -86", "planar"],
    ),
    (
        "empty geometry collection",
        r#"{"type": "GeometryCollection", "geometries": []}"#,
        P,
        "features[0].geometry.geometries",
        &["empty"],
    ),
    (
        "geometry collection without geometries",
        r#"{"type": "GeometryCollection"}"#,
        P,
        G,
        &["\"geometries\""],
    ),
];

#[test]
fn each_bad_feature_is_reported_at_its_path() {
    for &(what, geometry, mode, path, needles) in ISSUE_CASES {
        let opts = LoadOptions {
            coordinates: mode,
            ..LoadOptions::default()
        };
        let issues = issues_of(&one(geometry), &opts);
        assert_eq!(issues.len(), 1, "{what}: {issues:?}");
        assert_eq!(issues[0].path, path, "{what}: path of {:?}", issues[0]);
        for needle in needles {
            assert!(
                issues[0].message.contains(needle),
                "{what}: {:?} lacks {needle:?}",
                issues[0].message
            );
        }
    }
}

#[test]
fn a_bad_feature_next_to_a_good_one_does_not_stop_it() {
    for &(what, geometry, mode, _, _) in ISSUE_CASES {
        let opts = LoadOptions {
            coordinates: mode,
            ..LoadOptions::default()
        };
        let doc = format!(
            r#"[{{"type": "Point", "coordinates": [1, 2]}}, {{"type": "Feature", "geometry": {geometry}}}]"#
        );
        let f = load_str(&doc, &opts).unwrap_or_else(|e| panic!("{what}: {e}"));
        assert_eq!(f.unit_count(), 1, "{what}");
        assert_eq!(f.issues().len(), 1, "{what}");
        assert!(
            f.issues()[0].path.starts_with("[1]"),
            "{what}: {:?}",
            f.issues()[0]
        );
    }
}

/// Messages are sentences: long enough to say something, no Rust debug output in them.
fn assert_readable(msg: &str, what: &str) {
    assert!(msg.len() >= 12, "{what}: message too short: {msg:?}");
    for bad in [
        "Some(", "None", "Err(", "Ok(", "Value::", "unwrap", "panicked", "\\\"",
    ] {
        assert!(!msg.contains(bad), "{what}: message shows {bad:?}: {msg}");
    }
}

#[test]
fn issue_messages_are_readable_sentences() {
    for &(what, geometry, mode, path, _) in ISSUE_CASES {
        let opts = LoadOptions {
            coordinates: mode,
            ..LoadOptions::default()
        };
        for issue in issues_of(&one(geometry), &opts) {
            assert_readable(&issue.message, what);
            assert_eq!(
                issue.to_string(),
                format!("{path}: {}", issue.message),
                "{what}: Display"
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Whole-document errors

type DocCase = (
    &'static str,
    String,
    fn(&LoadError) -> bool,
    &'static [&'static str],
);

fn is_not_json(e: &LoadError) -> bool {
    matches!(e, LoadError::NotJson(_))
}
fn is_not_rgeojson(e: &LoadError) -> bool {
    matches!(e, LoadError::NotRGeoJson(_))
}

fn doc_cases() -> Vec<DocCase> {
    vec![
        (
            "not JSON",
            "{\"type\": \"Point\", coordinates".into(),
            is_not_json,
            &["not valid JSON", "line 1"],
        ),
        (
            "empty text",
            String::new(),
            is_not_json,
            &["not valid JSON"],
        ),
        (
            "trailing garbage",
            r#"{"type": "Point", "coordinates": [0, 0]} x"#.into(),
            is_not_json,
            &["not valid JSON"],
        ),
        (
            "NaN literal",
            r#"{"type": "Point", "coordinates": [NaN, 0]}"#.into(),
            is_not_json,
            &["NaN"],
        ),
        (
            "Infinity literal",
            r#"{"type": "Point", "coordinates": [0, Infinity]}"#.into(),
            is_not_json,
            &["NaN", "Infinity"],
        ),
        (
            "-Infinity literal",
            r#"{"type": "Point", "coordinates": [-Infinity, 0]}"#.into(),
            is_not_json,
            &["NaN", "Infinity"],
        ),
        (
            "NaN on a later line",
            "{\"type\": \"Point\",\n \"coordinates\": [0,\n NaN]}".into(),
            is_not_json,
            &["NaN"],
        ),
        (
            "number out of range",
            r#"{"type": "Point", "coordinates": [1e400, 0]}"#.into(),
            is_not_json,
            &["not valid JSON"],
        ),
        (
            "unknown top-level type",
            r#"{"type": "Circle", "coordinates": [0, 0]}"#.into(),
            is_not_rgeojson,
            &["Circle", "FeatureCollection"],
        ),
        (
            "top-level number",
            "42".into(),
            is_not_rgeojson,
            &["object or an array", "42"],
        ),
        (
            "top-level object without type",
            r#"{"name": "x"}"#.into(),
            is_not_rgeojson,
            &["no \"type\""],
        ),
        (
            "collection without features",
            r#"{"type": "FeatureCollection"}"#.into(),
            is_not_rgeojson,
            &["\"features\""],
        ),
        (
            "backend dbs not an object",
            r#"{"search": {}, "dbs": []}"#.into(),
            is_not_rgeojson,
            &["dbs"],
        ),
        (
            "10 000-deep arrays",
            format!("{}{}", "[".repeat(10_000), "]".repeat(10_000)),
            |_| true,
            &[],
        ),
        (
            "10 000-deep collections",
            deep_collections(10_000),
            |_| true,
            &[],
        ),
    ]
}

/// `n` GeometryCollections nested in text, a point in the innermost.
fn deep_collections(n: usize) -> String {
    let open = r#"{"type": "GeometryCollection", "geometries": ["#;
    format!(
        "{}{}{}",
        open.repeat(n),
        r#"{"type": "Point", "coordinates": [0, 0]}"#,
        "]}".repeat(n)
    )
}

#[test]
fn documents_that_cannot_be_used_fail_whole() {
    for (what, text, kind, needles) in doc_cases() {
        let err = match load_str(&text, &LoadOptions::planar()) {
            Ok(f) => panic!(
                "{what}: loaded {} units, issues {:?}",
                f.unit_count(),
                f.issues()
            ),
            Err(e) => e,
        };
        assert!(kind(&err), "{what}: wrong error kind {err:?}");
        let msg = err.to_string();
        assert_readable(&msg, what);
        for needle in needles {
            assert!(msg.contains(needle), "{what}: {msg:?} lacks {needle:?}");
        }
    }
}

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

// ---------------------------------------------------------------------------------------------
// Partial loads

#[test]
fn three_bad_features_among_a_hundred() {
    let bad = [17usize, 42, 99];
    let features: Vec<String> = (0..100)
        .map(|i| {
            let coords = match i {
                17 => r#"["17", 0]"#.to_string(),
                42 => "[42]".to_string(),
                99 => "[99, null]".to_string(),
                _ => format!("[{i}, 0]"),
            };
            format!(r#"{{"type": "Feature", "properties": {{"i": {i}}}, "geometry": {{"type": "Point", "coordinates": {coords}}}}}"#)
        })
        .collect();
    let doc = format!(
        r#"{{"type": "FeatureCollection", "features": [{}]}}"#,
        features.join(",")
    );
    let f = load_str(&doc, &LoadOptions::planar()).unwrap();
    assert_eq!(f.unit_count(), 97);
    let paths: Vec<&str> = f.issues().iter().map(|i| i.path.as_str()).collect();
    assert_eq!(
        paths,
        [
            "features[17].geometry.coordinates[0]",
            "features[42].geometry.coordinates",
            "features[99].geometry.coordinates[1]",
        ]
    );
    for u in f.units() {
        let i = u.properties["i"].as_u64().unwrap() as usize;
        assert!(!bad.contains(&i), "bad feature {i} loaded");
        assert_eq!(u.path, format!("features[{i}]"));
    }
}

#[test]
fn geometry_collection_with_one_bad_child_is_rejected_whole() {
    let doc = one(r#"{"type": "GeometryCollection", "geometries": [
            {"type": "Point", "coordinates": [0, 0]},
            {"type": "LineString", "coordinates": [[0, 0], [1, 1]], "repulsion": [[1, 2], [2, 1]]},
            {"type": "Point", "coordinates": [5, 5]}]}"#);
    match load_str(&doc, &LoadOptions::planar()) {
        Err(LoadError::NothingLoaded(issues)) => {
            assert_eq!(issues.len(), 1);
            assert_eq!(
                issues[0].path,
                "features[0].geometry.geometries[1].repulsion"
            );
            assert!(
                issues[0].message.contains("positive definite"),
                "{:?}",
                issues[0]
            );
        }
        other => panic!("expected the only feature to be rejected, got {other:?}"),
    }
}

#[test]
fn all_features_bad_is_nothing_loaded_with_every_issue() {
    let doc = r#"{"type": "FeatureCollection", "features": [
        {"type": "Feature", "geometry": {"type": "Point", "coordinates": [1]}},
        {"type": "Feature", "geometry": {"type": "Hexagon", "coordinates": [1, 1]}},
        {"type": "Feature", "geometry": null},
        {"type": "Feature", "geometry": {"type": "Point", "coordinates": [0, 0], "repulsion": [[0, 0], [0, 0]]}},
        {"type": "Feature", "geometry": {"type": "Point", "coordinates": ["a", 0]}}]}"#;
    match load_str(doc, &LoadOptions::planar()) {
        Err(e @ LoadError::NothingLoaded(_)) => {
            let LoadError::NothingLoaded(issues) = &e else {
                unreachable!()
            };
            assert_eq!(issues.len(), 5);
            let msg = e.to_string();
            assert!(
                msg.starts_with("no feature could be loaded (5 rejected)"),
                "{msg}"
            );
            assert!(msg.contains("features[0].geometry.coordinates: "), "{msg}");
            assert!(msg.contains("and 2 more"), "{msg}");
        }
        other => panic!("expected NothingLoaded, got {other:?}"),
    }
}

#[test]
fn non_feature_entries_are_reported_not_dropped() {
    let doc = r#"[5, "x", {"type": "Point", "coordinates": [0, 0]}, {"properties": {}}, {"type": "Polygon2"}]"#;
    let f = load_str(doc, &LoadOptions::planar()).unwrap();
    assert_eq!(f.unit_count(), 1);
    let paths: Vec<&str> = f.issues().iter().map(|i| i.path.as_str()).collect();
    assert_eq!(paths, ["[0]", "[1]", "[3]", "[4].type"]);
    for i in f.issues() {
        assert_readable(&i.message, &i.path);
    }
}

// ---------------------------------------------------------------------------------------------
// Encodings

#[test]
fn byte_order_mark_is_ignored() {
    let text = "\u{feff}{\"type\": \"Point\", \"coordinates\": [0, 0]}";
    assert_eq!(
        load_str(text, &LoadOptions::planar()).unwrap().unit_count(),
        1
    );
    assert_eq!(
        load_bytes(text.as_bytes(), &LoadOptions::planar())
            .unwrap()
            .unit_count(),
        1
    );
}

#[test]
fn non_utf8_bytes_are_an_error() {
    let mut bytes = br#"{"type": "Feature", "properties": {"name": "caf"#.to_vec();
    bytes.push(0xE9); // Latin-1 é
    bytes.extend_from_slice(br#""}, "geometry": {"type": "Point", "coordinates": [0, 0]}}"#);
    match load_bytes(&bytes, &LoadOptions::planar()) {
        Err(e @ LoadError::NotJson(_)) => {
            let msg = e.to_string();
            assert!(msg.contains("UTF-8"), "{msg}");
            assert!(
                msg.contains(&format!(
                    "offset {}",
                    bytes.iter().position(|&b| b == 0xE9).unwrap()
                )),
                "{msg}"
            );
        }
        other => panic!("expected NotJson, got {other:?}"),
    }
}

// ---------------------------------------------------------------------------------------------
// No panics on mangled input

#[test]
fn mangled_documents_never_panic() {
    let base = r#"{"type": "FeatureCollection", "features": [
        {"type": "Feature", "geometry": {"type": "MultiEllipse", "coordinates": [[0, 0], [5, 5]],
          "shape": [[[1, 0.5], [0, 1]], [[2, 0], [0, 1]]], "repulsion": [[4, 1.5], [1.5, 2]]}},
        {"type": "Feature", "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [4, 0], [4, 4], [0, 0]]]}},
        {"type": "Feature", "geometry": {"type": "GeometryCollection", "geometries": [
          {"type": "Rectangle", "coordinates": [[0, 0], [1, 1]]},
          {"type": "LineString", "coordinates": [[0, 0], [1, 1, 2]]}]}}]}"#;
    let bytes = base.as_bytes();
    let alphabet = b"[]{},:\"0123456789.-eE nul";
    let mut seed: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next = || {
        seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (seed >> 33) as usize
    };
    for _ in 0..3000 {
        let mut m = bytes.to_vec();
        for _ in 0..1 + next() % 4 {
            let at = next() % m.len();
            match next() % 3 {
                0 => m[at] = alphabet[next() % alphabet.len()],
                1 => {
                    m.remove(at);
                }
                _ => m.insert(at, alphabet[next() % alphabet.len()]),
            }
        }
        for mode in [CoordMode::Planar, CoordMode::LonLat] {
            let opts = LoadOptions {
                coordinates: mode,
                ..LoadOptions::default()
            };
            if let Ok(f) = load_bytes(&m, &opts) {
                let v = f.value_at(rgeofield::DVec2::new(0.5, 0.5));
                assert!((0.0..=1.0).contains(&v), "value {v}");
                assert!(f.gradient_at(rgeofield::DVec2::new(2.0, 0.5)).is_finite());
            }
        }
    }
}

#[test]
fn a_repeated_key_is_an_error_not_the_last_one_wins() {
    let text = r#"{"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [0, 0]},
         "geometry": {"type": "Point", "coordinates": [5, 5]}}]}"#;
    match load_str(text, &LoadOptions::planar()) {
        Err(LoadError::NotJson(m)) => {
            assert!(
                m.contains("\"geometry\" appears twice") && m.contains("line 3"),
                "{m}"
            )
        }
        other => panic!("expected a JSON error, got {other:?}"),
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
