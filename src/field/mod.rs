//! The potential field: validated units, their spatial index, values and gradients.
//!
//! A field is built from units already read (`Contents`); reading documents and temporary
//! features is the loader's (`rgeojson`), drawing them the renderer's.

mod build;
mod combine;
mod index;
mod live;
mod live_grid;
mod metric;
mod part;
pub mod shape;
mod snapshot;
mod time_zones;
mod touched;

pub(crate) use build::{cutoff_q, Contents};
pub use combine::Combine;
pub use index::{GridIndex, Index};
pub(crate) use live::{check_expiry, LiveUnits};
pub use live::{Flight, LiveReader, Touched, Track};
pub use metric::Metric;
pub use part::Part;
pub use touched::{touched_tiles, MAX_SWITCHED_BOXES, MAX_TOUCHED_TILES};

use crate::altitude::Height;
use crate::error::Issue;
use crate::geo::{Aabb, CoordMode};
use crate::math;
use glam::DVec2;
use std::ops::Range;

/// The cut-off of the near index: σ ≥ e⁻⁸ ≈ 3.4·10⁻⁴ (beyond every built-in ramp's cut-off).
pub(crate) const NEAR_Q: f64 = 8.0;

/// `∇σ = −σ∇q`, and zero where σ underflows (so that an overflowing ∇q cannot give NaN).
fn dsigma(q: f64, grad_q: DVec2) -> DVec2 {
    let s = math::exp(-q);
    if s > 0.0 && grad_q.is_finite() {
        -s * grad_q
    } else {
        DVec2::ZERO
    }
}

/// Each unit's part of smallest q among `found` (`(unit, q, ∇q)`, none NaN), in unit order; at
/// equal q the part found first. Ordered through [`math::sort_u64`], the crate's one sort of
/// integers, by unit and then position in `found`.
fn nearest_per_unit(found: &[(u32, f64, DVec2)]) -> Vec<(u32, f64, DVec2)> {
    let mut keys: Vec<u64> = found
        .iter()
        .enumerate()
        .map(|(k, e)| (u64::from(e.0) << 32) | k as u64)
        .collect();
    math::sort_u64(&mut keys);
    let mut nearest: Vec<(u32, f64, DVec2)> = Vec::with_capacity(keys.len());
    for &e in keys
        .iter()
        .filter_map(|&k| found.get((k & 0xffff_ffff) as usize))
    {
        match nearest.last_mut() {
            Some(last) if last.0 == e.0 => {
                if e.1 < last.1 {
                    *last = e;
                }
            }
            _ => nearest.push(e),
        }
    }
    nearest
}

/// What is known of one loaded unit (one feature, or one bare geometry).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct UnitInfo {
    /// JSON path of the feature in the input, e.g. `features[4]`.
    pub path: String,
    /// The geometry type, e.g. `"MultiEllipse"`.
    pub kind: String,
    /// The LAR-backend collection the feature came from, if any.
    pub collection: Option<String>,
    /// The feature's `id`, if any.
    pub id: Option<serde_json::Value>,
    /// The feature's `properties` (`null` when absent); shared by the snapshots of a field and
    /// by the vertex units of a track.
    pub properties: std::sync::Arc<serde_json::Value>,
    /// The geometry in RGeoJSON form as read (a standard-encoded one read back through its
    /// marker), with the repulsion a load option gave it written out; what `to_geojson`
    /// writes. `None` for temporary units.
    #[serde(skip)]
    pub geometry: Option<std::sync::Arc<serde_json::Value>>,
    /// When the unit is active (`properties.time`, or a zone's applicability); `None`: always.
    #[serde(skip)]
    pub time: Option<crate::time::Activity>,
    /// The operating-altitude band, each limit with its reference (`properties.altitude`:
    /// above ground; zone formats: AGL, AMSL or WGS 84, format §7.2, §9); `None`: every
    /// altitude.
    #[serde(skip)]
    pub altitude: Option<crate::altitude::Band>,
    /// A temporary unit's expiry (seconds since the epoch): inactive from then on.
    #[serde(skip)]
    pub expires: Option<f64>,
    /// The slot of a temporary unit removed since (reused by a later upsert).
    #[serde(skip)]
    pub removed: bool,
}

impl UnitInfo {
    /// The instants in `[t0, t1]` where the unit may switch on or off (its window, schedule and
    /// expiry), at most `max` of the window's.
    pub fn changes_between(&self, t0: f64, t1: f64, max: usize) -> Vec<f64> {
        if self.removed {
            return Vec::new();
        }
        let mut out = self
            .time
            .as_ref()
            .map(|w| w.changes_between(t0, t1, max))
            .unwrap_or_default();
        out.extend(self.expires.filter(|&e| t0 <= e && e <= t1));
        out
    }

