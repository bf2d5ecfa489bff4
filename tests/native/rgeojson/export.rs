//! `Field::to_geojson` (format §1.10): each export, in either encoding, loads back as the same
//! field — values on a grid equal to 1e-12, the same units with the same kinds, ids and
//! properties, nothing reported — for every geometry type and both coordinate modes; the
//! standard encoding is RFC 7946 throughout and survives a store that keeps only standard
//! geometry members.

use rgeofield::{load_str, CoordMode, DVec2, Encoding, Field, LoadOptions, MARKER};
use serde_json::{json, Value};

/// One feature per geometry type (plane coordinates; `lonlat` scales them, below).
fn features() -> Vec<Value> {
    let b = json!([[2, 0.5], [0.5, 1]]);
    let geometries = [
        json!({"type": "Point", "coordinates": [1, 2]}),
        json!({"type": "MultiPoint", "coordinates": [[1, 2], [3, 1]], "repulsion": [[3, 0], [0, 2]]}),
        json!({"type": "LineString", "coordinates": [[0, 0], [2, 1], [3, 3, 9]]}),
        json!({"type": "MultiLineString", "coordinates": [[[0, 0], [1, 1]], [[2, 0], [3, 1]]]}),
        json!({"type": "Rectangle", "coordinates": [[3, 2], [0.5, -1]], "repulsion": [[2, 0], [0, 0.5]]}),
        json!({"type": "MultiRectangle", "coordinates": [[[0, 0], [1, 1]], [[2, 2], [4, 3]]]}),
        json!({"type": "Ellipse", "coordinates": [1, 1], "shape": b}),
        json!({"type": "MultiEllipse", "coordinates": [[1, 1], [3, 2]], "shape": b}),
        json!({"type": "MultiEllipse", "coordinates": [[1, 1], [3, 2]], "shape": [b, [[1, 0], [0, 3]]]}),
        json!({"type": "Polygon", "coordinates": [[[0, 0], [4, 0], [4, 4], [0, 4]], [[1, 1], [2, 1], [2, 2], [1, 1]]]}),
        json!({"type": "Polygon", "coordinates": [[0, 0], [3, 0], [0, 3]]}),
        json!({"type": "MultiPolygon", "coordinates": [[[[0, 0], [2, 0], [0, 2], [0, 0]]], [[[3, 3], [4, 3], [4, 4]]]]}),
        json!({"type": "GeometryCollection", "repulsion": [[2, 0], [0, 2]], "geometries": [
            {"type": "Rectangle", "coordinates": [[0, 0], [1, 1]]},
            {"type": "Point", "coordinates": [3, 3], "repulsion": [[1, 0], [0, 4]]},
            {"type": "GeometryCollection", "geometries": [{"type": "Ellipse", "coordinates": [2, 0], "shape": b}]}]}),
    ];
    geometries
        .into_iter()
        .enumerate()
        .map(|(i, g)| {
            let props = if i % 3 == 0 {
                json!({"name": format!("f{i}"), "altitude": {"upper": 120}})
            } else if i % 3 == 1 {
                json!({"time": {"start": "2026-06-01T00:00:00Z", "end": "2026-06-02T00:00:00Z"}})
            } else {
                Value::Null
            };
            json!({"type": "Feature", "id": i, "properties": props, "geometry": g})
        })
        .collect()
}

/// The plane document moved to degrees near Lafayette (0.01° per unit; matrices in m², ×1e6).
fn to_lonlat(v: &Value, key: Option<&str>) -> Value {
    match v {
        Value::Array(a)
            if key == Some("coordinates") && a.first().is_some_and(Value::is_number) =>
        {
            let n = |k: usize| a.get(k).and_then(Value::as_f64).unwrap_or(0.0);
            let mut p = vec![json!(-86.9 + 0.01 * n(0)), json!(40.4 + 0.01 * n(1))];
            p.extend(a.get(2).cloned());
            Value::Array(p)
        }
        Value::Array(a)
            if matches!(key, Some("shape" | "repulsion"))
                && a.first()
                    .is_some_and(|r| r.get(0).is_some_and(Value::is_number)) =>
        {
            let m: Vec<Value> = a
                .iter()
                .map(|r| {
                    json!(r
                        .as_array()
                        .unwrap()
                        .iter()
                        .map(|x| x.as_f64().unwrap() * 1e6)
                        .collect::<Vec<_>>())
                })
                .collect();
            Value::Array(m)
        }
        Value::Array(a) => Value::Array(a.iter().map(|x| to_lonlat(x, key)).collect()),
        Value::Object(o) => Value::Object(
            o.iter()
                .map(|(k, x)| (k.clone(), to_lonlat(x, Some(k))))
                .collect(),
        ),
        other => other.clone(),
    }
}

