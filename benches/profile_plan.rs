//! Plans many times, for a profiler:
//! - `cargo bench --bench profile_plan -- [CELLS] [RUNS]`: the route benchmark's 10⁶-cell case;
//! - `cargo bench --bench profile_plan -- fleet FILE [SCENE] [RUNS]`: a heavy moment of the fleet
//!   simulation written by `node benches/fleet_scene.mjs` (scene 0: the slowest call), its
//!   flights filed into the city in their order, then the call planned RUNS times.
//!
//! Instructions per plan: (instructions with RUNS = 2 − with RUNS = 0) / 2 under callgrind.

mod route_scene;

use rgeofield::route::{read_hovers, read_position, read_route, FileInput, PlanInput, PlanOptions};
use rgeofield::{load_str, Field, LoadOptions};
use route_scene::lonlat_field;
use serde::Deserialize;
use serde_json::Value;

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    if args.first().map(String::as_str) == Some("fleet") {
        return fleet(&args[1..]);
    }
    let cells: f64 = args.first().and_then(|s| s.parse().ok()).unwrap_or(1e6);
    let runs: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(10);
    let (field, a, b) = lonlat_field(2000, 10.0, 7);
    let res = 10_000.0 * 0.98 / cells.sqrt();
    let t = std::time::Instant::now();
    let mut last = None;
    for _ in 0..runs {
        let mut o = PlanOptions {
            resolution: Some(res),
            margin: Some(0.0),
            max_cells: 20_000_000,
            ..PlanOptions::default()
        };
        last = Some(field.plan_route(a, b, &mut o).unwrap());
    }
    let p = last.unwrap();
    println!(
        "{} cells: {:.1} ms per plan; cost {:.1}, expanded {}, evaluations {}, {} waypoints",
        p.cells,
        t.elapsed().as_secs_f64() * 1e3 / runs as f64,
        p.report.cost,
        p.expanded,
        p.evaluations,
        p.positions.len()
    );
}

/// The fleet's scene: `FILE [SCENE] [RUNS]`.
fn fleet(args: &[String]) {
    let file = args.first().expect("fleet FILE [SCENE] [RUNS]");
    let scene: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(0);
    let runs: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(file).unwrap()).unwrap();
    let s = &doc["scenes"][scene];
    let city = concat!(env!("CARGO_MANIFEST_DIR"), "/www/data/columbus.rgeojson");
    let mut field: Field = load_str(
        &std::fs::read_to_string(city).unwrap(),
        &LoadOptions::default(),
    )
    .unwrap();
    let flights = s["flights"].as_array().unwrap();
    for f in flights {
        let request = FileInput::deserialize(&f["flight"])
            .unwrap()
            .resolve()
            .unwrap();
        let route = &f["route"];
        let (positions, hovers) = (read_route(route).unwrap(), read_hovers(route).unwrap());
        let id = f["id"].as_str().unwrap();
        field
            .file_flight_hovering(id, &positions, &hovers, &request)
            .unwrap();
    }
    let (from, to) = (
        read_position(&s["from"], "the start").unwrap(),
        read_position(&s["to"], "the goal").unwrap(),
    );
    let input = PlanInput::deserialize(&s["options"]).unwrap();
    let t = std::time::Instant::now();
    for _ in 0..runs {
        let mut r = input.resolve().unwrap();
        match field.plan_request(from, to, &mut r) {
            Ok(p) => {
                let sum = p.positions.iter().fold(0u64, |h, q| {
                    (h ^ q.x.to_bits() ^ q.y.to_bits().rotate_left(17)).rotate_left(5)
                });
                println!(
                    "{}: {} flights; cost {:?}, {} waypoints (hash {sum:016x}), {} hovers, expanded {}, evaluations {}",
                    s["request"], flights.len(), p.report.cost, p.positions.len(), p.waits.len(), p.expanded, p.evaluations
                );
            }
            Err(e) => println!("{}: {} flights; {e}", s["request"], flights.len()),
        }
    }
    if runs > 0 {
        println!(
            "{:.1} ms per plan (wasm in the fleet: {} ms CPU)",
            t.elapsed().as_secs_f64() * 1e3 / runs as f64,
            s["ms"]
        );
    }
}
