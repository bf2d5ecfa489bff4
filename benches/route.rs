//! Route benchmark: optimality of planned routes against a much finer reference search, speed
//! of planning against the `pathfinding` crate's A* on the same grid and costs, and the speed
//! of the exact check. Prints Markdown tables.
//!
//! `cargo bench --bench route` (add `-- quick` for fewer repetitions).

mod route_scene;

use rgeofield::route::{astar, search, successors, CheckOptions, Ends, Moves, PlanOptions};
use rgeofield::{load_str, DVec2, Field, LoadOptions};
use route_scene::{lonlat_field, Rng};
use std::fmt::Write as _;
use std::time::Instant;

/// A random SPD matrix with principal lengths in [s0, s1].
fn spd(r: &mut Rng, s0: f64, s1: f64) -> String {
    let (a, b, th) = (
        r.range(s0, s1),
        r.range(s0, s1),
        r.range(0.0, std::f64::consts::PI),
    );
    let (c, s) = (th.cos(), th.sin());
    let (a2, b2) = (a * a, b * b);
    let m11 = a2 * c * c + b2 * s * s;
    let m22 = a2 * s * s + b2 * c * c;
    let m12 = (a2 - b2) * c * s;
    format!("[[{m11}, {m12}], [{m12}, {m22}]]")
}

/// `n` random units of every kind in `[0, size]²` (planar), as RGeoJSON.
fn synthetic(seed: u64, n: usize, size: f64, s0: f64, s1: f64) -> String {
    let mut r = Rng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
    let mut f = Vec::new();
    for k in 0..n {
        let (x, y) = (r.range(0.0, size), r.range(0.0, size));
        let a = spd(&mut r, s0, s1);
        let l = size / 30.0;
        let g = match k % 4 {
            0 => format!(r#"{{"type": "Point", "coordinates": [{x}, {y}], "repulsion": {a}}}"#),
            1 => format!(
                r#"{{"type": "LineString", "coordinates": [[{x}, {y}], [{}, {}]], "repulsion": {a}}}"#,
                x + r.range(-l, l),
                y + r.range(-l, l)
            ),
            2 => format!(
                r#"{{"type": "Rectangle", "coordinates": [[{x}, {y}], [{}, {}]], "repulsion": {a}}}"#,
                x + r.range(0.1, 0.5) * l,
                y + r.range(0.1, 0.5) * l
            ),
            _ => format!(
                r#"{{"type": "Ellipse", "coordinates": [{x}, {y}], "shape": [[{}, {}], [0, {}]], "repulsion": {a}}}"#,
                r.range(0.1, 0.4) * l,
                r.range(-0.1, 0.1) * l,
                r.range(0.1, 0.4) * l
            ),
        };
        f.push(format!(
            r#"{{"type": "Feature", "properties": {{}}, "geometry": {g}}}"#
        ));
    }
    format!(
        r#"{{"type": "FeatureCollection", "features": [{}]}}"#,
        f.join(",")
    )
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn time<T>(reps: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut out = None;
    let mut ts = Vec::new();
    for _ in 0..reps {
        let t = Instant::now();
        out = Some(f());
        ts.push(t.elapsed().as_secs_f64() * 1e3);
    }
    (median(ts), out.unwrap())
}

/// Cost of a plan with the given options (the exact check's cost), or NaN.
fn plan_cost(field: &Field, a: DVec2, b: DVec2, o: &mut PlanOptions) -> (f64, usize) {
    match field.plan_route(a, b, o) {
        Ok(p) => (p.report.cost, p.positions.len()),
        Err(e) => {
            eprintln!("plan failed: {e}");
            (f64::NAN, 0)
        }
    }
}

fn optimality(quick: bool) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "### Optimality (cost = ∫(1 + λT) ds, λ = 1, limit 1)\n");
    let _ = writeln!(
        s,
        "| case | 8-neighbour A*, no refinement | planned (16-nb + shorten + refine) | reference (8× finer grid + refine) | planned / reference | time planned |"
    );
    let _ = writeln!(s, "|---|---:|---:|---:|---:|---:|");
    let mut cases: Vec<(String, String, DVec2, DVec2)> = Vec::new();
    // Larp's room (GPL-3.0, not in the repository) when RGEOFIELD_LARP_DIR names its folder.
    match std::env::var_os("RGEOFIELD_LARP_DIR") {
        Some(dir) => cases.push((
            "Larp room (20,20)→(60,60)".into(),
            std::fs::read_to_string(std::path::Path::new(&dir).join("data.rgj"))
                .expect("Larp's data.rgj in RGEOFIELD_LARP_DIR"),
            DVec2::new(20.0, 20.0),
            DVec2::new(60.0, 60.0),
        )),
        None => eprintln!("route: RGEOFIELD_LARP_DIR is not set; the Larp room is left out"),
    }
    let seeds: &[u64] = if quick { &[1, 2] } else { &[1, 2, 3, 4, 5] };
    for &seed in seeds {
        cases.push((
            format!("synthetic seed {seed} (40 units)"),
            synthetic(seed, 40, 100.0, 1.0, 4.0),
            DVec2::new(2.0, 3.0),
            DVec2::new(97.0, 96.0),
        ));
    }
    let mut worst: f64 = 0.0;
    for (name, text, a, b) in cases {
        let field = load_str(&text, &LoadOptions::planar()).unwrap();
        let raw8 = plan_cost(
            &field,
            a,
            b,
            &mut PlanOptions {
                moves: Moves::Eight,
                refine: false,
                ..PlanOptions::default()
            },
        )
        .0;
        let t = Instant::now();
        let (planned, _) = plan_cost(&field, a, b, &mut PlanOptions::default());
        let ms = t.elapsed().as_secs_f64() * 1e3;
        let grid = field.plan_grid(a, b, &PlanOptions::default()).unwrap();
        let fine = grid.h / 8.0;
        let (reference, _) = plan_cost(
            &field,
            a,
            b,
            &mut PlanOptions {
                resolution: Some(fine),
                max_cells: 50_000_000,
                margin: Some((0.25 * (b - a).length()).max(4.0 * grid.h)),
                ..PlanOptions::default()
            },
        );
        let ratio = planned / reference;
        worst = worst.max(ratio);
        let _ = writeln!(
            s,
            "| {name} | {raw8:.3} | {planned:.3} | {reference:.3} | {ratio:.4} | {ms:.0} ms |"
        );
    }
    let _ = writeln!(s, "\nWorst planned / reference: {worst:.4} (bar: ≤ 1.01). Larp reference values: the authors' planner 73.77, 16-neighbour Dijkstra at 0.0625 73.60, shortened + refined 72.91.\n");
    s
}

