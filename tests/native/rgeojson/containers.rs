//! Each accepted container, coordinate mode and load option (format §1–2), one behaviour per
//! test; values computed by hand from format §3.

use crate::field::units::{assert_close, assert_same_field, e, grid, lonlat, planar, DEG, R};
use rgeofield::{load_str, load_value, Combine, DVec2, LoadOptions};

// ---------------------------------------------------------------------------------------------
// Positions and coordinate modes

#[test]
fn altitude_is_ignored() {
    let pairs = [
        (
            r#"{"type": "Point", "coordinates": [1, 2, 300]}"#,
            r#"{"type": "Point", "coordinates": [1, 2]}"#,
        ),
        (
            r#"{"type": "LineString", "coordinates": [[0, 0, 5], [3, 1, -2.5]]}"#,
            r#"{"type": "LineString", "coordinates": [[0, 0], [3, 1]]}"#,
        ),
        (
            r#"{"type": "Polygon", "coordinates": [[[0, 0, 1], [3, 0, 1], [0, 3, 1], [0, 0, 1]]]}"#,
            r#"{"type": "Polygon", "coordinates": [[[0, 0], [3, 0], [0, 3], [0, 0]]]}"#,
        ),
        (
            r#"{"type": "Ellipse", "coordinates": [1, 1, 99], "shape": [[2, 0], [0, 1]]}"#,
            r#"{"type": "Ellipse", "coordinates": [1, 1], "shape": [[2, 0], [0, 1]]}"#,
        ),
    ];
    for (with, without) in pairs {
        let (a, b) = (planar(with), planar(without));
        assert!(a.issues().is_empty(), "{with}: {:?}", a.issues());
        assert_same_field(&a, &b, &grid(-3.0, 6.0, -3.0, 6.0, 30), with);
    }
}

