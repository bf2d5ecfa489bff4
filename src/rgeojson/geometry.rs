//! RGeoJSON geometry objects → unit parts in local frames (format §1–3).

use super::path::Path;
use super::read::{array, describe, is_matrix, matrix, position, positions};
use super::ring::polygon;
use crate::error::Issue;
use crate::field::shape::{Ellipse, Point, Rect, Segment, Shape};
use crate::field::{Metric, Part};
use crate::geo::{Aabb, CoordMode, Frame};
use glam::DVec2;
use serde_json::Value;

/// Every geometry type RGeoJSON accepts.
pub const GEOMETRY_TYPES: [&str; 11] = [
    "Point",
    "MultiPoint",
    "LineString",
    "MultiLineString",
    "Rectangle",
    "MultiRectangle",
    "Ellipse",
    "MultiEllipse",
    "Polygon",
    "MultiPolygon",
    "GeometryCollection",
];

/// How geometries are read: coordinate mode, nesting limit and the resource limits.
pub struct Reader {
    pub mode: CoordMode,
    /// Deepest GeometryCollection nesting accepted.
    pub max_depth: usize,
}

impl Reader {
    /// Reads geometry `v` at `path` into parts (appended to `out`, unit index 0; the caller
    /// sets it) and warnings for what it repaired (appended to `warnings`; format §1.7).
    /// `inherited` is the repulsion used when the geometry has none of its own.
    pub fn geometry(
        &self,
        v: &Value,
        path: &Path,
        inherited: Metric,
        depth: usize,
        out: &mut Vec<Part>,
        warnings: &mut Vec<Issue>,
    ) -> Result<(), Issue> {
        let Value::Object(obj) = v else {
            return Err(path.issue(format!("expected a geometry object, found {}", describe(v))));
        };
        let kind = match obj.get("type") {
            Some(Value::String(s)) => s.as_str(),
            Some(other) => {
                let p = path.key("type");
                return Err(p.issue(format!(
                    "\"type\" must be a string, found {}",
                    describe(other)
                )));
            }
            None => return Err(path.issue("geometry has no \"type\" member")),
        };
        let metric = match obj.get("repulsion") {
            Some(a) => {
                let p = path.key("repulsion");
                Metric::new(matrix(a, &p, "repulsion")?).map_err(|m| p.issue(m))?
            }
            None => inherited,
        };
        if kind == "GeometryCollection" {
            let geometries = obj.get("geometries");
            return self.collection(geometries, path, metric, depth, out, warnings);
        }
        let cp = path.key("coordinates");
        let Some(coords) = obj.get("coordinates") else {
            if GEOMETRY_TYPES.contains(&kind) {
                return Err(path.issue(format!("{kind} has no \"coordinates\" member")));
            }
            return Err(unknown_type(path, kind));
        };
        let shape = || {
            obj.get("shape").ok_or_else(|| {
                path.issue(format!(
                    "{kind} needs a \"shape\" member (its 2×2 matrix B)"
                ))
            })
        };
        let sp = path.key("shape");
        let mode = self.mode;
        let mut push = |frame: Frame, shape: Shape| {
            out.push(Part::new(frame, shape, metric));
        };
        match kind {
            "Point" => {
                let (f, s) = point(position(coords, &cp, mode)?, mode);
                push(f, s);
            }
            "MultiPoint" => {
                for c in positions(coords, &cp, mode, 1, "MultiPoint")? {
                    let (f, s) = point(c, mode);
                    push(f, s);
                }
            }
            "LineString" => line(
                &positions(coords, &cp, mode, 2, "LineString")?,
                mode,
                &mut push,
            ),
            "MultiLineString" => {
                for (i, l) in non_empty(coords, &cp, "MultiLineString")?
                    .iter()
                    .enumerate()
                {
                    line(
                        &positions(l, &cp.index(i), mode, 2, "a LineString")?,
                        mode,
                        &mut push,
                    );
                }
            }
            "Rectangle" => {
                let (f, s) = rect(coords, &cp, mode)?;
                push(f, s);
            }
            "MultiRectangle" => {
                for (i, r) in non_empty(coords, &cp, "MultiRectangle")?.iter().enumerate() {
                    let (f, s) = rect(r, &cp.index(i), mode)?;
                    push(f, s);
                }
            }
            "Ellipse" => {
                let c = position(coords, &cp, mode)?;
                let (f, s) = ellipse(c, shape()?, &sp, mode)?;
                push(f, s);
            }
            "MultiEllipse" => {
                let centres = positions(coords, &cp, mode, 1, "MultiEllipse")?;
                let b = shape()?;
                if is_matrix(b) {
                    for c in centres {
                        let (f, s) = ellipse(c, b, &sp, mode)?;
                        push(f, s);
                    }
                } else {
                    let shapes = array(b, &sp, "one shape matrix per ellipse")?;
                    if shapes.len() != centres.len() {
                        return Err(sp.issue(format!(
                            "MultiEllipse has {} centres but {} shape matrices",
                            centres.len(),
                            shapes.len()
                        )));
                    }
                    for (i, (c, b)) in centres.into_iter().zip(shapes).enumerate() {
                        let (f, s) = ellipse(c, b, &sp.index(i), mode)?;
                        push(f, s);
                    }
                }
            }
            "Polygon" => polygon(coords, &cp, mode, &mut push, warnings)?,
            "MultiPolygon" => {
                for (i, p) in non_empty(coords, &cp, "MultiPolygon")?.iter().enumerate() {
                    polygon(p, &cp.index(i), mode, &mut push, warnings)?;
                }
            }
            other => return Err(unknown_type(path, other)),
        }
        Ok(())
    }

