//! Polygons and their rings (format §1.5). A ring of at least 3 distinct positions bounds an
//! area; a ring that collapsed to fewer (as simplified boundary files have) covers none, so it is
//! read as what it still is — the segment between its 2 distinct positions, or the point of its
//! one — with a warning: the feature loads, and that ring restricts exactly as a LineString or a
//! Point of those positions with the same repulsion would.

use super::geometry::{frame_of, line, non_empty, point};
use super::path::Path;
use super::read::positions;
use crate::error::Issue;
use crate::field::shape::{Polygon, Shape};
use crate::geo::{CoordMode, Frame};
use glam::DVec2;
use serde_json::Value;

/// One ring as read: an area's boundary, or its distinct positions (fewer than 3).
enum Ring {
    Area(Vec<DVec2>),
    Collapsed(Vec<DVec2>),
}

/// A polygon as rings `[[[x, y], …], …]`, or as one flat ring `[[x, y], …]` (Larp's files):
/// the rings that bound an area make one polygon part; each collapsed ring its segment or point.
pub fn polygon(
    v: &Value,
    path: &Path,
    mode: CoordMode,
    push: &mut impl FnMut(Frame, Shape),
    warnings: &mut Vec<Issue>,
) -> Result<(), Issue> {
    let a = non_empty(v, path, "Polygon")?;
    let flat = matches!(a.first().and_then(|p| p.get(0)), Some(Value::Number(_)));
    let mut areas = Vec::new();
    let mut collapsed = Vec::new();
    let mut take = |r: &Value, rp: &Path| -> Result<(), Issue> {
        match ring(r, rp, mode)? {
            Ring::Area(r) => areas.push(r),
            Ring::Collapsed(d) => {
                // The path is rendered only for a ring that needs a warning.
                warnings.push(Issue::warning(rp.render(), collapse_message(d.len())));
                collapsed.push(d);
            }
        }
        Ok(())
    };
    if flat {
        take(v, path)?;
    } else {
        for (i, r) in a.iter().enumerate() {
            take(r, &path.index(i))?;
        }
    }
    if !areas.is_empty() {
        let f = frame_of(mode, areas.iter().flatten().copied());
        let local: Vec<Vec<DVec2>> = areas
            .iter()
            .map(|r| r.iter().map(|&p| f.to_local(p)).collect())
            .collect();
        match Polygon::new(&local) {
            Some(p) => push(f, Shape::Polygon(p)),
            None => return Err(path.issue("Polygon has no positions")),
        }
    }
    for d in &collapsed {
        match d.as_slice() {
            [c] => {
                let (f, s) = point(*c, mode);
                push(f, s);
            }
            _ => line(d, mode, push),
        }
    }
    Ok(())
}

fn collapse_message(distinct: usize) -> String {
    let read_as = if distinct == 1 {
        "the point at its one position"
    } else {
        "the segment between them"
    };
    format!(
        "a polygon ring needs at least 3 distinct positions to bound an area, found {distinct}; read as {read_as}"
    )
}

/// A linear ring (the closing position is optional), or its distinct positions when fewer than 3.
fn ring(v: &Value, path: &Path, mode: CoordMode) -> Result<Ring, Issue> {
    // At least one position: an empty ring is no place at all.
    let mut r = positions(v, path, mode, 1, "a polygon ring")?;
    if r.len() > 3 && r.first() == r.last() {
        r.pop();
    }
    // Up to three distinct positions are enough to know (one pass, no copy).
    let mut seen: Vec<DVec2> = Vec::with_capacity(3);
    for &p in &r {
        if seen.len() == 3 {
            break;
        }
        if !seen.contains(&p) {
            seen.push(p);
        }
    }
    Ok(if seen.len() < 3 {
        Ring::Collapsed(seen)
    } else {
        Ring::Area(r)
    })
}
