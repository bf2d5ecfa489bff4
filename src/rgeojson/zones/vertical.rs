//! Vertical limits of a zone's layer → an altitude band (format §9.3): a value with a unit of
//! measure (metres, feet, flight levels) and a reference (AGL, AMSL, WGS 84; `STD`, standard
//! pressure, as AMSL); `null` or absent: open.

use super::{found, Members};
use crate::altitude::{Band, Limit, Reference};
use crate::error::Issue;
use serde_json::Value;

/// Metres in a foot.
const FOOT: f64 = 0.3048;

/// A unit of measure's metres per unit: `m`, `ft`, `FL` (100 ft), any case.
fn metres_per(uom: &str) -> Option<f64> {
    match uom.to_ascii_uppercase().as_str() {
        "M" => Some(1.0),
        "FT" => Some(FOOT),
        "FL" => Some(100.0 * FOOT),
        _ => None,
    }
}

fn reference(name: &str) -> Option<Reference> {
    match name.to_ascii_uppercase().as_str() {
        "AGL" | "SFC" => Some(Reference::Ground),
        "AMSL" | "MSL" | "STD" => Some(Reference::MeanSea),
        "WGS84" => Some(Reference::Ellipsoid),
        _ => None,
    }
}

/// The names of a layer's members in one format.
pub struct Names {
    pub lower: &'static str,
    pub upper: &'static str,
    pub lower_reference: &'static str,
    pub upper_reference: &'static str,
    pub uom: &'static str,
}

/// ED-318 `layer`: `lower`, `upper`, `lowerReference`, `upperReference`, `uom`.
pub const ED318: Names = Names {
    lower: "lower",
    upper: "upper",
    lower_reference: "lowerReference",
    upper_reference: "upperReference",
    uom: "uom",
};

/// ED-269 `geometry[i]`: `lowerLimit`, `upperLimit`, `lowerVerticalReference`,
/// `upperVerticalReference`, `uomDimensions`.
pub const ED269: Names = Names {
    lower: "lowerLimit",
    upper: "upperLimit",
    lower_reference: "lowerVerticalReference",
    upper_reference: "upperVerticalReference",
    uom: "uomDimensions",
};

/// The band of the members `m` (the object at `path`); `uom` absent means metres.
pub fn band(m: &Members, names: &Names) -> Result<Band, Issue> {
    let uom = match m.get(names.uom) {
        None | Some(Value::Null) => 1.0,
        Some(Value::String(s)) => metres_per(s).ok_or_else(|| {
            m.issue(
                names.uom,
                format!(
                    "unknown unit of measure {}; expected \"m\", \"ft\" or \"FL\"",
                    found(&Value::String(s.clone()))
                ),
            )
        })?,
        Some(other) => {
            return Err(m.issue(
                names.uom,
                format!("expected \"m\", \"ft\" or \"FL\", found {}", found(other)),
            ))
        }
    };
    let lower = limit(
        m,
        names.lower,
        names.lower_reference,
        uom,
        f64::NEG_INFINITY,
    )?;
    let upper = limit(m, names.upper, names.upper_reference, uom, f64::INFINITY)?;
    let comparable = lower.reference == upper.reference
        || (lower.reference != Reference::Ground && upper.reference != Reference::Ground);
    if comparable && lower.metres > upper.metres {
        return Err(m.issue(
            names.lower,
            format!(
                "the lower limit ({} m) is above the upper limit ({} m)",
                crate::math::num(lower.metres),
                crate::math::num(upper.metres)
            ),
        ));
    }
    Ok(Band { lower, upper })
}

/// One limit: a number (or a numeric string, as ED-269 files carry), `null`/absent for open
/// (`open` metres), and its reference (default AGL).
fn limit(m: &Members, key: &str, ref_key: &str, uom: f64, open: f64) -> Result<Limit, Issue> {
    let reference = match m.get(ref_key) {
        None | Some(Value::Null) => Reference::Ground,
        Some(Value::String(s)) => self::reference(s).ok_or_else(|| {
            m.issue(
                ref_key,
                format!("unknown vertical reference {}; expected \"AGL\", \"AMSL\", \"WGS84\" or \"STD\"", found(&Value::String(s.clone()))),
            )
        })?,
        Some(other) => {
            return Err(m.issue(ref_key, format!("expected \"AGL\", \"AMSL\" or \"WGS84\", found {}", found(other))))
        }
    };
    let value = match m.get(key) {
        None | Some(Value::Null) => None,
        Some(Value::Number(n)) => n.as_f64(),
        // Read as the JSON number it spells, by the parser that read every other number of
        // the document: `str::parse::<f64>` would link core's second float parser and its
        // 10 KB table of powers of five into the wasm.
        Some(Value::String(s)) => serde_json::from_str::<f64>(s.trim()).ok(),
        Some(_) => None,
    };
    let metres = match (m.get(key), value) {
        (None | Some(Value::Null), _) => open,
        (_, Some(v)) if v.is_finite() => v * uom,
        (Some(other), _) => {
            return Err(m.issue(
                key,
                format!("expected a number (or null: open), found {}", found(other)),
            ))
        }
    };
    Ok(Limit { metres, reference })
}
