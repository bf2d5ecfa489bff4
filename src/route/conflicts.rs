//! Conflicts between filed flights (format §8.4): when one flight, flying its route, is in
//! another's field at a value at or above the limit.
//!
//! Flight `a` is in `b`'s field at instant `t` at `σ = exp(−q)` of `b`'s vertex unit active
//! at `t`, at `a`'s position then (linear along its route between its vertex times: where it
//! flies, as a flown check has it). Between consecutive instants where `a` turns or `b`'s
//! active vertex changes, `a` moves on a line and `b`'s unit stands still, so `q` is a convex
//! quadratic in time and the value has one peak: on each such piece the peak is found by
//! golden-section search and the instants where the value crosses the limit by bisection
//! (`minimize`), to the resolution of the times; a piece whose stretch of `a`'s line stays
//! outside the box where `b`'s vertex reaches the limit is skipped (below it throughout).
//! Nothing is sampled between the pieces' ends;
//! what is modelled rather than exact is the track itself: the field holds a flight at its
//! vertices, not between them (format §8.4 on the vertex spacing).

use super::check::validate_limit_lambda;
use super::minimize::{crossing, golden};
use super::{CheckOptions, RouteError};
use crate::field::{Field, Part, Track};
use crate::geo::Aabb;
use glam::DVec2;

/// The option names of `conflicts`.
pub const CONFLICT_OPTIONS: &[&str] = &["limit"];

/// The options of `conflicts`, as callers give them.
#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct ConflictInput {
    /// A conflict is a value at or above this; in (0, 1], default the check's (1).
    pub limit: Option<f64>,
}

impl ConflictInput {
    /// The limit, checked.
    pub fn resolve(&self) -> Result<f64, RouteError> {
        let limit = self.limit.unwrap_or(CheckOptions::default().limit);
        validate_limit_lambda(limit, 0.0)?;
        Ok(limit)
    }
}

/// Two filed flights that come within each other's limit.
#[derive(Clone, Debug, PartialEq)]
pub struct Conflict {
    /// The flights' ids, `a < b`.
    pub a: String,
    pub b: String,
    /// `a` is in `b`'s field at or above the limit at some instant; `b` in `a`'s.
    pub a_in_b: bool,
    pub b_in_a: bool,
    /// From the first instant either is to the last (seconds since the epoch); the value may
    /// dip below the limit between.
    pub start: f64,
    pub end: f64,
    /// The closest approach: the largest value, when, and where `a` and `b` are then.
    pub max_value: f64,
    pub time: f64,
    pub positions: [DVec2; 2],
}

/// One flight with what the pair tests need: its id and track, each vertex's part, where it
/// flies and how far its field reaches at the limit.
pub(crate) struct Held<'a> {
    id: &'a str,
    track: &'a Track,
    parts: Vec<&'a Part>,
    path: Aabb,
    reach: Aabb,
}

impl<'a> Held<'a> {
    /// Flight `id` along `track`, vertex `i` held as `parts[i]`, for pair tests at `limit`.
    pub(crate) fn new(
        id: &'a str,
        track: &'a Track,
        parts: Vec<&'a Part>,
        limit: f64,
    ) -> Option<Self> {
        let path = Aabb::of_points(track.positions.iter().copied())?;
        let q_cut = -limit.ln();
        let reach = parts.iter().map(|p| p.reach(q_cut)).reduce(Aabb::union)?;
        Some(Held {
            id,
            track,
            parts,
            path,
            reach,
        })
    }
}

impl Field {
    /// The pairs of filed flights of which one comes into the other's field at a value at or
    /// above `limit` (checked by [`ConflictInput::resolve`]), sorted by ids, each pair once.
    pub fn conflicts(&self, limit: f64) -> Vec<Conflict> {
        let held = self.held_flights(limit);
        let mut out = Vec::new();
        for (i, a) in held.iter().enumerate() {
            out.extend(
                held.iter()
                    .skip(i + 1)
                    .filter_map(|b| conflict(a, b, limit)),
            );
        }
        out
    }

    /// The filed flights, by id, for pair tests at `limit`.
    pub(crate) fn held_flights(&self, limit: f64) -> Vec<Held<'_>> {
        self.flights()
            .filter_map(|f| {
                let parts = f.units.iter().map(|&u| self.unit_parts(u as usize).first());
                Held::new(f.id, f.track, parts.collect::<Option<_>>()?, limit)
            })
            .collect()
    }
}

