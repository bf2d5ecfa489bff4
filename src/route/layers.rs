//! Altitude layers (format §5.5, `layers` and `climb`): a plan across bands of height, each
//! band's grid from the units whose altitude band meets it, searched as one stack of grids
//! with climbs between bands at a cell; and the checks of 3-D routes' heights.

use super::astar::{search_stack, Ends, Stack};
use super::check::{validate_limit_lambda, validate_positions, Heights, When};
use super::error::{NoRoute, RouteError};
use super::grid::PlanGrid;
use super::plan::{connections, corners, layout, smooth};
use super::refine::Coster;
use super::segment::Limit;
use super::{CheckOptions, Plan, PlanOptions};
use crate::field::Field;
use crate::math::num;
use crate::options::{required, two_numbers};
use glam::DVec2;

/// Blocked rows between two bands of the stack: no move of the search reaches across.
const GAP: usize = 2;

/// One band of `layers`: metres above ground.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LayerInput {
    pub lower: f64,
    pub upper: f64,
}

impl<'de> serde::Deserialize<'de> for LayerInput {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let [lower, upper] = two_numbers(d, "LayerInput", &["lower", "upper"])?;
        Ok(LayerInput {
            lower: required(lower, "lower")?,
            upper: required(upper, "upper")?,
        })
    }
}

/// `climb`: metres per second climbed or descended (none: height changes take no time) and
/// the cost of a metre climbed or descended (default 1, as a metre flown).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ClimbInput {
    pub rate: Option<f64>,
    pub cost: Option<f64>,
}

impl<'de> serde::Deserialize<'de> for ClimbInput {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let [rate, cost] = two_numbers(d, "ClimbInput", &["rate", "cost"])?;
        Ok(ClimbInput { rate, cost })
    }
}

/// The bands of a plan (ordered upwards, none overlapping) and its climb, checked.
#[derive(Clone, Debug, PartialEq)]
pub struct Layers {
    pub bands: Vec<(f64, f64)>,
    /// Metres per second (∞: no time).
    pub rate: f64,
    /// Cost per metre climbed or descended.
    pub cost: f64,
}

impl ClimbInput {
    /// The rate, checked (∞ when none).
    pub fn rate(&self) -> Result<f64, RouteError> {
        match self.rate {
            Some(r) if !(r > 0.0 && r.is_finite()) => Err(RouteError::not_a(
                "climb.rate",
                "a finite number of metres per second > 0",
                r,
            )),
            r => Ok(r.unwrap_or(f64::INFINITY)),
        }
    }
}

/// `layers` and `climb` of `planRoute`, checked: `None` without layers (and without climb).
pub fn layers_of(
    layers: &Option<Vec<LayerInput>>,
    climb: &Option<ClimbInput>,
) -> Result<Option<Layers>, RouteError> {
    let bad = |m: String| Err(RouteError::BadOption(m));
    let Some(list) = layers else {
        return match climb {
            Some(_) => bad("climb needs layers (the bands to climb between)".into()),
            None => Ok(None),
        };
    };
    if list.is_empty() {
        return bad("layers must hold at least one band { lower, upper }".into());
    }
    let mut bands = Vec::with_capacity(list.len());
    for (i, l) in list.iter().enumerate() {
        if !(l.lower.is_finite() && l.upper.is_finite() && l.lower < l.upper) {
            let what = "lower and upper must be finite metres with lower below upper";
            return Err(bad_band(i, what, l.lower, l.upper));
        }
        if let Some(&(_, below)) = bands.last() {
            if l.lower < below {
                let what = "lower must not be below the upper of the band before it (bands go upwards without overlapping)";
                return Err(bad_band(i, what, l.lower, below));
            }
        }
        bands.push((l.lower, l.upper));
    }
    let c = climb.unwrap_or_default();
    let cost = c.cost.unwrap_or(1.0);
    if !(cost >= 0.0 && cost.is_finite()) {
        return Err(RouteError::not_a("climb.cost", "a finite number ≥ 0", cost));
    }
    Ok(Some(Layers {
        bands,
        rate: c.rate()?,
        cost,
    }))
}