fn speed(quick: bool) -> String {
    let mut s = String::new();
    let reps = if quick { 3 } else { 7 };
    let _ = writeln!(s, "### Planning speed (native, median of {reps})\n");
    let _ = writeln!(s, "10 km × 10 km near 40° N, 2 000 units (points and lines, 250 m kernel), corner to corner; margin 0, resolution varied.\n");
    let _ = writeln!(s, "| cells | resolution | grid fill | our A* (16-nb) | pathfinding A* (same grid, costs) | A* ratio | cost ours / pathfinding | coarse-to-fine search | its grid cost / A*'s | full plan |");
    let _ = writeln!(s, "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    let (field, a, b) = lonlat_field(2000, 10.0, 7);
    let side = 10_000.0 * 0.98;
    let sizes: &[f64] = if quick {
        &[1e4, 1e5, 1e6]
    } else {
        &[1e4, 1e5, 1e6, 1e7]
    };
    for &cells in sizes {
        let res = side / cells.sqrt();
        let opts = || PlanOptions {
            resolution: Some(res),
            margin: Some(0.0),
            max_cells: 20_000_000,
            ..PlanOptions::default()
        };
        let r = if cells > 5e6 { 1 } else { reps };
        let (t_grid, grid) = time(r, || field.plan_grid(a, b, &opts()).unwrap());
        let moves = Moves::Sixteen.list();
        let (sa, sb) = (grid.cell_of(a), grid.cell_of(b));
        let (sa, sb) = (sa.1 * grid.nx + sa.0, sb.1 * grid.nx + sb.0);
        let mut g2 = grid.clone();
        g2.blocked[sa] = false;
        g2.blocked[sb] = false;
        let (t_ours, ours) = time(r, || astar(&g2, &moves, sa, sb, &mut |_| true).unwrap());
        let gx = (sb % g2.nx) as f64;
        let gy = (sb / g2.nx) as f64;
        let (t_pf, pf) = time(r, || {
            let mut buf = Vec::new();
            pathfinding::prelude::astar(
                &sa,
                |&c| {
                    successors(&g2, &moves, c, &mut buf);
                    buf.iter()
                        .map(|&(t, w)| (t, (w * 1e6) as u64))
                        .collect::<Vec<_>>()
                },
                |&c| {
                    let (x, y) = ((c % g2.nx) as f64, (c / g2.nx) as f64);
                    (g2.h * ((x - gx).powi(2) + (y - gy).powi(2)).sqrt() * 1e6) as u64
                },
                |&c| c == sb,
            )
        });
        let (t_c2f, c2f) = time(r, || {
            search(&g2, &moves, &Ends::cells(&g2, sa, sb), &mut |_| true).unwrap()
        });
        let (t_plan, _) = time(r, || field.plan_route(a, b, &mut opts()).unwrap());
        let ours_cost = ours.map_or(f64::NAN, |o| o.1.cost);
        let pf_cost = pf.map_or(f64::NAN, |p| p.1 as f64 / 1e6);
        let _ = writeln!(
            s,
            "| {} | {res:.1} m | {t_grid:.1} ms | {t_ours:.1} ms | {t_pf:.1} ms | {:.2} | {:.6} | {t_c2f:.1} ms | {:.4} | {t_plan:.1} ms |",
            grid.nx * grid.ny,
            t_pf / t_ours,
            ours_cost / pf_cost,
            c2f.map_or(f64::NAN, |c| c.1.cost) / ours_cost
        );
    }
    s
}

fn check_speed(quick: bool) -> String {
    let mut s = String::new();
    let reps = if quick { 5 } else { 21 };
    let (field, a, b) = lonlat_field(10_000, 10.0, 11);
    // A 1 000-vertex zig-zag route corner to corner.
    let mut route = Vec::new();
    let mut r = Rng(5);
    for k in 0..1000 {
        let t = k as f64 / 999.0;
        let p = a + (b - a) * t;
        route.push(p + DVec2::new(r.range(-1e-4, 1e-4), r.range(-1e-4, 1e-4)));
    }
    let (ms, rep) = time(reps, || {
        field.check_route(&route, &CheckOptions::default()).unwrap()
    });
    let (ms_loose, _) = time(reps, || {
        field
            .check_route(
                &route,
                &CheckOptions {
                    rel_tol: 1e-3,
                    ..CheckOptions::default()
                },
            )
            .unwrap()
    });
    let _ = writeln!(s, "### Check speed (native, median of {reps})\n");
    let _ = writeln!(
        s,
        "| route | units | tolerance | time | length | max value | violations |"
    );
    let _ = writeln!(s, "|---|---:|---:|---:|---:|---:|---:|");
    let _ = writeln!(
        s,
        "| 1 000 vertices, 14 km | 10 000 | 1e-6 | {ms:.2} ms | {:.0} m | {:.4} | {} |",
        rep.length,
        rep.max_value,
        rep.violations.len()
    );
    let _ = writeln!(
        s,
        "| 1 000 vertices, 14 km | 10 000 | 1e-3 | {ms_loose:.2} ms | | | |"
    );
    s
}

fn main() {
    let quick = std::env::args().any(|a| a == "quick");
    let only = std::env::args().find(|a| ["optimality", "speed", "check"].contains(&a.as_str()));
    let mut out = String::from("## Routes\n\n");
    if only.as_deref().is_none_or(|o| o == "optimality") {
        out += &optimality(quick);
    }
    if only.as_deref().is_none_or(|o| o == "speed") {
        out += &speed(quick);
    }
    if only.as_deref().is_none_or(|o| o == "check") {
        out += &check_speed(quick);
    }
    println!("{out}");
}
