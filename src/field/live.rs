//! Temporary units: added, moved and removed by id without re-reading the rest of the field.
//!
//! A temporary unit's parts are appended to the field's parts and inserted into the live grids
//! of both indices ([`super::live_grid::LiveGrid`]); a removal takes them out of the grids and
//! leaves their slots dead until a compaction (run when dead parts outnumber live temporary
//! ones, so its cost is amortised over the changes that made them). Unit slots are reused: a
//! unit's number stays valid while it lives.
//!
//! The units come read already (`rgeojson` reads a temporary feature, with the [`LiveReader`]
//! the load left in the field, and calls [`Field::upsert_units`]).

use super::live_grid::LiveGrid;
use super::{Field, Metric, Part, UnitInfo, NEAR_Q};
use crate::error::Issue;
use crate::geo::{mercator_tile, Aabb, CoordMode};
use glam::DVec2;

/// The unit number of a dead part.
pub(crate) const DEAD: u32 = u32::MAX;

/// Dead parts tolerated before a compaction, beyond as many as there are live temporary parts.
const SLACK: usize = 4096;

/// How temporary features are read: the load's coordinate mode, default repulsion and limits.
/// The loader gives it to the field it builds (`Contents`); the field keeps it for the
/// reading of later upserts (`Field::live_reader`) and never looks into it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LiveReader {
    pub mode: CoordMode,
    /// Repulsion of a geometry without its own (the load's `defaultRepulsion`).
    pub metric: Metric,
    pub max_depth: usize,
    /// Most positions one temporary feature may hold.
    pub max_positions: usize,
}

/// One upserted id: its unit slots, in the order read.
#[derive(Clone, Debug)]
struct Entry {
    id: String,
    units: Vec<u32>,
    /// The filed flight `units` are the vertices of (`None`: units upserted as features).
    track: Option<Box<Track>>,
}

/// A filed flight as the field holds it: one point unit per vertex, vertex `i` at
/// `positions[i]`, reached at `times[i]` and active in `windows[i]` (format §8.2).
#[derive(Clone, Debug, PartialEq)]
pub struct Track {
    pub positions: Vec<DVec2>,
    /// Seconds since the epoch, increasing.
    pub times: Vec<f64>,
    /// `[start, end)` of each vertex's unit; each ends where the next starts.
    pub windows: Vec<(f64, f64)>,
}

/// A filed flight held: its id, its track and the slots of its vertex units (in order).
#[derive(Clone, Copy, Debug)]
pub struct Flight<'a> {
    pub id: &'a str,
    pub track: &'a Track,
    pub units: &'a [u32],
}

/// The temporary units of a field.
#[derive(Clone, Debug, Default)]
pub(super) struct Live {
    /// How features are read (`None`: the field takes no temporary units).
    pub(super) reader: Option<LiveReader>,
    /// By id, sorted.
    entries: Vec<Entry>,
    free_units: Vec<u32>,
    /// Dead temporary parts, reusable by one-part units.
    free_parts: Vec<u32>,
    /// Parts `[..first_part)` and units `[..first_unit)` are the loaded ones (never removed).
    pub(super) first_part: u32,
    pub(super) first_unit: usize,
    live_parts: usize,
    dead_parts: usize,
}

impl Live {
    pub(super) fn new(first_part: u32, first_unit: usize, reader: Option<LiveReader>) -> Live {
        Live {
            reader,
            first_part,
            first_unit,
            ..Live::default()
        }
    }

    pub(super) fn free_slots(&self) -> usize {
        self.free_units.len()
    }

    fn find(&self, id: &str) -> Result<usize, usize> {
        self.entries.binary_search_by(|e| e.id.as_str().cmp(id))
    }
}

/// Where a change can alter the field: boxes in input coordinates, outside which σ of every
/// part added or removed is below e⁻⁸ ≈ 3.4·10⁻⁴ (every built-in ramp draws nothing there).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Touched {
    pub boxes: Vec<Aabb>,
}

impl Touched {
    /// The Web Mercator tiles `(x, y)` at zoom `z` (0–30) that meet the boxes (`lonlat`),
    /// each once, in row order; at most `max` of them (a large change at a deep zoom meets
    /// billions), the first rows first.
    pub fn tiles(&self, z: u32, max: usize) -> Vec<(u32, u32)> {
        let tile = |lon: f64, lat: f64| mercator_tile(DVec2::new(lon, lat), z);
        // One u64 key per tile, row first: a plain integer sort.
        let mut keys: Vec<u64> = Vec::new();
        for b in &self.boxes {
            let (x0, y0) = tile(b.min.x, b.max.y);
            let (x1, y1) = tile(b.max.x, b.min.y);
            for y in y0..=y1 {
                let room = (2 * max).saturating_sub(keys.len());
                keys.extend(
                    (x0..=x1)
                        .take(room)
                        .map(|x| (u64::from(y) << 32) | u64::from(x)),
                );
                if keys.len() >= 2 * max {
                    break;
                }
            }
            if keys.len() >= 2 * max {
                crate::math::sort_u64(&mut keys);
                keys.dedup();
                keys.truncate(max);
            }
        }
        crate::math::sort_u64(&mut keys);
        keys.dedup();
        keys.truncate(max);
        keys.iter()
            .map(|&k| ((k & 0xffff_ffff) as u32, (k >> 32) as u32))
            .collect()
    }

