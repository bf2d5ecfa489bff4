//! The time zones of a field (format §7.1 `timeZone`): the zones its units' weekly schedules
//! name, the tables of offsets given for them (by the load option `timeZones` or
//! [`Field::set_time_zones`]; there is no time-zone database in the core), and what is still
//! unknown. A table given applies to every unit in that zone, loaded or temporary, now and later.

use super::{Field, UnitInfo};
use crate::time::{Zone, ZoneTable};
use std::sync::Arc;

/// The tables a field holds, by zone name (a few: looked up one by one).
#[derive(Clone, Debug, Default)]
pub(super) struct TimeZones {
    /// Each name once.
    tables: Vec<(Arc<str>, Arc<ZoneTable>)>,
}

impl TimeZones {
    fn get(&self, name: &str) -> Option<&Arc<ZoneTable>> {
        self.tables
            .iter()
            .find(|(n, _)| **n == *name)
            .map(|(_, t)| t)
    }

    /// Adds or replaces the table of `name`.
    fn insert(&mut self, name: &str, table: ZoneTable) {
        let table = Arc::new(table);
        match self.tables.iter_mut().find(|(n, _)| **n == *name) {
            Some(slot) => slot.1 = table,
            None => self.tables.push((Arc::from(name), table)),
        }
    }

    /// Gives the unit's zone (if its schedule names one) the table held for it, if any.
    pub(super) fn attach(&self, info: &mut UnitInfo) {
        if let Some(zone) = info.time.as_mut().and_then(|w| w.zone_mut()) {
            zone.table = self.get(&zone.name).cloned();
        }
    }
}

impl Field {
    /// The zone of each unit whose weekly schedule names one.
    fn unit_zones(&self) -> impl Iterator<Item = &Zone> {
        self.units
            .iter()
            .filter(|u| !u.removed)
            .filter_map(|u| u.time.as_ref()?.zone())
    }

    /// The names of the time zones the units' weekly schedules are in, sorted, each once.
    pub fn time_zones(&self) -> Vec<&str> {
        sorted_names(self.unit_zones())
    }

    /// Adds or replaces the tables of the zones named (seconds; `ZoneTable`), for the units
    /// held and those upserted later. A table for a zone no unit names is kept for later ones.
    pub fn set_time_zones(&mut self, tables: Vec<(String, ZoneTable)>) {
        for (name, table) in tables {
            self.time_zones.insert(&name, table);
        }
        let zones = &self.time_zones;
        for info in &mut self.units {
            zones.attach(info);
        }
    }

    /// The table held for zone `name`, if any.
    pub fn time_zone_table(&self, name: &str) -> Option<&ZoneTable> {
        self.time_zones.get(name).map(|t| &**t)
    }

    /// The zones (of [`Field::time_zones`]) whose table is missing or does not determine their
    /// schedules at every instant of `[t0, t1]` (seconds): there, those schedules count as
    /// active.
    pub fn unresolved_time_zones(&self, t0: f64, t1: f64) -> Vec<&str> {
        sorted_names(
            self.unit_zones()
                .filter(|z| !(z.determines(t0) && z.determines(t1))),
        )
    }
}

/// The names of `zones`, sorted, each once: inserted one by one (a field names few zones, and a
/// sort of strings would add a sort routine to the wasm).
fn sorted_names<'a>(zones: impl Iterator<Item = &'a Zone>) -> Vec<&'a str> {
    let mut names: Vec<&str> = Vec::new();
    for z in zones {
        if let Err(i) = names.binary_search(&&*z.name) {
            names.insert(i, &z.name);
        }
    }
    names
}
