//! A mutation fuzzer over the whole pipeline: RGeoJSON bytes → load → evaluate → render →
//! check → plan. Seeds are valid documents of every container and geometry type; each input is
//! one to four mutations of a seed (byte flips, non-UTF-8 bytes, cuts, splices, repeated
//! ranges, extreme numbers, swapped type names, repeated keys, a byte-order mark, deep
//! nesting, huge coordinate arrays). Every input must end without a panic, with memory bounded
//! by its size, and with every rejection carrying a message; what loads must keep the field's
//! invariants (0 ≤ Ω ≤ 1, finite gradients, counts that add up, routes whose numbers make
//! sense).
//!
//! The test command runs it for a few seconds (`RGEOFIELD_FUZZ_SECS`, default 4); a longer
//! session: `RGEOFIELD_FUZZ_SECS=600 cargo test --release --test native fuzz -- --nocapture`.
//! The seed is `RGEOFIELD_FUZZ_SEED` (default: from the clock, printed). A failing input is
//! written to `target/fuzz-failures/` and named in the panic message.
//!
//! `inputs.rs` holds the seeds and the mutations, `memory.rs` the heap counter.

mod inputs;
mod memory;

use crate::common::rng::Rng;
use inputs::{mutate, seeds};
use rgeofield::raster::Ramp;
use rgeofield::route::{CheckOptions, PlanOptions};
use rgeofield::{load_bytes, Aabb, Combine, CoordMode, DVec2, Field, LoadOptions};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::{Duration, Instant};

/// Heap an input may take beyond what was live before it: a fixed allowance (grids, tiles,
/// scratch) plus a multiple of its size (the parsed tree and the parts it loads to).
fn memory_bound(input_len: usize) -> usize {
    (64 << 20) + 400 * input_len
}

/// What one input did.
#[derive(Default)]
struct Tally {
    inputs: usize,
    loaded: usize,
    partial: usize,
    refused: usize,
    not_json: usize,
    issues: usize,
    plans: usize,
    slowest: (Duration, usize),
    worst_memory: f64,
}

/// The box of all parts (input coordinates).
fn extent(f: &Field) -> Option<Aabb> {
    f.parts().iter().map(|p| p.bounds).reduce(Aabb::union)
}