    fn add(&mut self, p: &Part) {
        self.boxes.push(p.reach(NEAR_Q));
    }
}

/// Refuses an expiry that is not a time (an upsert checks it before reading the feature).
pub(crate) fn check_expiry(expires: Option<f64>) -> Result<(), Issue> {
    match expires.filter(|e| !e.is_finite()) {
        Some(e) => Err(Issue::error(
            String::new(),
            format!("expires must be a time, found {}", crate::math::num(e)),
        )),
        None => Ok(()),
    }
}

impl Field {
    /// How this field's temporary features are read (`None`: it takes none).
    pub(crate) fn live_reader(&self) -> Option<&LiveReader> {
        self.live.reader.as_ref()
    }

    /// Adds the temporary units `read` (each with its parts, as the loader read them) under
    /// `id`, replacing what `id` held before; the rest of the field is not touched. From
    /// `expires` on (seconds since the epoch, finite: see [`check_expiry`]) the units are
    /// inactive at any time asked (and [`Field::expire`] drops them).
    pub(crate) fn upsert_units(
        &mut self,
        id: &str,
        read: LiveUnits,
        expires: Option<f64>,
    ) -> Touched {
        // An id held already keeps its entry (no shifting of the sorted list): its units go.
        let mut touched = Touched::default();
        let held = self.live.find(id);
        if let Ok(at) = held {
            let old = self
                .live
                .entries
                .get_mut(at)
                .map(|e| std::mem::take(&mut e.units))
                .unwrap_or_default();
            for slot in old {
                self.drop_unit(slot, &mut touched);
            }
        }
        let mut slots = Vec::with_capacity(read.len());
        for (mut info, parts) in read {
            info.expires = expires;
            self.time_zones.attach(&mut info);
            slots.push(self.insert_unit(info, parts, &mut touched));
        }
        match held {
            Ok(at) => {
                if let Some(e) = self.live.entries.get_mut(at) {
                    e.units = slots;
                    e.track = None;
                }
            }
            Err(at) => self.live.entries.insert(
                at,
                Entry {
                    id: id.to_string(),
                    units: slots,
                    track: None,
                },
            ),
        }
        self.compact_if_needed();
        touched
    }

    /// Puts one temporary unit in a free slot (or a new one) and its parts in the live grids;
    /// returns the slot.
    fn insert_unit(&mut self, info: UnitInfo, parts: Vec<Part>, touched: &mut Touched) -> u32 {
        let slot = match self.live.free_units.pop() {
            Some(s) => s,
            None => {
                self.units.push(info.clone());
                self.unit_parts.push(0..0);
                self.units.len() as u32 - 1
            }
        };
        if let Some(u) = self.units.get_mut(slot as usize) {
            *u = info;
        }
        // A one-part unit takes a dead part's slot if there is one (a track's vertices
        // are: agents moving never grow the parts); others are appended, contiguous.
        let reuse = match parts.len() {
            1 => self.live.free_parts.pop(),
            _ => None,
        };
        let first = reuse.unwrap_or(self.parts.len() as u32);
        for (k, mut p) in parts.into_iter().enumerate() {
            p.unit = slot;
            let i = first + k as u32;
            self.index.live.insert(i, p.reach(self.cutoff_q));
            if let Some(near) = &mut self.near {
                near.live.insert(i, p.reach(NEAR_Q));
            }
            touched.add(&p);
            match self.parts.get_mut(i as usize) {
                Some(old) => *old = p,
                None => self.parts.push(p),
            }
            self.live.live_parts += 1;
        }
        if reuse.is_some() {
            self.live.dead_parts -= 1;
        }
        let end = if reuse.is_some() {
            first + 1
        } else {
            self.parts.len() as u32
        };
        if let Some(r) = self.unit_parts.get_mut(slot as usize) {
            *r = first..end;
        }
        slot
    }

    /// Removes temporary units `id`; `None` when no such id is held.
    pub fn remove(&mut self, id: &str) -> Option<Touched> {
        let at = self.live.find(id).ok()?;
        let entry = self.live.entries.remove(at);
        let mut touched = Touched::default();
        for slot in entry.units {
            self.drop_unit(slot, &mut touched);
        }
        Some(touched)
    }

    /// Removes every temporary unit whose expiry is at or before `now` (seconds since the
    /// epoch); the ids dropped whole are listed in the result's order of ids.
    pub fn expire(&mut self, now: f64) -> (Vec<String>, Touched) {
        let mut touched = Touched::default();
        let mut dropped = Vec::new();
        let entries = std::mem::take(&mut self.live.entries);
        let mut kept = Vec::with_capacity(entries.len());
        for e in entries {
            let expired = e.units.iter().all(|&u| {
                self.units
                    .get(u as usize)
                    .and_then(|u| u.expires)
                    .is_some_and(|x| x <= now)
            });
            if expired {
                for &slot in &e.units {
                    self.drop_unit(slot, &mut touched);
                }
                dropped.push(e.id);
            } else {
                kept.push(e);
            }
        }
        self.live.entries = kept;
        self.compact_if_needed();
        (dropped, touched)
    }

