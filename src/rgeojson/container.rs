//! Containers: which values of a document are features (format §1).
//!
//! Accepted: a bare geometry, a `Feature`, a `FeatureCollection`, a JSON array of any of these,
//! and a LAR-backend response (`{"search" | "location": …, "dbs": {NAME: [feature, …]}}`).

use super::geometry::GEOMETRY_TYPES;
use super::read::describe;
use crate::error::{Issue, LoadError};
use serde_json::{Map, Value};

/// One value that should become a unit, with its path and collection. The value is the
/// document's own: a unit that loads takes its geometry and properties out of it (the document
/// is dropped after the load), instead of copying them.
pub struct Candidate<'v> {
    pub path: String,
    pub value: &'v mut Value,
    pub collection: Option<String>,
}

/// What a document holds: candidates, and issues for entries that are not features at all
/// (each counts as one rejected feature).
#[derive(Default)]
pub struct Contents<'v> {
    pub candidates: Vec<Candidate<'v>>,
    pub issues: Vec<(Issue, Option<String>)>,
}

/// Finds the features of a document; fails only when the root is no accepted container.
pub fn contents(root: &mut Value) -> Result<Contents<'_>, LoadError> {
    let mut c = Contents::default();
    match (kind(root)?, root) {
        (Kind::Array, Value::Array(items)) => {
            for (i, item) in items.iter_mut().enumerate() {
                let path = format!("[{i}]");
                if let Err(issue) = c.element(item, path) {
                    c.issues.push((issue, None));
                }
            }
        }
        (Kind::Collection, Value::Object(obj)) => c.collection(obj, "")?,
        (Kind::Backend, Value::Object(obj)) => c.backend(obj)?,
        (_, root) => c.push(String::new(), root, None),
    }
    Ok(c)
}

/// What a document's root is.
enum Kind {
    Array,
    Collection,
    Backend,
    /// One feature or geometry.
    Single,
}

fn kind(root: &Value) -> Result<Kind, LoadError> {
    let obj = match root {
        Value::Array(_) => return Ok(Kind::Array),
        Value::Object(obj) => obj,
        other => {
            return Err(LoadError::NotRGeoJson(format!(
                "expected an object or an array, found {}",
                describe(other)
            )))
        }
    };
    match obj.get("type") {
        Some(Value::String(t)) if t == "FeatureCollection" => Ok(Kind::Collection),
        Some(Value::String(t)) if t == "Feature" || GEOMETRY_TYPES.contains(&t.as_str()) => {
            Ok(Kind::Single)
        }
        Some(Value::String(t)) => Err(LoadError::NotRGeoJson(format!(
            "unknown type \"{t}\" at the top level; expected FeatureCollection, Feature or one of {}",
            GEOMETRY_TYPES.join(", ")
        ))),
        Some(other) => Err(LoadError::NotRGeoJson(format!(
            "\"type\" must be a string, found {}",
            describe(other)
        ))),
        None if obj.contains_key("dbs") => Ok(Kind::Backend),
        None if obj.contains_key("geometry") => Ok(Kind::Single),
        None => Err(LoadError::NotRGeoJson(
            "the object has no \"type\"; expected a FeatureCollection, a Feature, a geometry, an array of them, or a LAR-backend response with \"dbs\"".into(),
        )),
    }
}

impl<'v> Contents<'v> {
    fn push(&mut self, path: String, value: &'v mut Value, collection: Option<String>) {
        self.candidates.push(Candidate {
            path,
            value,
            collection,
        });
    }

    fn collection(
        &mut self,
        obj: &'v mut Map<String, Value>,
        prefix: &str,
    ) -> Result<(), LoadError> {
        let Some(Value::Array(features)) = obj.get_mut("features") else {
            return Err(LoadError::NotRGeoJson(format!(
                "{}FeatureCollection has no \"features\" array",
                if prefix.is_empty() {
                    String::new()
                } else {
                    format!("{prefix}: ")
                }
            )));
        };
        for (i, f) in features.iter_mut().enumerate() {
            self.push(format!("{prefix}features[{i}]"), f, None);
        }
        Ok(())
    }

    /// An element of a top-level array: a FeatureCollection (its features), or one feature.
    fn element(&mut self, item: &'v mut Value, path: String) -> Result<(), Issue> {
        let is_collection = item.get("type").and_then(Value::as_str) == Some("FeatureCollection");
        match (is_collection, item) {
            (true, Value::Object(obj)) => self
                .collection(obj, &format!("{path}."))
                .map_err(|e| Issue::error(path.clone(), e.to_string())),
            (_, item) => {
                self.push(path, item, None);
                Ok(())
            }
        }
    }

    fn backend(&mut self, obj: &'v mut Map<String, Value>) -> Result<(), LoadError> {
        let Some(Value::Object(dbs)) = obj.get_mut("dbs") else {
            return Err(LoadError::NotRGeoJson(
                "\"dbs\" of a LAR-backend response must be an object of collections".into(),
            ));
        };
        for (name, entries) in dbs {
            match entries {
                Value::Array(list) => {
                    for (i, f) in list.iter_mut().enumerate() {
                        self.push(format!("dbs.{name}[{i}]"), f, Some(name.clone()));
                    }
                }
                other => self.issues.push((
                    Issue::error(
                        format!("dbs.{name}"),
                        format!(
                            "a collection must be an array of features, found {}",
                            describe(other)
                        ),
                    ),
                    Some(name.clone()),
                )),
            }
        }
        Ok(())
    }
}