    /// From when to when, from `t0` on, the unit may be active at height `alt`, given
    /// `switches`: what [`UnitInfo::changes_between`] lists from `t0` (at most `max`). Between
    /// its switches a unit's activity is constant, so it is inactive before the first (when
    /// inactive at `t0`) and after the last (when inactive then, and all are listed: fewer than
    /// `max`); `None` when it is never active from `t0` to past its switches.
    #[inline(never)]
    pub fn active_span(
        &self,
        t0: f64,
        switches: &[f64],
        max: usize,
        alt: Option<Height>,
    ) -> Option<(f64, f64)> {
        let (first, last) = switches
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &c| {
                (a.min(c), b.max(c))
            });
        let at_start = self.active(Some(t0), alt);
        if !at_start && switches.is_empty() {
            return None;
        }
        let open = switches.is_empty() || switches.len() >= max || self.active(Some(last), alt);
        Some((
            if at_start { t0 } else { first },
            if open { f64::INFINITY } else { last },
        ))
    }

    /// Whether the unit counts at time `t` (seconds since the epoch) and height `alt`; `None`
    /// for either: every time, every altitude.
    #[inline]
    pub fn active(&self, t: Option<f64>, alt: Option<Height>) -> bool {
        if self.removed || t.is_some_and(f64::is_nan) {
            return false;
        }
        let in_time = match (t, &self.time) {
            (Some(t), Some(w)) => w.contains(t),
            _ => true,
        } && !matches!((t, self.expires), (Some(t), Some(e)) if t >= e);
        let in_band = match (alt, self.altitude) {
            (Some(h), Some(band)) => band.contains(h),
            _ => true,
        };
        in_time && in_band
    }
}

/// Loaded, rejected and excluded counts of one collection (the unnamed collection is `None`):
/// its features (zones) received are `loaded + rejected + excluded`.
#[derive(Clone, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct CollectionCount {
    pub name: Option<String>,
    pub loaded: usize,
    /// Features rejected: one issue of severity `error` each.
    pub rejected: usize,
    /// Features read but not loaded as restricting units: zones left out by `zoneTypes` or
    /// `authorizations` (format §9.4), and features of collections the load option
    /// `collections` leaves out (those are not read).
    pub excluded: usize,
}

/// A zone read but not loaded as restricting units: its type is not in `zoneTypes`, or its
/// identifier is in `authorizations` (format §9.4).
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Excluded {
    /// JSON path of the zone, e.g. `features[3]` or `UASZoneList[0]`.
    pub path: String,
    /// The zone's identifier.
    pub identifier: String,
    /// Why it restricts nothing, e.g. `"type NO_RESTRICTION is not in zoneTypes"`.
    pub reason: String,
}

/// A potential field over validated units.
///
/// Guarantees: every part has finite coordinates and a symmetric positive-definite repulsion;
/// evaluation cannot fail and always returns a value in `[0, 1]`.
#[derive(Clone, Debug)]
pub struct Field {
    mode: CoordMode,
    combine: Combine,
    parts: Vec<Part>,
    units: Vec<UnitInfo>,
    /// `unit_parts[u]` is the range of `parts` belonging to unit `u`.
    unit_parts: Vec<Range<u32>>,
    index: Index,
    /// A finer index at `q ≤ NEAR_Q`, consulted first (present when the cut-off is further).
    near: Option<Index>,
    /// Value queries ignore a part where `q > cutoff_q` (∞: exact, no cut-off).
    cutoff_q: f64,
    issues: Vec<Issue>,
    counts: Vec<CollectionCount>,
    excluded: Vec<Excluded>,
    /// Temporary units (`upsert`, `remove`, `expire`).
    live: live::Live,
    /// The offsets of the time zones weekly schedules name (format §7.1).
    time_zones: time_zones::TimeZones,
}

impl Field {
    /// Parts whose cut-off box meets the segment `a → b`, each once, into `out`.
    pub(crate) fn near_segment(&self, a: DVec2, b: DVec2, out: &mut Vec<u32>) {
        self.index
            .query_box(Aabb::point(a).union(Aabb::point(b)), out);
        let q = self.cutoff_q;
        out.retain(|&i| {
            self.parts
                .get(i as usize)
                .is_some_and(|p| p.is_live() && p.reach(q).meets_segment(a, b - a))
        });
    }

    /// The coordinate mode positions are read in.
    pub fn mode(&self) -> CoordMode {
        self.mode
    }

