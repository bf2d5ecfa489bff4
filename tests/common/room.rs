//! The planning room: a planar scene authored for the route tests
//! (`tests/fixtures/route/room.rgeojson`: outer walls, two partitions that force an S-shaped
//! route, a column, a table, a shelf, two point hazards and a cable run; start and goal are
//! the document's `start` and `goal` members), and a reference for its cost computed without
//! the crate's route code:
//!
//! - [`cost_of`] integrates `∫(1 + λT(Ω)) ds`, `T = Ω/(1 − Ω)` (format §5), along a polyline
//!   by composite Simpson on steps of at most [`STEP`], with Ω from `Field::value_at`;
//! - [`reference`] is a 16-neighbour Dijkstra on a grid over the room whose edges are blocked
//!   where they cross a wall or a rectangle (exact segment tests on the document's
//!   coordinates) or reach Ω ≥ limit at a sample, and cost the Simpson rule over the edge's
//!   two halves; its path is then measured again with [`cost_of`], so the reference is the
//!   true cost of a compliant route, an upper bound of the best one.
//!
//! Shared by the native planner tests (`tests/native/route/plan.rs`) and the wasm one
//! (`tests/route_wasm.rs`).

use rgeofield::{load_str, DVec2, Field, LoadOptions};
use serde_json::Value;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// The scene, compiled into the test (also into the wasm test, which cannot read files).
pub const ROOM: &str = include_str!("../fixtures/route/room.rgeojson");

/// The room's inside: every route stays in it (the outer walls are restricted).
pub const LO: DVec2 = DVec2::new(0.0, 0.0);
pub const HI: DVec2 = DVec2::new(100.0, 80.0);

/// Largest integration step of [`cost_of`] (plane units).
pub const STEP: f64 = 0.01;

/// The document as JSON, read without the crate.
fn document() -> Value {
    serde_json::from_str(ROOM).unwrap_or_else(|e| panic!("{e}"))
}

fn position(v: &Value) -> DVec2 {
    let n = |k: usize| {
        v[k].as_f64()
            .unwrap_or_else(|| panic!("not a position: {v}"))
    };
    DVec2::new(n(0), n(1))
}

/// The room loaded in `planar` mode.
pub fn field() -> Field {
    load_str(ROOM, &LoadOptions::planar()).unwrap_or_else(|e| panic!("the room: {e}"))
}

/// The document's `start` and `goal`.
pub fn ends() -> (DVec2, DVec2) {
    let doc = document();
    (position(&doc["start"]), position(&doc["goal"]))
}

/// A point inside the column (a restricted rectangle of the room).
pub fn inside_the_column() -> DVec2 {
    DVec2::new(49.0, 36.0)
}

/// The walls (segments of every LineString) and rectangles of the document.
pub struct Obstacles {
    segments: Vec<(DVec2, DVec2)>,
    boxes: Vec<(DVec2, DVec2)>,
}

impl Obstacles {
    pub fn of_room() -> Obstacles {
        let doc = document();
        let mut o = Obstacles {
            segments: Vec::new(),
            boxes: Vec::new(),
        };
        for f in doc["features"].as_array().into_iter().flatten() {
            let g = &f["geometry"];
            let positions = || -> Vec<DVec2> {
                let list = g["coordinates"].as_array().into_iter().flatten();
                list.map(position).collect()
            };
            match g["type"].as_str() {
                Some("LineString") => {
                    let pts = positions();
                    o.segments.extend(pts.windows(2).map(|w| (w[0], w[1])));
                }
                Some("Rectangle") => {
                    let pts = positions();
                    o.boxes.push((pts[0].min(pts[1]), pts[0].max(pts[1])));
                }
                _ => {}
            }
        }
        o
    }

    /// Whether the segment `a`–`b` touches a wall or a rectangle.
    pub fn crossed_by(&self, a: DVec2, b: DVec2) -> bool {
        self.segments
            .iter()
            .any(|&(p, q)| segments_meet(a, b, p, q))
            || self
                .boxes
                .iter()
                .any(|&(lo, hi)| segment_meets_box(a, b, lo, hi))
    }

    pub fn count(&self) -> (usize, usize) {
        (self.segments.len(), self.boxes.len())
    }
}

fn cross(o: DVec2, a: DVec2, b: DVec2) -> f64 {
    (a - o).perp_dot(b - o)
}

/// Closed segments `a`–`b` and `p`–`q` share a point (orientation tests; collinear overlaps
/// count).
fn segments_meet(a: DVec2, b: DVec2, p: DVec2, q: DVec2) -> bool {
    let (d1, d2) = (cross(p, q, a), cross(p, q, b));
    let (d3, d4) = (cross(a, b, p), cross(a, b, q));
    let within = |o: DVec2, s: DVec2, t: DVec2| {
        o.x.min(s.x) <= t.x && t.x <= o.x.max(s.x) && o.y.min(s.y) <= t.y && t.y <= o.y.max(s.y)
    };
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && within(p, q, a))
        || (d2 == 0.0 && within(p, q, b))
        || (d3 == 0.0 && within(a, b, p))
        || (d4 == 0.0 && within(a, b, q))
}

/// The segment `a`–`b` touches the closed box `lo`–`hi` (slab clipping).
fn segment_meets_box(a: DVec2, b: DVec2, lo: DVec2, hi: DVec2) -> bool {
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (s, d, l, h) in [(a.x, b.x - a.x, lo.x, hi.x), (a.y, b.y - a.y, lo.y, hi.y)] {
        if d == 0.0 {
            if s < l || s > h {
                return false;
            }
            continue;
        }
        let (u, v) = ((l - s) / d, (h - s) / d);
        t0 = t0.max(u.min(v));
        t1 = t1.min(u.max(v));
    }
    t0 <= t1
}

