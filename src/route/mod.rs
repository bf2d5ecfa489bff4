//! Routes through the field: exact compliance checks and low-cost planning (format §5).
//!
//! - [`Field::check_route`] measures a polyline: its length, `energy = ∫Ω ds`,
//!   `risk = ∫T(Ω) ds` with `T(Ω) = Ω/(1 − Ω)`, `cost = ∫(1 + λT) ds`, the maximum of Ω and
//!   every stretch where Ω reaches the limit. The maximum and the violations are exact
//!   (closed form per segment and unit type, see `profile.rs`), not sampled; the integrals are
//!   adaptive Gauss–Kronrod to a relative tolerance (`quad.rs`).
//! - [`Field::plan_route`] finds a low-cost compliant route between two positions: a grid
//!   A* search, then shortening and a continuous refinement, then the exact check.
//!
//! ```
//! use rgeofield::{load_str, LoadOptions, DVec2};
//! use rgeofield::route::CheckOptions;
//!
//! let field = load_str(r#"{"type": "LineString", "coordinates": [[0, -5], [0, 5]],
//!                          "repulsion": [[1, 0], [0, 1]]}"#, &LoadOptions::planar()).unwrap();
//! // Crossing the restricted line between any two sample points is still a violation.
//! let r = field.check_route(&[DVec2::new(-10.0, 0.0), DVec2::new(10.0, 0.3)],
//!                           &CheckOptions::default()).unwrap();
//! assert!(!r.compliant && r.max_value == 1.0 && r.risk.is_infinite());
//! assert!((r.violations[0].enter - 10f64.hypot(0.15)).abs() < 1e-9); // crossing at x = 0
//! ```

mod along;
mod astar;
mod check;
mod conflicts;
mod envelope;
mod epochs;
mod error;
mod filed;
mod flight;
mod gather;
mod geojson;
mod grid;
mod layers;
mod minimize;
mod options;
mod plan;
mod profile;
mod quad;
mod refine;
mod segment;
mod sipp;
mod timed;

pub use along::{profile_samples, RouteProfile, PROFILE_SAMPLES};
pub use astar::{astar, astar_within, successors, Ends, Move, Moves, SearchStats, Stopped};
pub use check::{Heights, Timing, When};
pub use conflicts::{Conflict, ConflictInput, CONFLICT_OPTIONS};
pub use error::{NoRoute, RouteError};
pub use filed::{FileInput, FileRequest, FlightError, FILE_OPTIONS};
pub use flight::{Hover, SpaceTime, Wait};
pub use geojson::{
    json_text, plan_feature, plan_feature_3d, read_hovers, read_position, read_position_3d,
    read_route, read_route_3d, LineGeometry, PlanFeature, PlanProperties,
};
pub use grid::{PlanGrid, PLAN_SIGMA_CUT};
pub use layers::{ClimbInput, LayerInput, LayeredPlan, Layers};
pub use options::{
    CheckInput, CheckRequest, PlanInput, PlanRequest, WaitInput, CHECK_OPTIONS, PLAN_OPTIONS,
};
pub use plan::search;

use crate::field::Field;
use glam::DVec2;

/// Options of [`Field::check_route`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CheckOptions {
    /// Ω at or above this is a violation; in (0, 1], default 1.
    pub limit: f64,
    /// Weight λ ≥ 0 of the risk in `cost = length + λ·risk`; default 1.
    pub lambda: f64,
    /// Relative tolerance of the integrals, default 1e-6.
    pub rel_tol: f64,
}

impl Default for CheckOptions {
    fn default() -> Self {
        CheckOptions {
            limit: 1.0,
            lambda: 1.0,
            rel_tol: 1e-6,
        }
    }
}

/// A stretch of one segment where one unit's value reaches the limit.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Violation {
    /// Segment index (segment `i` runs from position `i` to `i + 1`).
    pub segment: usize,
    /// Unit index (into `Field::units`); for [`crate::Combine::Union`], the unit with the
    /// largest value at the peak.
    pub unit: usize,
    /// The unit's LAR-backend collection, if any.
    pub collection: Option<String>,
    /// Distance along the segment where Ω first reaches the limit, and where it drops below it
    /// again (metres or plane units).
    pub enter: f64,
    pub exit: f64,
    /// The largest value in the stretch.
    pub peak: f64,
}

/// What [`Field::check_route`] measured (serialises with camelCase names, as JavaScript gets it:
/// [`RouteReport::serialize_members`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RouteReport {
    /// Metres (`lonlat`; each segment measured in the east–north frame at its midpoint) or
    /// plane units.
    pub length: f64,
    /// `∫Ω ds`.
    pub energy: f64,
    /// `∫T(Ω) ds`, `T = Ω/(1 − Ω)`; +∞ when the route reaches Ω = 1.
    pub risk: f64,
    /// `∫(1 + λT) ds = length + λ·risk`.
    pub cost: f64,
    /// Largest Ω along the route (exact).
    pub max_value: f64,
    /// `max_value < limit`.
    pub compliant: bool,
    pub violations: Vec<Violation>,
}

