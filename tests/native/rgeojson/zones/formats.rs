//! ED-318 and ED-269 documents of our own (`tests/fixtures/geozones/`): every member mapped
//! to units, bands, types, applicability and properties (format §9).

use rgeofield::altitude::{Height, Reference};
use rgeofield::time::parse_rfc3339;
use rgeofield::time::sun::{sun_event, SunEvent};
use rgeofield::{load_str, DVec2, Field, Format, LoadOptions, ZoneType};

const ED318: &str = include_str!("../../../fixtures/geozones/ed318.json");
const ED269: &str = include_str!("../../../fixtures/geozones/ed269.json");
const INVALID: &str = include_str!("../../../fixtures/geozones/ed318_invalid.json");

/// Metres per degree of latitude on the sphere of the `lonlat` frames.
const METRES_PER_DEGREE: f64 = 6_378_137.0 * std::f64::consts::PI / 180.0;

fn load(text: &str, o: &LoadOptions) -> Field {
    load_str(text, o).unwrap_or_else(|e| panic!("{e}"))
}

fn t(s: &str) -> f64 {
    parse_rfc3339(s).unwrap()
}

fn paths(f: &Field) -> Vec<&str> {
    f.units().iter().map(|u| u.path.as_str()).collect()
}

#[test]
fn ed318_zones_become_one_unit_per_layer() {
    let f = load(ED318, &LoadOptions::default());
    assert_eq!(
        paths(&f),
        [
            "features[0].geometry",
            "features[1].geometry.geometries[0]",
            "features[1].geometry.geometries[1]",
            "features[2].geometry"
        ]
    );
    let kinds: Vec<&str> = f.units().iter().map(|u| u.kind.as_str()).collect();
    assert_eq!(kinds, ["Polygon", "Polygon", "MultiPolygon", "Circle"]);
    let c = &f.collection_counts()[0];
    assert_eq!((c.loaded, c.rejected, c.excluded), (3, 0, 1));
    assert!(f.issues().is_empty(), "{:?}", f.issues());
    let ex = &f.excluded()[0];
    assert_eq!(
        (ex.path.as_str(), ex.identifier.as_str()),
        ("features[3]", "TST-OPEN")
    );
    assert_eq!(ex.reason, "type NO_RESTRICTION is not in zoneTypes");
    // The zone's own members are the unit's properties; its identifier the unit's id.
    let u = &f.units()[0];
    assert_eq!(u.id, Some(serde_json::json!("TST-PROHIBITED")));
    assert_eq!(u.properties["name"][1]["text"], "Carré d'essai");
    assert_eq!(
        u.properties["zoneAuthority"][0]["email"],
        "zones@example.org"
    );
    assert_eq!(u.properties["message"], "No flights");
}

#[test]
fn bands_keep_their_units_and_references() {
    let f = load(ED318, &LoadOptions::default());
    let band = |u: usize| f.units()[u].altitude.unwrap();
    let b = band(2); // FL 10 to FL 50, standard pressure (as AMSL)
    assert!((b.lower.metres - 304.8).abs() < 1e-9 && (b.upper.metres - 1524.0).abs() < 1e-9);
    assert_eq!(b.lower.reference, Reference::MeanSea);
    let b = band(3); // 30 ft AGL to 1600 ft AMSL
    assert!((b.lower.metres - 9.144).abs() < 1e-9 && (b.upper.metres - 487.68).abs() < 1e-9);
    assert_eq!(
        (b.lower.reference, b.upper.reference),
        (Reference::Ground, Reference::MeanSea)
    );
    let f = load(ED269, &LoadOptions::default());
    let b = f.units()[0].altitude.unwrap(); // "0" (a string) to null: open
    assert_eq!((b.lower.metres, b.upper.metres), (0.0, f64::INFINITY));
    let b = f.units()[1].altitude.unwrap(); // 400 ft AGL to 2000 ft AMSL
    assert!((b.lower.metres - 121.92).abs() < 1e-9 && (b.upper.metres - 609.6).abs() < 1e-9);
}

#[test]
fn mean_sea_bands_compare_with_the_ground_and_count_without_it() {
    let f = load(ED318, &LoadOptions::default());
    let count = |above_ground, ground| {
        f.at(
            None,
            Some(Height {
                above_ground,
                ground,
            }),
        )
        .unit_count()
    };
    assert_eq!(count(40.0, None), 4);
    assert_eq!(count(40.0, Some(400.0)), 4);
    // 50 m AGL layer out; the disc's 1600 ft AMSL ceiling is below 500 m AMSL.
    assert_eq!(count(100.0, Some(400.0)), 2);
    // Unknown ground: the AMSL limits hold, the AGL ones still apply.
    assert_eq!(count(100.0, None), 3);
    // Below FL 10 and the disc's 30 ft floor.
    assert_eq!(count(5.0, Some(200.0)), 2);
}

