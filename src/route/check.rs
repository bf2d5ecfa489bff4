//! `Field::check_route`: a polyline against the field — length, integrals, exact maximum and
//! violations (DESIGN §5).

use super::error::RouteError;
use super::segment::{analyse_segment, Limit, Scratch, SegReport};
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
            "limit must be in (0, 1], found {limit}"
        )));
    }
    if !(lambda >= 0.0 && lambda.is_finite()) {
        return Err(RouteError::BadOption(format!(
            "lambda must be a finite number ≥ 0, found {lambda}"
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
                self.rel_tol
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
    let lim = Limit::new(o.limit);
    let mut scratch = Scratch::for_polyline();
    let mut report = RouteReport::default();
    for (segment, w) in positions.windows(2).enumerate() {
        let s: SegReport = analyse_segment(field, w[0], w[1], lim, o.rel_tol, &mut scratch);
        report.length += s.length;
        report.energy += s.energy;
        report.risk += s.risk;
        report.max_value = report.max_value.max(s.max_value);
        for v in s.violations {
            let collection = field
                .units
                .get(v.unit as usize)
                .and_then(|u| u.collection.clone());
            report.violations.push(Violation {
                segment,
                unit: v.unit as usize,
                collection,
                enter: v.lo * s.length,
                exit: v.hi * s.length,
                peak: v.peak,
            });
        }
    }
    report.cost = cost_of(report.length, report.risk, o.lambda);
    report.compliant = report.max_value < o.limit;
    report
}