/// Loads and exercises one input; `Err` describes a broken invariant.
fn exercise(bytes: &[u8], opts: &LoadOptions, r: &mut Rng, t: &mut Tally) -> Result<(), String> {
    let field = match load_bytes(bytes, opts) {
        Ok(f) => f,
        Err(e) => {
            t.refused += 1;
            t.not_json += usize::from(matches!(e, rgeofield::LoadError::NotJson(_)));
            let m = e.to_string();
            if m.trim().is_empty() {
                return Err("a refusal without a message".into());
            }
            if let rgeofield::LoadError::NothingLoaded(issues) = &e {
                if issues.is_empty() || issues.iter().any(|i| i.message.is_empty()) {
                    return Err(format!("NothingLoaded with empty issues: {issues:?}"));
                }
            }
            return Ok(());
        }
    };
    t.loaded += 1;
    let issues = field.issues();
    t.issues += issues.len();
    if !issues.is_empty() {
        t.partial += 1;
    }
    if issues.iter().any(|i| i.message.trim().is_empty()) {
        return Err(format!("an issue without a message: {issues:?}"));
    }
    let counts = field.collection_counts();
    let loaded: usize = counts.iter().map(|c| c.loaded).sum();
    let rejected: usize = counts.iter().map(|c| c.rejected).sum();
    // Rejected features are the issues of severity error; warnings are of loaded ones.
    let errors = issues.iter().filter(|i| i.is_error()).count();
    if loaded != field.unit_count() || rejected != errors {
        return Err(format!(
            "counts do not add up: loaded {loaded} vs {} units, rejected {rejected} vs {errors} error issues",
            field.unit_count(),
        ));
    }
    let Some(b) = extent(&field) else {
        return Err("a field without parts loaded".into());
    };
    let lonlat = field.mode() == CoordMode::LonLat;
    // Values and gradients at random points in and around the extent.
    // At least a few kernels wide (about 1 km in lonlat, 10 units in planar).
    let least = if field.mode() == CoordMode::LonLat {
        0.01
    } else {
        10.0
    };
    let (c, size) = (b.centre(), b.size().max(DVec2::splat(least)));
    let clamp = |p: DVec2| {
        if lonlat {
            DVec2::new(p.x.clamp(-180.0, 180.0), p.y.clamp(-85.0, 85.0))
        } else {
            p
        }
    };
    let points: Vec<DVec2> = (0..24)
        .map(|_| clamp(c + DVec2::new(r.f(-1.0, 1.0), r.f(-1.0, 1.0)) * size))
        .collect();
    for &p in &points {
        let v = field.value_at(p);
        if !(0.0..=1.0).contains(&v) {
            return Err(format!("Ω = {v} at {p}"));
        }
        let g = field.gradient_at(p);
        if !g.is_finite() {
            return Err(format!("gradient {g} at {p}"));
        }
    }
    // A small image of the extent.
    let area = Aabb {
        min: clamp(b.min - 0.25 * size),
        max: clamp(b.max + 0.25 * size),
    };
    if area.size().x > 0.0 && area.size().y > 0.0 {
        if let Ok(img) = field.render_area(area, 48, 32, &Ramp::prototype()) {
            if img.len() != 48 * 32 * 4 {
                return Err(format!("an image of {} bytes", img.len()));
            }
        }
    }
    if lonlat {
        let _ = field.render_tile(3, 2, 3, 64, &Ramp::heat());
    }
    // A route across the extent, checked and planned on a small grid.
    let (a, z) = (points[0], points[1]);
    match field.check_route(&[a, c, z], &CheckOptions::default()) {
        Ok(rep) => {
            if !(rep.length >= 0.0
                && rep.length.is_finite()
                && (0.0..=1.0).contains(&rep.max_value))
                || rep.energy.is_nan()
                || rep.risk.is_nan()
            {
                return Err(format!("check report {rep:?}"));
            }
        }
        Err(e) if e.to_string().is_empty() => return Err("a check error without a message".into()),
        Err(_) => {}
    }
    // The same features as temporary units of a copy: upserted (errors must name their
    // path), some removed or expired, then values and a flown check.
    let mut live = field.clone();
    if let Ok(doc) = serde_json::from_slice::<serde_json::Value>(bytes) {
        let features = doc
            .get("features")
            .and_then(|f| f.as_array())
            .cloned()
            .unwrap_or_default();
        for (k, f) in features.iter().take(8).enumerate() {
            let expires = (k % 3 == 0).then_some(1.8e9 + k as f64);
            if let Err(e) = live.upsert(&format!("f{}", k % 5), f, expires) {
                if e.message.trim().is_empty() || !e.path.starts_with("upsert[") {
                    return Err(format!("upsert issue {e:?}"));
                }
            }
        }
        let _ = live.remove("f1");
        let _ = live.expire(1.8e9 + 3.0);
        for &p in &points[..6] {
            let v = live.value_at(p);
            if !(0.0..=1.0).contains(&v) {
                return Err(format!("Ω = {v} at {p} with temporary units"));
            }
        }
        let when = rgeofield::route::When::Flown(rgeofield::route::Timing {
            departure: 1.8e9 - 20.0,
            speed: if lonlat { 30.0 } else { 0.5 },
        });
        if let Ok(rep) = live.check_route_timed(&[a, c, z], &CheckOptions::default(), when, None) {
            if !(rep.length.is_finite() && (0.0..=1.0).contains(&rep.max_value)) {
                return Err(format!("flown check report {rep:?}"));
            }
        }
    }
    // Planning costs tens of milliseconds: one input in eight.
    if r.below(8) != 0 {
        return Ok(());
    }
    let mut o = PlanOptions {
        max_cells: 70_000,
        limit: 0.9,
        ..PlanOptions::default()
    };
    match field.plan_route(a, z, &mut o) {
        Ok(plan) => {
            t.plans += 1;
            if !plan.report.compliant {
                return Err(format!(
                    "a planned route from {a:?} to {z:?} fails its check: {:?}",
                    plan.report
                ));
            }
        }
        Err(e) if e.to_string().is_empty() => return Err("a plan error without a message".into()),
        Err(_) => {}
    }
    Ok(())
}