#[test]
fn a_circle_is_a_disc_of_its_radius_in_metres() {
    let f = load(ED318, &LoadOptions::default());
    let centre = DVec2::new(6.80, 46.50);
    let north = |m: f64| centre + DVec2::new(0.0, m / METRES_PER_DEGREE);
    assert_eq!(f.value_at(centre), 1.0);
    assert_eq!(f.value_at(north(999.0)), 1.0);
    // CONDITIONAL's default repulsion is 100²·I m²: σ = e⁻¹ 100 m outside the 1000 m edge.
    assert!((f.value_at(north(1100.0)) - (-1f64).exp()).abs() < 1e-6);
}

#[test]
fn repulsion_per_zone_type_can_be_overridden() {
    let o = LoadOptions {
        zones: rgeofield::ZoneOptions {
            zone_repulsion: vec![(
                ZoneType::Conditional,
                [[400.0 * 400.0, 0.0], [0.0, 400.0 * 400.0]],
            )],
            ..Default::default()
        },
        ..LoadOptions::default()
    };
    let f = load(ED318, &o);
    let p = DVec2::new(6.80, 46.50 + 1400.0 / METRES_PER_DEGREE);
    assert!((f.value_at(p) - (-1f64).exp()).abs() < 1e-6);
    // PROHIBITED's default (500 m) is harder than CONDITIONAL's: felt further out.
    let d = load(ED318, &LoadOptions::default());
    let outside = |lon: f64, lat: f64, m: f64| DVec2::new(lon, lat + m / METRES_PER_DEGREE);
    assert!(d.value_at(outside(6.61, 46.52, 300.0)) > d.value_at(outside(6.80, 46.50, 1300.0)));
}

#[test]
fn zone_types_and_authorizations_exclude_zones() {
    let o = LoadOptions {
        zones: rgeofield::ZoneOptions {
            zone_types: vec![ZoneType::Prohibited, ZoneType::NoRestriction],
            ..Default::default()
        },
        ..LoadOptions::default()
    };
    let f = load(ED318, &o);
    assert_eq!(paths(&f), ["features[0].geometry", "features[3].geometry"]);
    let c = &f.collection_counts()[0];
    assert_eq!((c.loaded, c.rejected, c.excluded), (2, 0, 2));
    let o = LoadOptions {
        zones: rgeofield::ZoneOptions {
            authorizations: vec!["TST269-WEEKEND".into()],
            ..Default::default()
        },
        ..LoadOptions::default()
    };
    let f = load(ED269, &o);
    let ids: Vec<(&str, &str)> = f
        .excluded()
        .iter()
        .map(|e| (e.identifier.as_str(), e.reason.as_str()))
        .collect();
    assert_eq!(
        ids,
        [
            ("TST269-WEEKEND", "its identifier is in authorizations"),
            ("TST269-FREE", "type NO_RESTRICTION is not in zoneTypes")
        ]
    );
    assert_eq!(f.unit_count(), 2);
}

#[test]
fn ed269_zones_read_layers_circles_and_schedules() {
    let f = load(ED269, &LoadOptions::default());
    assert_eq!(
        paths(&f),
        [
            "UASZoneList[0].geometry[0].horizontalProjection",
            "UASZoneList[0].geometry[1].horizontalProjection",
            "UASZoneList[1].geometry[0].horizontalProjection"
        ]
    );
    let u = &f.units()[0];
    assert_eq!(u.properties["message"], "Stay out");
    assert!(u.properties.get("geometry").is_none());
    assert!(u.time.is_none(), "permanent");
    let c = DVec2::new(7.0, 46.5);
    assert_eq!(
        f.value_at(c + DVec2::new(0.0, 1999.0 / METRES_PER_DEGREE)),
        1.0
    );
    // REQ_AUTHORISATION (ED-269's spelling), Saturdays and Sundays 17:00–23:59:59 UTC in 2026.
    let weekend = |s: &str| f.at(Some(t(s)), None).unit_count();
    assert_eq!(weekend("2026-07-04T18:00:00Z"), 3); // a Saturday
    assert_eq!(weekend("2026-07-03T18:00:00Z"), 2); // a Friday
    assert_eq!(weekend("2027-07-03T18:00:00Z"), 2); // a Saturday after the period
}

#[test]
fn schedules_with_offsets_and_periods() {
    let f = load(ED318, &LoadOptions::default());
    let active = |s: &str| {
        f.at(Some(t(s)), None)
            .units()
            .iter()
            .any(|u| u.path.starts_with("features[1]"))
    };
    assert!(active("2026-07-04T10:00:00Z")); // Saturday 12:00 +02:00
    assert!(!active("2026-07-03T10:00:00Z")); // Friday
    assert!(active("2026-07-03T23:00:00Z")); // every day 22:00–02:00 UTC
    assert!(active("2026-07-04T01:30:00Z"));
    assert!(!active("2026-07-04T02:00:00Z"));
    assert!(!active("2026-10-03T10:00:00Z")); // after the period
}

