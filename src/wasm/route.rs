//! `checkRoute` and `planRoute`: routes and positions as GeoJSON (text or objects), the
//! options as the core reads them, reports as plain data.

use super::convert::{options_from_js, set, text_of, to_js};
use super::error::ArgError;
use super::Field;
use crate::call_options::CallOptionsInput;
use crate::options::OptionError;
use crate::route::{
    json_text, plan_feature_3d, read_position_3d, read_route_3d, CheckRequest, PlanRequest,
    RouteProfile, When, CHECK_OPTIONS, PLAN_OPTIONS,
};
use glam::DVec2;
use wasm_bindgen::prelude::*;

/// `checkRoute`'s options, read and checked.
pub(super) fn check_options(options: JsValue) -> Result<CheckRequest, JsValue> {
    let o: CallOptionsInput = options_from_js(options, "checkRoute", CHECK_OPTIONS)?;
    Ok(o.check().resolve()?)
}

/// `planRoute`'s options, read and checked, and the `onProgress` callback.
pub(super) fn plan_options<'a>(
    options: JsValue,
) -> Result<(PlanRequest<'a>, Option<js_sys::Function>), JsValue> {
    let (options, on_progress) = take_on_progress(options)?;
    let o: CallOptionsInput = options_from_js(options.clone(), "planRoute", PLAN_OPTIONS)?;
    let mut input = o.plan();
    input.repulsion = super::flights::repulsion_of(&options)?;
    Ok((input.resolve()?, on_progress))
}

/// `onProgress` is a function, not data: taken out of a copy of the options before the rest
/// is read.
fn take_on_progress(options: JsValue) -> Result<(JsValue, Option<js_sys::Function>), OptionError> {
    let key: JsValue = "onProgress".into();
    let Some(obj) = options
        .dyn_ref::<js_sys::Object>()
        .filter(|o| js_sys::Reflect::has(o, &key).unwrap_or(false))
    else {
        return Ok((options, None));
    };
    let f = js_sys::Reflect::get(obj, &key).unwrap_or_default();
    let on_progress = match f.is_undefined() {
        true => None,
        false => Some(f.dyn_into().map_err(|_| OptionError::NotAFunction)?),
    };
    let copy = js_sys::Object::assign(&js_sys::Object::new(), obj);
    let _ = js_sys::Reflect::delete_property(&copy, &key);
    Ok((copy.into(), on_progress))
}

/// A route argument as JSON.
pub(super) fn route_json(route: &JsValue) -> Result<serde_json::Value, JsValue> {
    let text = text_of(route, "a route", "a route")?;
    Ok(json_text(&text, "a route")?)
}

/// A route argument as positions, and their altitudes when it has them.
fn route_of(route: &JsValue) -> Result<(Vec<DVec2>, Option<Vec<f64>>), JsValue> {
    Ok(read_route_3d(&route_json(route)?)?)
}

/// A start or goal argument as a position; `what` is "start" or "goal".
fn position_of(v: &JsValue, what: &'static str) -> Result<(DVec2, Option<f64>), JsValue> {
    let (text_what, name) = match what {
        "start" => ("a start position", "the start"),
        _ => ("a goal position", "the goal"),
    };
    let text = text_of(v, text_what, text_what)?;
    Ok(read_position_3d(&json_text(&text, text_what)?, name)?)
}

/// `{ distance, value }` as two Float64Arrays.
fn profile_js(p: &RouteProfile) -> Result<JsValue, ArgError> {
    let obj: JsValue = js_sys::Object::new().into();
    set(
        &obj,
        "distance",
        &js_sys::Float64Array::from(&p.distance[..]).into(),
    )?;
    set(
        &obj,
        "value",
        &js_sys::Float64Array::from(&p.value[..]).into(),
    )?;
    Ok(obj)
}

/// The message of a value `onProgress` threw.
fn thrown_message(e: &JsValue) -> String {
    e.as_string()
        .or_else(|| e.dyn_ref::<js_sys::Error>().map(|e| e.message().into()))
        .unwrap_or_else(|| "a non-error value".into())
}

#[wasm_bindgen]
impl Field {
    /// `{ length, energy, risk, cost, maxValue, compliant, violations }` of a route (a GeoJSON
    /// LineString, a Feature holding one, or an array of positions). With `profile: n`, also
    /// `profile: { distance, value }` (Float64Arrays): Ω at n points evenly spaced along the
    /// route, distances from the start as `length` measures them, in the field the check
    /// uses (flown: the units active when the drone is there).
    #[wasm_bindgen(js_name = checkRoute, unchecked_return_type = "CheckReport")]
    pub fn check_route(
        &self,
        #[wasm_bindgen(unchecked_param_type = "RouteInput")] route: JsValue,
        #[wasm_bindgen(unchecked_optional_param_type = "CheckOptions | null")] options: JsValue,
    ) -> Result<JsValue, JsValue> {
        let c = check_options(options)?;
        let (positions, alts) = route_of(&route)?;
        let report = match (c.heights(alts.as_deref())?, c.when, c.altitude) {
            (Some(z), when, _) => self.inner.check_route_3d(&positions, z, &c.options, when),
            (None, When::Fixed(None), None) => self.inner.check_route(&positions, &c.options),
            (None, when, alt) => self
                .inner
                .check_route_timed(&positions, &c.options, when, alt),
        }?;
        let out = to_js(&report)?;
        if let Some(n) = c.profile {
            let profile = self
                .inner
                .route_profile(&positions, n, c.when, c.altitude)?;
            set(&out, "profile", &profile_js(&profile)?)?;
        }
        Ok(out)
    }

    /// A GeoJSON `Feature<LineString>` from `from` to `to` (positions `[x, y]`; across
    /// `layers`, `[x, y, altitude]` when given) with the
    /// check's numbers in `properties`; throws with the reason when there is no route.
    #[wasm_bindgen(js_name = planRoute, unchecked_return_type = "Plan")]
    pub fn plan_route(
        &self,
        #[wasm_bindgen(unchecked_param_type = "PositionInput")] from: JsValue,
        #[wasm_bindgen(unchecked_param_type = "PositionInput")] to: JsValue,
        #[wasm_bindgen(unchecked_optional_param_type = "PlanOptions | null")] options: JsValue,
    ) -> Result<JsValue, JsValue> {
        let (mut plan, on_progress) = plan_options(options)?;
        let from = position_of(&from, "start")?;
        let to = position_of(&to, "goal")?;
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
            plan.options.progress = Some(&mut report);
        }
        let result = self.inner.plan_asked(from, to, &mut plan);
        if let Some(e) = thrown {
            return Err(ArgError::Thrown(thrown_message(&e)).into());
        }
        let p = result?;
        let climbed = (!p.altitudes.is_empty()).then_some(p.climbed);
        Ok(to_js(&plan_feature_3d(&p.plan, &p.altitudes, climbed))?)
    }
}
