//! The JavaScript binding (format §6). Translation only: convert arguments, call one core
//! function, convert the result; typed core errors become JS `Error`s here.

use crate::geo::CoordMode;
use crate::raster::{Ramp, Scratch};
use crate::{Aabb, Combine, LoadOptions};
use glam::DVec2;
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use wasm_bindgen::prelude::*;
use wasm_bindgen::Clamped;

pub(crate) fn to_js<T: Serialize + ?Sized>(value: &T) -> Result<JsValue, JsError> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsError::new(&e.to_string()))
}

pub(crate) fn options_from_js<T: for<'de> Deserialize<'de> + Default>(
    v: JsValue,
    what: &str,
    allowed: &[&str],
) -> Result<T, JsError> {
    if v.is_undefined() || v.is_null() {
        return Ok(T::default());
    }
    // serde-wasm-bindgen reads only the fields it knows, so a misspelt option would pass
    // silently: check the keys here.
    if let Some(obj) = v.dyn_ref::<js_sys::Object>() {
        for key in js_sys::Object::keys(obj)
            .iter()
            .filter_map(|k| k.as_string())
        {
            if !allowed.contains(&key.as_str()) {
                return Err(JsError::new(&format!(
                    "unknown {what} option \"{key}\"; expected one of {}",
                    allowed.join(", ")
                )));
            }
        }
    }
    serde_wasm_bindgen::from_value(v)
        .map_err(|e| JsError::new(&format!("invalid {what} options: {e}")))
}

const LOAD_OPTIONS: &[&str] = &[
    "coordinates",
    "defaultRepulsion",
    "collectionRepulsion",
    "combine",
    "cutoff",
    "maxDepth",
    "maxBytes",
    "maxFeatures",
    "maxPositions",
];
const RENDER_OPTIONS: &[&str] = &["size", "ramp"];

/// A JS string as it is, an object as `JSON.stringify` writes it; `expected` and `what` name
/// the value in the errors (nothing given; an object that cannot be stringified).
pub(crate) fn text_of(v: &JsValue, expected: &str, what: &str) -> Result<String, JsError> {
    match v.as_string() {
        Some(s) => Ok(s),
        None if v.is_undefined() || v.is_null() => {
            Err(JsError::new(&format!("expected {expected}, found nothing")))
        }
        None => js_sys::JSON::stringify(v).map(String::from).map_err(|e| {
            JsError::new(&format!(
                "{what} cannot be read as JSON: {}",
                js_sys::Error::from(e).message()
            ))
        }),
    }
}

/// The options of `Field.fromRGeoJSON`, read and checked.
pub(crate) fn load_options(options: JsValue) -> Result<LoadOptions, JsError> {
    options_from_js::<JsLoadOptions>(options, "load", LOAD_OPTIONS)?.into_core()
}

/// The options of `renderTile` and `renderArea` that do not depend on the call: unknown keys,
/// types, the ramp and the tile size.
pub(crate) fn check_render_options(options: JsValue) -> Result<(), JsError> {
    let o: JsRenderOptions = options_from_js(options, "render", RENDER_OPTIONS)?;
    if let Some(ramp) = &o.ramp {
        ramp.to_core()?;
    }
    if let Some(size) = o.size {
        crate::raster::PixelGrid::tile(0, 0, 0, size).map_err(|e| JsError::new(&e.0))?;
    }
    Ok(())
}

/// Options of `Field.fromRGeoJSON`, as JavaScript spells them.
#[derive(Deserialize, Default)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
struct JsLoadOptions {
    coordinates: Option<String>,
    default_repulsion: Option<[[f64; 2]; 2]>,
    /// `{ name: matrix }`, read entry by entry below (a map type would add a B-tree to the wasm).
    #[serde(default, with = "serde_wasm_bindgen::preserve")]
    collection_repulsion: JsValue,
    combine: Option<String>,
    cutoff: Option<f64>,
    max_depth: Option<usize>,
    max_bytes: Option<usize>,
    max_features: Option<usize>,
    max_positions: Option<usize>,
}