    /// [`Field::upsert_units`] of a filed flight's vertex units (in the order of `track`'s
    /// vertices), recorded as the flight `track`.
    pub(crate) fn upsert_flight(&mut self, id: &str, read: LiveUnits, track: Track) -> Touched {
        let touched = self.upsert_units(id, read, None);
        if let Ok(at) = self.live.find(id) {
            if let Some(e) = self.live.entries.get_mut(at) {
                e.track = Some(Box::new(track));
            }
        }
        touched
    }

    /// The filed flights held, by id.
    pub fn flights(&self) -> impl Iterator<Item = Flight<'_>> {
        self.live.entries.iter().filter_map(|e| {
            Some(Flight {
                id: &e.id,
                track: e.track.as_deref()?,
                units: &e.units,
            })
        })
    }

    /// The ids of the temporary units held, sorted.
    pub fn live_ids(&self) -> impl Iterator<Item = &str> {
        self.live.entries.iter().map(|e| e.id.as_str())
    }

    #[inline(never)]
    fn drop_unit(&mut self, slot: u32, touched: &mut Touched) {
        let range = self
            .unit_parts
            .get_mut(slot as usize)
            .map(std::mem::take)
            .unwrap_or(0..0);
        for i in range {
            self.index.live.remove(i);
            if let Some(near) = &mut self.near {
                near.live.remove(i);
            }
            if let Some(p) = self.parts.get_mut(i as usize) {
                touched.add(p);
                p.unit = DEAD;
                self.live.live_parts -= 1;
                self.live.dead_parts += 1;
                self.live.free_parts.push(i);
            }
        }
        // The slot's description stays until a later unit takes the slot (`removed` hides it).
        if let Some(u) = self.units.get_mut(slot as usize) {
            u.removed = true;
        }
        self.live.free_units.push(slot);
    }

    fn compact_if_needed(&mut self) {
        if self.live.dead_parts > SLACK + self.live.live_parts {
            self.compact();
        }
    }

    /// Drops dead parts and re-builds the live grids from the live ones (cells re-tuned to
    /// their sizes). Loaded parts keep their numbers.
    fn compact(&mut self) {
        let first = self.live.first_part as usize;
        let mut renumber = vec![DEAD; self.parts.len().saturating_sub(first)];
        let tail = self.parts.split_off(first.min(self.parts.len()));
        for (k, p) in tail.into_iter().enumerate() {
            if p.unit != DEAD {
                if let Some(r) = renumber.get_mut(k) {
                    *r = self.parts.len() as u32;
                }
                self.parts.push(p);
            }
        }
        // Loaded units keep their parts (they come first).
        let first_unit = self.live.first_unit;
        for r in self.unit_parts.iter_mut().skip(first_unit) {
            if (r.start as usize) >= first && r.start < r.end {
                let (s, e) = (r.start as usize - first, r.end as usize - first - 1);
                if let (Some(&a), Some(&b)) = (renumber.get(s), renumber.get(e)) {
                    *r = a..b + 1;
                }
            }
        }
        let base = self.live.first_part;
        let boxes = |q: f64| -> Vec<(u32, Aabb)> {
            (base..self.parts.len() as u32)
                .filter_map(|i| Some((i, self.parts.get(i as usize)?.reach(q))))
                .collect()
        };
        self.index.live = LiveGrid::build(base, &boxes(self.cutoff_q));
        if self.near.is_some() {
            let near = LiveGrid::build(base, &boxes(NEAR_Q));
            if let Some(n) = &mut self.near {
                n.live = near;
            }
        }
        self.live.dead_parts = 0;
        self.live.free_parts.clear();
    }

    /// True when the field holds no temporary units.
    pub fn is_static(&self) -> bool {
        self.live.entries.is_empty()
    }
}

/// `UnitInfo` and parts of temporary units, as the loader reads them (one per unit).
pub(crate) type LiveUnits = Vec<(UnitInfo, Vec<Part>)>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tiles_cover_the_boxes_once() {
        let t = Touched {
            boxes: vec![
                Aabb::point(DVec2::new(-0.1, 0.1)).grow(DVec2::splat(0.01)),
                Aabb::point(DVec2::new(0.1, -0.1)).grow(DVec2::splat(0.01)),
            ],
        };
        assert_eq!(t.tiles(0, 10), vec![(0, 0)]);
        assert_eq!(t.tiles(1, 10), vec![(0, 0), (1, 1)]);
        let z10 = t.tiles(10, 10);
        assert_eq!(z10, vec![(511, 511), (512, 512)]);
        let world = Touched {
            boxes: vec![Aabb::point(DVec2::ZERO).grow(DVec2::new(180.0, 85.0))],
        };
        assert_eq!(world.tiles(30, 1000).len(), 1000, "capped, not 2⁶⁰ tiles");
        assert_eq!(world.tiles(2, 1000).len(), 16);
    }
}