    fn collection(
        &self,
        geometries: Option<&Value>,
        path: &Path,
        metric: Metric,
        depth: usize,
        out: &mut Vec<Part>,
        warnings: &mut Vec<Issue>,
    ) -> Result<(), Issue> {
        if depth >= self.max_depth {
            return Err(path.issue(format!(
                "GeometryCollection nesting is deeper than {} levels",
                self.max_depth
            )));
        }
        let gp = path.key("geometries");
        let Some(g) = geometries else {
            return Err(path.issue("GeometryCollection has no \"geometries\" member"));
        };
        for (i, child) in non_empty(g, &gp, "GeometryCollection")?.iter().enumerate() {
            self.geometry(child, &gp.index(i), metric, depth + 1, out, warnings)?;
        }
        Ok(())
    }
}

/// The positions a geometry holds (arrays of numbers under `coordinates`, through
/// GeometryCollections), whatever its validity: the size it would load at.
pub fn count_positions(v: &Value) -> usize {
    fn leaves(v: &Value) -> usize {
        match v {
            Value::Array(a) if a.first().is_some_and(Value::is_number) => 1,
            Value::Array(a) => a.iter().map(leaves).fold(0, usize::saturating_add),
            _ => 0,
        }
    }
    let coordinates = v.get("coordinates").map_or(0, leaves);
    let members = match v.get("geometries") {
        Some(Value::Array(g)) => g.iter().map(count_positions).fold(0, usize::saturating_add),
        _ => 0,
    };
    coordinates.saturating_add(members)
}

fn unknown_type(path: &Path, kind: &str) -> Issue {
    path.key("type").issue(format!(
        "unknown geometry type \"{kind}\"; expected one of {}",
        GEOMETRY_TYPES.join(", ")
    ))
}

pub(super) fn non_empty<'v>(v: &'v Value, path: &Path, what: &str) -> Result<&'v [Value], Issue> {
    let a = array(v, path, &format!("{what} coordinates"))?;
    if a.is_empty() {
        return Err(path.issue(format!("{what} is empty: it restricts nothing")));
    }
    Ok(a)
}

pub(super) fn frame_of(mode: CoordMode, points: impl IntoIterator<Item = DVec2>) -> Frame {
    let centre = Aabb::of_points(points).map_or(DVec2::ZERO, Aabb::centre);
    Frame::at(mode, centre)
}

/// The part of a point at `c` with repulsion `metric`.
pub fn point_part(c: DVec2, mode: CoordMode, metric: Metric) -> Part {
    let (f, s) = point(c, mode);
    Part::new(f, s, metric)
}

pub(super) fn point(c: DVec2, mode: CoordMode) -> (Frame, Shape) {
    (Frame::at(mode, c), Shape::Point(Point { c: DVec2::ZERO }))
}

/// Each segment of a line is its own part, in the frame of its own bounding box.
pub(super) fn line(pts: &[DVec2], mode: CoordMode, push: &mut impl FnMut(Frame, Shape)) {
    for w in pts.windows(2) {
        let f = frame_of(mode, [w[0], w[1]]);
        push(
            f,
            Shape::Segment(Segment::new(f.to_local(w[0]), f.to_local(w[1]))),
        );
    }
}

fn rect(v: &Value, path: &Path, mode: CoordMode) -> Result<(Frame, Shape), Issue> {
    let c = positions(v, path, mode, 2, "a Rectangle")?;
    if c.len() != 2 {
        return Err(path.issue(format!(
            "a Rectangle has exactly 2 positions (opposite corners), found {}",
            c.len()
        )));
    }
    let f = frame_of(mode, [c[0], c[1]]);
    Ok((
        f,
        Shape::Rect(Rect::new(f.to_local(c[0]), f.to_local(c[1]))),
    ))
}

fn ellipse(c: DVec2, b: &Value, path: &Path, mode: CoordMode) -> Result<(Frame, Shape), Issue> {
    let e = Ellipse::new(DVec2::ZERO, matrix(b, path, "shape")?).map_err(|m| path.issue(m))?;
    Ok((Frame::at(mode, c), Shape::Ellipse(e)))
}
