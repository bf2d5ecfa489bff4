//! Collapsed polygon rings (format §1.7): a ring of fewer than 3 distinct positions loads with
//! a warning and restricts as the segment or point it collapsed to, with the same repulsion.

use crate::field::units::{assert_same_field, grid, lonlat, planar};
use rgeofield::{load_str, DVec2, Field, LoadOptions, Severity};

/// A feature holding `geometry`, in a FeatureCollection.
fn doc(geometry: &str) -> String {
    format!(
        r#"{{"type": "FeatureCollection", "features": [{{"type": "Feature", "properties": {{"name": "b"}}, "geometry": {geometry}}}]}}"#
    )
}

/// One warning at `path`, the feature loaded as one unit, nothing rejected.
fn assert_one_warning(f: &Field, path: &str, says: &str) {
    assert_eq!(f.unit_count(), 1, "{:?}", f.issues());
    assert_eq!(f.issues().len(), 1, "{:?}", f.issues());
    let w = &f.issues()[0];
    assert_eq!(w.severity, Severity::Warning, "{w:?}");
    assert_eq!(w.path, path);
    assert!(w.message.contains(says), "{:?} lacks {says:?}", w.message);
    let c = &f.collection_counts()[0];
    assert_eq!(
        (c.loaded, c.rejected),
        (1, 0),
        "received = loaded + rejected"
    );
}

#[test]
fn a_multipolygon_with_a_collapsed_ring_loads_and_restricts_along_it() {
    let rep = r#""repulsion": [[2, 0.5], [0.5, 1]]"#;
    // The second polygon collapsed to a back-and-forth between two positions.
    let collapsed = doc(&format!(
        r#"{{"type": "MultiPolygon", {rep}, "coordinates": [
            [[[0, 0], [4, 0], [4, 3], [0, 0]]],
            [[[8, 1], [9, 3], [8, 1], [9, 3], [8, 1]]]]}}"#
    ));
    let same = doc(&format!(
        r#"{{"type": "GeometryCollection", {rep}, "geometries": [
            {{"type": "Polygon", "coordinates": [[[0, 0], [4, 0], [4, 3], [0, 0]]]}},
            {{"type": "LineString", "coordinates": [[8, 1], [9, 3]]}}]}}"#
    ));
    let (f, g) = (planar(&collapsed), planar(&same));
    assert_one_warning(
        &f,
        "features[0].geometry.coordinates[1][0]",
        "found 2; read as the segment",
    );
    assert!(g.issues().is_empty());
    assert_same_field(&f, &g, &grid(-3.0, 12.0, -3.0, 6.0, 45), "planar");
    // Along the collapsed ring the field is 1, as on a line.
    assert_eq!(f.value_at(DVec2::new(8.5, 2.0)), 1.0);
}

#[test]
fn a_ring_of_one_position_is_a_point_in_both_modes() {
    let collapsed = doc(r#"{"type": "MultiPolygon", "coordinates": [
            [[[-86.9, 40.4], [-86.8, 40.4], [-86.8, 40.5], [-86.9, 40.4]]],
            [[[-86.7, 40.45], [-86.7, 40.45], [-86.7, 40.45], [-86.7, 40.45]]]]}"#);
    let same = doc(r#"{"type": "GeometryCollection", "geometries": [
            {"type": "Polygon", "coordinates": [[[-86.9, 40.4], [-86.8, 40.4], [-86.8, 40.5], [-86.9, 40.4]]]},
            {"type": "Point", "coordinates": [-86.7, 40.45]}]}"#);
    let (f, g) = (lonlat(&collapsed), lonlat(&same));
    assert_one_warning(
        &f,
        "features[0].geometry.coordinates[1][0]",
        "found 1; read as the point",
    );
    assert_same_field(&f, &g, &grid(-86.95, -86.65, 40.35, 40.55, 40), "lonlat");
}

#[test]
fn a_collapsed_hole_is_its_segment_and_a_lone_collapsed_ring_still_loads() {
    // A hole that collapsed covers no area: the polygon is whole, the segment restricts.
    let f = planar(&doc(
        r#"{"type": "Polygon", "coordinates": [[[0, 0], [6, 0], [6, 6], [0, 6]], [[2, 2], [3, 3], [2, 2]]]}"#,
    ));
    let g = planar(&doc(r#"{"type": "GeometryCollection", "geometries": [
            {"type": "Polygon", "coordinates": [[[0, 0], [6, 0], [6, 6], [0, 6]]]},
            {"type": "LineString", "coordinates": [[2, 2], [3, 3]]}]}"#));
    assert_one_warning(&f, "features[0].geometry.coordinates[1]", "found 2");
    assert_same_field(&f, &g, &grid(-2.0, 8.0, -2.0, 8.0, 30), "hole");
    // A Polygon whose only ring collapsed is its segment.
    let f = planar(&doc(
        r#"{"type": "Polygon", "coordinates": [[[1, 1], [2, 1], [1, 1]]]}"#,
    ));
    let g = planar(&doc(
        r#"{"type": "LineString", "coordinates": [[1, 1], [2, 1]]}"#,
    ));
    assert_one_warning(&f, "features[0].geometry.coordinates[0]", "found 2");
    assert_same_field(&f, &g, &grid(-1.0, 4.0, -1.0, 3.0, 30), "lone ring");
}

/// Opt-in: `RGEOFIELD_REAL_DIR=DIR cargo test --test native rgeojson::rings -- --nocapture`
/// loads every `*.geojson` of DIR (public boundary and facility files) in `lonlat` mode and
/// prints how many features loaded, were rejected, and how many rings collapsed; received =
/// loaded + rejected in each.
#[test]
fn real_files_lose_nothing_to_collapsed_rings() {
    let Some(dir) = std::env::var_os("RGEOFIELD_REAL_DIR").filter(|d| !d.is_empty()) else {
        eprintln!("RGEOFIELD_REAL_DIR is not set: the real-file check is skipped");
        return;
    };
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot read {dir:?}: {e}"))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "geojson"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no *.geojson in {dir:?}");
    for path in files {
        let text = std::fs::read_to_string(&path).unwrap();
        let received = serde_json::from_str::<serde_json::Value>(&text).unwrap()["features"]
            .as_array()
            .map_or(0, Vec::len);
        let f = load_str(&text, &LoadOptions::default()).unwrap();
        let errors = f.issues().iter().filter(|i| i.is_error()).count();
        let collapsed = f
            .issues()
            .iter()
            .filter(|i| !i.is_error() && i.message.contains("distinct positions"))
            .count();
        eprintln!(
            "{}: {received} received, {} loaded, {errors} rejected, {collapsed} collapsed rings",
            path.display(),
            f.unit_count()
        );
        assert_eq!(f.unit_count() + errors, received, "{}", path.display());
    }
}