    /// The parts of unit `u` (empty for an unknown index).
    pub fn unit_parts(&self, u: usize) -> &[Part] {
        self.unit_parts
            .get(u)
            .and_then(|r| self.parts.get(r.start as usize..r.end as usize))
            .unwrap_or(&[])
    }

    /// The σ below which value queries may ignore a unit (0: none is ignored).
    pub fn cutoff(&self) -> f64 {
        math::exp(-self.cutoff_q)
    }

    /// The same cut-off as `q = −ln σ`: value queries ignore a part where `q > cutoff_q`
    /// (∞: none is ignored).
    pub(crate) fn cutoff_q(&self) -> f64 {
        self.cutoff_q
    }

    /// The index of every live part's box at the cut-off.
    pub(crate) fn index(&self) -> &Index {
        &self.index
    }

    /// The finer index of every live part's box at `q ≤ NEAR_Q`, when the cut-off is further.
    pub(crate) fn near_index(&self) -> Option<&Index> {
        self.near.as_ref()
    }

    /// The combination rule.
    pub fn combine(&self) -> Combine {
        self.combine
    }

    /// Number of units (features; a Multi* or GeometryCollection counts once), loaded and
    /// temporary.
    pub fn unit_count(&self) -> usize {
        self.units.len() - self.live.free_slots()
    }

    /// The units: the loaded ones in input order, then temporary ones (a removed temporary
    /// unit leaves a slot with `removed` set, which a later upsert reuses).
    pub fn units(&self) -> &[UnitInfo] {
        &self.units
    }

    /// The loaded units (read with the field, never removed), in input order: the first ones of
    /// [`Field::units`].
    pub fn loaded_units(&self) -> &[UnitInfo] {
        self.units.get(..self.live.first_unit).unwrap_or(&[])
    }

    /// Evaluable parts of all units.
    pub fn parts(&self) -> &[Part] {
        &self.parts
    }

    /// One issue of severity `error` per rejected feature, and the `warning`s of features that
    /// loaded (what was repaired or ignored), in document order per kind (format §1.7).
    pub fn issues(&self) -> &[Issue] {
        &self.issues
    }

    /// The zones read but not loaded as restricting units, in input order (format §9.4).
    pub fn excluded(&self) -> &[Excluded] {
        &self.excluded
    }

    /// Loaded and rejected counts per collection, in order of first appearance (LAR-backend
    /// collections appear in name order: the `dbs` object is read as a sorted map).
    pub fn collection_counts(&self) -> &[CollectionCount] {
        &self.counts
    }

    /// `q` of every unit near `x` (its smallest `q` over its parts), as `(unit, q)`, sorted by unit.
    fn unit_qs(&self, x: DVec2) -> Vec<(usize, f64)> {
        let mut out: Vec<(usize, f64)> = Vec::new();
        self.index.for_each_at(x, |i| {
            if let Some(p) = self.parts.get(i as usize) {
                out.push((p.unit as usize, p.q_at(x)));
            }
        });
        out.retain(|e| e.1 <= self.cutoff_q);
        math::sort_by_index(&mut out);
        // Each unit once, with its smallest q.
        out.dedup_by(|later, kept| {
            let same = later.0 == kept.0;
            if same {
                kept.1 = kept.1.min(later.1);
            }
            same
        });
        out
    }

    /// The part with the smallest `q` at `x`, and that `q` (exact for `q ≤ cutoff_q`).
    ///
    /// The near index answers whenever it finds `q ≤ NEAR_Q`: a part it does not hold has
    /// `q > NEAR_Q` there. Otherwise the full index is asked.
    /// [`Field::nearest`] when its `q` is at most `q_max ≤ NEAR_Q`, else possibly `None`
    /// (one cheap look-up in the near index).
    pub(crate) fn nearest_within(&self, x: DVec2, q_max: f64) -> Option<(usize, f64)> {
        match &self.near {
            Some(near) if q_max <= NEAR_Q => self.nearest_in(near, x).filter(|&(_, q)| q <= q_max),
            _ => self.nearest(x).filter(|&(_, q)| q <= q_max),
        }
    }

    #[inline]
    pub(crate) fn nearest(&self, x: DVec2) -> Option<(usize, f64)> {
        if let Some(near) = &self.near {
            if let Some(hit) = self.nearest_in(near, x) {
                if hit.1 <= NEAR_Q {
                    return Some(hit);
                }
            }
        }
        self.nearest_in(&self.index, x)
            .filter(|&(_, q)| q <= self.cutoff_q)
    }