/// Band `i` of `layers` is not what it must be (`what`): the two numbers compared.
#[cold]
#[inline(never)]
fn bad_band(i: usize, what: &str, a: f64, b: f64) -> RouteError {
    RouteError::BadOption(format!(
        "layers[{i}]: {what}, found {} and {}",
        num(a),
        num(b)
    ))
}

/// A 3-D route's heights: one per position, each finite; the rate > 0.
pub(crate) fn validate_heights(n: usize, z: Heights) -> Result<(), RouteError> {
    if z.alts.len() != n {
        return Err(RouteError::NotARoute(format!(
            "{} altitudes for {n} positions",
            z.alts.len()
        )));
    }
    if let Some(index) = z.alts.iter().position(|a| !a.is_finite()) {
        return Err(RouteError::NotFinite { index });
    }
    if z.rate.is_nan() || z.rate <= 0.0 {
        return Err(RouteError::not_a("climb.rate", "> 0", z.rate));
    }
    Ok(())
}

/// A plan across layers: the plan (its report the 3-D check), each position's height and the
/// metres climbed and descended in all.
#[derive(Clone, Debug, PartialEq)]
pub struct LayeredPlan {
    pub plan: Plan,
    pub altitudes: Vec<f64>,
    pub climbed: f64,
}

/// Where a plan across layers flies: its bands, the ends' heights (`None`: the lowest band's
/// middle), when (the bands' units are those active at a fixed instant; for a flight, at
/// every instant) and the ground's height.
pub(crate) struct Across<'a> {
    pub layers: &'a Layers,
    pub ends: (Option<f64>, Option<f64>),
    pub when: When,
    pub ground: Option<f64>,
}

impl Field {
    /// Plans from `from` to `to` across `layers` (format §5.5): `ends` are the start's and the
    /// goal's heights (`None`: the lowest band's middle). Each band's grid holds the units
    /// whose band meets it (at `when`'s instant; for a flight, at every instant); the search
    /// runs over (cell, band) with climbs at a cell free in both bands and in the units met on
    /// the way, at `layers.cost` per metre. The plan flies at each band's middle height and
    /// climbs vertically; its report is the 3-D check (flown: climbs at `layers.rate`).
    pub fn plan_layers(
        &self,
        (from, to): (DVec2, DVec2),
        ends: (Option<f64>, Option<f64>),
        o: &mut PlanOptions,
        layers: &Layers,
        when: When,
        ground: Option<f64>,
    ) -> Result<LayeredPlan, RouteError> {
        let across = Across {
            layers,
            ends,
            when,
            ground,
        };
        plan_bands(self, from, to, o, Some(&across))
    }
}

