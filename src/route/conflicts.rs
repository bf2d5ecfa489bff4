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
use crate::field::{Field, Flight, Part};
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

/// One flight with what the pair tests need: where it flies and how far its field reaches.
struct Held<'a> {
    flight: Flight<'a>,
    path: Aabb,
    reach: Aabb,
}

impl Field {
    /// The pairs of filed flights of which one comes into the other's field at a value at or
    /// above `limit` (checked by [`ConflictInput::resolve`]), sorted by ids, each pair once.
    pub fn conflicts(&self, limit: f64) -> Vec<Conflict> {
        let q_cut = -limit.ln();
        let held: Vec<Held> = self
            .flights()
            .filter_map(|flight| {
                let path = Aabb::of_points(flight.track.positions.iter().copied())?;
                let reach = flight
                    .units
                    .iter()
                    .flat_map(|&u| self.unit_parts(u as usize))
                    .map(|p| p.reach(q_cut))
                    .reduce(Aabb::union)?;
                Some(Held {
                    flight,
                    path,
                    reach,
                })
            })
            .collect();
        let mut out = Vec::new();
        for (i, a) in held.iter().enumerate() {
            for b in held.iter().skip(i + 1) {
                let near = meets(a.path, b.reach) || meets(b.path, a.reach);
                if let Some(c) = near
                    .then(|| self.pair(&a.flight, &b.flight, limit))
                    .flatten()
                {
                    out.push(c);
                }
            }
        }
        out
    }

    /// The conflict of `a` and `b`, if they have one.
    fn pair(&self, a: &Flight, b: &Flight, limit: f64) -> Option<Conflict> {
        let ab = self.inside(a, b, limit);
        let ba = self.inside(b, a, limit);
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
            positions: [position(a, time)?, position(b, time)?],
        })
    }

    /// When `x` is in `y`'s field at or above `limit` while both are there, and the largest
    /// value: each piece between the instants where `x` turns or `y`'s active vertex changes
    /// has one peak (golden-section search), the limit crossed at most once on either side of
    /// it (bisection).
    fn inside(&self, x: &Flight, y: &Flight, limit: f64) -> Inside {
        let mut out = Inside {
            start: f64::INFINITY,
            end: f64::NEG_INFINITY,
            value: 0.0,
            time: 0.0,
        };
        let (xt, yw) = (&x.track.times, &y.track.windows);
        let (Some(&x0), Some(&x1), Some(y0), Some(y1)) =
            (xt.first(), xt.last(), yw.first(), yw.last())
        else {
            return out;
        };
        let (t0, t1) = (x0.max(y0.0), x1.min(y1.1));
        let mut cuts: Vec<f64> = xt.iter().copied().chain(yw.iter().map(|w| w.0)).collect();
        cuts.extend([t0, t1]);
        cuts.retain(|&t| t >= t0 && t <= t1);
        crate::math::sort_f64(&mut cuts);
        cuts.dedup();
        let q_cut = -limit.ln();
        for w in cuts.windows(2) {
            let (a, b) = (w[0], w[1]);
            // The vertex of y active on the piece; a piece whose stretch of x's line stays
            // outside its reach at the limit is below it throughout.
            let Some(part) = self.vertex_part(y, a) else {
                continue;
            };
            let line = Aabb::of_points([a, b].into_iter().filter_map(|t| position(x, t)));
            if !line.is_some_and(|l| meets(l, part.reach(q_cut))) {
                continue;
            }
            // −σ, as the minimisers take it.
            let mut f = |t: f64| -value_at(x, part, t.max(a).min(b));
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

    /// The part of `y`'s vertex unit active at `t`.
    fn vertex_part(&self, y: &Flight, t: f64) -> Option<&Part> {
        let windows = &y.track.windows;
        let k = windows.partition_point(|w| w.1 <= t);
        windows.get(k).filter(|w| w.0 <= t)?;
        self.unit_parts(*y.units.get(k)? as usize).first()
    }
}

/// σ of `part` at `x`'s position at `t`.
#[inline(never)]
fn value_at(x: &Flight, part: &Part, t: f64) -> f64 {
    position(x, t).map_or(0.0, |p| crate::math::exp(-part.q_at(p)))
}

/// What [`Field::inside`] found: the first and last instant at or above the limit (none:
/// `start > end`), the largest value and when.
struct Inside {
    start: f64,
    end: f64,
    value: f64,
    time: f64,
}

/// Where flight `x` is at `t`: linear between its vertex times, at its first position before
/// it leaves and at its last after it arrives.
fn position(x: &Flight, t: f64) -> Option<DVec2> {
    let (times, positions) = (&x.track.times, &x.track.positions);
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
