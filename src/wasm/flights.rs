//! Filed flights: `fileFlight` (a route or a plan flown at a speed, held as a predicted track)
//! and `conflicts` (the pairs of filed flights within each other's limit).

use super::convert::{options_from_js, set};
use super::error::ArgError;
use super::live::touched_js;
use super::load::matrix_of;
use super::route::route_json;
use super::Field;
use crate::call_options::CallOptionsInput;
use crate::route::{
    read_hovers, read_route, Conflict, ConflictInput, FileInput, FlightError, CONFLICT_OPTIONS,
    FILE_OPTIONS,
};
use wasm_bindgen::prelude::*;

/// One conflict as JavaScript gets it (times in ms since 1970), built member by member.
fn conflict_js(c: &Conflict) -> Result<JsValue, ArgError> {
    let o: JsValue = js_sys::Object::new().into();
    let pair = |x: f64, y: f64| JsValue::from(js_sys::Array::of2(&x.into(), &y.into()));
    let [pa, pb] = c.positions;
    let members: [(&str, JsValue); 9] = [
        ("a", c.a.as_str().into()),
        ("b", c.b.as_str().into()),
        ("aInB", c.a_in_b.into()),
        ("bInA", c.b_in_a.into()),
        ("start", (c.start * 1000.0).into()),
        ("end", (c.end * 1000.0).into()),
        ("maxValue", c.max_value.into()),
        ("time", (c.time * 1000.0).into()),
        (
            "positions",
            js_sys::Array::of2(&pair(pa.x, pa.y), &pair(pb.x, pb.y)).into(),
        ),
    ];
    for (key, value) in &members {
        set(&o, key, value)?;
    }
    Ok(o)
}

/// The `repulsion` member of `options` (of `fileFlight`, `planRoute`), read by the load's
/// matrix reader (one copy of it in the wasm); `None` when absent.
pub(super) fn repulsion_of(options: &JsValue) -> Result<Option<[[f64; 2]; 2]>, JsValue> {
    let repulsion = js_sys::Reflect::get(options, &"repulsion".into()).unwrap_or_default();
    match repulsion.is_undefined() || repulsion.is_null() {
        true => Ok(None),
        false => Ok(Some(matrix_of(repulsion, "repulsion")?)),
    }
}

impl From<FlightError> for JsValue {
    fn from(e: FlightError) -> JsValue {
        match e {
            FlightError::Route(e) => e.into(),
            FlightError::Field(e) => e.into(),
        }
    }
}

#[wasm_bindgen]
impl Field {
    /// Files flight `id`: `route` (a plan, a LineString, a Feature holding one, or positions)
    /// flown from `departure` at `speed` becomes a predicted track, replacing what `id` held
    /// (format §8.4); `remove(id)` cancels it. Returns `{ bounds }`: where the field changed.
    #[wasm_bindgen(js_name = fileFlight, unchecked_return_type = "Touched")]
    pub fn file_flight(
        &mut self,
        id: &str,
        #[wasm_bindgen(unchecked_param_type = "RouteInput | Plan")] route: JsValue,
        #[wasm_bindgen(unchecked_param_type = "FileFlightOptions")] options: JsValue,
    ) -> Result<JsValue, JsValue> {
        // `departure` and `speed` read by the options' one reader, `repulsion` by the load's
        // matrix reader (one copy of each in the wasm), against fileFlight's own names.
        let o: CallOptionsInput = options_from_js(options.clone(), "fileFlight", FILE_OPTIONS)?;
        let input = FileInput {
            departure: o.departure,
            speed: o.speed,
            repulsion: repulsion_of(&options)?,
        };
        let request = input.resolve()?;
        // A space-time plan hovers where its `properties.waits` say.
        let route = route_json(&route)?;
        let (positions, hovers) = (read_route(&route)?, read_hovers(&route)?);
        let touched = self
            .inner
            .file_flight_hovering(id, &positions, &hovers, &request)?;
        touched_js(&touched, None)
    }

    /// The pairs of filed flights of which one comes into the other's field at a value at or
    /// above `limit` (default 1), sorted by ids, each pair once (format §8.4).
    #[wasm_bindgen(unchecked_return_type = "Conflict[]")]
    pub fn conflicts(
        &self,
        #[wasm_bindgen(unchecked_optional_param_type = "ConflictOptions | null")] options: JsValue,
    ) -> Result<JsValue, JsValue> {
        // Its one option is checkRoute's `limit`: read by the options' one reader (one copy of
        // it in the wasm), against conflicts' own names.
        let o: CallOptionsInput = options_from_js(options, "conflicts", CONFLICT_OPTIONS)?;
        let o = ConflictInput { limit: o.limit };
        let out = js_sys::Array::new();
        for c in self.inner.conflicts(o.resolve()?) {
            out.push(&conflict_js(&c)?);
        }
        Ok(out.into())
    }
}
