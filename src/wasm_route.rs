//! The JavaScript binding of routes (`checkRoute`, `planRoute`): translation only.

use crate::route::{
    plan_feature, read_position, read_route, CheckOptions, PlanOptions, Timing, When,
};
use crate::wasm::{options_from_js, text_of, to_js, Field, JsTime};
use serde::Deserialize;
use wasm_bindgen::prelude::*;

const CHECK_OPTIONS: &[&str] = &[
    "limit",
    "lambda",
    "tolerance",
    "time",
    "departure",
    "speed",
    "altitude",
];
const PLAN_OPTIONS: &[&str] = &[
    "limit",
    "lambda",
    "resolution",
    "margin",
    "maxCells",
    "onProgress",
    "time",
    "departure",
    "speed",
    "altitude",
];

#[derive(Deserialize, Default)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
struct JsCheckOptions {
    limit: Option<f64>,
    lambda: Option<f64>,
    tolerance: Option<f64>,
    time: Option<JsTime>,
    departure: Option<JsTime>,
    speed: Option<f64>,
    altitude: Option<f64>,
}

#[derive(Deserialize, Default)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
struct JsPlanOptions {
    limit: Option<f64>,
    lambda: Option<f64>,
    resolution: Option<f64>,
    margin: Option<f64>,
    max_cells: Option<f64>,
    time: Option<JsTime>,
    departure: Option<JsTime>,
    speed: Option<f64>,
    altitude: Option<f64>,
}

/// `time` (one instant), or `departure` and `speed` (a flight), or neither; `what` names the
/// method in errors.
fn when_of(
    time: &Option<JsTime>,
    departure: &Option<JsTime>,
    speed: Option<f64>,
    what: &str,
) -> Result<When, JsError> {
    Ok(match (departure, speed, time) {
        (Some(_), _, Some(_)) => {
            return Err(JsError::new(&format!(
                "{what}: give time (one instant) or departure and speed (a flight), not both"
            )))
        }
        (Some(d), Some(speed), None) => When::Flown(Timing {
            departure: d.seconds("departure")?,
            speed,
        }),
        (Some(_), None, None) => {
            return Err(JsError::new(&format!(
                "{what}: departure needs speed (metres per second over the ground)"
            )))
        }
        (None, Some(_), _) => return Err(JsError::new(&format!("{what}: speed needs departure"))),
        (None, None, t) => When::Fixed(t.as_ref().map(|t| t.seconds("time")).transpose()?),
    })
}

/// A JS value as JSON (strings are parsed, objects stringified).
fn json_of(v: &JsValue, what: &str) -> Result<serde_json::Value, JsError> {
    let text = text_of(v, what, what)?;
    crate::strict_json::from_str(&text)
        .map_err(|e| JsError::new(&format!("{what} is not JSON: {e}")))
}

fn err(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

#[wasm_bindgen]
impl Field {
    /// `{ length, energy, risk, cost, maxValue, compliant, violations }` of a route (a GeoJSON
    /// LineString, a Feature holding one, or an array of positions).
    #[wasm_bindgen(js_name = checkRoute)]
    pub fn check_route(&self, route: JsValue, options: JsValue) -> Result<JsValue, JsError> {
        let o: JsCheckOptions = options_from_js(options, "checkRoute", CHECK_OPTIONS)?;
        let d = CheckOptions::default();
        let opts = CheckOptions {
            limit: o.limit.unwrap_or(d.limit),
            lambda: o.lambda.unwrap_or(d.lambda),
            rel_tol: o.tolerance.unwrap_or(d.rel_tol),
        };
        let positions = read_route(&json_of(&route, "a route")?).map_err(err)?;
        let when = when_of(&o.time, &o.departure, o.speed, "checkRoute")?;
        let report = match (when, o.altitude) {
            (When::Fixed(None), None) => self.inner.check_route(&positions, &opts),
            (when, alt) => self.inner.check_route_timed(&positions, &opts, when, alt),
        }
        .map_err(err)?;
        to_js(&report)
    }

    /// A GeoJSON `Feature<LineString>` from `from` to `to` (positions `[x, y]`) with the
    /// check's numbers in `properties`; throws with the reason when there is no route.
    #[wasm_bindgen(js_name = planRoute)]
    pub fn plan_route(
        &self,
        from: JsValue,
        to: JsValue,
        options: JsValue,
    ) -> Result<JsValue, JsError> {
        // `onProgress` is a function, not data: taken out before the options are read.
        let mut on_progress: Option<js_sys::Function> = None;
        let options = match options.dyn_ref::<js_sys::Object>() {
            Some(obj) if js_sys::Reflect::has(obj, &"onProgress".into()).unwrap_or(false) => {
                let f = js_sys::Reflect::get(obj, &"onProgress".into()).unwrap_or_default();
                if !f.is_undefined() {
                    on_progress = Some(f.dyn_into().map_err(|_| {
                        JsError::new("invalid planRoute option onProgress: expected a function")
                    })?);
                }
                let copy = js_sys::Object::assign(&js_sys::Object::new(), obj);
                let _ = js_sys::Reflect::delete_property(&copy, &"onProgress".into());
                copy.into()
            }
            _ => options,
        };
        let o: JsPlanOptions = options_from_js(options, "planRoute", PLAN_OPTIONS)?;
        let from = read_position(&json_of(&from, "a start position")?, "the start").map_err(err)?;
        let to = read_position(&json_of(&to, "a goal position")?, "the goal").map_err(err)?;
        let d = PlanOptions::default();
        let max_cells = match o.max_cells {
            Some(m) if !(m >= 1.0 && m.is_finite() && m.fract() == 0.0) => {
                return Err(JsError::new(&format!(
                    "invalid planRoute option maxCells: expected a positive integer, found {}",
                    crate::math::num(m)
                )))
            }
            Some(m) => m as usize,
            None => d.max_cells,
        };
        let mut opts = PlanOptions {
            limit: o.limit.unwrap_or(d.limit),
            lambda: o.lambda.unwrap_or(d.lambda),
            resolution: o.resolution,
            margin: o.margin,
            max_cells,
            ..d
        };
        // The callback gets the fraction of the grid searched; `false` cancels, and an
        // exception cancels and is passed on.
        let mut thrown: Option<JsValue> = None;
        let mut report = |fraction: f64| match &on_progress {
            None => true,
            Some(f) => match f.call1(&JsValue::NULL, &fraction.into()) {
                Ok(v) => v != JsValue::FALSE,
                Err(e) => {
                    thrown = Some(e);
                    false
                }
            },
        };
        if on_progress.is_some() {
            opts.progress = Some(&mut report);
        }
        let when = when_of(&o.time, &o.departure, o.speed, "planRoute")?;
        let result = self
            .inner
            .plan_route_timed(from, to, &mut opts, when, o.altitude);
        if let Some(e) = thrown {
            return Err(JsError::new(&format!(
                "planRoute: onProgress threw: {}",
                e.as_string()
                    .or_else(|| e.dyn_ref::<js_sys::Error>().map(|e| e.message().into()))
                    .unwrap_or_else(|| "a non-error value".into())
            )));
        }
        let plan = result.map_err(err)?;
        to_js(&plan_feature(&plan))
    }
}
