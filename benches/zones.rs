//! Zone data (format §9): loading an ED-318 document of 50 000 zones against the same shapes
//! as RGeoJSON in the same process, `at({ time, altitude })` on it, and sunrise/sunset against
//! the almanac table of the tests.
//!
//! `cargo bench --bench zones [-- POINTS.geojson]`: the zones are placed on the first 50 000
//! positions of the Point features of the file given (cycled, shifted, when it holds fewer),
//! or, without one, on positions from the bench's own seeded generator over the contiguous
//! United States. Nothing is copied into the repository: the document is generated at run time.
//! Each third zone is a circle, a square, or a GeometryCollection of two layers (a square
//! below 60 m AGL and a larger one from 60 m AGL to 1500 ft AMSL); every second zone has a
//! weekly schedule (weekdays 08:00–18:00Z) and every sixth a sunrise-to-sunset one. The
//! RGeoJSON document has one feature per layer with the zone's descriptive members, its band
//! as `properties.altitude` (an AMSL ceiling left open) and its weekly schedule as
//! `properties.time` (a sunrise-to-sunset span left out: RGeoJSON has none).

#[path = "../tests/native/time/almanac.rs"]
mod almanac;

use rgeofield::altitude::Height;
use rgeofield::{load_str, LoadOptions};
use serde_json::{json, Value};
use std::time::Instant;

const ZONES: usize = 50_000;
const TYPES: [&str; 3] = ["PROHIBITED", "REQ_AUTHORIZATION", "CONDITIONAL"];
/// Degrees of latitude in 500 m.
const HALF_KM: f64 = 500.0 / 111_320.0;

/// Positions: the Point features of `path`, or the seeded generator's.
fn positions(path: Option<&str>) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    if let Some(path) = path {
        let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
        let doc: Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"));
        for f in doc["features"].as_array().into_iter().flatten() {
            let c = &f["geometry"]["coordinates"];
            if let (Some(x), Some(y)) = (c[0].as_f64(), c[1].as_f64()) {
                if (-180.0..=180.0).contains(&x) && (-80.0..=80.0).contains(&y) {
                    out.push((x, y));
                }
            }
        }
        assert!(!out.is_empty(), "{path} holds no Point features");
    } else {
        // A 64-bit linear congruential generator (Knuth's MMIX constants), seed 318.
        let mut s: u64 = 318;
        let mut next = || {
            s = s
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..ZONES {
            out.push((-124.0 + 57.0 * next(), 25.0 + 24.0 * next()));
        }
    }
    let n = out.len();
    (0..ZONES)
        .map(|i| {
            let (x, y) = out[i % n];
            let shift = (i / n) as f64 * 0.01; // cycled positions move 1 km east per round
            (x + shift, y)
        })
        .collect()
}

fn square(x: f64, y: f64, half: f64) -> Value {
    let dx = half / y.to_radians().cos();
    json!([[
        [x - dx, y - half],
        [x + dx, y - half],
        [x + dx, y + half],
        [x - dx, y + half],
        [x - dx, y - half]
    ]])
}

fn agl(lower: f64, upper: f64) -> Value {
    json!({ "lower": lower, "lowerReference": "AGL", "upper": upper, "upperReference": "AGL", "uom": "m" })
}

/// Zone `i`'s ED-318 geometry, and its layers as RGeoJSON geometries with their bands.
fn shapes(i: usize, (x, y): (f64, f64)) -> (Value, Vec<(Value, Value)>) {
    let radius = 300.0 + (i % 7) as f64 * 200.0;
    match i % 3 {
        0 => (
            json!({ "type": "Point", "coordinates": [x, y], "extent": { "subType": "Circle", "radius": radius }, "layer": agl(0.0, 120.0) }),
            vec![(
                json!({ "type": "Ellipse", "coordinates": [x, y], "shape": [[radius, 0], [0, radius]] }),
                json!({ "lower": 0, "upper": 120 }),
            )],
        ),
        1 => (
            json!({ "type": "Polygon", "coordinates": square(x, y, HALF_KM), "layer": agl(0.0, 120.0) }),
            vec![(
                json!({ "type": "Polygon", "coordinates": square(x, y, HALF_KM) }),
                json!({ "lower": 0, "upper": 120 }),
            )],
        ),
        _ => (
            json!({ "type": "GeometryCollection", "geometries": [
                { "type": "Polygon", "coordinates": square(x, y, HALF_KM), "layer": agl(0.0, 60.0) },
                { "type": "Polygon", "coordinates": square(x, y, 2.0 * HALF_KM),
                  "layer": { "lower": 60, "lowerReference": "AGL", "upper": 1500, "upperReference": "AMSL", "uom": "ft" } }
            ] }),
            vec![
                (
                    json!({ "type": "Polygon", "coordinates": square(x, y, HALF_KM) }),
                    json!({ "lower": 0, "upper": 60 }),
                ),
                (
                    json!({ "type": "Polygon", "coordinates": square(x, y, 2.0 * HALF_KM) }),
                    json!({ "lower": 60 }),
                ),
            ],
        ),
    }
}