impl JsLoadOptions {
    fn into_core(self) -> Result<LoadOptions, JsError> {
        let mut o = LoadOptions::default();
        if let Some(c) = self.coordinates {
            o.coordinates = CoordMode::parse(&c).ok_or_else(|| {
                JsError::new(&format!(
                    "invalid option coordinates: \"{c}\"; expected \"lonlat\" or \"planar\""
                ))
            })?;
        }
        if let Some(c) = self.combine {
            o.combine = Combine::parse(&c).ok_or_else(|| {
                JsError::new(&format!(
                    "invalid option combine: \"{c}\"; expected \"max\" or \"union\""
                ))
            })?;
        }
        o.default_repulsion = self.default_repulsion;
        if !(self.collection_repulsion.is_undefined() || self.collection_repulsion.is_null()) {
            let Some(obj) = self.collection_repulsion.dyn_ref::<js_sys::Object>() else {
                return Err(JsError::new(
                    "invalid option collectionRepulsion: expected an object { collection: [[a11, a12], [a21, a22]] }",
                ));
            };
            for entry in js_sys::Object::entries(obj).iter() {
                let pair = js_sys::Array::from(&entry);
                let name = pair.get(0).as_string().unwrap_or_default();
                let m: [[f64; 2]; 2] =
                    serde_wasm_bindgen::from_value(pair.get(1)).map_err(|e| {
                        JsError::new(&format!("invalid option collectionRepulsion.{name}: {e}"))
                    })?;
                o.collection_repulsion.push((name, m));
            }
        }
        if let Some(c) = self.cutoff {
            o.cutoff = c;
        }
        if let Some(d) = self.max_depth {
            o.max_depth = d;
        }
        if let Some(b) = self.max_bytes {
            o.max_bytes = b;
        }
        if let Some(f) = self.max_features {
            o.max_features = f;
        }
        if let Some(p) = self.max_positions {
            o.max_positions = p;
        }
        Ok(o)
    }
}

/// Options of `renderTile` and `renderArea`.
#[derive(Deserialize, Default)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
struct JsRenderOptions {
    size: Option<usize>,
    ramp: Option<JsRamp>,
}

/// A ramp by name, or colour stops `[[value, [r, g, b, a]], …]`.
#[derive(Deserialize, Clone, Debug, PartialEq)]
#[serde(untagged)]
enum JsRamp {
    Named(String),
    Stops(Vec<(f64, [f64; 4])>),
}

impl JsRamp {
    fn to_core(&self) -> Result<Ramp, JsError> {
        match self {
            JsRamp::Named(n) => Ramp::named(n).ok_or_else(|| {
                JsError::new(&format!("unknown ramp \"{n}\"; expected \"prototype\", \"heat\", \"viridis\" or colour stops [[value, [r, g, b, a]], …]"))
            }),
            JsRamp::Stops(s) => Ramp::from_stops(s).map_err(|e| JsError::new(&format!("invalid ramp: {e}"))),
        }
    }
}

/// The renderer's state kept between calls: the last ramp (its table) and scratch buffers.
#[derive(Debug, Default)]
struct RenderCache {
    ramp: Option<(JsRamp, Ramp)>,
    scratch: Scratch,
}

/// A potential field loaded from RGeoJSON.
#[wasm_bindgen]
#[derive(Debug)]
pub struct Field {
    pub(crate) inner: crate::Field,
    cache: RefCell<RenderCache>,
}

#[wasm_bindgen]
impl Field {
    /// Loads RGeoJSON text or a parsed object. Throws when nothing can be loaded; rejected
    /// features are listed in `issues`.
    #[wasm_bindgen(js_name = fromRGeoJSON)]
    pub fn from_rgeojson(input: JsValue, options: JsValue) -> Result<Field, JsError> {
        let options = load_options(options)?;
        let text = text_of(&input, "RGeoJSON text or an object", "the input object")?;
        crate::load_str(&text, &options)
            .map(|inner| Field {
                inner,
                cache: RefCell::default(),
            })
            .map_err(|e| JsError::new(&e.to_string()))
    }

    /// Features loaded (a Multi* or GeometryCollection feature counts once).
    #[wasm_bindgen(getter, js_name = unitCount)]
    pub fn unit_count(&self) -> u32 {
        self.inner.unit_count() as u32
    }

    /// `[{ path, message }]`, one per rejected feature.
    #[wasm_bindgen(getter)]
    pub fn issues(&self) -> Result<JsValue, JsError> {
        to_js(self.inner.issues())
    }

    /// `[{ path, kind, collection, id, properties }]`, one per unit (loaded, then temporary;
    /// `null` in the slot of a temporary unit removed since).
    #[wasm_bindgen(getter)]
    pub fn units(&self) -> Result<JsValue, JsError> {
        let units: Vec<Option<&crate::UnitInfo>> = self
            .inner
            .units()
            .iter()
            .map(|u| (!u.removed).then_some(u))
            .collect();
        to_js(&units)
    }

    /// `[{ name, loaded, rejected }]` per collection (`name` null outside LAR-backend input).
    #[wasm_bindgen(getter)]
    pub fn collections(&self) -> Result<JsValue, JsError> {
        to_js(self.inner.collection_counts())
    }

    /// `"lonlat"` or `"planar"`.
    #[wasm_bindgen(getter)]
    pub fn coordinates(&self) -> String {
        match self.inner.mode() {
            CoordMode::LonLat => "lonlat".into(),
            CoordMode::Planar => "planar".into(),
        }
    }

