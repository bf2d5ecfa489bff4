//! The standard-GeoJSON encoding of RGeoJSON (format §1.10): every geometry valid RFC 7946, and
//! what RFC 7946 has no member for kept where a GeoJSON store keeps it — in the feature's
//! `properties`, under [`MARKER`] (OGC API servers such as pygeoapi, PostGIS and MongoDB keep
//! a feature's properties but rebuild its geometry from the standard members only).
//!
//! The marker is the geometry's shadow: `{"type": RGeoJSON type, "shape"?, "repulsion"?,
//! "geometries"?}`. An Ellipse is its centre `Point` (a MultiEllipse its `MultiPoint`) with its
//! `shape` in the marker, as ED-318's circle is a Point with its extent; a Rectangle is its
//! `Polygon` (the closed 5-position ring of its corners, counter-clockwise) marked `Rectangle`;
//! a `repulsion` moves to the marker; a GeometryCollection's marker lists its members' markers
//! (`null` for a member with none). Read back, the marked geometry is the same RGeoJSON
//! geometry: a Rectangle unit, not a polygon unit, and the same field.

use super::geometry::GEOMETRY_TYPES;
use super::path::Path;
use super::read::{array, describe, number};
use crate::error::Issue;
use serde_json::{Map, Value};

/// The member of a feature's `properties` that says which RGeoJSON geometry its standard
/// geometry stands for.
pub const MARKER: &str = "rgeojson:geometry";

/// The members a marker may have.
const MARKER_MEMBERS: [&str; 4] = ["type", "shape", "repulsion", "geometries"];

/// The RGeoJSON geometry that standard geometry `g` and its `marker` stand for. `gp` and `mp`
/// are their paths, for the issues.
pub fn from_standard(g: &Value, gp: &Path, marker: &Value, mp: &Path) -> Result<Value, Issue> {
    let Value::Object(m) = marker else {
        return Err(mp.issue(format!(
            "expected {{\"type\": an RGeoJSON geometry type, …}}, found {}",
            describe(marker)
        )));
    };
    if let Some(k) = m.keys().find(|k| !MARKER_MEMBERS.contains(&k.as_str())) {
        return Err(mp.key(k).issue(format!(
            "unknown member \"{k}\"; a marker has {}",
            MARKER_MEMBERS.join(", ")
        )));
    }
    let kind = match m.get("type") {
        Some(Value::String(t)) if GEOMETRY_TYPES.contains(&t.as_str()) => t.as_str(),
        Some(other) => {
            return Err(mp.key("type").issue(format!(
                "expected one of {}, found {}",
                GEOMETRY_TYPES.join(", "),
                describe(other)
            )))
        }
        None => return Err(mp.issue("the marker has no \"type\"")),
    };
    let Value::Object(gobj) = g else {
        return Err(gp.issue(format!("expected a geometry object, found {}", describe(g))));
    };
    let standard = standard_type(kind);
    let found = gobj.get("type").and_then(Value::as_str).unwrap_or("");
    if found != standard {
        return Err(gp.key("type").issue(format!(
            "the marker says {kind}, whose standard form is a {standard}, but the geometry is {}",
            gobj.get("type").map_or("without a type".into(), describe)
        )));
    }
    let mut out = gobj.clone();
    out.insert("type".into(), Value::String(kind.into()));
    members_of(kind, &mut out, gp, m, mp)?;
    if let Some(r) = m.get("repulsion") {
        if gobj.get("repulsion").is_some_and(|own| own != r) {
            return Err(mp.key("repulsion").issue(
                "the geometry has a different repulsion of its own: which one is meant is unknown",
            ));
        }
        out.insert("repulsion".into(), r.clone());
    }
    Ok(Value::Object(out))
}

