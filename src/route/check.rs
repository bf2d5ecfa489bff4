//! `Field::check_route`: a polyline against the field — length, integrals, exact maximum and
//! violations (format §5).

use super::error::RouteError;
use super::segment::{analyse_segment, Limit, Scratch};
use super::{CheckOptions, RouteReport, Violation};
use crate::field::Field;
use crate::geo::{CoordMode, MAX_LATITUDE, MAX_PLANAR};
use glam::DVec2;

/// Positions are finite and, in `lonlat` mode, valid longitudes and latitudes.
pub fn validate_positions(mode: CoordMode, positions: &[DVec2]) -> Result<(), RouteError> {
    for (index, p) in positions.iter().enumerate() {
        if !p.is_finite() {
            return Err(RouteError::NotFinite { index });
        }
        if mode == CoordMode::Planar && p.abs().max_element() > MAX_PLANAR {
            return Err(RouteError::TooFar {
                index,
                x: p.x,
                y: p.y,
            });
        }
        if mode == CoordMode::LonLat && (p.x.abs() > 180.0 || p.y.abs() > MAX_LATITUDE) {
            return Err(RouteError::OutOfRange {
                index,
                x: p.x,
                y: p.y,
            });
        }
    }
    Ok(())
}

/// `limit ∈ (0, 1]`, `λ ≥ 0`, both finite.
pub fn validate_limit_lambda(limit: f64, lambda: f64) -> Result<(), RouteError> {
    if !(limit > 0.0 && limit <= 1.0) {
        return Err(RouteError::BadOption(format!(
            "limit must be in (0, 1], found {}",
            crate::math::num(limit)
        )));
    }
    if !(lambda >= 0.0 && lambda.is_finite()) {
        return Err(RouteError::BadOption(format!(
            "lambda must be a finite number ≥ 0, found {}",
            crate::math::num(lambda)
        )));
    }
    Ok(())
}

impl CheckOptions {
    pub(crate) fn validate(&self) -> Result<(), RouteError> {
        validate_limit_lambda(self.limit, self.lambda)?;
        if !(self.rel_tol > 0.0 && self.rel_tol < 1.0) {
            return Err(RouteError::BadOption(format!(
                "tolerance must be in (0, 1), found {}",
                crate::math::num(self.rel_tol)
            )));
        }
        Ok(())
    }
}

/// `length + λ·risk`, with `0·∞ = 0` (λ = 0 ignores the field).
pub fn cost_of(length: f64, risk: f64, lambda: f64) -> f64 {
    if lambda == 0.0 {
        length
    } else {
        length + lambda * risk
    }
}

/// The report of the polyline `positions` (validated by the caller), segment by segment.
pub fn check(field: &Field, positions: &[DVec2], o: &CheckOptions) -> RouteReport {
    check_timed(field, positions, o, When::Fixed(None), None)
}

/// When and where a route is flown, for a time-aware check.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Timing {
    /// Departure, seconds since the epoch.
    pub departure: f64,
    /// Ground speed, metres per second (plane units per second in `planar`), > 0.
    pub speed: f64,
}

/// The time of a check: one instant for the whole route (`None`: every unit counts), or a
/// flight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum When {
    Fixed(Option<f64>),
    Flown(Timing),
}

/// A time-aware check cuts one segment at no more than this many instants where units switch.
const MAX_CUTS: usize = 4096;

/// The report of `positions` at one instant, or flown from a departure at a ground speed: each
/// stretch is measured in the field of the instant the drone flies it (a segment is cut where
/// a unit switches on or off while the drone is near it), at operating altitude `alt`. Unit indices are the
/// field's.
pub fn check_timed(
    field: &Field,
    positions: &[DVec2],
    o: &CheckOptions,
    when: When,
    alt: Option<crate::altitude::Height>,
) -> RouteReport {
    check_timed_with(
        field,
        positions,
        o,
        when,
        alt,
        (&mut FlownMemo::default(), false),
    )
}

/// What the segments of flown checks added, stretch by stretch, by segment and departure: for
/// a caller that checks many flights sharing segments (a plan's shortening trials) in one field
/// with one set of options and altitude. A segment found here adds what it added before, in
/// the same order: the same sums.
#[derive(Default)]
pub(crate) struct FlownMemo {
    /// Sorted by key: the segment's ends, its departure and the speed (their bits).
    segments: Vec<([u64; 6], Vec<RouteReport>)>,
}

