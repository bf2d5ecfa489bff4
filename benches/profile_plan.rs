//! Plans the route benchmark's 10⁶-cell case many times, for a profiler:
//! `cargo bench --bench profile_plan -- [CELLS] [RUNS] [BANDS]`. With BANDS > 0 the plan runs
//! across that many altitude layers (`planRoute`'s `layers`: 60 m bands from the ground up,
//! climbs at cost 1 per metre); the scene's units have no altitude, so each band holds all of
//! them and the number measured is the layers' own cost (grids, stacked search, runs).

mod route_scene;

use rgeofield::route::{Layers, PlanOptions, When};
use route_scene::lonlat_field;

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    let cells: f64 = args.first().and_then(|s| s.parse().ok()).unwrap_or(1e6);
    let runs: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(10);
    let bands: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(0);
    let layers = Layers {
        bands: (0..bands)
            .map(|k| (60.0 * k as f64, 60.0 * (k + 1) as f64))
            .collect(),
        rate: f64::INFINITY,
        cost: 1.0,
    };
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
        last = Some(if bands == 0 {
            field.plan_route(a, b, &mut o).unwrap()
        } else {
            let across = field.plan_layers(
                (a, b),
                (None, None),
                &mut o,
                &layers,
                When::Fixed(None),
                None,
            );
            across.unwrap().plan
        });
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
