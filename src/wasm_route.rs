//! The JavaScript binding of routes (`checkRoute`, `planRoute`): translation only.

use crate::route::{
    plan_feature, profile_samples, read_position, read_route, validate_when, CheckOptions,
    PlanOptions, RouteProfile, Timing, When,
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
    "profile",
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
    profile: Option<f64>,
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
    crate::rgeojson::strict::from_str(&text)
        .map_err(|e| JsError::new(&format!("{what} is not JSON: {e}")))
}

fn err(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

/// What `checkRoute`'s options ask for, read and checked.
pub(crate) struct CheckCall {
    opts: CheckOptions,
    when: When,
    altitude: Option<f64>,
    profile: Option<usize>,
}

/// `checkRoute`'s options, read and checked (everything but the route).
pub(crate) fn check_options(options: JsValue) -> Result<CheckCall, JsError> {
    let o: JsCheckOptions = options_from_js(options, "checkRoute", CHECK_OPTIONS)?;
    let d = CheckOptions::default();
    let opts = CheckOptions {
        limit: o.limit.unwrap_or(d.limit),
        lambda: o.lambda.unwrap_or(d.lambda),
        rel_tol: o.tolerance.unwrap_or(d.rel_tol),
    };
    let when = when_of(&o.time, &o.departure, o.speed, "checkRoute")?;
    opts.validate().map_err(err)?;
    validate_when(when, o.altitude).map_err(err)?;
    let profile = o.profile.map(profile_samples).transpose().map_err(err)?;
    Ok(CheckCall {
        opts,
        when,
        altitude: o.altitude,
        profile,
    })
}

/// What `planRoute`'s options ask for, read and checked (the callback apart).
pub(crate) struct PlanCall<'a> {
    opts: PlanOptions<'a>,
    when: When,
    altitude: Option<f64>,
    on_progress: Option<js_sys::Function>,
}

/// `planRoute`'s options, read and checked (everything but the positions).
pub(crate) fn plan_options<'a>(options: JsValue) -> Result<PlanCall<'a>, JsError> {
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
    let opts = PlanOptions {
        limit: o.limit.unwrap_or(d.limit),
        lambda: o.lambda.unwrap_or(d.lambda),
        resolution: o.resolution,
        margin: o.margin,
        max_cells,
        ..d
    };
    let when = when_of(&o.time, &o.departure, o.speed, "planRoute")?;
    opts.validate().map_err(err)?;
    validate_when(when, o.altitude).map_err(err)?;
    Ok(PlanCall {
        opts,
        when,
        altitude: o.altitude,
        on_progress,
    })
}

/// `{ distance, value }` as two Float64Arrays.
fn profile_js(p: &RouteProfile) -> Result<JsValue, JsError> {
    let obj = js_sys::Object::new();
    let set = |k: &str, v: &[f64]| {
        js_sys::Reflect::set(&obj, &k.into(), &js_sys::Float64Array::from(v).into())
            .map_err(|_| JsError::new("cannot build the profile"))
    };
    set("distance", &p.distance)?;
    set("value", &p.value)?;
    Ok(obj.into())
}

#[wasm_bindgen]
impl Field {
    /// `{ length, energy, risk, cost, maxValue, compliant, violations }` of a route (a GeoJSON
    /// LineString, a Feature holding one, or an array of positions). With `profile: n`, also
    /// `profile: { distance, value }` (Float64Arrays): Ω at n points evenly spaced along the
    /// route, distances from the start as `length` measures them, in the field the check
    /// uses (flown: the units active when the drone is there).
    #[wasm_bindgen(js_name = checkRoute)]
    pub fn check_route(&self, route: JsValue, options: JsValue) -> Result<JsValue, JsError> {
        let c = check_options(options)?;
        let positions = read_route(&json_of(&route, "a route")?).map_err(err)?;
        let report = match (c.when, c.altitude) {
            (When::Fixed(None), None) => self.inner.check_route(&positions, &c.opts),
            (when, alt) => self.inner.check_route_timed(&positions, &c.opts, when, alt),
        }
        .map_err(err)?;
        let out = to_js(&report)?;
        if let Some(n) = c.profile {
            let profile = self
                .inner
                .route_profile(&positions, n, c.when, c.altitude)
                .map_err(err)?;
            js_sys::Reflect::set(&out, &"profile".into(), &profile_js(&profile)?)
                .map_err(|_| JsError::new("cannot add the profile to the report"))?;
        }
        Ok(out)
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
        let PlanCall {
            mut opts,
            when,
            altitude,
            on_progress,
        } = plan_options(options)?;
        let from = read_position(&json_of(&from, "a start position")?, "the start").map_err(err)?;
        let to = read_position(&json_of(&to, "a goal position")?, "the goal").map_err(err)?;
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
        let result = self
            .inner
            .plan_route_timed(from, to, &mut opts, when, altitude);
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
