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
        return Err(RouteError::not_a("limit", "in (0, 1]", limit));
    }
    if !(lambda >= 0.0 && lambda.is_finite()) {
        return Err(RouteError::not_a("lambda", "a finite number ≥ 0", lambda));
    }
    Ok(())
}

impl CheckOptions {
    pub(crate) fn validate(&self) -> Result<(), RouteError> {
        validate_limit_lambda(self.limit, self.lambda)?;
        if !(self.rel_tol > 0.0 && self.rel_tol < 1.0) {
            return Err(RouteError::not_a("tolerance", "in (0, 1)", self.rel_tol));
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
/// a unit near it switches on or off), at operating altitude `alt`. Unit indices are the
/// field's.
pub fn check_timed(
    field: &Field,
    positions: &[DVec2],
    o: &CheckOptions,
    when: When,
    alt: Option<crate::altitude::Height>,
) -> RouteReport {
    let mut report = match when {
        When::Flown(timing) if field.is_time_dependent() => {
            check_cut(field, positions, o, When::Flown(timing), alt, None)
        }
        // Nothing changes with time: the field at any instant.
        When::Flown(_) => check_at(field, positions, o, None, alt),
        When::Fixed(t) => check_at(field, positions, o, t, alt),
    };
    report.cost = cost_of(report.length, report.risk, o.lambda);
    report.compliant = report.max_value < o.limit;
    report
}

/// Adds one stretch `[fa, fb]` of segment `segment` (of length `len`), measured in `snap`, whose
/// unit `k` is unit `origin[k]` of `field` (`origin` empty: the same numbers).
#[allow(clippy::too_many_arguments)]
#[inline(never)]
fn add_stretch(
    report: &mut RouteReport,
    field: &Field,
    snap: &Field,
    origin: &[u32],
    (segment, len): (usize, f64),
    (pa, pb, fa): (DVec2, DVec2, f64),
    o: &CheckOptions,
    scratch: &mut Scratch,
) {
    let s = analyse_segment(snap, pa, pb, Limit::new(o.limit), o.rel_tol, scratch);
    report.length += s.length;
    report.energy += s.energy;
    report.risk += s.risk;
    report.max_value = report.max_value.max(s.max_value);
    for v in s.violations {
        let unit = origin
            .get(v.unit as usize)
            .map_or(v.unit as usize, |&u| u as usize);
        report.violations.push(Violation {
            segment,
            unit,
            collection: field.units().get(unit).and_then(|u| u.collection.clone()),
            enter: fa * len + v.lo * s.length,
            exit: fa * len + v.hi * s.length,
            peak: v.peak,
        });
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
        add_stretch(
            &mut report,
            field,
            snap,
            origin,
            (segment, 0.0),
            (w[0], w[1], 0.0),
            o,
            &mut scratch,
        );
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

/// A 3-D route's heights: metres above ground at each position, the ground's metres above
/// mean sea level (for AMSL and WGS 84 limits; `None`: unknown) and the climb rate (metres per
/// second; ∞: height changes take no time).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Heights<'a> {
    pub alts: &'a [f64],
    pub ground: Option<f64>,
    pub rate: f64,
}

impl Heights<'_> {
    /// Height `f` of the way along segment `i`.
    fn at(&self, i: usize, f: f64) -> crate::altitude::Height {
        let (za, zb) = self.ends(i);
        crate::altitude::Height {
            above_ground: za + (zb - za) * f,
            ground: self.ground,
        }
    }

    fn ends(&self, i: usize) -> (f64, f64) {
        let z = |k: usize| self.alts.get(k).copied().unwrap_or(0.0);
        (z(i), z(i + 1))
    }

    /// Seconds segment `i` of ground length `len` takes at `speed`: the longer of flying it
    /// and climbing it.
    pub(crate) fn seconds(&self, i: usize, len: f64, speed: f64) -> f64 {
        let (za, zb) = self.ends(i);
        (len / speed).max((zb - za).abs() / self.rate)
    }
}

/// The report of a 3-D route (`z.alts` one per position), at one instant or flown.
pub fn check_3d(
    field: &Field,
    positions: &[DVec2],
    z: Heights,
    o: &CheckOptions,
    when: When,
) -> RouteReport {
    let mut report = check_cut(field, positions, o, when, None, Some(z));
    report.cost = cost_of(report.length, report.risk, o.lambda);
    report.compliant = report.max_value < o.limit;
    report
}

/// Flown at `timing`, or along 3-D heights `z`: each segment in a field of the units near it,
/// cut where one of them switches while the drone is on it and where its height crosses a
/// unit's limit, each stretch in the units active at its middle instant and height; a unit
/// that the height meets at one point only (a band touched) counts at that point.
fn check_cut(
    field: &Field,
    positions: &[DVec2],
    o: &CheckOptions,
    when: When,
    alt: Option<crate::altitude::Height>,
    z: Option<Heights>,
) -> RouteReport {
    let mut report = RouteReport::default();
    let mut scratch = Scratch::default();
    let mut near: Vec<u32> = Vec::new();
    let mut units: Vec<u64> = Vec::new();
    let mut cuts: Vec<f64> = Vec::new();
    let mut keys: Vec<u64> = Vec::new();
    let mut points: Vec<(f64, usize)> = Vec::new();
    let mut spans: Vec<(f64, f64, usize)> = Vec::new();
    let (mut t, speed, fixed) = match when {
        When::Flown(timing) => (timing.departure, timing.speed, None),
        When::Fixed(t) => (0.0, f64::INFINITY, t),
    };
    let timed = matches!(when, When::Flown(_)) && field.is_time_dependent();
    for (segment, w) in positions.windows(2).enumerate() {
        let len = super::segment::seg_length(field, w[0], w[1]);
        let secs = match (z, when) {
            (Some(z), When::Flown(_)) => z.seconds(segment, len, speed),
            _ => len / speed,
        };
        let (t0, t1) = (t, t + secs);
        t = t1;
        // The units whose parts can reach the segment, each once.
        field.near_segment(w[0], w[1], &mut near);
        units.clear();
        units.extend(
            near.iter()
                .filter_map(|&i| Some(u64::from(field.parts().get(i as usize)?.unit))),
        );
        crate::math::sort_u64(&mut units);
        units.dedup();
        cuts.clear();
        // The earliest MAX_CUTS switches, kept bounded while gathered.
        let mut truncated = false;
        if timed {
            for &u in &units {
                if let Some(info) = field.units().get(u as usize) {
                    cuts.extend(
                        info.changes_between(t0, t1, MAX_CUTS)
                            .into_iter()
                            .filter(|&c| c > t0 && c < t1)
                            .map(|c| (c - t0) / (t1 - t0)),
                    );
                }
                if cuts.len() > 2 * MAX_CUTS {
                    bound_cuts(&mut cuts, &mut keys, &mut truncated);
                }
            }
            bound_cuts(&mut cuts, &mut keys, &mut truncated);
        }
        // Past the last switch kept, other switches may follow.
        let unsure = if truncated {
            cuts.last().copied().unwrap_or(0.0)
        } else {
            2.0
        };
        points.clear();
        if let Some(z) = z {
            let (za, zb) = z.ends(segment);
            for &u in &units {
                let span = field.units().get(u as usize).and_then(|i| i.altitude);
                if let Some((fa, fb)) = span.and_then(|b| b.span(za, zb, z.ground)) {
                    cuts.extend([fa, fb].into_iter().filter(|&f| f > 0.0 && f < 1.0));
                    if fa == fb {
                        points.push((fa, u as usize));
                    }
                }
            }
            crate::math::sort_f64_with(&mut cuts, &mut keys);
            cuts.dedup();
        }
        // The vertices themselves at the ends (w0 + (w1 − w0) need not round to w1).
        let lerp = |f: f64| match f {
            0.0 => w[0],
            1.0 => w[1],
            f => w[0] + (w[1] - w[0]) * f,
        };
        let time_at = |f: f64| {
            if timed {
                Some(t0 + f * (t1 - t0))
            } else {
                fixed
            }
        };
        let height_at = |f: f64| z.map(|z| z.at(segment, f)).or(alt);
        // The stretches between cuts, then the points of bands met there only (`only`: that
        // unit counts at the point), all measured alike.
        let mut fa = 0.0;
        spans.clear();
        for &fb in cuts.iter().chain(&[1.0]) {
            spans.push((fa, fb, usize::MAX));
            fa = fb;
        }
        spans.extend(points.iter().map(|&(f, u)| (f, f, u)));
        for &(fa, fb, only) in &spans {
            let mid = 0.5 * (fa + fb);
            let (tm, h) = (time_at(mid), height_at(mid));
            // Past the last cut kept, every unit active at some instant of that stretch counts
            // (conservative, never optimistic).
            let (ta, tb) = (t0 + fa * (t1 - t0), t0 + fb * (t1 - t0));
            let last = fa >= unsure;
            let only = field.units().get(only);
            let (snap, origin) = field.local(&near, |u| {
                u.active(tm, h)
                    || only.is_some_and(|o| std::ptr::eq(o, u) && u.active(tm, None))
                    || (last
                        && u.active(None, h)
                        && (u.active(Some(ta), h) || !u.changes_between(ta, tb, 1).is_empty()))
            });
            add_stretch(
                &mut report,
                field,
                &snap,
                &origin,
                (segment, len),
                (lerp(fa), lerp(fb), fa),
                o,
                &mut scratch,
            );
        }
    }
    report
}