/// The members that make standard geometry `out` (its type already set to `kind`) the
/// RGeoJSON one: an Ellipse's shape, a Rectangle's corners, a collection's members.
fn members_of(
    kind: &str,
    out: &mut Map<String, Value>,
    gp: &Path,
    m: &Map<String, Value>,
    mp: &Path,
) -> Result<(), Issue> {
    let cp = gp.key("coordinates");
    let coords = || out.get("coordinates").unwrap_or(&Value::Null);
    match kind {
        "Ellipse" | "MultiEllipse" => {
            let shape = m
                .get("shape")
                .ok_or_else(|| mp.issue(format!("an {kind} marker needs its \"shape\"")))?;
            out.insert("shape".into(), shape.clone());
        }
        "Rectangle" => {
            let rect = corners(coords(), &cp)?;
            out.insert("coordinates".into(), rect);
        }
        "MultiRectangle" => {
            let polygons = array(coords(), &cp, "MultiPolygon coordinates")?;
            let mut rects = Vec::with_capacity(polygons.len());
            for (i, p) in polygons.iter().enumerate() {
                rects.push(corners(p, &cp.index(i))?);
            }
            out.insert("coordinates".into(), Value::Array(rects));
        }
        "GeometryCollection" => collection(out, gp, m, mp)?,
        _ => {}
    }
    Ok(())
}

/// The standard GeoJSON type of an RGeoJSON type.
fn standard_type(kind: &str) -> &str {
    match kind {
        "Ellipse" => "Point",
        "MultiEllipse" => "MultiPoint",
        "Rectangle" => "Polygon",
        "MultiRectangle" => "MultiPolygon",
        other => other,
    }
}

/// The members of a marked GeometryCollection, each with its own marker.
fn collection(
    out: &mut Map<String, Value>,
    gp: &Path,
    m: &Map<String, Value>,
    mp: &Path,
) -> Result<(), Issue> {
    let Some(markers) = m.get("geometries") else {
        return Ok(());
    };
    let mgp = mp.key("geometries");
    let markers = array(markers, &mgp, "one marker or null per member")?;
    let ggp = gp.key("geometries");
    let members = array(
        out.get("geometries").unwrap_or(&Value::Null),
        &ggp,
        "geometries",
    )?;
    if members.len() != markers.len() {
        return Err(mgp.issue(format!(
            "the GeometryCollection has {} members but its marker {}",
            members.len(),
            markers.len()
        )));
    }
    let mut read = Vec::with_capacity(members.len());
    for (i, (g, mk)) in members.iter().zip(markers).enumerate() {
        read.push(match mk {
            Value::Null => g.clone(),
            mk => from_standard(g, &ggp.index(i), mk, &mgp.index(i))?,
        });
    }
    out.insert("geometries".into(), Value::Array(read));
    Ok(())
}

/// `[[x0, y0], [x1, y1]]` of a Rectangle's standard Polygon: one ring whose 4 distinct
/// positions (a closing fifth optional) are the corners of their bounding box.
fn corners(v: &Value, path: &Path) -> Result<Value, Issue> {
    let bad = || {
        path.issue("a Rectangle's standard form is a Polygon of one ring: its 4 corners and the first again")
    };
    let rings = array(v, path, "Polygon coordinates")?;
    let [ring] = rings else { return Err(bad()) };
    let rp = path.index(0);
    let ring = array(ring, &rp, "a polygon ring")?;
    let mut xy = Vec::with_capacity(ring.len());
    for (i, p) in ring.iter().enumerate() {
        let pp = rp.index(i);
        let a = array(p, &pp, "a position [x, y]")?;
        let (Some(x), Some(y)) = (a.first(), a.get(1)) else {
            return Err(pp.issue("a position has 2 or 3 numbers"));
        };
        xy.push((number(x, &pp.index(0))?, number(y, &pp.index(1))?));
    }
    if xy.len() == 5 && xy.first() == xy.last() {
        xy.pop();
    }
    let lo = xy.iter().fold((f64::INFINITY, f64::INFINITY), |m, p| {
        (m.0.min(p.0), m.1.min(p.1))
    });
    let hi = xy
        .iter()
        .fold((f64::NEG_INFINITY, f64::NEG_INFINITY), |m, p| {
            (m.0.max(p.0), m.1.max(p.1))
        });
    let all = [lo, (hi.0, lo.1), hi, (lo.0, hi.1)];
    let mut seen = [false; 4];
    for p in &xy {
        match all.iter().position(|c| c == p) {
            Some(k) => seen[k] = true,
            None => return Err(bad()),
        }
    }
    if xy.len() != 4 || seen.contains(&false) {
        return Err(bad());
    }
    Ok(pairs(&[[lo.0, lo.1], [hi.0, hi.1]]))
}