/// A plan in `field` (`across`: `None`) or across layers: the grids of the bands (one: the
/// field's own) searched as one stack, each run of the path in one band shortened and refined
/// in that band's field, the whole checked exactly (inputs validated here).
pub(crate) fn plan_bands(
    field: &Field,
    from: DVec2,
    to: DVec2,
    o: &mut PlanOptions,
    across: Option<&Across>,
) -> Result<LayeredPlan, RouteError> {
    validate_positions(field.mode(), &[from, to])?;
    validate_limit_lambda(o.limit, o.lambda)?;
    let bands = across.map_or(&[][..], |a| &a.layers.bands[..]);
    let mid = |k: usize| bands.get(k).map_or(0.0, |b| 0.5 * (b.0 + b.1));
    let ends = across.map_or((None, None), |a| a.ends);
    let band_of = |z: Option<f64>, what: &str| match z {
        None => Ok(0),
        Some(z) => bands
            .iter()
            .position(|b| b.0 <= z && z <= b.1)
            .ok_or_else(|| {
                RouteError::BadOption(format!(
                    "the {what}'s altitude {} is in none of the layers",
                    num(z)
                ))
            }),
    };
    // The units active at the instant whose band meets heights [a, b].
    let field_of = |a: f64, b: f64| {
        let (t, ground) = across.map_or((None, None), |x| match x.when {
            When::Fixed(t) => (t, x.ground),
            When::Flown(_) => (None, x.ground),
        });
        let keep: Vec<bool> = field
            .units()
            .iter()
            .map(|u| u.active(t, None) && u.altitude.is_none_or(|x| x.span(a, b, ground).is_some()))
            .collect();
        field.filtered(&keep).0
    };
    let owned: Vec<Field> = bands.iter().map(|b| field_of(b.0, b.1)).collect();
    let fields: Vec<&Field> = match across {
        Some(_) => owned.iter().collect(),
        None => vec![field],
    };
    let (kf, kt) = (band_of(ends.0, "start")?, band_of(ends.1, "goal")?);
    for (k, p, start) in [(kf, from, true), (kt, to, false)] {
        if let Some(f) = fields.get(k) {
            super::plan::free_end(f, p, o.limit, start)?;
        }
    }
    let (frame, lo, nx, ny, h) = layout(field, from, to, o)?;
    let lim = Limit::new(o.limit);
    let grid_of = |f: &Field| PlanGrid::build(f, frame, lo, (nx, ny, h), lim.q_lim, o.lambda);
    let (rows, count) = (ny + GAP, bands.len().max(1));
    let cells = (count * rows * nx) as f64;
    if count > 1 && cells > o.max_cells as f64 {
        return Err(RouteError::TooManyCells {
            cells,
            max: o.max_cells,
        });
    }
    let grids: Vec<PlanGrid> = fields.iter().map(|f| grid_of(f)).collect();
    let mut stack = Stack {
        rows,
        climbs: Vec::new(),
    };
    for (k, pair) in grids.windows(2).enumerate() {
        let way = grid_of(&field_of(mid(k), mid(k + 1)));
        let open = (0..nx * ny)
            .map(|c| {
                [&way, &pair[0], &pair[1]]
                    .iter()
                    .all(|g| !g.blocked.get(c).copied().unwrap_or(true))
            })
            .collect();
        let cost = across.map_or(0.0, |a| a.layers.cost);
        stack.climbs.push((open, cost * (mid(k + 1) - mid(k))));
    }
    let stacked = (count > 1).then(|| PlanGrid::stack(&grids, GAP));
    let band = if count > 1 { rows * nx } else { nx * ny };
    let (from_l, to_l) = (frame.to_local(from), frame.to_local(to));
    let mut costers: Vec<Coster> = fields
        .iter()
        .map(|f| Coster::new(f, frame, lim, o.lambda))
        .collect();
    let mut end_cells = |k: usize, p: DVec2, start: bool| {
        let (Some(g), Some(c)) = (grids.get(k), costers.get_mut(k)) else {
            return Vec::new();
        };
        let mut v = connections(c, g, frame.to_local(p), start);
        v.iter_mut().for_each(|e| e.0 += k * band);
        v
    };
    let starts = end_cells(kf, from, true);
    let mut goals = end_cells(kt, to, false);
    crate::math::sort_by_index(&mut goals);
    let enclosed = || {
        RouteError::NoRoute(NoRoute::Enclosed {
            cells: count * nx * ny,
            resolution: h,
        })
    };
    if starts.is_empty() || goals.is_empty() {
        return Err(enclosed());
    }
    let goal_at = (to_l - lo) / h - 0.5;
    let search_ends = Ends {
        starts,
        goals,
        goal_at: (goal_at.x, goal_at.y),
    };
    let mut keep_going = |f: f64| o.progress.as_mut().is_none_or(|p| p(f));
    let moves = o.moves.list();
    let found = match (&stacked, grids.first()) {
        (Some(all), _) => search_stack(
            all,
            &moves,
            &search_ends,
            None,
            Some(&stack),
            &mut keep_going,
        ),
        (None, Some(g)) => super::plan::search(g, &moves, &search_ends, &mut keep_going),
        (None, None) => Ok(None),
    }
    .map_err(|_| RouteError::Cancelled)?;
    let Some((path, stats)) = found else {
        return Err(enclosed());
    };
    // Each run of cells in one band, shortened and refined there between its ends (the start,
    // the goal or the cell of a climb).
    let mut positions: Vec<DVec2> = Vec::new();
    let mut altitudes: Vec<f64> = Vec::new();
    let runs = path.chunk_by(|a, b| a / band == b / band);
    let last = runs.clone().count().saturating_sub(1);
    for (r, run) in runs.enumerate() {
        let k = run.first().map_or(0, |c| c / band);
        let local: Vec<usize> = run.iter().map(|c| c % band).collect();
        let (Some(g), Some(coster)) = (grids.get(k), costers.get_mut(k)) else {
            continue;
        };
        let centre = |c: Option<&usize>| {
            c.map_or(DVec2::ZERO, |&c| frame.to_local(g.centre(c % nx, c / nx)))
        };
        let a = if r == 0 {
            from_l
        } else {
            centre(local.first())
        };
        let b = if r == last {
            to_l
        } else {
            centre(local.last())
        };
        let mut pts = corners(g, &local, a, b);
        if o.refine {
            pts = smooth(coster, pts, h);
        }
        if across.is_some() {
            altitudes.extend(pts.iter().map(|_| mid(k)));
        }
        positions.extend(pts.iter().map(|&p| frame.to_input(p)));
    }
    if !keep_going(1.0) {
        return Err(RouteError::Cancelled);
    }
    let opts = CheckOptions {
        limit: o.limit,
        lambda: o.lambda,
        rel_tol: 1e-6,
    };
    let report = match across {
        None => super::check::check(field, &positions, &opts),
        Some(a) => {
            // A start or goal given at another height climbs to its band's middle there.
            if let Some(z) = ends.0.filter(|&z| z != mid(kf)) {
                positions.insert(0, from);
                altitudes.insert(0, z);
            }
            if let Some(z) = ends.1.filter(|&z| z != mid(kt)) {
                positions.push(to);
                altitudes.push(z);
            }
            let z = Heights {
                alts: &altitudes,
                ground: a.ground,
                rate: a.layers.rate,
            };
            field.check_route_3d(&positions, z, &opts, a.when)?
        }
    };
    if !report.compliant {
        // Only under the union rule, whose sum of units can reach the limit between centres.
        return Err(RouteError::NoRoute(NoRoute::NotCompliant {
            max_value: report.max_value,
            limit: o.limit,
        }));
    }
    let climbed = altitudes.windows(2).map(|w| (w[1] - w[0]).abs()).sum();
    let evaluations = costers.iter().map(|c| c.evaluations).sum();
    Ok(LayeredPlan {
        plan: Plan {
            positions,
            report,
            cells: count * nx * ny,
            resolution: h,
            expanded: stats.expanded,
            grid_cost: stats.cost,
            evaluations,
            waits: Vec::new(),
        },
        altitudes,
        climbed,
    })
}

