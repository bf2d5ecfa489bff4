//! Filed flights: `fileFlight` (a route or a plan flown at a speed, held as a predicted track)
//! and `conflicts` (the pairs of filed flights within each other's limit).

use super::convert::{options_from_js, text_of, to_js};
use super::live::touched_js;
use super::Field;
use crate::route::{
    json_text, read_route, ConflictInput, FileInput, FlightError, CONFLICT_OPTIONS, FILE_OPTIONS,
};
use serde::Serialize;
use wasm_bindgen::prelude::*;

/// One conflict as JavaScript gets it: times in ms since 1970.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct JsConflict<'a> {
    a: &'a str,
    b: &'a str,
    a_in_b: bool,
    b_in_a: bool,
    intervals: Vec<[f64; 2]>,
    max_value: f64,
    time: f64,
    positions: [[f64; 2]; 2],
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
    /// (format §8.2); `remove(id)` cancels it. Returns `{ bounds }`: where the field changed.
    #[wasm_bindgen(js_name = fileFlight, unchecked_return_type = "Touched")]
    pub fn file_flight(
        &mut self,
        id: &str,
        #[wasm_bindgen(unchecked_param_type = "RouteInput | Plan")] route: JsValue,
        #[wasm_bindgen(unchecked_param_type = "FileFlightOptions")] options: JsValue,
    ) -> Result<JsValue, JsValue> {
        let o: FileInput = options_from_js(options, "fileFlight", FILE_OPTIONS)?;
        let request = o.resolve()?;
        let text = text_of(&route, "a route", "a route")?;
        let positions = read_route(&json_text(&text, "a route")?)?;
        let touched = self.inner.file_flight(id, &positions, &request)?;
        touched_js(&touched, None)
    }

    /// The pairs of filed flights of which one comes into the other's field at a value at or
    /// above `limit` (default 1), sorted by ids, each pair once (format §8.2).
    #[wasm_bindgen(unchecked_return_type = "Conflict[]")]
    pub fn conflicts(
        &self,
        #[wasm_bindgen(unchecked_optional_param_type = "ConflictOptions | null")] options: JsValue,
    ) -> Result<JsValue, JsValue> {
        let o: ConflictInput = options_from_js(options, "conflicts", CONFLICT_OPTIONS)?;
        let found = self.inner.conflicts(o.resolve()?);
        let ms = |t: f64| t * 1000.0;
        let out: Vec<JsConflict> = found
            .iter()
            .map(|c| JsConflict {
                a: &c.a,
                b: &c.b,
                a_in_b: c.a_in_b,
                b_in_a: c.b_in_a,
                intervals: c.intervals.iter().map(|&(s, e)| [ms(s), ms(e)]).collect(),
                max_value: c.max_value,
                time: ms(c.time),
                positions: c.positions.map(|p| [p.x, p.y]),
            })
            .collect();
        Ok(to_js(&out)?)
    }
}
