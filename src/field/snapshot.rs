//! Fields made from a field: the units active at a time and altitude ([`Field::at`]), and the
//! parts near a place for evaluation only ([`Field::local`]).

use super::build::{Contents, Loaded};
use super::{Field, Part, UnitInfo};
use crate::altitude::Height;
use crate::math;

/// A snapshot shares the loaded grids when its loaded parts are more than this many times the
/// temporary parts it keeps: putting a part in the two live grids costs about five times its
/// share of one static index over all (11 400 against 2 100 instructions, natively; a field of
/// 20 loaded zones and about 2 000 filed flights' vertices), so indexing everything again is the
/// cheaper below that (docs/decisions.md, `Field::at`).
const LIVE_COST: usize = 4;

impl Field {
    /// The field at time `t` (seconds since the epoch) and operating height `alt` (metres
    /// above ground, and the ground's height when known): the units active then and there, in their order (`None` for either:
    /// every time, every altitude). A unit outside its window or band contributes nothing.
    /// Issues and collection counts are the load's.
    pub fn at(&self, t: Option<f64>, alt: Option<Height>) -> Field {
        self.at_with_origin(t, alt).0
    }

    /// [`Field::at`], and for each of its units the index of the same unit here.
    pub(crate) fn at_with_origin(&self, t: Option<f64>, alt: Option<Height>) -> (Field, Vec<u32>) {
        let keep: Vec<bool> = self.units.iter().map(|u| u.active(t, alt)).collect();
        self.filtered(&keep)
    }

    /// The field of the units `keep` marks, in their order, and for each the index here.
    ///
    /// When every loaded unit is kept and their parts outnumber the kept temporary ones
    /// [`LIVE_COST`] times, their parts and static grids are taken as they are (no index is
    /// built for them) and the kept temporary units stay temporary; otherwise every kept unit
    /// counts as loaded in the new field and one index is built for them all.
    pub(crate) fn filtered(&self, keep: &[bool]) -> (Field, Vec<u32>) {
        if !keep.contains(&false) {
            return (self.clone(), (0..self.units.len() as u32).collect());
        }
        let kept = |u: usize| keep.get(u).copied().unwrap_or(false);
        let (first_unit, first_part) = (self.live.first_unit, self.live.first_part);
        let temporary: usize = (first_unit..self.units.len())
            .filter(|&u| kept(u))
            .map(|u| self.unit_parts(u).len())
            .sum();
        let share = (0..first_unit).all(kept) && first_part as usize > LIVE_COST * temporary;
        let mut parts: Vec<Part> = Vec::new();
        let mut units: Vec<UnitInfo> = Vec::new();
        let mut origin: Vec<u32> = Vec::new();
        if share {
            parts.extend_from_slice(self.parts.get(..first_part as usize).unwrap_or(&[]));
            units.extend_from_slice(self.units.get(..first_unit).unwrap_or(&[]));
            origin.extend(0..first_unit as u32);
        }
        let from = if share { first_unit } else { 0 };
        for (u, info) in self.units.iter().enumerate().skip(from) {
            if kept(u) {
                let unit = units.len() as u32;
                parts.extend(
                    self.unit_parts(u)
                        .iter()
                        .map(|p| Part { unit, ..p.clone() }),
                );
                units.push(info.clone());
                origin.push(u as u32);
            }
        }
        let loaded = share.then(|| Loaded::of(self));
        let mut field = Field::build(self.contents_with(parts, units), loaded);
        field.time_zones = self.time_zones.clone();
        (field, origin)
    }

    /// Whether some unit has a time window or an expiry.
    pub fn is_time_dependent(&self) -> bool {
        self.units
            .iter()
            .any(|u| !u.removed && (u.time.is_some() || u.expires.is_some()))
    }

    /// The instants in `[t0, t1]` where some unit's activity may change, sorted, at most `max`.
    pub fn changes_between(&self, t0: f64, t1: f64, max: usize) -> Vec<f64> {
        let mut out: Vec<f64> = self
            .units
            .iter()
            .flat_map(|u| u.changes_between(t0, t1, max))
            .collect();
        math::sort_f64(&mut out);
        out.dedup();
        out.truncate(max);
        out
    }

    /// A field of the parts of `units` (indices here), for evaluation only, as [`Field::local`]
    /// makes it: a grid of an epoch's units needs their parts, not their descriptions.
    pub(crate) fn of_units(&self, units: &[usize]) -> Field {
        let near: Vec<u32> = units
            .iter()
            .filter_map(|&u| self.unit_parts.get(u))
            .flat_map(|r| r.start..r.end)
            .collect();
        // Gridded however few they are: a grid's fill asks its index at every block.
        self.parts_field(&near, &|_| true, false).0
    }

    /// A field of the parts `near` (indices here) of the units `keep` accepts, for evaluation
    /// only (its units carry no descriptions), and for each of its units the index here.
    pub(crate) fn local(
        &self,
        near: &[u32],
        keep: impl Fn(&UnitInfo) -> bool,
    ) -> (Field, Vec<u32>) {
        self.parts_field(near, &keep, true)
    }

