//! Routes as GeoJSON: reading a LineString (bare, in a Feature, or a plain array of positions)
//! and writing a plan as a `Feature<LineString>` with the check's numbers in `properties`.

use super::error::RouteError;
use super::{Plan, RouteReport};
use glam::DVec2;
use serde_json::Value;

/// One position `[x, y]` or `[x, y, z]` (the altitude is ignored); `what` names it in errors.
pub fn read_position(v: &Value, what: &str) -> Result<DVec2, RouteError> {
    Ok(read_position_3d(v, what)?.0)
}

/// One position `[x, y]` or `[x, y, z]` and its altitude `z` when it has one.
pub fn read_position_3d(v: &Value, what: &str) -> Result<(DVec2, Option<f64>), RouteError> {
    let bad = || {
        RouteError::NotARoute(format!(
            "{what} is not a position [x, y] or [x, y, altitude] of finite numbers, found {}",
            brief(v)
        ))
    };
    let a = v.as_array().ok_or_else(bad)?;
    if !(2..=3).contains(&a.len()) {
        return Err(bad());
    }
    let n = |k: usize| a.get(k).and_then(Value::as_f64).ok_or_else(bad);
    let z = if a.len() == 3 { Some(n(2)?) } else { None };
    Ok((DVec2::new(n(0)?, n(1)?), z))
}

/// What a value is, for "found …" (as the loader says it: no JSON writer in the wasm for this).
fn brief(v: &Value) -> String {
    match v {
        Value::Array(a) if a.len() <= 4 => {
            let items: Vec<String> = a.iter().map(crate::rgeojson::describe).collect();
            format!("[{}]", items.join(", "))
        }
        other => crate::rgeojson::describe(other),
    }
}

/// The positions of a route given as a LineString geometry, a Feature holding one, or an array
/// of positions.
pub fn read_route(v: &Value) -> Result<Vec<DVec2>, RouteError> {
    Ok(read_route_3d(v)?.0)
}

/// [`read_route`] and the route's altitudes: every position's third member, or none (a route
/// mixing `[x, y]` and `[x, y, z]` is an error naming the first position that differs).
pub fn read_route_3d(v: &Value) -> Result<(Vec<DVec2>, Option<Vec<f64>>), RouteError> {
    let coords = match v {
        Value::Array(_) => v,
        Value::Object(o) => match o.get("type").and_then(Value::as_str) {
            Some("LineString") => o
                .get("coordinates")
                .ok_or_else(|| RouteError::NotARoute("the LineString has no coordinates".into()))?,
            Some("Feature") => {
                let g = o
                    .get("geometry")
                    .filter(|g| !g.is_null())
                    .ok_or_else(|| RouteError::NotARoute("the Feature has no geometry".into()))?;
                if g.get("type").and_then(Value::as_str) != Some("LineString") {
                    return Err(RouteError::NotARoute(format!(
                        "the Feature's geometry is {}",
                        g.get("type").map_or("untyped".into(), brief)
                    )));
                }
                return read_route_3d(g);
            }
            Some(t) => return Err(RouteError::NotARoute(format!("found a {t}"))),
            None => return Err(RouteError::NotARoute("the object has no \"type\"".into())),
        },
        other => return Err(RouteError::NotARoute(format!("found {}", brief(other)))),
    };
    let list = coords
        .as_array()
        .ok_or_else(|| RouteError::NotARoute("coordinates are not an array".into()))?;
    let mut positions = Vec::with_capacity(list.len());
    let mut alts = Vec::with_capacity(list.len());
    for (i, p) in list.iter().enumerate() {
        let (xy, z) = read_position_3d(p, &format!("position {i}"))?;
        if i > 0 && z.is_some() != (alts.len() == i) {
            return Err(RouteError::NotARoute(format!(
                "position {i} has {} altitude and position 0 {}: give every position [x, y, altitude] or none",
                if z.is_some() { "an" } else { "no" },
                if z.is_some() { "has none" } else { "has one" }
            )));
        }
        positions.push(xy);
        alts.extend(z);
    }
    let alts = (!alts.is_empty() && alts.len() == positions.len()).then_some(alts);
    Ok((positions, alts))
}

/// The hovers of a route given as a plan: a Feature's `properties.waits` (format §5.5), each
/// `{ vertex, seconds }`; none for any other route or when the member is absent.
pub fn read_hovers(v: &Value) -> Result<Vec<super::Hover>, RouteError> {
    let waits = match v.get("properties").and_then(|p| p.get("waits")) {
        Some(w) if !w.is_null() && v.get("type").and_then(Value::as_str) == Some("Feature") => w,
        _ => return Ok(Vec::new()),
    };
    let bad = |at: String, w: &Value| {
        RouteError::NotARoute(format!(
            "properties.waits{at}: expected hovers {{ vertex, seconds }}, found {}",
            brief(w)
        ))
    };
    let list = waits.as_array().ok_or_else(|| bad(String::new(), waits))?;
    let mut out = Vec::with_capacity(list.len());
    for (i, w) in list.iter().enumerate() {
        let vertex = w.get("vertex").and_then(Value::as_u64);
        let seconds = w.get("seconds").and_then(Value::as_f64);
        match (vertex.and_then(|v| usize::try_from(v).ok()), seconds) {
            (Some(vertex), Some(seconds)) => out.push(super::Hover { vertex, seconds }),
            _ => return Err(bad(format!("[{i}]"), w)),
        }
    }
    Ok(out)
}