    /// Ω at one position.
    #[wasm_bindgen(js_name = valueAt)]
    pub fn value_at(&self, x: f64, y: f64) -> f64 {
        self.inner.value_at(DVec2::new(x, y))
    }

    /// Ω at `[x0, y0, x1, y1, …]`.
    pub fn sample(&self, xy: &[f64]) -> Result<Vec<f64>, JsError> {
        if xy.len() % 2 != 0 {
            return Err(JsError::new(&format!(
                "sample takes [x0, y0, x1, y1, …]: an even number of coordinates, found {}",
                xy.len()
            )));
        }
        Ok(self.inner.sample(xy))
    }

    /// `[dΩ/dx, dΩ/dy]` per metre (per plane unit).
    #[wasm_bindgen(js_name = gradientAt)]
    pub fn gradient_at(&self, x: f64, y: f64) -> Result<JsValue, JsError> {
        let g = self.inner.gradient_at(DVec2::new(x, y));
        to_js(&[g.x, g.y])
    }

    /// `[{ unit, value }]`: σ of each unit reaching this position.
    #[wasm_bindgen(js_name = unitsAt)]
    pub fn units_at(&self, x: f64, y: f64) -> Result<JsValue, JsError> {
        #[derive(Serialize)]
        struct UnitValue {
            unit: usize,
            value: f64,
        }
        let v: Vec<UnitValue> = self
            .inner
            .unit_values_at(DVec2::new(x, y))
            .into_iter()
            .map(|(unit, value)| UnitValue { unit, value })
            .collect();
        to_js(&v)
    }

    /// Web Mercator tile `z/x/y` as straight RGBA (`size × size × 4` bytes; `size` 256 by
    /// default, 512 for devicePixelRatio 2).
    #[wasm_bindgen(js_name = renderTile)]
    pub fn render_tile(
        &self,
        z: u32,
        x: u32,
        y: u32,
        options: JsValue,
    ) -> Result<Clamped<Vec<u8>>, JsError> {
        let o: JsRenderOptions = options_from_js(options, "render", RENDER_OPTIONS)?;
        if self.inner.mode() != CoordMode::LonLat {
            return Err(JsError::new(
                "renderTile needs a lonlat field; use renderArea for planar fields",
            ));
        }
        let grid = crate::raster::PixelGrid::tile(z, x, y, o.size.unwrap_or(256))
            .map_err(|e| JsError::new(&e.0))?;
        self.render(&grid, o.ramp)
    }

    /// The rectangle `[minX, minY]–[maxX, maxY]` (north up) as a `width × height` RGBA image.
    #[wasm_bindgen(js_name = renderArea)]
    #[allow(clippy::too_many_arguments)]
    pub fn render_area(
        &self,
        min_x: f64,
        min_y: f64,
        max_x: f64,
        max_y: f64,
        width: usize,
        height: usize,
        options: JsValue,
    ) -> Result<Clamped<Vec<u8>>, JsError> {
        let o: JsRenderOptions = options_from_js(options, "render", RENDER_OPTIONS)?;
        if o.size.is_some() {
            return Err(JsError::new(
                "renderArea takes width and height, not a size option",
            ));
        }
        let bounds = Aabb {
            min: DVec2::new(min_x, min_y),
            max: DVec2::new(max_x, max_y),
        };
        let grid = crate::raster::PixelGrid::area(bounds, width, height)
            .map_err(|e| JsError::new(&e.0))?;
        self.render(&grid, o.ramp)
    }
}

impl Field {
    fn render(
        &self,
        grid: &crate::raster::PixelGrid,
        ramp: Option<JsRamp>,
    ) -> Result<Clamped<Vec<u8>>, JsError> {
        let spec = ramp.unwrap_or_else(|| JsRamp::Named("prototype".into()));
        let mut cache = self.cache.borrow_mut();
        let cache = &mut *cache;
        if cache.ramp.as_ref().map(|(k, _)| k) != Some(&spec) {
            cache.ramp = Some((spec.clone(), spec.to_core()?));
        }
        let mut out = Vec::new();
        if let Some((_, ramp)) = &cache.ramp {
            self.inner
                .render_grid(grid, ramp, &mut cache.scratch, &mut out);
        }
        Ok(Clamped(out))
    }
}

/// The size of this instance's WebAssembly memory in bytes (it grows, never shrinks): what a
/// long session watches to see that memory stays flat.
#[wasm_bindgen(js_name = memoryBytes)]
pub fn memory_bytes() -> f64 {
    core::arch::wasm32::memory_size(0) as f64 * 65_536.0
}

/// A time from JavaScript: an RFC 3339 string, or milliseconds since the epoch (`Date.now()`,
/// `date.getTime()`).
#[derive(Deserialize, Clone, Debug)]
#[serde(untagged)]
pub(crate) enum JsTime {
    Millis(f64),
    Text(String),
}

