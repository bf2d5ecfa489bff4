//! # rgeofield
//!
//! Drone airspace restrictions as potential fields (Rivera & Sun, "Air Traffic Management for
//! Collaborative Routing of UAVs via Potential Fields"). Each restriction is a *unit* — a point,
//! line, rectangle, ellipse or polygon with a 2×2 repulsion matrix A — whose field is
//! `σ = exp(−gᵀA⁻¹g)`; the shared field Ω is the maximum over units.
//!
//! The core is pure Rust; `wasm/` is the only module that knows about JavaScript.
//!
//! ## A tour
//!
//! Load RGeoJSON (here in plane coordinates, as in the paper's appendix) and evaluate it:
//!
//! ```
//! use rgeofield::{load_str, LoadOptions};
//! use glam::DVec2;
//!
//! let doc = r#"{"type": "FeatureCollection", "features": [
//!   {"type": "Feature", "properties": {"name": "mast"},
//!    "geometry": {"type": "Point", "coordinates": [100, 0], "repulsion": [[25, 0], [0, 25]]}},
//!   {"type": "Feature", "properties": {},
//!    "geometry": {"type": "Circle", "coordinates": [0, 0]}}
//! ]}"#;
//! let field = load_str(doc, &LoadOptions::planar()).unwrap();
//!
//! assert_eq!(field.unit_count(), 1);            // the point loaded…
//! assert_eq!(field.issues().len(), 1);          // …and the unknown type was reported:
//! assert_eq!(field.issues()[0].path, "features[1].geometry.type");
//!
//! let at_centre = field.value_at(DVec2::new(100.0, 0.0));
//! let five_away = field.value_at(DVec2::new(105.0, 0.0));
//! assert_eq!(at_centre, 1.0);
//! assert!((five_away - (-1f64).exp()).abs() < 1e-12); // 5² / 25 = 1
//!
//! // The gradient is analytic: dΩ/dx = −σ · 2(x − x̂)/25.
//! let g = field.gradient_at(DVec2::new(105.0, 0.0));
//! assert!((g.x + (-1f64).exp() * 10.0 / 25.0).abs() < 1e-12);
//! ```
//!
//! In the default `lonlat` mode positions are `[longitude, latitude]` and matrices are in metres:
//!
//! ```
//! use rgeofield::{load_str, LoadOptions};
//! use glam::DVec2;
//!
//! // No repulsion given: the 250 m default kernel applies.
//! let field = load_str(r#"{"type": "Point", "coordinates": [-86.92, 40.42]}"#,
//!                      &LoadOptions::default()).unwrap();
//! let metres_per_degree = 6_378_137.0 * std::f64::consts::PI / 180.0;
//! let north_250m = DVec2::new(-86.92, 40.42 + 250.0 / metres_per_degree);
//! assert!((field.value_at(north_250m) - (-1f64).exp()).abs() < 1e-9);
//! ```
#![forbid(unsafe_code)]
#![warn(missing_debug_implementations)]

pub mod altitude;
pub mod call_options;
mod error;
pub mod field;
pub mod geo;
mod math;
pub mod options;
pub mod raster;
mod rgeojson;
mod scan;
mod strict_json;
pub mod time;

pub mod route;
#[cfg(target_arch = "wasm32")]
mod wasm;

pub use error::{Issue, LoadError, Severity};
pub use field::{CollectionCount, Combine, Excluded, Field, Metric, UnitInfo};
pub use geo::{Aabb, CoordMode, Frame, EARTH_RADIUS};
pub use rgeojson::{
    load_bytes, load_documents, load_str, load_value, Document, Encoding, ExportError, ExportInput,
    Format, LoadInput, LoadOptions, ZoneOptions, ZoneType, DEFAULT_CUTOFF, EXPORT_OPTIONS,
    GEOMETRY_TYPES, LOAD_OPTIONS, MARKER, RESTRICTION_MEMBERS, ZONE_TYPES,
};

/// Re-exported so that callers use the same vector type as the API.
pub use glam::DVec2;