impl super::CheckRequest {
    /// The heights of a route with `alts` (its positions' third members, `None`: a 2-D route):
    /// a 3-D route takes no `altitude`, nor a profile; `ground` alone needs a 3-D route.
    pub fn heights<'a>(&self, alts: Option<&'a [f64]>) -> Result<Option<Heights<'a>>, RouteError> {
        let bad = |m: &str| Err(RouteError::BadOption(m.into()));
        match alts {
            None if self.altitude.is_none() && self.ground.is_some() => {
                bad("ground needs altitude, or a route of [x, y, altitude] positions")
            }
            None => Ok(None),
            Some(_) if self.altitude.is_some() => {
                bad("a route of [x, y, altitude] positions carries its heights: give altitude only with [x, y] positions")
            }
            Some(_) if self.profile.is_some() => {
                bad("profile is for routes of [x, y] positions")
            }
            Some(alts) => Ok(Some(Heights {
                alts,
                ground: self.ground,
                rate: self.climb_rate,
            })),
        }
    }
}

impl Field {
    /// The plan `r` asks for: across `r.layers` when given (the ends' heights, when they have
    /// them, choose their bands), otherwise [`Field::plan_request`] (heights ignored, no
    /// altitudes in the result).
    pub fn plan_asked(
        &self,
        (from, fz): (DVec2, Option<f64>),
        (to, tz): (DVec2, Option<f64>),
        r: &mut super::PlanRequest,
    ) -> Result<LayeredPlan, RouteError> {
        match &r.layers {
            Some(layers) => {
                let layers = layers.clone();
                self.plan_layers(
                    (from, to),
                    (fz, tz),
                    &mut r.options,
                    &layers,
                    r.when,
                    r.ground,
                )
            }
            None => Ok(LayeredPlan {
                plan: self.plan_request(from, to, r)?,
                altitudes: Vec::new(),
                climbed: 0.0,
            }),
        }
    }
}
