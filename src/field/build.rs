//! Building a field: the part range of every unit, the static grids over the loaded parts and
//! the live grids over the temporary ones. A load and every snapshot ([`Field::at`],
//! [`Field::local`]) go through the one constructor, [`Field::build`].

use super::index::{GridIndex, Index};
use super::live::{Live, LiveReader};
use super::live_grid::LiveGrid;
use super::{CollectionCount, Combine, Field, Part, UnitInfo, NEAR_Q};
use crate::error::Issue;
use crate::geo::{Aabb, CoordMode};
use crate::math;
use std::ops::Range;

/// What a field is made of: its settings, its units with their parts (the parts of unit `u`
/// have `unit == u` and are contiguous, in unit order), and what its load reported.
#[derive(Clone, Debug)]
pub struct Contents {
    pub mode: CoordMode,
    pub combine: Combine,
    /// Value queries ignore a part where `q > cutoff_q` (∞: exact, no cut-off); see
    /// [`cutoff_q`].
    pub cutoff_q: f64,
    pub parts: Vec<Part>,
    pub units: Vec<UnitInfo>,
    /// One error per rejected feature, and the warnings of loaded ones (format §1.7).
    pub issues: Vec<Issue>,
    pub counts: Vec<CollectionCount>,
    /// Zones read but not loaded as restricting units (format §9.4).
    pub excluded: Vec<super::Excluded>,
    /// How temporary features are read, kept for later upserts (`None`: the field takes none).
    pub reader: Option<LiveReader>,
}

/// The `q` cut-off of a value cut-off `σ ≥ cutoff` (0: none, `q = ∞`).
pub fn cutoff_q(cutoff: f64) -> f64 {
    if cutoff > 0.0 {
        -math::ln(cutoff)
    } else {
        f64::INFINITY
    }
}

/// The static grids over a field's loaded parts `[..first_part)`, whose units are
/// `[..first_unit)`; the parts and units after them are temporary.
pub(super) struct Loaded {
    index: GridIndex,
    near: Option<GridIndex>,
    first_part: u32,
    first_unit: usize,
}

/// At most this many parts of a field asked only a few times are listed rather than gridded.
const FEW_PARTS: usize = 32;

impl Loaded {
    /// Every part of `parts` loaded: grids at `cutoff_q`, and at [`NEAR_Q`] when that is nearer.
    fn over(parts: &[Part], units: usize, cutoff_q: f64) -> Loaded {
        let grid_at = |q: f64| {
            let boxes: Vec<Aabb> = parts.iter().map(|p| p.reach(q)).collect();
            GridIndex::build(&boxes)
        };
        Loaded {
            index: if cutoff_q.is_finite() {
                grid_at(cutoff_q)
            } else {
                GridIndex::everywhere(parts.len())
            },
            near: (cutoff_q > NEAR_Q).then(|| grid_at(NEAR_Q)),
            first_part: parts.len() as u32,
            first_unit: units,
        }
    }

    /// For a field asked only a few times (a flown check's stretch, one value along a route),
    /// a few parts all loaded and listed everywhere instead of gridded: an index lists the parts
    /// whose box may hold a point and every query tests each one, so the answers are the same
    /// without grids that would serve those few queries only. `None` past [`FEW_PARTS`].
    pub(super) fn listed(parts: usize, units: usize, cutoff_q: f64) -> Option<Loaded> {
        (parts <= FEW_PARTS).then(|| Loaded {
            index: GridIndex::everywhere(parts),
            near: (cutoff_q > NEAR_Q).then(|| GridIndex::everywhere(parts)),
            first_part: parts as u32,
            first_unit: units,
        })
    }

    /// The grids of `field`'s loaded parts, for a field that keeps them all (no index is built
    /// for them again).
    pub(super) fn of(field: &Field) -> Loaded {
        Loaded {
            index: field.index.base.clone(),
            near: field.near.as_ref().map(|n| n.base.clone()),
            first_part: field.live.first_part,
            first_unit: field.live.first_unit,
        }
    }
}

/// `ranges[u]`: the range of `parts` belonging to unit `u` (empty for a unit without parts).
fn unit_ranges(parts: &[Part], units: usize) -> Vec<Range<u32>> {
    let mut ranges = vec![0..0; units];
    for (i, p) in parts.iter().enumerate() {
        if let Some(r) = ranges.get_mut(p.unit as usize) {
            if r.start == r.end {
                *r = i as u32..i as u32 + 1;
            } else {
                r.end = i as u32 + 1;
            }
        }
    }
    ranges
}

impl Field {
    /// A field of `contents` whose units all count as loaded (the static grids are built over
    /// every part).
    pub(crate) fn assemble(contents: Contents) -> Field {
        Field::build(contents, None)
    }

    /// The one constructor. With `loaded`, the parts before its `first_part` (and units before
    /// its `first_unit`) are the loaded ones its grids index, and the rest are temporary (put
    /// in the live grids); without, every part is loaded.
    pub(super) fn build(contents: Contents, loaded: Option<Loaded>) -> Field {
        let Contents {
            mode,
            combine,
            cutoff_q,
            parts,
            units,
            issues,
            counts,
            excluded,
            reader,
        } = contents;
        let unit_parts = unit_ranges(&parts, units.len());
        let loaded = loaded.unwrap_or_else(|| Loaded::over(&parts, units.len(), cutoff_q));
        let first_part = loaded.first_part;
        let live_grid = |q: f64| {
            let items: Vec<(u32, Aabb)> = (first_part..parts.len() as u32)
                .filter_map(|i| Some((i, parts.get(i as usize)?.reach(q))))
                .collect();
            LiveGrid::build(first_part, &items)
        };
        let index = Index {
            base: loaded.index,
            live: live_grid(cutoff_q),
        };
        let near = loaded.near.map(|base| Index {
            base,
            live: live_grid(NEAR_Q),
        });
        Field {
            mode,
            combine,
            parts,
            units,
            unit_parts,
            index,
            near,
            cutoff_q,
            issues,
            counts,
            excluded,
            live: Live::new(first_part, loaded.first_unit, reader),
            time_zones: Default::default(),
        }
    }

    /// The settings and load report of this field with other units and parts, for a field
    /// made from this one.
    pub(super) fn contents_with(&self, parts: Vec<Part>, units: Vec<UnitInfo>) -> Contents {
        Contents {
            mode: self.mode,
            combine: self.combine,
            cutoff_q: self.cutoff_q,
            parts,
            units,
            issues: self.issues.clone(),
            counts: self.counts.clone(),
            excluded: self.excluded.clone(),
            reader: self.live.reader,
        }
    }
}