/// Mutated inputs every run goes through, however long they take (then more until the time ends).
const MIN_INPUTS: usize = 200;

#[test]
fn fuzz_the_pipeline() {
    let secs: f64 = std::env::var("RGEOFIELD_FUZZ_SECS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(4.0);
    let seed: u64 = std::env::var("RGEOFIELD_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(1, |d| d.as_nanos() as u64)
        });
    println!("fuzz: seed {seed}, {secs} s (RGEOFIELD_FUZZ_SEED / RGEOFIELD_FUZZ_SECS)");
    let seeds = seeds();
    let mut r = Rng(seed | 1);
    let mut t = Tally::default();
    let end = Instant::now() + Duration::from_secs_f64(secs);
    let mut slowest = Vec::new();
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/target/fuzz-failures");
    // A fixed hostile case first: a million-position line (refused by maxPositions, never built).
    let mut inputs: Vec<Vec<u8>> = vec![{
        let mut s = String::from(r#"{"type": "LineString", "coordinates": ["#);
        s.push_str(&vec!["[0.5,0.25]"; 1_000_001].join(","));
        s.push_str("]}");
        s.into_bytes()
    }];
    // At least MIN_INPUTS whatever the clock says: on a loaded machine the hostile case alone can
    // take the whole time, and what the run covers must not depend on the machine's speed.
    while t.inputs < MIN_INPUTS || Instant::now() < end || !inputs.is_empty() {
        let input = inputs.pop().unwrap_or_else(|| {
            let mut s = r.pick(&seeds).clone().into_bytes();
            let other = r.pick(&seeds).clone().into_bytes();
            for _ in 0..1 + r.below(4) {
                mutate(&mut r, &mut s, &other);
            }
            s
        });
        let opts = LoadOptions {
            coordinates: if r.below(3) == 0 {
                CoordMode::Planar
            } else {
                CoordMode::LonLat
            },
            combine: if r.below(4) == 0 {
                Combine::Union
            } else {
                Combine::Max
            },
            ..LoadOptions::default()
        };
        let before = memory::start();
        let started = Instant::now();
        let mut sub = Rng(r.next() | 1);
        let outcome = catch_unwind(AssertUnwindSafe(|| {
            exercise(&input, &opts, &mut sub, &mut t)
        }));
        let took = started.elapsed();
        let used = memory::peak_since(before);
        t.inputs += 1;
        if took > t.slowest.0 {
            t.slowest = (took, input.len());
            slowest = input.clone();
        }
        t.worst_memory = t
            .worst_memory
            .max(used as f64 / memory_bound(input.len()) as f64);
        let problem = match outcome {
            Err(p) => Some(format!(
                "panic: {}",
                p.downcast_ref::<String>()
                    .cloned()
                    .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default()
            )),
            Ok(Err(e)) => Some(e),
            Ok(Ok(())) if used > memory_bound(input.len()) => Some(format!(
                "{used} bytes of heap for a {}-byte input (bound {})",
                input.len(),
                memory_bound(input.len())
            )),
            Ok(Ok(())) => None,
        };
        if let Some(problem) = problem {
            let _ = std::fs::create_dir_all(dir);
            let file = format!("{dir}/seed-{seed}-input-{}.json", t.inputs);
            let _ = std::fs::write(&file, &input);
            panic!(
                "fuzz: {problem}\ninput ({:?}, {} bytes) saved as {file}",
                opts.coordinates,
                input.len()
            );
        }
    }
    let _ = std::fs::create_dir_all(dir);
    let _ = std::fs::write(format!("{dir}/slowest.json"), &slowest);
    println!(
        "fuzz: {} inputs: {} loaded ({} with rejected features, {} issues), {} refused as documents ({} not JSON); {} routes planned; slowest {:.1} ms ({} bytes, saved as target/fuzz-failures/slowest.json); worst heap use {:.0} % of the bound",
        t.inputs,
        t.loaded,
        t.partial,
        t.issues,
        t.refused,
        t.not_json,
        t.plans,
        t.slowest.0.as_secs_f64() * 1e3,
        t.slowest.1,
        100.0 * t.worst_memory
    );
    assert!(
        t.loaded > 0 && t.refused > 0,
        "the mutations should both keep and break documents"
    );
}
