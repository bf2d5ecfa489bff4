//! The options of `renderTile` and `renderArea` (format §4, §6): an image size and a ramp.

use super::{grid::check_size, Ramp, RampError, RenderError};

/// The option names of `renderTile` and `renderArea`.
pub const RENDER_OPTIONS: &[&str] = &["size", "ramp"];

/// The tile side without a `size` option, in pixels.
pub const DEFAULT_TILE_SIZE: usize = 256;

/// A ramp as callers give it: a name, or colour stops `[[value, [r, g, b, a]], …]`.
#[derive(Clone, Debug, PartialEq)]
pub enum RampSpec {
    Named(String),
    Stops(Vec<(f64, [f64; 4])>),
}

/// Read by a visitor (a string or a list of stops), not as an untagged enum: that would buffer
/// the value first and bring serde's buffering code into the wasm.
impl<'de> serde::Deserialize<'de> for RampSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(RampVisitor)
    }
}

struct RampVisitor;

impl<'de> serde::de::Visitor<'de> for RampVisitor {
    type Value = RampSpec;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a ramp name or colour stops [[value, [r, g, b, a]], …]")
    }

    fn visit_str<E>(self, s: &str) -> Result<RampSpec, E> {
        Ok(RampSpec::Named(s.to_string()))
    }

    fn visit_string<E>(self, s: String) -> Result<RampSpec, E> {
        Ok(RampSpec::Named(s))
    }

    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<RampSpec, A::Error> {
        let mut stops = Vec::new();
        while let Some(stop) = seq.next_element()? {
            stops.push(stop);
        }
        Ok(RampSpec::Stops(stops))
    }
}

impl Default for RampSpec {
    /// The `"prototype"` ramp.
    fn default() -> Self {
        RampSpec::Named("prototype".into())
    }
}

impl RampSpec {
    /// The ramp it names or describes.
    pub fn to_ramp(&self) -> Result<Ramp, RampError> {
        match self {
            RampSpec::Named(n) => n.parse(),
            RampSpec::Stops(s) => Ramp::from_stops(s),
        }
    }
}

/// The options of a render, as callers give them.
#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct RenderInput {
    /// A tile's side in pixels (default 256; 512 for devicePixelRatio 2); tiles only.
    pub size: Option<usize>,
    pub ramp: Option<RampSpec>,
}

impl RenderInput {
    /// The ramp asked for (default `"prototype"`), not built yet.
    pub fn ramp_spec(&self) -> RampSpec {
        self.ramp.clone().unwrap_or_default()
    }

    /// The tile side, checked.
    pub fn tile_size(&self) -> Result<usize, RenderError> {
        let size = self.size.unwrap_or(DEFAULT_TILE_SIZE);
        check_size(size, size)?;
        Ok(size)
    }

    /// No `size` (an area's size is its width and height).
    pub fn check_area(&self) -> Result<(), RenderError> {
        match self.size {
            Some(_) => Err(RenderError::SizeForArea),
            None => Ok(()),
        }
    }

    /// Every check that does not depend on the call: the ramp builds, the size is a tile side.
    pub fn validate(&self) -> Result<(), RenderError> {
        self.ramp_spec().to_ramp()?;
        self.tile_size().map(drop)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_and_checks() {
        let o = RenderInput::default();
        assert_eq!(o.tile_size(), Ok(256));
        assert_eq!(o.ramp_spec().to_ramp(), Ok(Ramp::prototype()));
        assert_eq!(o.validate(), Ok(()));
        assert_eq!(o.check_area(), Ok(()));
        let big = RenderInput {
            size: Some(5000),
            ..o.clone()
        };
        let e = big.validate().unwrap_err();
        assert_eq!(e.kind(), "option");
        assert_eq!(
            e.to_string(),
            "image size 5000×5000 is outside 1…4096 pixels per side"
        );
        assert_eq!(big.check_area(), Err(RenderError::SizeForArea));
        let hot = RenderInput {
            ramp: Some(RampSpec::Named("hot".into())),
            ..o
        };
        assert_eq!(
            hot.validate(),
            Err(RenderError::Ramp(RampError::Unknown("hot".into())))
        );
        assert_eq!(RenderError::Zoom(31).kind(), "input");
    }

    /// Every name of the list is a member the input reads (a value of no option's type is
    /// refused), and a name outside it is ignored (the binding refuses it).
    #[test]
    fn every_name_is_a_member() {
        let refused = |name: &str| serde_json::json!({ name: [[[]]] });
        for name in RENDER_OPTIONS {
            assert!(
                serde_json::from_value::<RenderInput>(refused(name)).is_err(),
                "{name}"
            );
        }
        assert!(serde_json::from_value::<RenderInput>(refused("sise")).is_ok());
    }
}
