//! Why a render request or a ramp cannot be used (rendering a valid request cannot fail).

use crate::geo::Aabb;
use crate::math::num;
use std::fmt;

/// A request that cannot be rendered. Kinds (see [`crate::error`]): `"option"` for what the
/// options cause (the size, the ramp), `"input"` for the rest.
#[derive(Clone, Debug, PartialEq)]
pub enum RenderError {
    /// The ramp option cannot be built.
    Ramp(RampError),
    /// `renderArea` was given a `size` option.
    SizeForArea,
    /// An image side is 0 or above [`super::MAX_SIZE`].
    Size { width: usize, height: usize },
    /// A zoom above [`super::MAX_ZOOM`].
    Zoom(u32),
    /// `x` or `y` is not below `2^z`.
    NoSuchTile { z: u32, x: u32, y: u32 },
    /// An area without a finite, positive width and height.
    Area(Aabb),
    /// Tiles of a `planar` field.
    NotLonLat,
}

impl RenderError {
    /// `"option"` for the image size and the ramp, `"input"` otherwise.
    pub fn kind(&self) -> &'static str {
        match self {
            RenderError::Size { .. } | RenderError::Ramp(_) | RenderError::SizeForArea => "option",
            _ => "input",
        }
    }
}

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RenderError::Ramp(e) => e.fmt(f),
            RenderError::SizeForArea => {
                write!(f, "renderArea takes width and height, not a size option")
            }
            RenderError::Size { width, height } => write!(
                f,
                "image size {width}×{height} is outside 1…{} pixels per side",
                super::MAX_SIZE
            ),
            RenderError::Zoom(z) => write!(f, "zoom {z} is above {}", super::MAX_ZOOM),
            RenderError::NoSuchTile { z, x, y } => write!(
                f,
                "tile {z}/{x}/{y} does not exist: x and y must be below 2^{z} = {}",
                1u64 << (*z).min(63)
            ),
            RenderError::Area(b) => write!(
                f,
                "area [{}, {}]–[{}, {}] must have a finite, positive width and height",
                num(b.min.x),
                num(b.min.y),
                num(b.max.x),
                num(b.max.y)
            ),
            RenderError::NotLonLat => write!(
                f,
                "renderTile needs a lonlat field; use renderArea for planar fields"
            ),
        }
    }
}

impl std::error::Error for RenderError {}

impl From<RampError> for RenderError {
    fn from(e: RampError) -> RenderError {
        RenderError::Ramp(e)
    }
}

/// A ramp that cannot be built (kind `"option"`).
#[derive(Clone, Debug, PartialEq)]
pub enum RampError {
    /// No built-in ramp has this name.
    Unknown(String),
    /// Fewer than two stops.
    TooFewStops(usize),
    /// Stop `stop`'s value is outside [0, 1].
    Value { stop: usize, value: f64 },
    /// A channel of stop `stop` is outside [0, 255].
    Channel { stop: usize, channel: f64 },
    /// Stop `stop`'s value is below the one before.
    NotAscending {
        stop: usize,
        before: f64,
        value: f64,
    },
}

impl RampError {
    /// `"option"`.
    pub fn kind(&self) -> &'static str {
        "option"
    }
}

impl fmt::Display for RampError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RampError::Unknown(n) => write!(
                f,
                "unknown ramp \"{n}\"; expected \"prototype\", \"heat\", \"viridis\" or colour stops [[value, [r, g, b, a]], …]"
            ),
            RampError::TooFewStops(n) => {
                write!(f, "invalid ramp: a ramp needs at least 2 colour stops, found {n}")
            }
            RampError::Value { stop, value } => write!(
                f,
                "invalid ramp: stop {stop}: value {} is outside [0, 1]",
                num(*value)
            ),
            RampError::Channel { stop, channel } => write!(
                f,
                "invalid ramp: stop {stop}: channel {} is outside [0, 255]",
                num(*channel)
            ),
            RampError::NotAscending {
                stop,
                before,
                value,
            } => write!(
                f,
                "invalid ramp: stop {stop}: values must be ascending ({} then {})",
                num(*before),
                num(*value)
            ),
        }
    }
}

impl std::error::Error for RampError {}