/// Adds what `r` measured to `total`, its violations' segments renumbered by `segment`.
#[inline(never)]
pub(crate) fn add_report(
    total: &mut RouteReport,
    r: &RouteReport,
    segment: &dyn Fn(usize) -> usize,
) {
    total.length += r.length;
    total.energy += r.energy;
    total.risk += r.risk;
    total.max_value = total.max_value.max(r.max_value);
    total
        .violations
        .extend(r.violations.iter().map(|v| Violation {
            segment: segment(v.segment),
            ..v.clone()
        }));
}

/// [`check_timed`], a flown check's segments looked up in `memo` first (and kept there). With
/// `until_limit`, a flown check ends at the first segment that reaches the limit: the report
/// is then not compliant and covers the segments up to that one only (for a caller that
/// discards non-compliant routes, as a plan's shortening does).
pub(crate) fn check_timed_with(
    field: &Field,
    positions: &[DVec2],
    o: &CheckOptions,
    when: When,
    alt: Option<crate::altitude::Height>,
    (memo, until_limit): (&mut FlownMemo, bool),
) -> RouteReport {
    let mut report = match when {
        When::Flown(timing) if field.is_time_dependent() => {
            check_flown(field, positions, o, timing, alt, (memo, until_limit))
        }
        // Nothing changes with time: the field at any instant.
        When::Flown(_) => check_at(field, positions, o, None, alt),
        When::Fixed(t) => check_at(field, positions, o, t, alt),
    };
    report.cost = cost_of(report.length, report.risk, o.lambda);
    report.compliant = report.max_value < o.limit;
    report
}

/// What one stretch `[fa, fb]` of segment `segment` (of length `len`) adds, measured in `snap`,
/// whose unit `k` is unit `origin[k]` of `field` (`origin` empty: the same numbers).
#[allow(clippy::too_many_arguments)]
#[inline(never)]
fn stretch(
    field: &Field,
    snap: &Field,
    origin: &[u32],
    (segment, len): (usize, f64),
    (pa, pb, fa): (DVec2, DVec2, f64),
    o: &CheckOptions,
    scratch: &mut Scratch,
) -> RouteReport {
    let s = analyse_segment(snap, pa, pb, Limit::new(o.limit), o.rel_tol, scratch);
    let violations = s
        .violations
        .iter()
        .map(|v| {
            let unit = origin
                .get(v.unit as usize)
                .map_or(v.unit as usize, |&u| u as usize);
            Violation {
                segment,
                unit,
                collection: field.units().get(unit).and_then(|u| u.collection.clone()),
                enter: fa * len + v.lo * s.length,
                exit: fa * len + v.hi * s.length,
                peak: v.peak,
            }
        })
        .collect();
    RouteReport {
        length: s.length,
        energy: s.energy,
        risk: s.risk,
        max_value: s.max_value,
        violations,
        ..RouteReport::default()
    }
}

/// Every segment in the field at instant `t` and altitude `alt` (one snapshot; none when both
/// are `None`).
fn check_at(
    field: &Field,
    positions: &[DVec2],
    o: &CheckOptions,
    t: Option<f64>,
    alt: Option<crate::altitude::Height>,
) -> RouteReport {
    let snapshot = (t.is_some() || alt.is_some()).then(|| field.at_with_origin(t, alt));
    let (snap, origin) = match &snapshot {
        Some((f, origin)) => (f, origin.as_slice()),
        None => (field, &[][..]),
    };
    let mut scratch = Scratch::for_polyline();
    let mut report = RouteReport::default();
    for (segment, w) in positions.windows(2).enumerate() {
        // Whole segments: `enter` and `exit` need no length of their own (fa = 0).
        let s = stretch(
            field,
            snap,
            origin,
            (segment, 0.0),
            (w[0], w[1], 0.0),
            o,
            &mut scratch,
        );
        add_report(&mut report, &s, &|_| segment);
    }
    report
}

/// Sorts and dedups `cuts`, keeping the earliest [`MAX_CUTS`]; `truncated` records a loss.
#[inline(never)]
fn bound_cuts(cuts: &mut Vec<f64>, keys: &mut Vec<u64>, truncated: &mut bool) {
    crate::math::sort_f64_with(cuts, keys);
    cuts.dedup();
    if cuts.len() > MAX_CUTS {
        cuts.truncate(MAX_CUTS);
        *truncated = true;
    }
}