#[test]
fn sun_events_are_computed_at_the_zone() {
    let f = load(ED318, &LoadOptions::default());
    let disc = |s: f64| {
        f.at(Some(s), None)
            .units()
            .iter()
            .any(|u| u.path == "features[2].geometry")
    };
    let day = (t("2026-07-03T00:00:00Z") / 86_400.0) as i64;
    let sunrise = sun_event(day, 6.80, 46.50, SunEvent::Sunrise).unwrap();
    let sunset = sun_event(day, 6.80, 46.50, SunEvent::Sunset).unwrap();
    assert!(disc(sunrise + 60.0) && !disc(sunrise - 60.0));
    assert!(disc(sunset - 60.0) && !disc(sunset + 60.0));
    let u = f
        .units()
        .iter()
        .find(|u| u.path == "features[2].geometry")
        .unwrap();
    let changes = u.changes_between(day as f64 * 86_400.0, (day + 1) as f64 * 86_400.0, 10);
    assert_eq!(changes, [sunrise, sunset]);
    // From 24 December 2026: Mondays from civil dawn to 09:00 UTC, Fridays 15:00 UTC to dusk.
    let monday = (t("2026-12-28T00:00:00Z") / 86_400.0) as i64;
    let dawn = sun_event(monday, 6.80, 46.50, SunEvent::CivilDawn).unwrap();
    assert!(disc(dawn + 60.0) && !disc(dawn - 60.0));
    let friday = monday + 4;
    let dusk = sun_event(friday, 6.80, 46.50, SunEvent::CivilDusk).unwrap();
    let set = sun_event(friday, 6.80, 46.50, SunEvent::Sunset).unwrap();
    assert!(disc((set + dusk) / 2.0) && !disc(dusk + 60.0));
}

#[test]
fn every_invalid_member_is_an_issue_with_its_path() {
    let f = load(INVALID, &LoadOptions::default());
    let issues: Vec<&str> = f.issues().iter().map(|i| i.path.as_str()).collect();
    assert_eq!(
        issues,
        [
            "metadata.validFrom",
            "features[0].properties.limitedApplicability[0].schedule[1].startTime",
            "features[1].geometry.extent.radius",
            "features[2].geometry.layer.uom",
            "features[3].properties.type",
            "features[4].properties.limitedApplicability[0].schedule[0].day[1]",
            "features[5].geometry.layer.lower",
        ],
        "{:#?}",
        f.issues()
    );
    // Six zones rejected; the metadata describes the document, not a zone: a warning.
    let c = &f.collection_counts()[0];
    assert_eq!((c.loaded, c.rejected, c.excluded), (1, 6, 0));
    let warnings: Vec<&str> = f
        .issues()
        .iter()
        .filter(|i| !i.is_error())
        .map(|i| i.path.as_str())
        .collect();
    assert_eq!(warnings, ["metadata.validFrom"]);
    assert_eq!(f.units()[0].id, Some(serde_json::json!("GOOD")));
}

#[test]
fn repeated_keys_reject_a_zone_only_where_they_define_it() {
    let zone = |id: &str, extra: &str| {
        format!(
            r#"{{"type": "Feature", "geometry": {{"type": "Polygon", "coordinates": [[[6.60, 46.50], [6.62, 46.50], [6.62, 46.52], [6.60, 46.50]]]}},
               "properties": {{"identifier": "{id}", "type": "PROHIBITED", "country": "CHE"{extra}}}}}"#
        )
    };
    let doc = format!(
        r#"{{"type": "FeatureCollection", "features": [{}, {}, {}]}}"#,
        zone("TWO-TYPES", r#", "type": "CONDITIONAL""#),
        zone("TWO-NOTES", r#", "note": "a", "note": "b""#),
        zone("PLAIN", ""),
    );
    let f = load(&doc, &LoadOptions::default());
    let issues: Vec<(&str, bool)> = f
        .issues()
        .iter()
        .map(|i| (i.path.as_str(), i.is_error()))
        .collect();
    assert_eq!(
        issues,
        [
            ("features[0].properties.type", true),
            ("features[1].properties.note", false)
        ],
        "{:#?}",
        f.issues()
    );
    let c = &f.collection_counts()[0];
    assert_eq!((c.loaded, c.rejected), (2, 1));
}

#[test]
fn a_field_of_zones_is_not_written_as_rgeojson() {
    let f = load(ED318, &LoadOptions::default());
    let e = f.to_geojson(rgeofield::Encoding::RGeoJson).unwrap_err();
    assert_eq!(e.kind(), "input");
    assert!(e.to_string().contains("ED-318 or ED-269"), "{e}");
}

#[test]
fn the_format_option_overrides_detection() {
    let plain = LoadOptions {
        format: Format::RGeoJson,
        ..LoadOptions::default()
    };
    let f = load(ED318, &plain);
    assert_eq!(f.unit_count(), 4, "as RGeoJSON: one unit per feature");
    assert_eq!(f.units()[2].kind, "Point");
    assert!(f.excluded().is_empty());
    let wrong = LoadOptions {
        format: Format::Ed269,
        ..LoadOptions::default()
    };
    let e = load_str(ED318, &wrong).unwrap_err();
    assert_eq!(e.kind(), "nothing-loaded", "{e}");
    let named = LoadOptions {
        format: Format::Ed318,
        ..LoadOptions::default()
    };
    assert_eq!(load(ED318, &named).unit_count(), 4);
}