impl RouteReport {
    /// How many members [`RouteReport::serialize_members`] writes.
    pub const MEMBERS: usize = 7;

    /// The members as the report serialises them, into a struct being written: the report's
    /// own, and a plan's `properties`, which hold them beside members of their own (one copy
    /// of the writer for both; serde's `flatten` would write the plan's through a map, a
    /// second serializer in the wasm).
    pub fn serialize_members<S: serde::ser::SerializeStruct>(
        &self,
        s: &mut S,
    ) -> Result<(), S::Error> {
        s.serialize_field("length", &self.length)?;
        s.serialize_field("energy", &self.energy)?;
        s.serialize_field("risk", &self.risk)?;
        s.serialize_field("cost", &self.cost)?;
        s.serialize_field("maxValue", &self.max_value)?;
        s.serialize_field("compliant", &self.compliant)?;
        s.serialize_field("violations", &self.violations)
    }
}

impl serde::Serialize for RouteReport {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut out = s.serialize_struct("RouteReport", RouteReport::MEMBERS)?;
        self.serialize_members(&mut out)?;
        out.end()
    }
}

/// Options of [`Field::plan_route`].
pub struct PlanOptions<'a> {
    /// Ω must stay below this; in (0, 1], default 1.
    pub limit: f64,
    /// λ ≥ 0 of `cost = ∫(1 + λT(Ω)) ds`, default 1.
    pub lambda: f64,
    /// Cell size in metres (`lonlat`) or plane units; default: about 256 cells along the
    /// longer side of the search box.
    pub resolution: Option<f64>,
    /// Search box = start–goal box grown by this on every side; default 25 % of the start–goal
    /// distance, at least 4 cells.
    pub margin: Option<f64>,
    /// Largest grid accepted (default 4·10⁶ cells); a larger one is an error.
    pub max_cells: usize,
    /// Called now and then with the fraction done; returning `false` cancels the plan.
    pub progress: Option<&'a mut dyn FnMut(f64) -> bool>,
    /// Grid neighbourhood (default 16; 8 for comparisons).
    pub moves: Moves,
    /// Shorten and refine the grid path (default true; false gives the raw grid path).
    pub refine: bool,
}

impl Default for PlanOptions<'_> {
    fn default() -> Self {
        PlanOptions {
            limit: 1.0,
            lambda: 1.0,
            resolution: None,
            margin: None,
            max_cells: 4_000_000,
            progress: None,
            moves: Moves::Sixteen,
            refine: true,
        }
    }
}

impl PlanOptions<'_> {
    /// `limit ∈ (0, 1]` and `λ ≥ 0`.
    pub(crate) fn validate(&self) -> Result<(), RouteError> {
        check::validate_limit_lambda(self.limit, self.lambda)
    }
}

impl std::fmt::Debug for PlanOptions<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PlanOptions")
            .field("limit", &self.limit)
            .field("lambda", &self.lambda)
            .field("resolution", &self.resolution)
            .field("margin", &self.margin)
            .field("max_cells", &self.max_cells)
            .field("moves", &self.moves)
            .field("refine", &self.refine)
            .finish_non_exhaustive()
    }
}

/// A planned route and the exact check of it.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Waypoints in input coordinates, from the start to the goal.
    pub positions: Vec<DVec2>,
    /// `check_route` of `positions` with the plan's limit and λ.
    pub report: RouteReport,
    /// Grid cells searched over, and their size.
    pub cells: usize,
    pub resolution: f64,
    /// Cells A* expanded, and the grid cost of the raw grid path.
    pub expanded: usize,
    pub grid_cost: f64,
    /// Exact segment evaluations of the shortening and refinement (space-time plans: flights
    /// checked).
    pub evaluations: usize,
    /// Hovers of a space-time plan (format §5.5), none otherwise.
    pub waits: Vec<Hover>,
}

impl Field {
    /// Plans a compliant low-cost route from `from` to `to` (input coordinates): minimises
    /// `∫(1 + λT(Ω)) ds` subject to `Ω < limit`. No route is `Err(RouteError::NoRoute(_))`
    /// with the reason; a cancelled plan is `Err(RouteError::Cancelled)`.
    pub fn plan_route(
        &self,
        from: DVec2,
        to: DVec2,
        opts: &mut PlanOptions,
    ) -> Result<Plan, RouteError> {
        plan::plan(self, from, to, opts)
    }

