//! Readers of JSON values into numbers, positions and matrices, with paths in their errors.

use super::path::Path;
use crate::error::Issue;
use crate::geo::{CoordMode, MAX_LATITUDE, MAX_PLANAR};
use crate::math::num;
use glam::DVec2;
use serde_json::{Map, Value};

/// A short description of a JSON value for messages: `a string "12"`, `null`, `an object`.
pub fn describe(v: &Value) -> String {
    match v {
        Value::Null => "null".into(),
        Value::Bool(b) => format!("{b}"),
        Value::Number(n) => format!("the number {n}"),
        Value::String(s) if s.chars().count() > 24 => {
            format!("a string \"{}…\"", s.chars().take(24).collect::<String>())
        }
        Value::String(s) => format!("a string \"{s}\""),
        Value::Array(a) => format!("an array of {}", a.len()),
        Value::Object(_) => "an object".into(),
    }
}

pub fn number(v: &Value, path: &Path) -> Result<f64, Issue> {
    match v {
        Value::Number(n) => match n.as_f64() {
            Some(x) if x.is_finite() => Ok(x),
            _ => Err(path.issue(format!("{n} is not a finite number"))),
        },
        Value::Null => Err(path
            .issue("expected a finite number, found null (NaN and Infinity become null in JSON)")),
        other => Err(path.issue(format!("expected a number, found {}", describe(other)))),
    }
}

pub fn array<'v>(v: &'v Value, path: &Path, what: &str) -> Result<&'v [Value], Issue> {
    match v {
        Value::Array(a) => Ok(a),
        other => Err(path.issue(format!(
            "expected {what} (an array), found {}",
            describe(other)
        ))),
    }
}

/// `[x, y]` or `[x, y, altitude]`; in `lonlat` mode checked against the valid ranges.
pub fn position(v: &Value, path: &Path, mode: CoordMode) -> Result<DVec2, Issue> {
    let a = array(v, path, "a position [x, y]")?;
    if a.len() < 2 || a.len() > 3 {
        return Err(path.issue(format!(
            "a position has 2 or 3 numbers ([x, y] or [x, y, altitude]), found {}",
            a.len()
        )));
    }
    let mut xy = [0.0; 2];
    for (k, slot) in xy.iter_mut().enumerate() {
        *slot = number(&a[k], &path.index(k))?;
    }
    if let Some(z) = a.get(2) {
        number(z, &path.index(2))?;
    }
    let p = DVec2::new(xy[0], xy[1]);
    if mode == CoordMode::Planar && p.abs().max_element() > MAX_PLANAR {
        return Err(path.issue(format!(
            "plane coordinates are at most {} in magnitude, found [{}, {}]",
            num(MAX_PLANAR),
            num(p.x),
            num(p.y)
        )));
    }
    if mode == CoordMode::LonLat {
        const HINT: &str = "if these are plane coordinates, load with coordinates: \"planar\"";
        if !(-180.0..=180.0).contains(&p.x) {
            return Err(path.issue(format!(
                "longitude {} is outside [-180, 180]; {HINT}",
                num(p.x)
            )));
        }
        if !(-MAX_LATITUDE..=MAX_LATITUDE).contains(&p.y) {
            return Err(path.issue(format!(
                "latitude {} is outside [-{m}, {m}] (Web Mercator); {HINT}",
                num(p.y),
                m = num(MAX_LATITUDE)
            )));
        }
    }
    Ok(p)
}

/// An array of at least `min` positions.
pub fn positions(
    v: &Value,
    path: &Path,
    mode: CoordMode,
    min: usize,
    what: &str,
) -> Result<Vec<DVec2>, Issue> {
    let a = array(v, path, what)?;
    if a.len() < min {
        return Err(path.issue(format!(
            "{what} needs at least {min} position{}, found {}",
            if min == 1 { "" } else { "s" },
            a.len()
        )));
    }
    a.iter()
        .enumerate()
        .map(|(i, p)| position(p, &path.index(i), mode))
        .collect()
}

/// Whether `v` looks like a 2×2 matrix (an array whose first element is an array of numbers).
pub fn is_matrix(v: &Value) -> bool {
    matches!(v.get(0).and_then(|r| r.get(0)), Some(Value::Number(_)))
}

/// A row-major 2×2 matrix `[[a11, a12], [a21, a22]]`.
pub fn matrix(v: &Value, path: &Path, name: &str) -> Result<[[f64; 2]; 2], Issue> {
    let shape_err = || {
        path.issue(format!(
            "{name} must be a 2×2 matrix [[a11, a12], [a21, a22]], found {}",
            describe(v)
        ))
    };
    let rows = array(v, path, name).map_err(|_| shape_err())?;
    if rows.len() != 2 {
        return Err(shape_err());
    }
    let mut m = [[0.0; 2]; 2];
    for (i, row) in rows.iter().enumerate() {
        let rp = path.index(i);
        let r = array(row, &rp, "a matrix row").map_err(|_| shape_err())?;
        if r.len() != 2 {
            return Err(rp.issue(format!(
                "{name} row {i} has {} entries; a 2×2 matrix has 2 per row",
                r.len()
            )));
        }
        for (j, x) in r.iter().enumerate() {
            m[i][j] = number(x, &rp.index(j))?;
        }
    }
    Ok(m)
}

/// A copy of `map` without the members `dropped` names. Built by insertion, not by removing
/// from a copy: a removal from serde_json's map links the B-tree's rebalancing (some 6 KB of
/// wasm) and a map collected from an iterator a sort routine.
pub fn without(map: &Map<String, Value>, dropped: &dyn Fn(&str) -> bool) -> Map<String, Value> {
    let mut out = Map::new();
    for (k, v) in map {
        if !dropped(k) {
            out.insert(k.clone(), v.clone());
        }
    }
    out
}