#[test]
fn lonlat_default_kernel_is_250_m_north_and_east() {
    let (lon, lat) = (-86.92, 40.42);
    let f = lonlat(r#"{"type": "Point", "coordinates": [-86.92, 40.42]}"#);
    let dlat = 250.0 / (R * DEG);
    let dlon = 250.0 / (R * (lat * DEG).cos() * DEG);
    for (what, p) in [
        ("north", DVec2::new(lon, lat + dlat)),
        ("south", DVec2::new(lon, lat - dlat)),
        ("east", DVec2::new(lon + dlon, lat)),
        ("west", DVec2::new(lon - dlon, lat)),
    ] {
        assert!(
            (f.value_at(p) - e(1.0)).abs() < 1e-9,
            "250 m {what}: {}",
            f.value_at(p)
        );
    }
    let ne = DVec2::new(lon + dlon, lat + dlat); // √2·250 m away: q = 2
    assert!(
        (f.value_at(ne) - e(2.0)).abs() < 1e-9,
        "north-east: {}",
        f.value_at(ne)
    );
}

#[test]
fn lonlat_rectangle_is_axis_aligned_in_its_centre_frame() {
    // Frame at the box centre φr = 40.425: a point 250 m beyond the east face (at φr) and one
    // 250 m beyond the north face are both at q = 1 with the default kernel.
    let f = lonlat(r#"{"type": "Rectangle", "coordinates": [[-86.92, 40.42], [-86.91, 40.43]]}"#);
    let phi_r: f64 = 40.425;
    let east = DVec2::new(-86.91 + 250.0 / (R * (phi_r * DEG).cos() * DEG), phi_r);
    let north = DVec2::new(-86.915, 40.43 + 250.0 / (R * DEG));
    assert!(
        (f.value_at(east) - e(1.0)).abs() < 1e-9,
        "east: {}",
        f.value_at(east)
    );
    assert!(
        (f.value_at(north) - e(1.0)).abs() < 1e-9,
        "north: {}",
        f.value_at(north)
    );
    assert_eq!(f.value_at(DVec2::new(-86.915, 40.425)), 1.0, "inside");
}

#[test]
fn lonlat_ellipse_shape_is_in_metres() {
    // B = diag(500, 300) m; 600 m east of the centre: g = 100 m, q = 100²/250².
    let (lon, lat) = (8.5, 47.3);
    let f =
        lonlat(r#"{"type": "Ellipse", "coordinates": [8.5, 47.3], "shape": [[500, 0], [0, 300]]}"#);
    let east = DVec2::new(lon + 600.0 / (R * (lat * DEG).cos() * DEG), lat);
    assert!(
        (f.value_at(east) - e(0.16)).abs() < 1e-9,
        "east: {}",
        f.value_at(east)
    );
    let north_inside = DVec2::new(lon, lat + 290.0 / (R * DEG));
    assert_eq!(f.value_at(north_inside), 1.0);
}

// ---------------------------------------------------------------------------------------------
// Options

#[test]
fn default_repulsion_override_applies_only_without_own_repulsion() {
    let opts = LoadOptions {
        default_repulsion: Some([[4.0, 0.0], [0.0, 4.0]]),
        ..LoadOptions::planar()
    };
    let f = load_str(
        r#"[{"type": "Point", "coordinates": [0, 0]},
            {"type": "Point", "coordinates": [100, 0], "repulsion": [[1, 0], [0, 1]]}]"#,
        &opts,
    )
    .unwrap();
    assert_close(f.value_at(DVec2::new(2.0, 0.0)), e(1.0), "default 4·I");
    assert_close(f.value_at(DVec2::new(101.0, 0.0)), e(1.0), "own I");
}

#[test]
fn planar_default_repulsion_is_identity() {
    let f = planar(r#"{"type": "Point", "coordinates": [0, 0]}"#);
    assert_close(f.value_at(DVec2::new(1.0, 0.0)), e(1.0), "A = I");
}

const BACKEND: &str = r#"{
  "search": {"longitude": -86.9081, "latitude": 40.4259, "radius": 4750.0},
  "dbs": {
    "AVIATIONFACILITIES": [{"geometry": {"type": "Point", "coordinates": [-86.9370, 40.4123]}}],
    "FIRESTATIONS": [
      {"geometry": {"type": "Point", "coordinates": [-86.8950, 40.4190]}},
      {"geometry": {"type": "Point", "coordinates": [-86.8731, 40.4010]}}],
    "HOSPITALS": [{"geometry": {"type": "Point", "coordinates": [-86.8880, 40.4195]},
                   "properties": {"name": "IU Health Arnett"}}]
  }
}"#;

#[test]
fn collection_repulsion_overrides_the_default_for_its_collection() {
    let opts = LoadOptions {
        collection_repulsion: vec![("HOSPITALS".into(), [[1e6, 0.0], [0.0, 1e6]])],
        ..LoadOptions::default()
    };
    let f = load_str(BACKEND, &opts).unwrap();
    let north_1km = |lon: f64, lat: f64| DVec2::new(lon, lat + 1000.0 / (R * DEG));
    let hospital = f.value_at(north_1km(-86.8880, 40.4195));
    assert!(
        (hospital - e(1.0)).abs() < 1e-9,
        "hospital, 1000 m kernel: {hospital}"
    );
    let airport = f.value_at(north_1km(-86.9370, 40.4123));
    assert!(
        (airport - e(16.0)).abs() < 1e-9,
        "airport, 250 m default: {airport}"
    );
}

#[test]
fn combine_union_is_one_minus_product_and_max_is_max() {
    let doc = r#"[{"type": "Point", "coordinates": [0, 0]},
                  {"type": "Point", "coordinates": [2, 0], "repulsion": [[2, 0], [0, 2]]}]"#;
    let max = planar(doc);
    let union = load_str(
        doc,
        &LoadOptions {
            combine: Combine::Union,
            ..LoadOptions::planar()
        },
    )
    .unwrap();
    assert_eq!(union.combine(), Combine::Union);
    for p in grid(-2.0, 4.0, -2.0, 2.0, 24) {
        let s1 = e(p.length_squared());
        let s2 = e((p - DVec2::new(2.0, 0.0)).length_squared() / 2.0);
        assert_close(max.value_at(p), s1.max(s2), &format!("max at {p}"));
        assert_close(
            union.value_at(p),
            1.0 - (1.0 - s1) * (1.0 - s2),
            &format!("union at {p}"),
        );
    }
    let mid = DVec2::new(1.0, 0.0);
    assert!(
        union.value_at(mid) > max.value_at(mid),
        "union reinforces overlaps"
    );
}

// ---------------------------------------------------------------------------------------------
// Containers

#[test]
fn backend_response_keeps_collections_on_units() {
    let located = BACKEND.replace("\"search\"", "\"location\"");
    for (what, doc) in [("search", BACKEND), ("location", located.as_str())] {
        let f = lonlat(doc);
        assert_eq!(f.unit_count(), 4, "{what}");
        assert!(f.issues().is_empty(), "{what}: {:?}", f.issues());
        let mut names: Vec<&str> = f
            .units()
            .iter()
            .map(|u| u.collection.as_deref().unwrap_or("-"))
            .collect();
        names.sort_unstable();
        assert_eq!(
            names,
            [
                "AVIATIONFACILITIES",
                "FIRESTATIONS",
                "FIRESTATIONS",
                "HOSPITALS"
            ],
            "{what}"
        );
        let h = f
            .units()
            .iter()
            .find(|u| u.collection.as_deref() == Some("HOSPITALS"))
            .unwrap();
        assert_eq!(h.path, "dbs.HOSPITALS[0]");
        assert_eq!(h.properties["name"], "IU Health Arnett");
        assert_eq!(
            f.value_at(DVec2::new(-86.8731, 40.4010)),
            1.0,
            "{what}: a fire station"
        );
    }
}

#[test]
fn array_of_features_collections_and_geometries() {
    let f = planar(
        r#"[{"type": "Feature", "properties": {"k": 1}, "geometry": {"type": "Point", "coordinates": [0, 0]}},
            {"type": "Point", "coordinates": [10, 0]},
            {"type": "FeatureCollection", "features": [
               {"type": "Feature", "properties": null, "geometry": {"type": "Point", "coordinates": [20, 0]}},
               {"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [30, 0]}}]}]"#,
    );
    assert_eq!(f.unit_count(), 4);
    let paths: Vec<&str> = f.units().iter().map(|u| u.path.as_str()).collect();
    assert_eq!(paths, ["[0]", "[1]", "[2].features[0]", "[2].features[1]"]);
    for x in [0.0, 10.0, 20.0, 30.0] {
        assert_eq!(f.value_at(DVec2::new(x, 0.0)), 1.0, "unit at x = {x}");
    }
}

#[test]
fn bare_geometry_is_one_unit() {
    let f = planar(r#"{"type": "Rectangle", "coordinates": [[0, 0], [1, 1]]}"#);
    assert_eq!(f.unit_count(), 1);
    assert_eq!(f.units()[0].kind, "Rectangle");
    assert_eq!(f.units()[0].path, "");
    assert_eq!(f.value_at(DVec2::new(0.5, 0.5)), 1.0);
}

#[test]
fn feature_keeps_id_and_properties() {
    let f = planar(
        r#"{"type": "Feature", "id": "mast-7", "properties": {"h": 30},
            "geometry": {"type": "Point", "coordinates": [0, 0]}}"#,
    );
    assert_eq!(f.unit_count(), 1);
    let u = &f.units()[0];
    assert_eq!(u.id, Some(serde_json::json!("mast-7")));
    assert_eq!(u.properties["h"], 30);
    assert_eq!(u.kind, "Point");
}

#[test]
fn empty_feature_collection_is_an_empty_field() {
    let f = lonlat(r#"{"type": "FeatureCollection", "features": []}"#);
    assert_eq!(f.unit_count(), 0);
    assert!(f.issues().is_empty());
    for p in grid(-180.0, 180.0, -85.0, 85.0, 12) {
        assert_eq!(f.value_at(p), 0.0, "value at {p}");
        assert_eq!(f.gradient_at(p), DVec2::ZERO, "gradient at {p}");
    }
    assert_eq!(f.sample(&[0.0, 0.0, 10.0, 10.0]), vec![0.0, 0.0]);
}

#[test]
fn load_value_equals_load_str() {
    let text = r#"{"type": "LineString", "coordinates": [[0, 0], [3, 1]], "repulsion": [[2, 0.3], [0.3, 1]]}"#;
    let v: serde_json::Value = serde_json::from_str(text).unwrap();
    let a = load_value(&v, &LoadOptions::planar()).unwrap();
    assert_same_field(
        &a,
        &planar(text),
        &grid(-2.0, 5.0, -2.0, 3.0, 20),
        "value vs text",
    );
}

#[test]
fn collection_counts_add_up_to_what_was_received() {
    let doc = r#"{"dbs": {
        "A": [{"geometry": {"type": "Point", "coordinates": [1, 1]}},
              {"geometry": {"type": "Point", "coordinates": [1]}},
              {"geometry": {"type": "Point", "coordinates": [2, 2]}}],
        "B": [{"geometry": null}],
        "C": "not a list",
        "D": [{"geometry": {"type": "Point", "coordinates": [3, 3]}}]}}"#;
    let f = lonlat(doc);
    let received = [("A", 3), ("B", 1), ("C", 1), ("D", 1)];
    for (name, n) in received {
        let c = f
            .collection_counts()
            .iter()
            .find(|c| c.name.as_deref() == Some(name))
            .unwrap_or_else(|| panic!("no count for {name}: {:?}", f.collection_counts()));
        assert_eq!(c.loaded + c.rejected, n, "{name}: {c:?}");
    }
    let loaded: usize = f.collection_counts().iter().map(|c| c.loaded).sum();
    let rejected: usize = f.collection_counts().iter().map(|c| c.rejected).sum();
    assert_eq!((loaded, rejected), (3, 3));
    assert_eq!(loaded, f.unit_count());
    assert_eq!(rejected, f.issues().len());
}

#[test]
fn the_collections_option_loads_only_those_the_others_counted_as_excluded() {
    let doc = r#"{"dbs": {
        "A": [{"geometry": {"type": "Point", "coordinates": [1, 1]}},
              {"geometry": {"type": "Point", "coordinates": [1]}}],
        "B": [{"geometry": {"type": "Point", "coordinates": [2, 2]}},
              {"geometry": null, "geometry": null}],
        "C": "not a list",
        "D": [{"geometry": {"type": "Point", "coordinates": [3, 3]}}]}}"#;
    let only = |names: &[&str]| LoadOptions {
        collections: Some(names.iter().map(|n| n.to_string()).collect()),
        ..LoadOptions::default()
    };
    let f = load_str(doc, &only(&["A", "D", "NOT-IN-IT"])).unwrap();
    let counts: Vec<(&str, usize, usize, usize)> = f
        .collection_counts()
        .iter()
        .map(|c| {
            (
                c.name.as_deref().unwrap_or(""),
                c.loaded,
                c.rejected,
                c.excluded,
            )
        })
        .collect();
    assert_eq!(
        counts,
        [
            ("C", 0, 0, 1),
            ("A", 1, 1, 0),
            ("B", 0, 0, 2),
            ("D", 1, 0, 0)
        ]
    );
    // The excluded are not read: no issue of B or C.
    assert_eq!(f.issues().len(), 1, "{:?}", f.issues());
    assert!(f.issues()[0].path.starts_with("dbs.A[1]"));
    assert_eq!(
        f.units()
            .iter()
            .filter_map(|u| u.collection.as_deref())
            .collect::<Vec<_>>(),
        ["A", "D"]
    );
    // The same as the document without B and C.
    let without = r#"{"dbs": {
        "A": [{"geometry": {"type": "Point", "coordinates": [1, 1]}},
              {"geometry": {"type": "Point", "coordinates": [1]}}],
        "D": [{"geometry": {"type": "Point", "coordinates": [3, 3]}}]}}"#;
    let g = lonlat(without);
    assert_same_field(&f, &g, &grid(0.9, 3.1, 0.9, 3.1, 20), "collections");
    // Plain RGeoJSON has no collections: it loads whole.
    let plain = r#"{"type": "Point", "coordinates": [1, 1]}"#;
    assert_eq!(load_str(plain, &only(&[])).unwrap().unit_count(), 1);
}

#[test]
fn collection_counts_of_a_feature_collection() {
    let f = planar(
        r#"{"type": "FeatureCollection", "features": [
            {"type": "Feature", "geometry": {"type": "Point", "coordinates": [0, 0]}},
            {"type": "Feature", "geometry": {"type": "Point", "coordinates": ["0", 0]}},
            {"type": "Feature", "geometry": {"type": "Point", "coordinates": [1, 0]}}]}"#,
    );
    assert_eq!(f.collection_counts().len(), 1);
    let c = &f.collection_counts()[0];
    assert_eq!((c.name.as_deref(), c.loaded, c.rejected), (None, 2, 1));
}

#[test]
fn empty_array_and_empty_backend_response_are_empty_fields() {
    for doc in ["[]", r#"{"search": {}, "dbs": {}}"#] {
        let f = lonlat(doc);
        assert_eq!((f.unit_count(), f.issues().len()), (0, 0), "{doc}");
        assert_eq!(f.value_at(DVec2::new(-86.9, 40.4)), 0.0, "{doc}");
    }
}