    /// [`Field::local`]; with `listed`, a few parts are listed everywhere instead of gridded
    /// (`Loaded::listed`: for a field asked a few times).
    #[inline(never)]
    fn parts_field(
        &self,
        near: &[u32],
        keep: &dyn Fn(&UnitInfo) -> bool,
        listed: bool,
    ) -> (Field, Vec<u32>) {
        // By unit, then part (one integer sort): the parts of a unit contiguous, units numbered
        // in order.
        let mut keys: Vec<u64> = near
            .iter()
            .filter_map(|&i| {
                let p = self.parts.get(i as usize)?;
                let info = self.units.get(p.unit as usize)?;
                keep(info).then_some((u64::from(p.unit) << 32) | u64::from(i))
            })
            .collect();
        math::sort_u64(&mut keys);
        let mut origin: Vec<u32> = Vec::new();
        let mut parts: Vec<Part> = Vec::with_capacity(keys.len());
        for &k in &keys {
            let (unit, i) = ((k >> 32) as u32, (k & 0xffff_ffff) as usize);
            if origin.last() != Some(&unit) {
                origin.push(unit);
            }
            if let Some(p) = self.parts.get(i) {
                parts.push(Part {
                    unit: origin.len() as u32 - 1,
                    ..p.clone()
                });
            }
        }
        let loaded = listed
            .then(|| Loaded::listed(parts.len(), origin.len(), self.cutoff_q))
            .flatten();
        let contents = Contents {
            mode: self.mode,
            combine: self.combine,
            cutoff_q: self.cutoff_q,
            parts,
            units: vec![UnitInfo::default(); origin.len()],
            issues: Vec::new(),
            counts: Vec::new(),
            excluded: Vec::new(),
            reader: None,
        };
        (Field::build(contents, loaded), origin)
    }
}

#[cfg(test)]
mod tests {
    use super::super::shape::{Point, Shape};
    use super::super::{cutoff_q, Combine, Metric};
    use super::*;
    use crate::geo::{CoordMode, Frame};
    use glam::DVec2;

    /// A planar point unit `unit` at `c` with repulsion `s²·I`.
    fn point(unit: u32, c: DVec2, s: f64) -> Part {
        let metric = Metric::isotropic(s).unwrap();
        let frame = Frame::at(CoordMode::Planar, c);
        let shape = Shape::Point(Point { c: DVec2::ZERO });
        Part {
            unit,
            ..Part::new(frame, shape, metric)
        }
    }

    /// Two loaded units, one of five parts at x = 0‥4 and one at 10, then temporary ones at
    /// x = 20, 30 and 35.
    fn field() -> Field {
        let mut parts: Vec<Part> = (0..5)
            .map(|x| point(0, DVec2::X * f64::from(x), 1.0))
            .collect();
        parts.push(point(1, DVec2::X * 10.0, 1.0));
        let mut f = Field::assemble(Contents {
            mode: CoordMode::Planar,
            combine: Combine::Max,
            cutoff_q: cutoff_q(1e-12),
            parts,
            units: vec![UnitInfo::default(); 2],
            issues: Vec::new(),
            counts: Vec::new(),
            excluded: Vec::new(),
            reader: None,
        });
        for (id, x) in [("a", 20.0), ("b", 30.0), ("c", 35.0)] {
            let unit = (UnitInfo::default(), vec![point(0, DVec2::X * x, 1.0)]);
            f.upsert_units(id, vec![unit], None);
        }
        f
    }

    fn values(f: &Field) -> Vec<f64> {
        (0..=40)
            .map(|k| f.value_at(DVec2::new(f64::from(k), 0.5)))
            .collect()
    }

    #[test]
    fn snapshots_share_or_rebuild_the_loaded_grids_and_agree_either_way() {
        let f = field();
        assert_eq!(f.unit_count(), 5);
        // Every loaded unit kept, its six parts over four times the one temporary part kept:
        // the temporary ones stay temporary in the snapshot.
        let (kept, origin) = f.filtered(&[true, true, false, true, false]);
        assert_eq!(origin, vec![0, 1, 3]);
        assert_eq!(kept.live.first_unit, 2, "loaded units shared");
        assert_eq!(kept.unit_parts(2)[0].unit, 2, "renumbered");
        // A loaded unit dropped, or more temporary parts kept: every kept unit counts as loaded.
        let (rebuilt, origin) = f.filtered(&[false, true, true, true, false]);
        assert_eq!(origin, vec![1, 2, 3]);
        assert_eq!(rebuilt.live.first_unit, 3);
        let (many, origin) = f.filtered(&[true, true, false, true, true]);
        assert_eq!(origin, vec![0, 1, 3, 4]);
        assert_eq!(many.live.first_unit, 4);
        // They agree with the field holding the same units from the start.
        let expect = |xs: &[f64]| {
            let parts = xs
                .iter()
                .enumerate()
                .map(|(u, &x)| point(u as u32, DVec2::X * x, 1.0))
                .collect();
            values(&Field::assemble(Contents {
                units: vec![UnitInfo::default(); xs.len()],
                ..f.contents_with(parts, Vec::new())
            }))
        };
        let loaded = [0.0, 1.0, 2.0, 3.0, 4.0, 10.0];
        let with = |t: &[f64]| [&loaded[..], t].concat();
        assert_eq!(values(&kept), expect(&with(&[30.0])));
        assert_eq!(values(&rebuilt), expect(&[10.0, 20.0, 30.0]));
        assert_eq!(values(&many), expect(&with(&[30.0, 35.0])));
        // A snapshot takes temporary units as its source does.
        let mut later = kept;
        let unit = (UnitInfo::default(), vec![point(0, DVec2::X * 40.0, 1.0)]);
        later.upsert_units("c", vec![unit], None);
        assert_eq!(later.value_at(DVec2::X * 40.0), 1.0);
        assert_eq!(later.unit_count(), 4);
        let mut later = many;
        let unit = (UnitInfo::default(), vec![point(0, DVec2::X * 40.0, 1.0)]);
        later.upsert_units("c", vec![unit], None);
        assert_eq!(later.value_at(DVec2::X * 40.0), 1.0);
        assert_eq!(later.unit_count(), 5);
    }
}