    /// The grid `plan_route` would search (for comparisons with other searches).
    pub fn plan_grid(
        &self,
        from: DVec2,
        to: DVec2,
        opts: &PlanOptions,
    ) -> Result<PlanGrid, RouteError> {
        check::validate_positions(self.mode(), &[from, to])?;
        opts.validate()?;
        let (frame, lo, nx, ny, h) = plan::layout(self, from, to, opts)?;
        let q_lim = segment::Limit::new(opts.limit).q_lim;
        Ok(PlanGrid::build(
            self,
            frame,
            lo,
            (nx, ny, h),
            q_lim,
            opts.lambda,
        ))
    }

    /// Checks the polyline `positions` (input coordinates; positions on a segment are linear
    /// in them). Errors for fewer than two positions, non-finite numbers, positions outside
    /// the lon/lat range (`lonlat` mode) and invalid options.
    pub fn check_route(
        &self,
        positions: &[DVec2],
        opts: &CheckOptions,
    ) -> Result<RouteReport, RouteError> {
        if positions.len() < 2 {
            return Err(RouteError::TooFewPositions(positions.len()));
        }
        check::validate_positions(self.mode(), positions)?;
        opts.validate()?;
        Ok(check::check(self, positions, opts))
    }

    /// [`Field::check_route`] at one instant, or for a drone leaving at a departure time at a
    /// ground speed (each stretch measured in the field of the time it is flown), at altitude
    /// `alt` (metres above ground; `None`: every unit counts).
    pub fn check_route_timed(
        &self,
        positions: &[DVec2],
        opts: &CheckOptions,
        when: When,
        alt: Option<crate::altitude::Height>,
    ) -> Result<RouteReport, RouteError> {
        if positions.len() < 2 {
            return Err(RouteError::TooFewPositions(positions.len()));
        }
        check::validate_positions(self.mode(), positions)?;
        opts.validate()?;
        validate_when(when, alt)?;
        if let When::Flown(t) = when {
            let total: f64 = positions
                .windows(2)
                .map(|w| segment::seg_length(self, w[0], w[1]))
                .sum();
            flight_ends(t, total)?;
        }
        Ok(check::check_timed(self, positions, opts, when, alt))
    }
}

impl Field {
    /// [`Field::check_route_timed`] of a 3-D route: `z.alts` holds each position's metres
    /// above ground, linear along each segment; a unit counts on the part of a segment whose
    /// height is in its band (the segment is cut exactly where the height crosses a limit).
    /// Flown, a segment takes the longer of its ground length at the speed and its height
    /// change at `z.rate`.
    pub fn check_route_3d(
        &self,
        positions: &[DVec2],
        z: Heights,
        opts: &CheckOptions,
        when: When,
    ) -> Result<RouteReport, RouteError> {
        if positions.len() < 2 {
            return Err(RouteError::TooFewPositions(positions.len()));
        }
        check::validate_positions(self.mode(), positions)?;
        opts.validate()?;
        let h = z.ground.map(|g| crate::altitude::Height {
            above_ground: 0.0,
            ground: Some(g),
        });
        validate_when(when, h)?;
        layers::validate_heights(positions.len(), z)?;
        if let When::Flown(t) = when {
            let secs: f64 = positions
                .windows(2)
                .enumerate()
                .map(|(i, w)| z.seconds(i, segment::seg_length(self, w[0], w[1]), t.speed))
                .sum();
            flight_ends(t, secs * t.speed)?;
        }
        Ok(check::check_3d(self, positions, z, opts, when))
    }
}

/// A flight of `length` at `t` arrives at a finite time.
fn flight_ends(t: Timing, length: f64) -> Result<(), RouteError> {
    if (t.departure + length / t.speed).is_finite() {
        Ok(())
    } else {
        Err(RouteError::BadOption(format!(
            "a flight of {} at speed {} would not arrive at a representable time; give a larger speed",
            crate::math::num(length),
            crate::math::num(t.speed)
        )))
    }
}

/// A flight's speed is finite and > 0, its departure finite; an altitude finite.
pub(crate) fn validate_when(
    when: When,
    alt: Option<crate::altitude::Height>,
) -> Result<(), RouteError> {
    if let When::Flown(timing) = when {
        if !(timing.speed > 0.0 && timing.speed.is_finite()) {
            return Err(RouteError::not_a(
                "speed",
                "a finite number > 0",
                timing.speed,
            ));
        }
        if !timing.departure.is_finite() {
            return Err(RouteError::BadOption(
                "departure must be a finite time".to_string(),
            ));
        }
    }
    if let Some(a) = alt.map(|h| h.above_ground).filter(|a| !a.is_finite()) {
        return Err(RouteError::not_a(
            "altitude",
            "a finite number of metres",
            a,
        ));
    }
    if let Some(g) = alt.and_then(|h| h.ground).filter(|g| !g.is_finite()) {
        return Err(RouteError::not_a(
            "ground",
            "a finite number of metres above mean sea level",
            g,
        ));
    }
    Ok(())
}