fn cases() -> Vec<(CoordMode, Value, Vec<DVec2>)> {
    let fc = json!({"type": "FeatureCollection", "features": features()});
    let mut planar_grid = Vec::new();
    let mut lonlat_grid = Vec::new();
    for i in 0..=40 {
        for j in 0..=40 {
            let (x, y) = (-2.0 + 0.175 * i as f64, -2.0 + 0.175 * j as f64);
            planar_grid.push(DVec2::new(x, y));
            lonlat_grid.push(DVec2::new(-86.9 + 0.01 * x, 40.4 + 0.01 * y));
        }
    }
    vec![
        (CoordMode::Planar, fc.clone(), planar_grid),
        (CoordMode::LonLat, to_lonlat(&fc, None), lonlat_grid),
    ]
}

fn options(mode: CoordMode) -> LoadOptions {
    LoadOptions {
        coordinates: mode,
        cutoff: 0.0,
        ..LoadOptions::default()
    }
}

/// `b` is the field of `a` read again: same units (kind, id, properties), values to 1e-12.
fn assert_same(a: &Field, b: &Field, grid: &[DVec2], what: &str) {
    assert!(b.issues().is_empty(), "{what}: {:?}", b.issues());
    assert_eq!(a.unit_count(), b.unit_count(), "{what}");
    for (u, v) in a.units().iter().zip(b.units()) {
        assert_eq!(u.kind, v.kind, "{what}: {}", u.path);
        assert_eq!(u.id, v.id, "{what}: {}", u.path);
        assert_eq!(u.properties, v.properties, "{what}: {}", u.path);
        assert_eq!(u.altitude, v.altitude, "{what}: {}", u.path);
    }
    let t = rgeofield::Field::unit_values_at;
    for &p in grid {
        let (x, y) = (a.value_at(p), b.value_at(p));
        assert!((x - y).abs() <= 1e-12, "{what}: at {p}: {x} vs {y}");
        let (ux, uy) = (t(a, p), t(b, p));
        assert_eq!(ux.len(), uy.len(), "{what}: at {p}");
    }
}

const STANDARD: [&str; 7] = [
    "Point",
    "MultiPoint",
    "LineString",
    "MultiLineString",
    "Polygon",
    "MultiPolygon",
    "GeometryCollection",
];

/// Every geometry is RFC 7946's, rings closed with at least 4 positions; returns the geometry
/// with only the standard members (what a GeoJSON store keeps).
fn standard_only(g: &Value) -> Value {
    let kind = g["type"].as_str().unwrap();
    assert!(STANDARD.contains(&kind), "{kind} is not RFC 7946");
    if kind == "GeometryCollection" {
        let members = g["geometries"]
            .as_array()
            .unwrap()
            .iter()
            .map(standard_only);
        return json!({"type": kind, "geometries": members.collect::<Vec<_>>()});
    }
    let rings: Vec<&Value> = match kind {
        "Polygon" => g["coordinates"].as_array().unwrap().iter().collect(),
        "MultiPolygon" => g["coordinates"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|p| p.as_array().unwrap())
            .collect(),
        _ => Vec::new(),
    };
    for r in rings {
        let r = r.as_array().unwrap();
        assert!(r.len() >= 4 && r.first() == r.last(), "ring {r:?}");
    }
    json!({"type": kind, "coordinates": g["coordinates"]})
}

#[test]
fn each_export_loads_back_as_the_same_field() {
    for (mode, doc, grid) in cases() {
        let f = load_str(&doc.to_string(), &options(mode)).unwrap();
        assert!(f.issues().is_empty(), "{mode:?}: {:?}", f.issues());
        assert_eq!(f.unit_count(), features().len());
        for encoding in [Encoding::RGeoJson, Encoding::Standard] {
            let text = f.to_geojson(encoding).unwrap();
            let what = format!("{mode:?} {encoding:?}");
            let g = load_str(&text, &options(mode)).unwrap_or_else(|e| panic!("{what}: {e}"));
            assert_same(&f, &g, &grid, &what);
            // And once more: an export of the reloaded field is the same text.
            assert_eq!(g.to_geojson(encoding).unwrap(), text, "{what}: stable");
        }
    }
}