    /// [`Field::nearest`] within one index, in two cheap passes: the part with the smallest
    /// box lower bound is evaluated first, then only parts whose bound is below the best `q`.
    #[inline]
    fn nearest_in(&self, index: &Index, x: DVec2) -> Option<(usize, f64)> {
        let (mut first, mut first_lb) = (None, f64::INFINITY);
        index.for_each_at(x, |i| {
            if let Some(p) = self.parts.get(i as usize) {
                let lb = p.q_lower_bound(x);
                if lb < first_lb || first.is_none() {
                    (first, first_lb) = (Some(i as usize), lb);
                }
            }
        });
        let f = first?;
        let mut best = (f, self.parts.get(f)?.q_at(x));
        index.for_each_at(x, |i| {
            let i = i as usize;
            if let Some(p) = self.parts.get(i) {
                if i != f && p.q_lower_bound(x) < best.1 {
                    let q = p.q_at(x);
                    if q < best.1 {
                        best = (i, q);
                    }
                }
            }
        });
        Some(best)
    }

    /// σ of every unit whose cut-off region contains `x`, as `(unit index, σ)`.
    pub fn unit_values_at(&self, x: DVec2) -> Vec<(usize, f64)> {
        self.unit_qs(x)
            .into_iter()
            .map(|(u, q)| (u, math::exp(-q)))
            .filter(|&(_, s)| s > 0.0)
            .collect()
    }

    /// Ω at input position `x`. A unit whose σ at `x` is below the load's `cutoff` contributes
    /// nothing (`LoadOptions::cutoff`, default 1e-12), so with the max rule Ω is exact where
    /// Ω ≥ cutoff and 0 below it.
    pub fn value_at(&self, x: DVec2) -> f64 {
        match self.combine {
            Combine::Max => math::exp(-self.nearest(x).map_or(f64::INFINITY, |(_, q)| q)),
            Combine::Union => {
                // 1 − ∏(1 − σ) as −expm1(Σ ln(1 − σ)): accurate for small Ω too.
                let log_keep: f64 = self
                    .unit_qs(x)
                    .iter()
                    .map(|&(_, q)| math::ln_1p(-math::exp(-q)))
                    .sum();
                -math::exp_m1(log_keep)
            }
        }
    }

    /// Ω at many positions, `xy = [x0, y0, x1, y1, …]`; a trailing odd number is ignored by
    /// `chunks_exact` — callers check the length (the JS binding does).
    pub fn sample(&self, xy: &[f64]) -> Vec<f64> {
        xy.chunks_exact(2)
            .map(|c| self.value_at(DVec2::new(c[0], c[1])))
            .collect()
    }

    /// `∇Ω` at `x`, per metre east/north at `x` in `lonlat` mode (per plane unit in `planar`).
    ///
    /// Analytic: `∇σ = −σ∇q` of the maximal unit for [`Combine::Max`] (at ties, the first
    /// unit), the product rule for [`Combine::Union`]. Zero where Ω is flat (inside a restriction
    /// or beyond every cut-off).
    pub fn gradient_at(&self, x: DVec2) -> DVec2 {
        let per_input = self.per_input_gradient(x);
        per_input / self.mode.units_per_input(x)
    }

    /// `∂Ω/∂x` with respect to input coordinates.
    fn per_input_gradient(&self, x: DVec2) -> DVec2 {
        if self.combine == Combine::Max {
            return self
                .nearest(x)
                .and_then(|(i, _)| self.parts.get(i))
                .map_or(DVec2::ZERO, |p| {
                    let (q, g) = p.q_grad_at(x);
                    dsigma(q, g)
                });
        }
        let mut best: Vec<(u32, f64, DVec2)> = Vec::new();
        self.index.for_each_at(x, |i| {
            if let Some(p) = self.parts.get(i as usize) {
                let (q, g) = p.q_grad_at(x);
                best.push((p.unit, q, g));
            }
        });
        best.retain(|e| e.1 <= self.cutoff_q);
        let best = nearest_per_unit(&best);
        match self.combine {
            Combine::Max => DVec2::ZERO,
            Combine::Union => {
                // ∇Ω = Σᵢ ∏_{j≠i}(1 − σⱼ) ∇σᵢ, with prefix and suffix products.
                let keep: Vec<f64> = best.iter().map(|e| 1.0 - math::exp(-e.1)).collect();
                let mut suffix = vec![1.0; keep.len() + 1];
                for i in (0..keep.len()).rev() {
                    suffix[i] = suffix[i + 1] * keep[i];
                }
                let mut prefix = 1.0;
                let mut grad = DVec2::ZERO;
                for (i, &(_, q, g)) in best.iter().enumerate() {
                    grad += prefix * suffix[i + 1] * dsigma(q, g);
                    prefix *= keep[i];
                }
                grad
            }
        }
    }
}