/// Zone `i` at `(x, y)` as an ED-318 feature and as the RGeoJSON features of its layers.
fn zone(i: usize, (x, y): (f64, f64)) -> (Value, Vec<Value>) {
    let (geometry, layers) = shapes(i, (x, y));
    let mut props = json!({ "identifier": format!("BENCH{i:05}"), "country": "USA", "type": TYPES[i % 3],
        "variant": "COMMON", "name": [{ "text": format!("Zone {i}"), "lang": "en-US" }] });
    let mut time = Value::Null;
    if i % 6 == 5 {
        props["limitedApplicability"] =
            json!([{ "schedule": [{ "day": ["ANY"], "startEvent": "SR", "endEvent": "SS" }] }]);
    } else if i % 2 == 1 {
        props["limitedApplicability"] = json!([{ "startDateTime": "2026-01-01T00:00:00Z",
            "schedule": [{ "day": ["MON", "TUE", "WED", "THU", "FRI"], "startTime": "08:00:00Z", "endTime": "18:00:00Z" }] }]);
        time = json!({ "start": "2026-01-01T00:00:00Z", "weekly": { "days": ["Mon", "Tue", "Wed", "Thu", "Fri"], "start": "08:00", "end": "18:00" } });
    }
    // The RGeoJSON features carry the zone's descriptive members too: the same data, encoded
    // the other way.
    let plain = layers
        .into_iter()
        .map(|(g, altitude)| {
            let mut p = props.clone();
            p["altitude"] = altitude;
            p["time"] = time.clone();
            if let Some(o) = p.as_object_mut() {
                o.remove("limitedApplicability");
                o.remove("type");
            }
            json!({ "type": "Feature", "geometry": g, "properties": p })
        })
        .collect();
    (
        json!({ "type": "Feature", "geometry": geometry, "properties": props }),
        plain,
    )
}

/// Median milliseconds of `runs` calls of `f`.
fn median_ms(runs: usize, mut f: impl FnMut()) -> f64 {
    let mut ms: Vec<f64> = (0..runs)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    ms.sort_by(f64::total_cmp);
    ms[runs / 2]
}

fn main() {
    let path = std::env::args().skip(1).find(|a| !a.starts_with('-'));
    let (mut ed318, mut plain) = (Vec::new(), Vec::new());
    for (i, p) in positions(path.as_deref()).into_iter().enumerate() {
        let (z, layers) = zone(i, p);
        ed318.push(z);
        plain.extend(layers);
    }
    let ed318 = json!({ "type": "FeatureCollection", "metadata": { "issued": "2026-01-01T00:00:00Z" }, "features": ed318 }).to_string();
    let plain = json!({ "type": "FeatureCollection", "features": plain }).to_string();
    let o = LoadOptions::default();
    let zones = load_str(&ed318, &o).unwrap_or_else(|e| panic!("{e}"));
    let same = load_str(&plain, &o).unwrap_or_else(|e| panic!("{e}"));
    assert!(zones.issues().is_empty() && same.issues().is_empty());
    assert_eq!(zones.unit_count(), same.unit_count());
    let t_zones = median_ms(5, || drop(load_str(&ed318, &o)));
    let t_plain = median_ms(5, || drop(load_str(&plain, &o)));
    let source = path
        .as_deref()
        .map_or("the seeded generator".to_string(), |p| {
            p.rsplit('/').next().unwrap_or(p).to_string()
        });
    println!(
        "positions from {source}; {ZONES} zones, {} units; median of 5",
        zones.unit_count()
    );
    println!();
    let parse = |text: &str| median_ms(5, || drop(serde_json::from_str::<Value>(text)));
    println!("| document | MB | load ms | ratio | serde_json parse alone, ms |");
    println!("|---|---|---|---|---|");
    println!(
        "| ED-318 | {:.1} | {t_zones:.0} | {:.2}× | {:.0} |",
        ed318.len() as f64 / 1e6,
        t_zones / t_plain,
        parse(&ed318)
    );
    println!(
        "| the same shapes as RGeoJSON | {:.1} | {t_plain:.0} | 1 | {:.0} |",
        plain.len() as f64 / 1e6,
        parse(&plain)
    );
    println!();
    let when = rgeofield::time::parse_rfc3339("2026-07-01T12:00:00Z").unwrap_or(0.0);
    let h = Some(Height {
        above_ground: 90.0,
        ground: Some(200.0),
    });
    let active = zones.at(Some(when), h).unit_count();
    let t_at = median_ms(5, || drop(zones.at(Some(when), h)));
    println!("| call | ms | units active |");
    println!("|---|---|---|");
    println!(
        "| `at({{ time: 2026-07-01T12:00Z, altitude: 90, ground: 200 }})` | {t_at:.0} | {active} |"
    );
    println!();
    let errors = almanac::errors_minutes();
    let worst = errors.iter().fold(0f64, |m, e| m.max(e.abs()));
    let mean = errors.iter().map(|e| e.abs()).sum::<f64>() / errors.len() as f64;
    println!("sun events against the almanac ({} published times): largest |error| {worst:.2} min, mean {mean:.2} min (the table is rounded to the minute)", errors.len());
}