#[test]
fn the_standard_encoding_is_rfc_7946_and_survives_a_store() {
    for (mode, doc, grid) in cases() {
        let f = load_str(&doc.to_string(), &options(mode)).unwrap();
        let mut exported: Value =
            serde_json::from_str(&f.to_geojson(Encoding::Standard).unwrap()).unwrap();
        for feature in exported["features"].as_array_mut().unwrap() {
            let stored = standard_only(&feature["geometry"]);
            feature["geometry"] = stored;
        }
        let g = load_str(&exported.to_string(), &options(mode)).unwrap();
        assert_same(&f, &g, &grid, &format!("{mode:?} stored"));
        // A Rectangle stays a Rectangle unit, not a polygon.
        assert_eq!(g.units()[4].kind, "Rectangle");
        assert_eq!(exported["features"][4]["geometry"]["type"], "Polygon");
        assert_eq!(
            exported["features"][4]["properties"][MARKER]["type"],
            "Rectangle"
        );
    }
}

#[test]
fn an_option_repulsion_is_written_out() {
    let doc = r#"{"dbs": {"H": [{"geometry": {"type": "Point", "coordinates": [-86.9, 40.4]}}],
                  "S": [{"geometry": {"type": "Ellipse", "coordinates": [-86.91, 40.41], "shape": [[1e4, 0], [0, 4e4]]}}]}}"#;
    let opts = LoadOptions {
        default_repulsion: Some([[9e4, 0.0], [0.0, 4e4]]),
        collection_repulsion: vec![("H".into(), [[1e6, 0.0], [0.0, 1e6]])],
        ..LoadOptions::default()
    };
    let f = load_str(doc, &opts).unwrap();
    let grid: Vec<DVec2> = (0..400)
        .map(|k| {
            DVec2::new(
                -86.93 + 0.0001 * (k % 20) as f64 * 2.5,
                40.38 + 0.0001 * (k / 20) as f64 * 2.5,
            )
        })
        .collect();
    for encoding in [Encoding::RGeoJson, Encoding::Standard] {
        let g = load_str(&f.to_geojson(encoding).unwrap(), &LoadOptions::default()).unwrap();
        for &p in &grid {
            assert!(
                (f.value_at(p) - g.value_at(p)).abs() <= 1e-12,
                "{encoding:?} at {p}"
            );
        }
    }
}

#[test]
fn a_marker_that_does_not_fit_its_geometry_is_an_issue_at_its_path() {
    let bad = [
        (
            json!({"type": "Ellipse"}),
            json!({"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [0, 1], [0, 0]]]}),
            "geometry.type",
        ),
        (
            json!({"type": "Ellipse"}),
            json!({"type": "Point", "coordinates": [0, 0]}),
            "properties.rgeojson:geometry",
        ),
        (
            json!({"type": "Rectangle"}),
            json!({"type": "Polygon", "coordinates": [[[0, 0], [2, 0], [1, 1], [0, 1], [0, 0]]]}),
            "geometry.coordinates",
        ),
        (
            json!({"type": "Circle"}),
            json!({"type": "Point", "coordinates": [0, 0]}),
            "properties.rgeojson:geometry.type",
        ),
        (
            json!({"type": "Point", "extent": 5}),
            json!({"type": "Point", "coordinates": [0, 0]}),
            "properties.rgeojson:geometry.extent",
        ),
    ];
    for (marker, geometry, path) in bad {
        let doc = json!({"type": "FeatureCollection", "features": [
            {"type": "Feature", "properties": {MARKER: marker}, "geometry": geometry},
            {"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [5, 5]}}]});
        let f = load_str(&doc.to_string(), &LoadOptions::planar()).unwrap();
        assert_eq!(f.unit_count(), 1, "{marker}");
        assert_eq!(f.issues().len(), 1, "{marker}");
        assert_eq!(
            f.issues()[0].path,
            format!("features[0].{path}"),
            "{marker}: {}",
            f.issues()[0]
        );
    }
}

/// The bundled demo dataset in the standard encoding (what the pygeoapi set-up serves) is the
/// same field, every geometry RFC 7946.
#[test]
fn the_bundled_dataset_converts_to_the_standard_encoding() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/www/data/lafayette.rgeojson");
    let text = std::fs::read_to_string(path).unwrap();
    let opts = LoadOptions::default();
    let f = load_str(&text, &opts).unwrap();
    assert!(f.issues().is_empty(), "{:?}", f.issues());
    let standard = f.to_geojson(Encoding::Standard).unwrap();
    let doc: Value = serde_json::from_str(&standard).unwrap();
    for feature in doc["features"].as_array().unwrap() {
        standard_only(&feature["geometry"]);
    }
    let g = load_str(&standard, &opts).unwrap();
    let grid: Vec<DVec2> = (0..2500)
        .map(|k| {
            DVec2::new(
                -86.97 + 0.0016 * (k % 50) as f64,
                40.38 + 0.0014 * (k / 50) as f64,
            )
        })
        .collect();
    assert_same(&f, &g, &grid, "lafayette");
}