/// Standard GeoJSON of RGeoJSON geometry `g` (already read without issue) and its marker, if it
/// needs one.
pub fn to_standard(g: &Value) -> (Value, Option<Value>) {
    let Value::Object(obj) = g else {
        return (g.clone(), None);
    };
    let kind = obj.get("type").and_then(Value::as_str).unwrap_or("");
    // The repulsion, and an ellipse's shape, move to the marker.
    let ellipse = matches!(kind, "Ellipse" | "MultiEllipse");
    let moved = |k: &str| k == "repulsion" || (ellipse && k == "shape");
    let mut out = super::read::without(obj, &moved);
    let mut marker = super::read::without(obj, &|k| !moved(k));
    out.insert("type".into(), Value::String(standard_type(kind).into()));
    let coords = obj.get("coordinates").unwrap_or(&Value::Null);
    match kind {
        "Rectangle" => {
            out.insert("coordinates".into(), rect_polygon(coords));
        }
        "MultiRectangle" => {
            let polygons = coords.as_array().map_or(&[][..], Vec::as_slice);
            let polygons = polygons.iter().map(rect_polygon).collect();
            out.insert("coordinates".into(), Value::Array(polygons));
        }
        "Polygon" => {
            out.insert("coordinates".into(), closed_rings(coords));
        }
        "MultiPolygon" => {
            let polygons = coords.as_array().map_or(&[][..], Vec::as_slice);
            out.insert(
                "coordinates".into(),
                Value::Array(polygons.iter().map(closed_rings).collect()),
            );
        }
        "GeometryCollection" => {
            let members = obj.get("geometries").and_then(Value::as_array);
            let (members, markers): (Vec<Value>, Vec<Option<Value>>) =
                members.into_iter().flatten().map(to_standard).unzip();
            if markers.iter().any(Option::is_some) {
                let markers = markers.into_iter().map(|m| m.unwrap_or(Value::Null));
                marker.insert("geometries".into(), Value::Array(markers.collect()));
            }
            out.insert("geometries".into(), Value::Array(members));
        }
        _ => {}
    }
    let needed = !marker.is_empty() || standard_type(kind) != kind;
    let marker = needed.then(|| {
        marker.insert("type".into(), Value::String(kind.into()));
        Value::Object(marker)
    });
    (Value::Object(out), marker)
}

/// The Polygon of a Rectangle's two corners: one closed ring, counter-clockwise.
fn rect_polygon(corners: &Value) -> Value {
    let xy = |i: usize, k: usize| {
        corners
            .get(i)
            .and_then(|p| p.get(k))
            .and_then(Value::as_f64)
            .unwrap_or(0.0)
    };
    let (x0, x1) = (xy(0, 0).min(xy(1, 0)), xy(0, 0).max(xy(1, 0)));
    let (y0, y1) = (xy(0, 1).min(xy(1, 1)), xy(0, 1).max(xy(1, 1)));
    let ring = pairs(&[[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]);
    Value::Array(vec![ring])
}

/// `[[x0, y0], [x1, y1], …]` (positions; a repulsion matrix's rows) as JSON, each number as
/// `json!` makes it (one not finite: `null`). Not `json!` itself: it converts each number by
/// `serde_json::to_value(…).unwrap()`, and that unwrap links the Debug formatting of
/// serde_json's error (with `str`'s escapes and their Unicode tables) into the wasm.
pub(super) fn pairs(p: &[[f64; 2]]) -> Value {
    Value::Array(
        p.iter()
            .map(|&[x, y]| Value::Array(vec![x.into(), y.into()]))
            .collect(),
    )
}

/// A polygon's rings, each closed (RFC 7946 §3.1.6), as nested rings (Larp's flat ring nested).
fn closed_rings(rings: &Value) -> Value {
    let Some(list) = rings.as_array() else {
        return rings.clone();
    };
    let flat = matches!(list.first().and_then(|p| p.get(0)), Some(Value::Number(_)));
    let close = |ring: &Value| -> Value {
        let mut r = ring.as_array().cloned().unwrap_or_default();
        if let (Some(first), Some(last)) = (r.first(), r.last()) {
            if first.get(0) != last.get(0) || first.get(1) != last.get(1) {
                r.push(first.clone());
            }
        }
        Value::Array(r)
    };
    if flat {
        Value::Array(vec![close(rings)])
    } else {
        Value::Array(list.iter().map(close).collect())
    }
}
