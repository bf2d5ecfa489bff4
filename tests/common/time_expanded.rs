//! A dense time-expanded reference for space-time plans: Dijkstra over (cell, time step) on a
//! square grid with 8-neighbour moves, written from the definitions alone. A step lasts
//! `h / (speed · SUB)`; a move takes its length over the speed, rounded to whole steps; it is
//! allowed when Ω stays below the limit at its two cell centres and its midpoint, each at the
//! time the drone is there (`Field::at`); it costs its length times the mean of `1 + λT(Ω)` at
//! those three points. Hovering is a move of one step to the same cell, costing `wait_cost` per
//! second, at most `wait_max` seconds in a row.

use rgeofield::{DVec2, Field};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Steps per straight cell move.
pub const SUB: usize = 5;

/// The reference problem: a grid of `n × n` cells of size `h` from corner `lo`.
pub struct Problem {
    pub lo: DVec2,
    pub n: usize,
    pub h: f64,
    pub limit: f64,
    pub lambda: f64,
    pub speed: f64,
    pub departure: f64,
    /// Time steps searched.
    pub steps: usize,
    /// Longest hover (seconds; 0: none) and its cost per second.
    pub wait_max: f64,
    pub wait_cost: f64,
}

impl Problem {
    fn centre(&self, c: usize) -> DVec2 {
        self.lo + (DVec2::new((c % self.n) as f64, (c / self.n) as f64) + 0.5) * self.h
    }

    fn dt(&self) -> f64 {
        self.h / (self.speed * SUB as f64)
    }
}

/// The lowest cost from the centre of cell `start` to that of `goal`, leaving at the departure.
pub fn reference_cost(field: &Field, p: &Problem, start: usize, goal: usize) -> Option<f64> {
    let (n, dt) = (p.n, p.dt());
    // Ω at every half step (index 2k: step k), cell centre and the midpoints are evaluated
    // directly.
    let snapshots: Vec<Field> = (0..=2 * p.steps)
        .map(|k| field.at(Some(p.departure + 0.5 * k as f64 * dt), None))
        .collect();
    let omega = |x: DVec2, half: usize| snapshots.get(half).map_or(1.0, |f| f.value_at(x));
    let unit = |o: f64| 1.0 + p.lambda * o / (1.0 - o);
    let max_hover = (p.wait_max / dt + 1e-9).floor() as usize;
    // State: (cell, step, hover steps so far); a hover as long as the search needs no count.
    let counted = max_hover < p.steps;
    let hovers = if counted { max_hover + 1 } else { 1 };
    let key = |c: usize, k: usize, w: usize| (c * (p.steps + 1) + k) * hovers + w;
    let mut best = vec![f64::INFINITY; n * n * (p.steps + 1) * hovers];
    let mut heap = BinaryHeap::new();
    best[key(start, 0, 0)] = 0.0;
    heap.push((Reverse(Ord64(0.0)), start, 0usize, 0usize));
    while let Some((Reverse(Ord64(g)), c, k, w)) = heap.pop() {
        if g > best[key(c, k, w)] {
            continue;
        }
        if c == goal {
            return Some(g);
        }
        let (x, y) = ((c % n) as i64, (c / n) as i64);
        let mut push = |to: usize, k1: usize, w1: usize, g1: f64| {
            if k1 <= p.steps && g1 < best[key(to, k1, w1)] {
                best[key(to, k1, w1)] = g1;
                heap.push((Reverse(Ord64(g1)), to, k1, w1));
            }
        };
        if w < max_hover && omega(p.centre(c), 2 * k + 2) < p.limit {
            push(
                c,
                k + 1,
                if counted { w + 1 } else { 0 },
                g + p.wait_cost * dt,
            );
        }
        for (dx, dy) in [
            (1, 0),
            (-1, 0),
            (0, 1),
            (0, -1),
            (1, 1),
            (1, -1),
            (-1, 1),
            (-1, -1),
        ] {
            let (u, v) = (x + dx, y + dy);
            if u < 0 || v < 0 || u >= n as i64 || v >= n as i64 {
                continue;
            }
            let to = (v as usize) * n + u as usize;
            let len = ((dx * dx + dy * dy) as f64).sqrt() * p.h;
            let steps = ((len / p.speed / dt).round() as usize).max(1);
            let (a, b) = (p.centre(c), p.centre(to));
            let o = [
                omega(a, 2 * k),
                omega(0.5 * (a + b), 2 * k + steps),
                omega(b, 2 * (k + steps)),
            ];
            if o.iter().all(|&o| o < p.limit) {
                let cost = len * (unit(o[0]) + unit(o[1]) + unit(o[2])) / 3.0;
                push(to, k + steps, 0, g + cost);
            }
        }
    }
    None
}

/// An `f64` ordered totally (costs are finite).
#[derive(Clone, Copy, PartialEq)]
struct Ord64(f64);

impl Eq for Ord64 {}
impl PartialOrd for Ord64 {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Ord64 {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&o.0)
    }
}