/// A LineString geometry.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct LineGeometry {
    #[serde(rename = "type")]
    pub kind: &'static str,
    /// `[x, y]`, or `[x, y, altitude]` for a plan across layers.
    pub coordinates: Vec<Vec<f64>>,
}

/// `properties` of a planned route: the check's numbers (camelCase) and the grid.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanProperties<'a> {
    /// Written member by member beside the others (not as a member `report`).
    pub report: &'a RouteReport,
    pub cells: usize,
    pub resolution: f64,
    /// Hovers of a space-time plan (absent when it has none).
    pub waits: &'a [super::Hover],
    /// Metres climbed and descended of a plan across layers (absent otherwise).
    pub climbed: Option<f64>,
}

impl serde::Serialize for PlanProperties<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let waits = !self.waits.is_empty();
        let len =
            RouteReport::MEMBERS + 2 + usize::from(waits) + usize::from(self.climbed.is_some());
        let mut out = s.serialize_struct("PlanProperties", len)?;
        self.report.serialize_members(&mut out)?;
        out.serialize_field("cells", &self.cells)?;
        out.serialize_field("resolution", &self.resolution)?;
        if waits {
            out.serialize_field("waits", self.waits)?;
        }
        if let Some(c) = self.climbed {
            out.serialize_field("climbed", &c)?;
        }
        out.end()
    }
}

/// A plan as a GeoJSON `Feature<LineString>`, ready to serialise. (serde_json writes an
/// infinite risk as `null`; the JS binding gives `Infinity`.)
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct PlanFeature<'a> {
    #[serde(rename = "type")]
    pub kind: &'static str,
    pub geometry: LineGeometry,
    pub properties: PlanProperties<'a>,
}

/// The GeoJSON feature of a plan.
pub fn plan_feature(p: &Plan) -> PlanFeature<'_> {
    plan_feature_3d(p, &[], None)
}

/// The GeoJSON feature of a plan whose positions have `altitudes` (none: 2-D), having
/// `climbed` metres.
pub fn plan_feature_3d<'a>(
    p: &'a Plan,
    altitudes: &[f64],
    climbed: Option<f64>,
) -> PlanFeature<'a> {
    PlanFeature {
        kind: "Feature",
        geometry: LineGeometry {
            kind: "LineString",
            coordinates: p
                .positions
                .iter()
                .enumerate()
                .map(|(i, q)| {
                    let mut c = vec![q.x, q.y];
                    c.extend(altitudes.get(i));
                    c
                })
                .collect(),
        },
        properties: PlanProperties {
            report: &p.report,
            cells: p.cells,
            resolution: p.resolution,
            waits: &p.waits,
            climbed,
        },
    }
}

/// JSON text (strict: an object with a key twice is an error) read as `what` — a route, a
/// start or goal position — for [`read_route`] and [`read_position`].
pub fn json_text(text: &str, what: &'static str) -> Result<Value, RouteError> {
    crate::strict_json::from_str(text).map_err(|e| RouteError::NotJson {
        what,
        detail: e.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::super::{Hover, Violation};
    use super::*;

    /// A plan's `properties` hold the check's members beside the grid's, in that order, and
    /// `waits` only when the plan hovers; the report alone writes the same members.
    #[test]
    fn plan_properties_hold_the_report_members_flat() {
        let report = RouteReport {
            length: 10.0,
            energy: 0.5,
            risk: 0.25,
            cost: 10.25,
            max_value: 0.4,
            compliant: true,
            violations: vec![Violation {
                segment: 1,
                unit: 2,
                collection: None,
                enter: 0.5,
                exit: 1.5,
                peak: 0.7,
            }],
        };
        let mut plan = Plan {
            positions: vec![DVec2::new(0.0, 0.0), DVec2::new(10.0, 0.0)],
            report,
            cells: 400,
            resolution: 0.5,
            expanded: 0,
            grid_cost: 0.0,
            evaluations: 0,
            waits: Vec::new(),
        };
        let members = r#""length":10.0,"energy":0.5,"risk":0.25,"cost":10.25,"maxValue":0.4,"compliant":true,"violations":[{"segment":1,"unit":2,"collection":null,"enter":0.5,"exit":1.5,"peak":0.7}]"#;
        let text = |p: &Plan| serde_json::to_string(&plan_feature(p)).unwrap();
        assert_eq!(
            text(&plan),
            format!(
                r#"{{"type":"Feature","geometry":{{"type":"LineString","coordinates":[[0.0,0.0],[10.0,0.0]]}},"properties":{{{members},"cells":400,"resolution":0.5}}}}"#
            )
        );
        plan.waits.push(Hover {
            vertex: 1,
            seconds: 4.0,
        });
        assert!(text(&plan)
            .ends_with(r#""cells":400,"resolution":0.5,"waits":[{"vertex":1,"seconds":4.0}]}}"#));
        assert_eq!(
            serde_json::to_string(&plan.report).unwrap(),
            format!("{{{members}}}")
        );
    }
}
