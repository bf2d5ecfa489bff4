//! Core errors as JavaScript `Error`s with a stable `kind` property (the list is in
//! `src/error.rs`; format §6), and the binding's own errors: arguments that are not what a
//! method takes.

use crate::error::{Issue, LoadError};
use crate::options::OptionError;
use crate::raster::{RampError, RenderError};
use crate::route::RouteError;
use crate::ExportError;
use std::fmt;
use wasm_bindgen::JsValue;

/// A JavaScript `Error` with `message` and a `kind` property.
fn js_error(kind: &str, message: &str) -> JsValue {
    let error = js_sys::Error::new(message);
    // Setting a property of a fresh Error cannot fail (it is not frozen).
    let _ = js_sys::Reflect::set(&error, &"kind".into(), &kind.into());
    error.into()
}

/// `impl From<E> for JsValue` for error types with `kind()` and `Display`.
macro_rules! to_js_error {
    ($($t:ty),*) => {$(
        impl From<$t> for JsValue {
            fn from(e: $t) -> JsValue {
                js_error(e.kind(), &e.to_string())
            }
        }
    )*};
}

to_js_error!(
    LoadError,
    ExportError,
    RouteError,
    RenderError,
    RampError,
    OptionError,
    Issue,
    ArgError
);

/// An argument JavaScript passed that cannot be converted, or a result that cannot be handed
/// back.
#[derive(Debug)]
pub(crate) enum ArgError {
    /// Nothing (`undefined` or `null`) where `expected` was due (kind `"input"`).
    Missing { expected: &'static str },
    /// An object `JSON.stringify` cannot write (kind `"json"`).
    NotStringifiable { what: &'static str, detail: String },
    /// Any other unusable argument; the message says what was expected (kind `"input"`).
    Input(String),
    /// A time argument that is not a time (kind `"input"`).
    Time(OptionError),
    /// `planRoute`'s `onProgress` threw (the message of what it threw); the plan was
    /// cancelled (kind `"cancelled"`).
    Thrown(String),
    /// A result that could not be converted to JavaScript (kind `"internal"`).
    Internal(String),
}

impl ArgError {
    pub(crate) fn kind(&self) -> &'static str {
        match self {
            ArgError::Missing { .. } | ArgError::Input(_) | ArgError::Time(_) => "input",
            ArgError::NotStringifiable { .. } => "json",
            ArgError::Thrown(_) => "cancelled",
            ArgError::Internal(_) => "internal",
        }
    }
}

impl fmt::Display for ArgError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ArgError::Missing { expected } => write!(f, "expected {expected}, found nothing"),
            ArgError::NotStringifiable { what, detail } => {
                write!(f, "{what} cannot be read as JSON: {detail}")
            }
            ArgError::Input(m) | ArgError::Internal(m) => f.write_str(m),
            ArgError::Time(e) => e.fmt(f),
            ArgError::Thrown(m) => write!(f, "planRoute: onProgress threw: {m}"),
        }
    }
}
