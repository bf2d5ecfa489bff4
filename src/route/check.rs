//! `Field::check_route`: a polyline against the field — length, integrals, exact maximum and
//! violations (DESIGN §5).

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

/// Time-aware checks cut a route at no more than this many instants where units switch.
const MAX_CUTS: usize = 4096;

/// The report of `positions` at one instant, or flown from a departure at a ground speed: each
/// stretch is measured in the field of the instant the drone flies it (the route is cut where
/// any unit's window opens or closes), at operating altitude `alt`. Unit indices are the
/// field's.
pub fn check_timed(
    field: &Field,
    positions: &[DVec2],
    o: &CheckOptions,
    when: When,
    alt: Option<f64>,
) -> RouteReport {
    let lim = Limit::new(o.limit);
    let lens: Vec<f64> = positions
        .windows(2)
        .map(|w| super::segment::seg_length(field, w[0], w[1]))
        .collect();
    let total: f64 = lens.iter().sum();
    let (timing, cuts) = match when {
        When::Flown(timing) => {
            let t_end = timing.departure + total / timing.speed;
            let cuts: Vec<f64> = field
                .changes_between(timing.departure, t_end, MAX_CUTS)
                .into_iter()
                .filter(|&c| c > timing.departure && c < t_end)
                .collect();
            (timing, cuts)
        }
        // One instant for the whole route: no cuts, and an infinite speed keeps every
        // position at that instant.
        When::Fixed(t) => (
            Timing {
                departure: t.unwrap_or(f64::NAN),
                speed: f64::INFINITY,
            },
            Vec::new(),
        ),
    };
    let instant = |mid: f64| match when {
        When::Fixed(t) => t,
        When::Flown(_) => Some(mid),
    };
    // One field (and scratch) per stretch of time between cuts, made when first needed.
    // With the field's index of each of its units.
    type Snapshot = (Option<Field>, Vec<u32>, Scratch);
    let mut fields: Vec<Option<Snapshot>> = (0..=cuts.len()).map(|_| None).collect();
    let mut report = RouteReport::default();
    let mut t = timing.departure;
    let mut at: Vec<f64> = Vec::with_capacity(8);
    for (segment, (w, &len)) in positions.windows(2).zip(&lens).enumerate() {
        let (t0, t1) = (t, t + len / timing.speed);
        t = t1;
        at.clear();
        at.push(0.0);
        if t1 > t0 {
            at.extend(
                cuts.iter()
                    .filter(|&&c| c > t0 && c < t1)
                    .map(|&c| (c - t0) / (t1 - t0)),
            );
        }
        at.push(1.0);
        for f in at.windows(2) {
            let (fa, fb) = (f[0], f[1]);
            // The vertices themselves at the ends (w0 + (w1 − w0) need not round to w1).
            let lerp = |f: f64| match f {
                0.0 => w[0],
                1.0 => w[1],
                f => w[0] + (w[1] - w[0]) * f,
            };
            let (pa, pb) = (lerp(fa), lerp(fb));
            let mid = t0 + 0.5 * (fa + fb) * (t1 - t0);
            let k = cuts.partition_point(|&c| c <= mid);
            let Some(slot) = fields.get_mut(k) else {
                continue;
            };
            let (snap, origin, scratch) = slot.get_or_insert_with(|| match (instant(mid), alt) {
                // Every unit counts: the field itself, not a copy.
                (None, None) => (None, Vec::new(), Scratch::for_polyline()),
                (t, a) => {
                    let (f, origin) = field.at_with_origin(t, a);
                    (Some(f), origin, Scratch::for_polyline())
                }
            });
            let snap = snap.as_ref().unwrap_or(field);
            let s = analyse_segment(snap, pa, pb, lim, o.rel_tol, scratch);
            report.length += s.length;
            report.energy += s.energy;
            report.risk += s.risk;
            report.max_value = report.max_value.max(s.max_value);
            for v in s.violations {
                let info = snap.units().get(v.unit as usize);
                let unit = origin
                    .get(v.unit as usize)
                    .map_or(v.unit as usize, |&u| u as usize);
                report.violations.push(Violation {
                    segment,
                    unit,
                    collection: info.and_then(|u| u.collection.clone()),
                    enter: fa * len + v.lo * s.length,
                    exit: fa * len + v.hi * s.length,
                    peak: v.peak,
                });
            }
        }
    }
    report.cost = cost_of(report.length, report.risk, o.lambda);
    report.compliant = report.max_value < o.limit;
    report
}
