//! An ED-318 GeoZone feature → [`Zone`] (format §9.2): `properties.identifier`, the zone type
//! `properties.type` (or `restriction`), `properties.limitedApplicability`, and a geometry —
//! Polygon, MultiPolygon, a Point with an `extent` of `subType` Circle and its `radius` in
//! metres, or a GeometryCollection of these — each with its vertical `layer`.

use super::applicability::applicability;
use super::vertical::{band, ED318};
use super::{found, position_of, Geometry, Layer, Members, Zone};
use crate::altitude::Band;
use crate::error::Issue;
use serde_json::Value;
use std::sync::Arc;

/// The zone of feature `v` at `path`.
pub fn zone(v: &Value, path: String) -> Result<Zone<'_>, Issue> {
    let f = Members::object(v, path)?;
    match f.get("type") {
        Some(Value::String(t)) if t == "Feature" => {}
        other => {
            return Err(f.issue(
                "type",
                format!(
                    "expected \"Feature\", found {}",
                    other.map_or("nothing".into(), found)
                ),
            ))
        }
    }
    let props_value = f.get("properties").unwrap_or(&Value::Null);
    let p = Members::object(props_value, f.at("properties"))?;
    let identifier = p.string("identifier")?.to_string();
    let kind_key = if p.get("type").is_none() && p.get("restriction").is_some() {
        "restriction"
    } else {
        "type"
    };
    let kind = p.zone_type(kind_key)?;
    let mut warnings = Vec::new();
    if p.get(kind_key).and_then(Value::as_str) == Some("REQ_AUTHORISATION") {
        warnings.push(Issue::warning(
            p.at(kind_key),
            "\"REQ_AUTHORISATION\" is ED-269's spelling; ED-318 writes \"REQ_AUTHORIZATION\" (read as that)",
        ));
    }
    untagged_texts(&p, &mut warnings);
    let geometry = f
        .get("geometry")
        .filter(|g| !g.is_null())
        .ok_or_else(|| f.whole("a zone needs a \"geometry\""))?;
    let mut layers = Vec::new();
    read_geometry(geometry, f.at("geometry"), None, true, &mut layers)?;
    let time = applicability(&p, "limitedApplicability", position_of(&layers))?;
    Ok(Zone {
        path: f.path.clone(),
        identifier,
        kind,
        layers,
        time,
        properties: Arc::new(props_value.clone()),
        warnings,
    })
}

/// Warnings for localized texts (`name`, `message`, `reason`… as `[{ text, lang }]`) without
/// their `lang`: kept, in no stated language.
fn untagged_texts(p: &Members, warnings: &mut Vec<Issue>) {
    for key in ["name", "message", "otherReasonInfo"] {
        let Some(Value::Array(items)) = p.get(key) else {
            continue;
        };
        for (i, item) in items.iter().enumerate() {
            if let Value::Object(text) = item {
                if text.contains_key("text") && !text.contains_key("lang") {
                    warnings.push(Issue::warning(
                        format!("{}[{i}]", p.at(key)),
                        "a localized text without \"lang\"; kept, in no stated language",
                    ));
                }
            }
        }
    }
}

/// Geometry `v` at `path` → its layers; `inherited`: the band of the enclosing collection.
fn read_geometry<'v>(
    v: &'v Value,
    path: String,
    inherited: Option<Band>,
    may_nest: bool,
    out: &mut Vec<Layer<'v>>,
) -> Result<(), Issue> {
    let g = Members::object(v, path)?;
    let own = match g.get("layer") {
        None | Some(Value::Null) => inherited,
        Some(l) => Some(band(&Members::object(l, g.at("layer"))?, &ED318)?),
    };
    let kind = g.string("type")?;
    match kind {
        "Polygon" | "MultiPolygon" => out.push(Layer {
            path: g.path.clone(),
            geometry: Geometry::Standard(v),
            band: own,
        }),
        "Point" => out.push(circle(&g, own)?),
        "GeometryCollection" if may_nest => {
            let list = g.array("geometries")?.ok_or_else(|| g.whole("a GeometryCollection needs \"geometries\""))?;
            if list.is_empty() {
                return Err(g.issue("geometries", "no geometry: a zone needs at least one"));
            }
            for (i, item) in list.iter().enumerate() {
                read_geometry(item, format!("{}.geometries[{i}]", g.path), own, false, out)?;
            }
        }
        other => {
            return Err(g.issue(
                "type",
                format!("a zone's geometry is a Polygon, a MultiPolygon, a Point with a Circle extent or a GeometryCollection of them, found \"{other}\""),
            ))
        }
    }
    Ok(())
}

/// A Point with `extent: { "subType": "Circle", "radius": metres }`.
fn circle<'v>(g: &Members<'v>, band: Option<Band>) -> Result<Layer<'v>, Issue> {
    let e = g.get("extent").ok_or_else(|| {
        g.whole("a Point zone needs an \"extent\" of subType Circle with its radius")
    })?;
    let e = Members::object(e, g.at("extent"))?;
    if e.string("subType")? != "Circle" {
        return Err(e.issue("subType", "the only extent ED-318 defines is \"Circle\""));
    }
    let radius = positive(&e, "radius")?;
    let centre = g
        .get("coordinates")
        .ok_or_else(|| g.whole("a Point needs \"coordinates\""))?;
    Ok(Layer {
        path: g.path.clone(),
        geometry: Geometry::Circle {
            centre,
            centre_path: g.at("coordinates"),
            radius,
        },
        band,
    })
}

/// Member `key`: a finite number > 0.
pub fn positive(m: &Members, key: &str) -> Result<f64, Issue> {
    match m.get(key) {
        Some(Value::Number(n)) if n.as_f64().is_some_and(|r| r > 0.0 && r.is_finite()) => {
            Ok(n.as_f64().unwrap_or(0.0))
        }
        Some(other) => Err(m.issue(
            key,
            format!("expected a radius in metres > 0, found {}", found(other)),
        )),
        None => Err(m.whole(format!("a circle needs \"{key}\" (metres)"))),
    }
}
