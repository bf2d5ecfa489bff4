//! The shared geozone samples (opt-in): the valid ones load with nothing rejected, the invalid
//! one with issues naming its bad members.
//!
//! The samples (EUROCAE's ED-318 examples, the Swiss ED-269 and ED-318 test data, an InterUSS
//! geo-awareness scenario) are not part of this repository. Set `RGEOFIELD_GEOZONES_DIR` to a
//! folder holding `ed318_examples/`, `ed318_che_cis_sample.json`, `ed269_che_cis_sample.json`
//! and `geo_awareness_che_1_scenario.json` to run these checks; without it each test says on
//! stderr that it was skipped and passes without checking anything. With the variable set, a
//! missing file is a failure naming it.

use rgeofield::{load_str, Field, LoadOptions};
use std::io::Write as _;
use std::path::Path;

/// The variable naming the folder with the samples.
pub const GEOZONES_DIR: &str = "RGEOFIELD_GEOZONES_DIR";

/// Sample `name` from the folder [`GEOZONES_DIR`] names, or `None` (and a note on stderr)
/// when the variable is not set.
fn sample(name: &str) -> Option<String> {
    let dir = std::env::var_os(GEOZONES_DIR).filter(|d| !d.is_empty());
    let Some(dir) = dir else {
        let _ = writeln!(
            std::io::stderr(),
            "skipped: {GEOZONES_DIR} is not set, so the geozone sample {name} was not loaded; \
             set it to the folder of the shared geozone samples to run this check"
        );
        return None;
    };
    let path = Path::new(&dir).join(name);
    match std::fs::read_to_string(&path) {
        Ok(text) => Some(text),
        Err(e) => panic!(
            "{GEOZONES_DIR} is set, but {} cannot be read ({e})",
            path.display()
        ),
    }
}

fn received(f: &Field) -> usize {
    f.collection_counts()
        .iter()
        .map(|c| c.loaded + c.rejected + c.excluded)
        .sum()
}

/// Every valid sample: every zone loaded or excluded (NO_RESTRICTION), nothing rejected.
#[test]
fn valid_samples_load_with_nothing_rejected() {
    let names = [
        "ed318_examples/Example_Collection.json",
        "ed318_examples/Example_GeoZone_2_Layers.json",
        "ed318_examples/Example_GeoZone_Circle.json",
        "ed318_examples/Example_GeoZone_with_extension.json",
        "ed318_che_cis_sample.json",
        "ed269_che_cis_sample.json",
        "geo_awareness_che_1_scenario.json",
    ];
    for name in names {
        let Some(text) = sample(name) else { return };
        let f = load_str(&text, &LoadOptions::default()).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(f.issues().is_empty(), "{name}: {:?}", f.issues());
        let c = &f.collection_counts()[0];
        assert_eq!(c.rejected, 0, "{name}");
        assert!(c.loaded > 0, "{name}");
        assert!(f.unit_count() >= c.loaded, "{name}: a unit per layer");
        let value: serde_json::Value = serde_json::from_str(&text).unwrap();
        let zones = value
            .get("features")
            .or_else(|| value.get("UASZoneList"))
            .and_then(|v| v.as_array())
            .map_or(0, |a| a.len());
        assert_eq!(
            received(&f),
            zones,
            "{name}: received = loaded + rejected + excluded"
        );
    }
}

/// The invalid example loads, with an issue naming each of its bad members: its metadata's
/// `validFrom` is no date-time, a name has no `lang`, and the zone type is spelt as ED-269
/// spells it. None of them makes the zone's restriction unknown, so each is a warning and the
/// zone loads with both layers.
#[test]
fn the_invalid_sample_names_its_bad_members() {
    let Some(text) = sample("ed318_examples/InvalidExample_GeoZone_2_Layers.json") else {
        return;
    };
    let f = load_str(&text, &LoadOptions::default()).unwrap();
    let mut paths: Vec<&str> = f.issues().iter().map(|i| i.path.as_str()).collect();
    paths.sort_unstable();
    assert_eq!(
        paths,
        [
            "features[0].properties.name[0]",
            "features[0].properties.type",
            "metadata.validFrom"
        ],
        "{:?}",
        f.issues()
    );
    assert!(f.issues().iter().all(|i| !i.is_error()), "{:?}", f.issues());
    assert_eq!(f.unit_count(), 2, "both layers of the zone load");
    let c = &f.collection_counts()[0];
    assert_eq!((c.loaded, c.rejected), (1, 0));
}
