//! An ED-269 `UASZone` → [`Zone`] (format §9.3): `identifier`, `restriction`, `applicability`,
//! and `geometry`, an array of layers, each with its vertical limits (`lowerLimit`,
//! `upperLimit`, `uomDimensions`, `lowerVerticalReference`, `upperVerticalReference`) and a
//! `horizontalProjection`: Polygon, MultiPolygon, or Circle with `center` and `radius`.

use super::applicability::applicability;
use super::ed318::positive;
use super::vertical::{band, ED269};
use super::{position_of, Geometry, Layer, Members, Zone};
use crate::error::Issue;
use serde_json::Value;
use std::sync::Arc;

/// The zone `v` at `path`.
pub fn zone(v: &Value, path: String) -> Result<Zone<'_>, Issue> {
    let z = Members::object(v, path)?;
    let identifier = z.string("identifier")?.to_string();
    let kind = z.zone_type("restriction")?;
    let list = z
        .array("geometry")?
        .ok_or_else(|| z.whole("a zone needs \"geometry\", an array of layers"))?;
    if list.is_empty() {
        return Err(z.issue("geometry", "no layer: a zone needs at least one"));
    }
    let mut layers = Vec::with_capacity(list.len());
    for (i, item) in list.iter().enumerate() {
        layers.push(layer(&Members::object(
            item,
            format!("{}.geometry[{i}]", z.path),
        )?)?);
    }
    let time = applicability(&z, "applicability", position_of(&layers))?;
    // The zone's own members, its layers' geometry apart (the units carry it).
    let properties = crate::rgeojson::read::without(z.map, &|k| k == "geometry");
    Ok(Zone {
        path: z.path.clone(),
        identifier,
        kind,
        layers,
        time,
        properties: Arc::new(Value::Object(properties)),
        warnings: Vec::new(),
    })
}

fn layer<'v>(l: &Members<'v>) -> Result<Layer<'v>, Issue> {
    let band = band(l, &ED269)?;
    let hp_value = l
        .get("horizontalProjection")
        .ok_or_else(|| l.whole("a layer needs a \"horizontalProjection\""))?;
    let hp = Members::object(hp_value, l.at("horizontalProjection"))?;
    let geometry = match hp.string("type")? {
        "Polygon" | "MultiPolygon" => Geometry::Standard(hp_value),
        "Circle" => Geometry::Circle {
            centre: hp.get("center").ok_or_else(|| hp.whole("a Circle needs \"center\": [lon, lat]"))?,
            centre_path: hp.at("center"),
            radius: positive(&hp, "radius")?,
        },
        other => {
            return Err(hp.issue(
                "type",
                format!("a horizontal projection is a Polygon, a MultiPolygon or a Circle, found \"{other}\""),
            ))
        }
    };
    Ok(Layer {
        path: hp.path.clone(),
        geometry,
        band: Some(band),
    })
}