/// The conflict of `a` and `b` at `limit`, if they have one (`a` named first).
pub(crate) fn conflict(a: &Held, b: &Held, limit: f64) -> Option<Conflict> {
    if !meets(a.path, b.reach) && !meets(b.path, a.reach) {
        return None;
    }
    let ab = inside(a, b, limit);
    let ba = inside(b, a, limit);
    let (a_in_b, b_in_a) = (ab.start <= ab.end, ba.start <= ba.end);
    if !a_in_b && !b_in_a {
        return None;
    }
    let best = if ab.value >= ba.value { &ab } else { &ba };
    let time = best.time;
    Some(Conflict {
        a: a.id.to_string(),
        b: b.id.to_string(),
        a_in_b,
        b_in_a,
        start: ab.start.min(ba.start),
        end: ab.end.max(ba.end),
        max_value: best.value,
        time,
        positions: [position(a.track, time)?, position(b.track, time)?],
    })
}

/// When `x` is in `y`'s field at or above `limit` while both are there, and the largest
/// value: each piece between the instants where `x` turns or `y`'s active vertex changes
/// has one peak (golden-section search), the limit crossed at most once on either side of
/// it (bisection).
fn inside(x: &Held, y: &Held, limit: f64) -> Inside {
    let mut out = Inside {
        start: f64::INFINITY,
        end: f64::NEG_INFINITY,
        value: 0.0,
        time: 0.0,
    };
    let (xt, yw) = (&x.track.times, &y.track.windows);
    let (Some(&x0), Some(&x1), Some(y0), Some(y1)) = (xt.first(), xt.last(), yw.first(), yw.last())
    else {
        return out;
    };
    let (t0, t1) = (x0.max(y0.0), x1.min(y1.1));
    let q_cut = -limit.ln();
    // The pieces in order, each up to the next instant where x turns or y's next window starts:
    // `i` is x's next turn, `k` y's next window (window k − 1 is active on the piece).
    let mut i = xt.partition_point(|&t| t <= t0);
    let mut k = yw.partition_point(|w| w.0 <= t0);
    let mut a = t0;
    while a < t1 {
        let next_x = xt.get(i).copied().unwrap_or(f64::INFINITY);
        let next_y = yw.get(k).map_or(f64::INFINITY, |w| w.0);
        let b = next_x.min(next_y).min(t1);
        // The vertex of y active on the piece; a piece whose stretch of x's line stays
        // outside its reach at the limit is below it throughout.
        let active = k
            .checked_sub(1)
            .filter(|&j| yw.get(j).is_some_and(|w| w.1 > a));
        let part = active.and_then(|j| y.parts.get(j).copied());
        let piece = (a, b);
        (i, k, a) = (
            i + usize::from(next_x <= b),
            k + usize::from(next_y <= b),
            b,
        );
        let Some(part) = part else {
            continue;
        };
        let (a, b) = piece;
        let line = Aabb::of_points([a, b].into_iter().filter_map(|t| position(x.track, t)));
        if !line.is_some_and(|l| meets(l, part.reach(q_cut))) {
            continue;
        }
        // −σ, as the minimisers take it.
        let mut f = |t: f64| -value_at(x.track, part, t.max(a).min(b));
        let (tm, fm) = golden(&mut f, a, b);
        if -fm > out.value {
            (out.value, out.time) = (-fm, tm);
        }
        if -fm >= limit && out.start > out.end {
            out.start = if -f(a) >= limit {
                a
            } else {
                crossing(&mut f, tm, a, -limit)
            };
        }
        if -fm >= limit {
            out.end = if -f(b) >= limit {
                b
            } else {
                crossing(&mut f, tm, b, -limit)
            };
        }
    }
    out
}

/// σ of `part` at `x`'s position at `t`.
#[inline(never)]
fn value_at(x: &Track, part: &Part, t: f64) -> f64 {
    position(x, t).map_or(0.0, |p| crate::math::exp(-part.q_at(p)))
}

/// What [`inside`] found: the first and last instant at or above the limit (none:
/// `start > end`), the largest value and when.
struct Inside {
    start: f64,
    end: f64,
    value: f64,
    time: f64,
}

/// Where flight `x` is at `t`: linear between its vertex times, at its first position before
/// it leaves and at its last after it arrives.
fn position(x: &Track, t: f64) -> Option<DVec2> {
    let (times, positions) = (&x.times, &x.positions);
    let k = times.partition_point(|&s| s < t);
    let Some((&t1, &p1)) = times.get(k).zip(positions.get(k)) else {
        return positions.last().copied();
    };
    match k
        .checked_sub(1)
        .and_then(|j| times.get(j).zip(positions.get(j)))
    {
        Some((&t0, &p0)) if t < t1 => Some(p0.lerp(p1, (t - t0) / (t1 - t0))),
        _ => Some(p1),
    }
}

/// The boxes share a point.
fn meets(a: Aabb, b: Aabb) -> bool {
    a.min.x <= b.max.x && b.min.x <= a.max.x && a.min.y <= b.max.y && b.min.y <= a.max.y
}