/// Flown at `timing`: each segment in a field of the units near it, cut where one of them
/// switches while the drone is within its parts' reach, each stretch in the units active in
/// its share of that time; with `until_limit`, no further than the first segment that reaches
/// the limit.
fn check_flown(
    field: &Field,
    positions: &[DVec2],
    o: &CheckOptions,
    timing: Timing,
    alt: Option<crate::altitude::Height>,
    (memo, until_limit): (&mut FlownMemo, bool),
) -> RouteReport {
    let mut report = RouteReport::default();
    let mut scratch = Scratch::default();
    let mut near: Vec<u32> = Vec::new();
    let mut units: Vec<u64> = Vec::new();
    let mut live: Vec<u64> = Vec::new();
    let mut hulls: Vec<(f64, f64)> = Vec::new();
    // Per unit near a segment, its part of the flight (fractions, then instants).
    let mut spans: Vec<(f64, f64)> = Vec::new();
    let mut parts: Vec<(f64, f64)> = Vec::new();
    let (mut ends, mut mids): (Vec<f64>, Vec<f64>) = (Vec::new(), Vec::new());
    let (mut cands, mut here): (Vec<u64>, Vec<u32>) = (Vec::new(), Vec::new());
    let mut cuts: Vec<f64> = Vec::new();
    let mut keys: Vec<u64> = Vec::new();
    let mut t = timing.departure;
    for (segment, w) in positions.windows(2).enumerate() {
        if until_limit && report.max_value >= o.limit {
            break;
        }
        let len = super::segment::seg_length(field, w[0], w[1]);
        let (t0, t1) = (t, t + len / timing.speed);
        t = t1;
        let key = [w[0].x, w[0].y, w[1].x, w[1].y, t0, timing.speed].map(f64::to_bits);
        let at = memo.segments.binary_search_by(|e| e.0.cmp(&key));
        if let Some((_, stretches)) = at.ok().and_then(|i| memo.segments.get(i)) {
            for s in stretches {
                add_report(&mut report, s, &|_| segment);
            }
            continue;
        }
        let mut stretches = Vec::new();
        // The units whose parts can reach the segment, each once.
        field.near_segment(w[0], w[1], &mut near);
        units.clear();
        units.extend(
            near.iter()
                .filter_map(|&i| Some(u64::from(field.parts().get(i as usize)?.unit))),
        );
        crate::math::sort_u64(&mut units);
        units.dedup();
        // Each unit's part of the flight over the segment: from when the drone enters the
        // reach of one of its parts near the segment to when it leaves the last (fractions of
        // the segment, flown at a constant speed). Outside it the unit adds nothing to the
        // segment, whether active or not.
        spans.clear();
        spans.resize(units.len(), (f64::INFINITY, f64::NEG_INFINITY));
        for &i in near.iter() {
            let Some(p) = field.parts().get(i as usize) else {
                continue;
            };
            let (Ok(k), Some((a, b))) = (
                units.binary_search(&u64::from(p.unit)),
                p.reach(field.cutoff_q()).segment_span(w[0], w[1] - w[0]),
            ) else {
                continue;
            };
            if let Some(s) = spans.get_mut(k) {
                *s = (s.0.min(a), s.1.max(b));
            }
        }
        let when = |f: f64| t0 + f * (t1 - t0);
        cuts.clear();
        // The earliest MAX_CUTS switches, kept bounded while gathered; and for each unit that
        // may be active while the drone is near it (`live`), its part of the flight (`parts`)
        // and from when to when in it the unit may be active (`hulls`): from its start or the
        // unit's first switch, to its last switch or, when it is active after that (or has
        // more switches than are listed), its end. Its switches are listed up to a little past
        // its end (the stretches' instants round to within a few ulps of the segment's);
        // outside its hull it is inactive (it does not switch there). Switches while the drone
        // is elsewhere cut no stretch.
        let mut truncated = false;
        let ulps = 8.0 * f64::EPSILON * t0.abs().max(t1.abs());
        live.clear();
        hulls.clear();
        parts.clear();
        for (&u, &(fa, fb)) in units.iter().zip(spans.iter()) {
            let (ta, tb) = (when(fa), when(fb));
            if let Some(info) = field.units().get(u as usize).filter(|_| fa <= fb) {
                let changes = info.changes_between(ta, tb + ulps, MAX_CUTS);
                if let Some((lo, hi)) = info.active_span(ta, &changes, MAX_CUTS, alt) {
                    live.push(u);
                    hulls.push((lo, hi.min(tb + ulps)));
                    parts.push((ta, tb));
                }
                cuts.extend(changes.into_iter().filter(|&c| c > t0 && c < t1 && c < tb));
            }
            if cuts.len() > 2 * MAX_CUTS {
                bound_cuts(&mut cuts, &mut keys, &mut truncated);
            }
        }
        bound_cuts(&mut cuts, &mut keys, &mut truncated);
        // The stretches (fractions of the segment) and their middle instants, increasing.
        ends.clear();
        ends.extend(cuts.iter().map(|&c| (c - t0) / (t1 - t0)));
        ends.push(1.0);
        mids.clear();
        let mut fa = 0.0;
        for &fb in &ends {
            mids.push(t0 + 0.5 * (fa + fb) * (t1 - t0));
            fa = fb;
        }
        // Each part a candidate of the stretches meeting its unit's hull where the unit is
        // active (by stretch, then part), the instant asked the middle of the stretch's share
        // of the unit's part of the flight (no switch of the unit inside it); and the
        // segment's parts that may be active at all (`near`): a filed flight's vertex is
        // active a few seconds, and near the drone for a few more, so a stretch looks at a
        // few of the segment's parts, not at all of them.
        cands.clear();
        let mut kept = 0;
        for j in 0..near.len() {
            let Some(&i) = near.get(j) else { break };
            let Some(p) = field.parts().get(i as usize) else {
                continue;
            };
            let Some(k) = live.binary_search(&u64::from(p.unit)).ok() else {
                continue;
            };
            let (Some(&(lo, hi)), Some(&(ta, tb)), Some(info)) = (
                hulls.get(k),
                parts.get(k),
                field.units().get(p.unit as usize),
            ) else {
                continue;
            };
            // Stretch `s` runs from `when(ends[s − 1])` (`t0` for the first) to `when(ends[s])`.
            let first = ends.partition_point(|&e| when(e) < lo);
            let last = ends.partition_point(|&e| when(e) < hi).min(ends.len() - 1);
            for s in first..=last {
                let start = s
                    .checked_sub(1)
                    .and_then(|r| ends.get(r))
                    .map_or(t0, |&e| when(e));
                let end = ends.get(s).map_or(t1, |&e| when(e));
                let (a, b) = (start.max(ta), end.min(tb));
                if info.active(Some(0.5 * (a + b)), alt) {
                    cands.push(((s as u64) << 32) | u64::from(i));
                }
            }
            if let Some(slot) = near.get_mut(kept) {
                *slot = i;
            }
            kept += 1;
        }
        near.truncate(kept);
        crate::math::sort_u64(&mut cands);
        let mut fa = 0.0;
        let mut next = 0;
        for (k, (&fb, &mid)) in ends.iter().zip(&mids).enumerate() {
            // The vertices themselves at the ends (w0 + (w1 − w0) need not round to w1).
            let lerp = |f: f64| match f {
                0.0 => w[0],
                1.0 => w[1],
                f => w[0] + (w[1] - w[0]) * f,
            };
            here.clear();
            while let Some(&key) = cands.get(next).filter(|&&key| key >> 32 == k as u64) {
                here.push(key as u32);
                next += 1;
            }
            // Past the last cut kept, other switches may follow: every unit active at some
            // instant of that stretch counts (conservative, never optimistic).
            let (ta, tb) = (t0 + fa * (t1 - t0), t0 + fb * (t1 - t0));
            let last = truncated && fb == 1.0;
            let (snap, origin) = field.local(if last { &near } else { &here }, |u| {
                !last
                    || (u.active(None, alt)
                        && (u.active(Some(mid), alt)
                            || u.active(Some(ta), alt)
                            || !u.changes_between(ta, tb, 1).is_empty()))
            });
            let s = stretch(
                field,
                &snap,
                &origin,
                (segment, len),
                (lerp(fa), lerp(fb), fa),
                o,
                &mut scratch,
            );
            add_report(&mut report, &s, &|_| segment);
            stretches.push(s);
            fa = fb;
        }
        if let Err(i) = at {
            memo.segments.insert(i, (key, stretches));
        }
    }
    report
}
