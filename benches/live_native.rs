//! Temporary units natively: 1 000 agents' 10-vertex predicted tracks upserted over 10 000 loaded
//! points, as parsed features and as JSON text (with the JSON parse alone for comparison), and
//! `Field::at` of the result. The wasm figures are `node benches/live.mjs`.
//! Usage: cargo bench --bench live_native

use rgeofield::{load_str, LoadOptions};
use serde_json::{json, Value};
use std::time::Instant;

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let points: Vec<String> = (0..10_000)
        .map(|i| {
            let (x, y) = (-86.95 + f64::from(i % 100) * 0.0007, 40.40 + f64::from(i / 100) * 0.0005);
            format!(r#"{{"type":"Feature","properties":{{}},"geometry":{{"type":"Point","coordinates":[{x},{y}]}}}}"#)
        })
        .collect();
    let doc = format!(
        r#"{{"type":"FeatureCollection","features":[{}]}}"#,
        points.join(",")
    );
    let mut field = load_str(&doc, &LoadOptions::default()).expect("the benchmark scene loads");
    let track = |k: usize| {
        let (x0, y0) = (
            -86.95 + (k % 40) as f64 * 0.002,
            40.40 + (k / 40) as f64 * 0.002,
        );
        let coordinates: Vec<Value> = (0..10)
            .map(|v| json!([x0 + f64::from(v) * 0.001, y0]))
            .collect();
        let times: Vec<String> = (0..10)
            .map(|v| format!("2026-06-01T14:{:02}:{:02}Z", v * 10 / 60, v * 10 % 60))
            .collect();
        json!({"type": "Feature", "properties": {"times": times},
               "geometry": {"type": "LineString", "coordinates": coordinates, "repulsion": [[14400, 0], [0, 14400]]}})
    };
    let features: Vec<Value> = (0..1000).map(track).collect();
    let texts: Vec<String> = features.iter().map(Value::to_string).collect();
    let (mut parsed, mut text, mut parse) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..7 {
        let t = Instant::now();
        for (k, f) in features.iter().enumerate() {
            field
                .upsert(&format!("a{k}"), f, None)
                .expect("a valid track");
        }
        parsed.push(ms(t));
        let t = Instant::now();
        for (k, f) in texts.iter().enumerate() {
            field
                .upsert_text(&format!("a{k}"), f, None)
                .expect("a valid track");
        }
        text.push(ms(t));
        let t = Instant::now();
        for f in &texts {
            let _: Value = serde_json::from_str(f).expect("JSON");
        }
        parse.push(ms(t));
    }
    let mut at = Vec::new();
    for _ in 0..7 {
        let t = Instant::now();
        let snapshot = field.at(Some(1.78e9), None);
        at.push(ms(t));
        assert_eq!(
            snapshot.unit_count(),
            10_000,
            "the tracks' windows are later"
        );
    }
    println!("### Temporary units, native (median of 7)\n");
    println!("| measure | time |\n|---|---:|");
    println!(
        "| 1 000 upserts, parsed features | {:.2} ms |",
        median(parsed)
    );
    println!("| 1 000 upserts, JSON text | {:.2} ms |", median(text));
    println!("| 1 000 JSON parses alone | {:.2} ms |", median(parse));
    println!(
        "| `at` with 10 000 loaded units and 10 000 temporary ones | {:.2} ms |",
        median(at)
    );
}
