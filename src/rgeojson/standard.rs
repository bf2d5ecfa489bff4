//! The standard-GeoJSON encoding of RGeoJSON (format §1.10).

/// The member of a feature's `properties` that says which RGeoJSON geometry its standard
/// geometry stands for.
pub const MARKER: &str = "rgeojson:geometry";