/// The integrand `1 + λT(Ω)` at `x`; +∞ at Ω ≥ `limit`.
pub fn integrand(field: &Field, x: DVec2, lambda: f64, limit: f64) -> f64 {
    let v = field.value_at(x);
    if v >= limit {
        f64::INFINITY
    } else {
        1.0 + lambda * v / (1.0 - v)
    }
}

/// `∫(1 + λT(Ω)) ds` along the polyline, composite Simpson on steps ≤ [`STEP`] per segment.
pub fn cost_of(field: &Field, positions: &[DVec2], lambda: f64) -> f64 {
    let mut total = 0.0;
    for w in positions.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = a.distance(b);
        let n = 2 * ((len / (2.0 * STEP)).ceil() as usize).max(1);
        let mut sum = 0.0;
        for k in 0..=n {
            let weight = if k == 0 || k == n {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            sum += weight * integrand(field, a.lerp(b, k as f64 / n as f64), lambda, 1.0);
        }
        total += sum * len / (3.0 * n as f64);
    }
    total
}

/// The 16 moves: (±1, 0), (0, ±1), (±1, ±1), (±1, ±2), (±2, ±1).
const MOVES: [(i64, i64); 16] = [
    (1, 0),
    (-1, 0),
    (0, 1),
    (0, -1),
    (1, 1),
    (1, -1),
    (-1, 1),
    (-1, -1),
    (1, 2),
    (1, -2),
    (-1, 2),
    (-1, -2),
    (2, 1),
    (2, -1),
    (-2, 1),
    (-2, -1),
];

/// A heap entry ordered by cost, smallest first.
struct Open(f64, usize);

impl PartialEq for Open {
    fn eq(&self, other: &Self) -> bool {
        self.0.total_cmp(&other.0) == Ordering::Equal
    }
}
impl Eq for Open {}
impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        other.0.total_cmp(&self.0)
    }
}

/// The reference route from `from` to `to` (both on the grid of step `h` from [`LO`]) and its
/// [`cost_of`]; `None` when the grid has no compliant path.
pub fn reference(
    field: &Field,
    (from, to): (DVec2, DVec2),
    h: f64,
    lambda: f64,
) -> Option<(f64, Vec<DVec2>)> {
    let obstacles = Obstacles::of_room();
    let (nx, ny) = (
        ((HI.x - LO.x) / h) as i64 + 1,
        ((HI.y - LO.y) / h) as i64 + 1,
    );
    // The integrand on the half-step grid: edge ends and midpoints are all on it.
    let (hx, hy) = (2 * nx - 1, 2 * ny - 1);
    let half: Vec<f64> = (0..hx * hy)
        .map(|k| {
            let x = LO + DVec2::new((k % hx) as f64, (k / hx) as f64) * (h / 2.0);
            integrand(field, x, lambda, 1.0)
        })
        .collect();
    let at = |i: i64, j: i64| half[(j * hx + i) as usize];
    let node = |p: DVec2| {
        let q = (p - LO) / h;
        (q.x.round() as i64, q.y.round() as i64)
    };
    let ((si, sj), (gi, gj)) = (node(from), node(to));
    let mut best = vec![f64::INFINITY; (nx * ny) as usize];
    let mut came = vec![usize::MAX; (nx * ny) as usize];
    let mut heap = BinaryHeap::new();
    let start = (sj * nx + si) as usize;
    best[start] = 0.0;
    heap.push(Open(0.0, start));
    let goal = (gj * nx + gi) as usize;
    while let Some(Open(c, k)) = heap.pop() {
        if k == goal {
            break;
        }
        if c > best[k] {
            continue;
        }
        let (i, j) = ((k as i64) % nx, (k as i64) / nx);
        for (di, dj) in MOVES {
            let (ti, tj) = (i + di, j + dj);
            if ti < 0 || tj < 0 || ti >= nx || tj >= ny {
                continue;
            }
            let (a, b) = (
                LO + DVec2::new(i as f64, j as f64) * h,
                LO + DVec2::new(ti as f64, tj as f64) * h,
            );
            // Simpson over each half of the edge: samples at 0, ¼, ½, ¾, 1 of it — the
            // quarter points are not on the half-step grid, so they are evaluated here.
            let (e0, e2, e4) = (at(2 * i, 2 * j), at(i + ti, j + tj), at(2 * ti, 2 * tj));
            if !(e0.is_finite() && e2.is_finite() && e4.is_finite()) {
                continue;
            }
            let e1 = integrand(field, a.lerp(b, 0.25), lambda, 1.0);
            let e3 = integrand(field, a.lerp(b, 0.75), lambda, 1.0);
            let edge = (e0 + 4.0 * e1 + 2.0 * e2 + 4.0 * e3 + e4) * a.distance(b) / 12.0;
            let t = (tj * nx + ti) as usize;
            if !edge.is_finite() || c + edge >= best[t] || obstacles.crossed_by(a, b) {
                continue;
            }
            best[t] = c + edge;
            came[t] = k;
            heap.push(Open(c + edge, t));
        }
    }
    if best[goal].is_infinite() {
        return None;
    }
    let mut path = vec![goal];
    while let Some(&k) = path.last() {
        if k == start {
            break;
        }
        path.push(came[k]);
    }
    let positions: Vec<DVec2> = path
        .iter()
        .rev()
        .map(|&k| LO + DVec2::new((k as i64 % nx) as f64, (k as i64 / nx) as f64) * h)
        .collect();
    Some((cost_of(field, &positions, lambda), positions))
}
