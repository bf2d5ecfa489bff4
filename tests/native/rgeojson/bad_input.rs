//! Bad input: every rejection says where (JSON path) and why, the rest still loads, and whole
//! documents that cannot be used fail with one [`LoadError`] whose message a person can act on.

use super::table;
use crate::common::rng::Rng;
use rgeofield::{load_bytes, load_str, CoordMode, Issue, LoadError, LoadOptions, Severity};

/// The issues of a load, whether some features loaded or none did.
pub(super) fn issues_of(text: &str, opts: &LoadOptions) -> Vec<Issue> {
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

/// The bad-feature table: one geometry per case, with its coordinate mode, the path of its one
/// issue and fragments of the message.
const FEATURES: &str = "tests/fixtures/bad_input/features.txt";
/// Its cases (a shorter table is a lost case, not a pass).
const FEATURE_CASES: usize = 39;

/// One bad feature: (what, geometry, load options, expected issue path, message fragments).
struct IssueCase {
    what: String,
    geometry: String,
    opts: LoadOptions,
    path: String,
    says: Vec<String>,
}

fn issue_cases() -> Vec<IssueCase> {
    let cases = table::read(FEATURES, &["mode", "path", "says"]);
    assert_eq!(cases.len(), FEATURE_CASES, "cases in {FEATURES}");
    cases
        .iter()
        .map(|c| IssueCase {
            what: format!("{} ({})", c.what, c.at),
            geometry: c.document.clone(),
            opts: LoadOptions {
                coordinates: match c.one("mode") {
                    "planar" => CoordMode::Planar,
                    "lonlat" => CoordMode::LonLat,
                    other => panic!("{}: mode {other:?}", c.at),
                },
                ..LoadOptions::default()
            },
            path: c.one("path").to_string(),
            says: c.all("says").into_iter().map(str::to_string).collect(),
        })
        .collect()
}

#[test]
fn each_bad_feature_is_reported_at_its_path() {
    for IssueCase {
        what,
        geometry,
        opts,
        path,
        says,
    } in issue_cases()
    {
        let issues = issues_of(&one(&geometry), &opts);
        assert_eq!(issues.len(), 1, "{what}: {issues:?}");
        assert_eq!(issues[0].path, path, "{what}: path of {:?}", issues[0]);
        assert_eq!(issues[0].severity, Severity::Error, "{what}: rejects");
        for needle in &says {
            assert!(
                issues[0].message.contains(needle.as_str()),
                "{what}: {:?} lacks {needle:?}",
                issues[0].message
            );
        }
    }
}

#[test]
fn a_bad_feature_next_to_a_good_one_does_not_stop_it() {
    for IssueCase {
        what,
        geometry,
        opts,
        ..
    } in issue_cases()
    {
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
    for IssueCase {
        what,
        geometry,
        opts,
        path,
        ..
    } in issue_cases()
    {
        for issue in issues_of(&one(&geometry), &opts) {
            assert_readable(&issue.message, &what);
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

/// The unusable-document table: each document, the kind of its error, fragments of the message.
const DOCUMENTS: &str = "tests/fixtures/bad_input/documents.txt";
const DOCUMENT_CASES: usize = 13;

/// (what, document, the error's kind, message fragments).
type DocCase = (String, String, fn(&LoadError) -> bool, Vec<String>);

fn is_not_json(e: &LoadError) -> bool {
    matches!(e, LoadError::NotJson(_))
}
fn is_not_rgeojson(e: &LoadError) -> bool {
    matches!(e, LoadError::NotRGeoJson(_))
}
fn is_any(_: &LoadError) -> bool {
    true
}

/// The table's cases, then two generated ones too large for it.
fn doc_cases() -> Vec<DocCase> {
    let cases = table::read(DOCUMENTS, &["error", "says"]);
    assert_eq!(cases.len(), DOCUMENT_CASES, "cases in {DOCUMENTS}");
    let mut out: Vec<DocCase> = cases
        .iter()
        .map(|c| {
            let kind: fn(&LoadError) -> bool = match c.one("error") {
                "json" => is_not_json,
                "rgeojson" => is_not_rgeojson,
                other => panic!("{}: error {other:?}", c.at),
            };
            let says = c.all("says").into_iter().map(str::to_string).collect();
            (
                format!("{} ({})", c.what, c.at),
                c.document.clone(),
                kind,
                says,
            )
        })
        .collect();
    out.push((
        "10 000-deep arrays".into(),
        format!("{}{}", "[".repeat(10_000), "]".repeat(10_000)),
        is_any,
        Vec::new(),
    ));
    out.push((
        "10 000-deep collections".into(),
        deep_collections(10_000),
        is_any,
        Vec::new(),
    ));
    out
}

/// `n` GeometryCollections nested in text, a point in the innermost.
pub(super) fn deep_collections(n: usize) -> String {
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
        assert_readable(&msg, &what);
        for needle in &needles {
            assert!(
                msg.contains(needle.as_str()),
                "{what}: {msg:?} lacks {needle:?}"
            );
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
    let mut r = Rng(0x2545_f491_4f6c_dd1d);
    for _ in 0..3000 {
        let mut m = bytes.to_vec();
        for _ in 0..1 + r.below(4) {
            let at = r.below(m.len());
            match r.below(3) {
                0 => m[at] = *r.pick(alphabet),
                1 => {
                    m.remove(at);
                }
                _ => m.insert(at, *r.pick(alphabet)),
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
