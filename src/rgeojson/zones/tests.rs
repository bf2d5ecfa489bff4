//! Detection of zone formats (format §9.1).

use super::{detect, Format};
use serde_json::json;

#[test]
fn documents_are_detected_by_their_members() {
    assert_eq!(detect(&json!({ "UASZoneList": [] })), Format::Ed269);
    let scenario =
        json!({ "features": [{ "identifier": "A", "restriction": "PROHIBITED", "geometry": [] }] });
    assert_eq!(detect(&scenario), Format::Ed269);
    let zone = json!({ "type": "FeatureCollection", "features": [{ "type": "Feature", "geometry": null,
        "properties": { "identifier": "A", "type": "PROHIBITED", "country": "CHE" } }] });
    assert_eq!(detect(&zone), Format::Ed318);
    // An RGeoJSON feature with a "type" property of its own is no zone.
    let plain = json!({ "type": "FeatureCollection", "features": [{ "type": "Feature", "geometry": null,
        "properties": { "identifier": "A", "type": "PROHIBITED" } }] });
    assert_eq!(detect(&plain), Format::RGeoJson);
    assert_eq!(
        detect(&json!({ "type": "Point", "coordinates": [0, 0] })),
        Format::RGeoJson
    );
}