impl JsTime {
    /// Seconds since the epoch; `what` names the option in errors.
    pub(crate) fn seconds(&self, what: &str) -> Result<f64, JsError> {
        match self {
            JsTime::Millis(ms) if ms.is_finite() => Ok(ms / 1000.0),
            JsTime::Millis(ms) => Err(JsError::new(&format!(
                "invalid option {what}: {} is not a time (milliseconds since 1970 or an RFC 3339 string)",
                crate::math::num(*ms)
            ))),
            JsTime::Text(s) => crate::time::parse_rfc3339(s)
                .map_err(|e| JsError::new(&format!("invalid option {what}: {e}"))),
        }
    }
}

/// Options of `Field.at`.
#[derive(Deserialize, Default)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
struct JsAtOptions {
    time: Option<JsTime>,
    altitude: Option<f64>,
}

/// `Field.at`'s options: the instant (seconds) and the altitude.
pub(crate) fn at_options(options: JsValue) -> Result<(Option<f64>, Option<f64>), JsError> {
    let o: JsAtOptions = options_from_js(options, "at", &["time", "altitude"])?;
    let t = o.time.map(|t| t.seconds("time")).transpose()?;
    if let Some(a) = o.altitude.filter(|a| !a.is_finite()) {
        return Err(JsError::new(&format!(
            "invalid option altitude: expected metres above ground, found {}",
            crate::math::num(a)
        )));
    }
    Ok((t, o.altitude))
}

#[wasm_bindgen]
impl Field {
    /// The field at `{ time, altitude }`: only the units active at that time (`properties.time`)
    /// and altitude (`properties.altitude`, metres above ground). Either may be left out (every
    /// time, every altitude). A new Field (free it too).
    pub fn at(&self, options: JsValue) -> Result<Field, JsError> {
        let (t, altitude) = at_options(options)?;
        Ok(Field {
            inner: self.inner.at(t, altitude),
            cache: RefCell::default(),
        })
    }
}

/// What a change touched: `{ ids, bounds: [[west, south, east, north], …] }` (input
/// coordinates; `ids` only from `expire`).
#[derive(Serialize)]
struct JsTouched {
    #[serde(skip_serializing_if = "Option::is_none")]
    ids: Option<Vec<String>>,
    bounds: Vec<[f64; 4]>,
}

pub(crate) fn touched_js(
    t: &crate::field::Touched,
    ids: Option<Vec<String>>,
) -> Result<JsValue, JsError> {
    to_js(&JsTouched {
        ids,
        bounds: t
            .boxes
            .iter()
            .map(|b| [b.min.x, b.min.y, b.max.x, b.max.y])
            .collect(),
    })
}

/// Options of `Field.upsert`.
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct JsUpsertOptions {
    expires: Option<JsTime>,
}

#[wasm_bindgen]
impl Field {
    /// Adds or replaces temporary unit(s) `id` from one RGeoJSON feature (text or object);
    /// `{ expires }` (RFC 3339 or ms) ends them. Returns `{ bounds }`: where the field changed.
    /// Throws, changing nothing, for a feature that cannot be loaded.
    pub fn upsert(
        &mut self,
        id: &str,
        feature: JsValue,
        options: JsValue,
    ) -> Result<JsValue, JsError> {
        let o: JsUpsertOptions = options_from_js(options, "upsert", &["expires"])?;
        let expires = o.expires.map(|t| t.seconds("expires")).transpose()?;
        let text = text_of(
            &feature,
            "an RGeoJSON feature (text or object)",
            "the feature",
        )?;
        let touched = self
            .inner
            .upsert_text(id, &text, expires)
            .map_err(|e| JsError::new(&e.to_string()))?;
        touched_js(&touched, None)
    }

    /// Removes temporary unit(s) `id`: `{ bounds }` where the field changed, or null when `id`
    /// is not held.
    pub fn remove(&mut self, id: &str) -> Result<JsValue, JsError> {
        match self.inner.remove(id) {
            Some(t) => touched_js(&t, None),
            None => Ok(JsValue::NULL),
        }
    }

    /// Drops the temporary units expired at `time` (RFC 3339 or ms): `{ ids, bounds }`.
    pub fn expire(&mut self, time: JsValue) -> Result<JsValue, JsError> {
        let t: JsTime = serde_wasm_bindgen::from_value(time).map_err(|_| {
            JsError::new("expire takes a time: milliseconds since 1970 or an RFC 3339 string")
        })?;
        let (ids, touched) = self.inner.expire(t.seconds("time")?);
        touched_js(&touched, Some(ids))
    }

    /// The ids of the temporary units held, sorted.
    #[wasm_bindgen(getter, js_name = liveIds)]
    pub fn live_ids(&self) -> Vec<String> {
        self.inner.live_ids().map(String::from).collect()
    }
}
