//! Values between JavaScript and the core: results as plain JS data, options read against the
//! core's list of names, inputs as JSON text, times.

use super::error::ArgError;
use crate::options::{Instant, OptionError};
use serde::{de::DeserializeOwned, Serialize};
use wasm_bindgen::prelude::*;

/// A result as plain JavaScript data (objects, arrays, numbers; maps as objects).
pub(crate) fn to_js<T: Serialize + ?Sized>(value: &T) -> Result<JsValue, ArgError> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| ArgError::Internal(e.to_string()))
}

/// A result holding JSON values of the input (a unit's `id` and `properties`) as JavaScript
/// data: written as JSON text by serde_json (the writer `toGeoJSON` has, so the wasm holds one
/// serializer of `serde_json::Value`, not a second one for serde-wasm-bindgen) and read by
/// `JSON.parse`. So the values are what `JSON.parse` makes of the input's own text: numbers
/// past 2^53 round as they do there (serde-wasm-bindgen refuses them), and a key `__proto__` is
/// a key, not a prototype. serde_json writes no non-finite number as one (it writes `null`):
/// only for results without floats of their own.
pub(crate) fn to_js_via_json<T: Serialize + ?Sized>(value: &T) -> Result<JsValue, ArgError> {
    let text = serde_json::to_string(value).map_err(|e| ArgError::Internal(e.to_string()))?;
    js_sys::JSON::parse(&text).map_err(|_| ArgError::Internal("JSON.parse refused a result".into()))
}

/// Sets `obj[key] = value` on an object this binding made.
pub(crate) fn set(obj: &JsValue, key: &str, value: &JsValue) -> Result<(), ArgError> {
    js_sys::Reflect::set(obj, &key.into(), value)
        .map(drop)
        .map_err(|_| ArgError::Internal(format!("cannot set {key} on the result")))
}

/// The options of `call` (`undefined` or `null`: every default). serde-wasm-bindgen reads only
/// the members it knows, so a misspelt option would pass silently: every key must be one of
/// `names`, the core's list for the call.
pub(crate) fn options_from_js<T: DeserializeOwned + Default>(
    v: JsValue,
    call: &'static str,
    names: &'static [&'static str],
) -> Result<T, OptionError> {
    if v.is_undefined() || v.is_null() {
        return Ok(T::default());
    }
    known_keys(&v, call, names)?;
    serde_wasm_bindgen::from_value(v).map_err(|e| unreadable(call, e))
}

/// An unknown key of the options object `v` of `call`, as an error. Not generic, and kept out
/// of line: one copy serves every option type [`options_from_js`] is instantiated for.
#[inline(never)]
fn known_keys(
    v: &JsValue,
    call: &'static str,
    names: &'static [&'static str],
) -> Result<(), OptionError> {
    let Some(obj) = v.dyn_ref::<js_sys::Object>() else {
        return Ok(());
    };
    let keys = js_sys::Object::keys(obj);
    match keys
        .iter()
        .filter_map(|k| k.as_string())
        .find(|k| !names.contains(&k.as_str()))
    {
        Some(key) => Err(OptionError::Unknown {
            call,
            key,
            expected: names,
        }),
        None => Ok(()),
    }
}

/// The options of `call` could not be read: the reader's message.
#[cold]
fn unreadable(call: &'static str, e: serde_wasm_bindgen::Error) -> OptionError {
    OptionError::Unreadable {
        call,
        detail: e.to_string(),
    }
}

/// A JS string as it is, an object as `JSON.stringify` writes it; `expected` and `what` name
/// the value in the errors (nothing given; an object that cannot be stringified).
pub(crate) fn text_of(
    v: &JsValue,
    expected: &'static str,
    what: &'static str,
) -> Result<String, ArgError> {
    match v.as_string() {
        Some(s) => Ok(s),
        None if v.is_undefined() || v.is_null() => Err(ArgError::Missing { expected }),
        None => {
            js_sys::JSON::stringify(v)
                .map(String::from)
                .map_err(|e| ArgError::NotStringifiable {
                    what,
                    detail: js_sys::Error::from(e).message().into(),
                })
        }
    }
}

/// A time argument (RFC 3339 text or ms) in seconds; `taken` is the message when it is neither
/// (`what` names it when it is a number or text that is no time).
pub(crate) fn time_arg(v: JsValue, what: &str, taken: &str) -> Result<f64, ArgError> {
    let t: Instant =
        serde_wasm_bindgen::from_value(v).map_err(|_| ArgError::Input(taken.to_string()))?;
    t.seconds(what).map_err(ArgError::Time)
}
