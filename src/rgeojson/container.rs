//! Containers: which values of a document are features (format §1).
//!
//! Accepted: a bare geometry, a `Feature`, a `FeatureCollection`, a JSON array of any of these,
//! and a LAR-backend response (`{"search" | "location": …, "dbs": {NAME: [feature, …]}}`).

use super::geometry::GEOMETRY_TYPES;
use super::read::describe;
use crate::error::{Issue, LoadError};
use serde_json::{Map, Value};

/// One value that should become a unit, with its path and collection.
pub struct Candidate<'v> {
    pub path: String,
    pub value: &'v Value,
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
pub fn contents(root: &Value) -> Result<Contents<'_>, LoadError> {
    let mut c = Contents::default();
    match root {
        Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                let path = format!("[{i}]");
                if let Err(issue) = c.element(item, path) {
                    c.issues.push((issue, None));
                }
            }
        }
        Value::Object(obj) => match obj.get("type") {
            Some(Value::String(t)) if t == "FeatureCollection" => c.collection(obj, "")?,
            Some(Value::String(t)) if t == "Feature" || GEOMETRY_TYPES.contains(&t.as_str()) => {
                c.push(String::new(), root, None)
            }
            Some(Value::String(t)) => {
                return Err(LoadError::NotRGeoJson(format!(
                    "unknown type \"{t}\" at the top level; expected FeatureCollection, Feature or one of {}",
                    GEOMETRY_TYPES.join(", ")
                )))
            }
            Some(other) => {
                return Err(LoadError::NotRGeoJson(format!(
                    "\"type\" must be a string, found {}",
                    describe(other)
                )))
            }
            None if obj.contains_key("dbs") => c.backend(obj)?,
            None if obj.contains_key("geometry") => c.push(String::new(), root, None),
            None => {
                return Err(LoadError::NotRGeoJson(
                    "the object has no \"type\"; expected a FeatureCollection, a Feature, a geometry, an array of them, or a LAR-backend response with \"dbs\"".into(),
                ))
            }
        },
        other => {
            return Err(LoadError::NotRGeoJson(format!(
                "expected an object or an array, found {}",
                describe(other)
            )))
        }
    }
    Ok(c)
}

impl<'v> Contents<'v> {
    fn push(&mut self, path: String, value: &'v Value, collection: Option<String>) {
        self.candidates.push(Candidate {
            path,
            value,
            collection,
        });
    }

    fn collection(&mut self, obj: &'v Map<String, Value>, prefix: &str) -> Result<(), LoadError> {
        let Some(Value::Array(features)) = obj.get("features") else {
            return Err(LoadError::NotRGeoJson(format!(
                "{}FeatureCollection has no \"features\" array",
                if prefix.is_empty() {
                    String::new()
                } else {
                    format!("{prefix}: ")
                }
            )));
        };
        for (i, f) in features.iter().enumerate() {
            self.push(format!("{prefix}features[{i}]"), f, None);
        }
        Ok(())
    }

    /// An element of a top-level array: a FeatureCollection (its features), or one feature.
    fn element(&mut self, item: &'v Value, path: String) -> Result<(), Issue> {
        if let Value::Object(obj) = item {
            if obj.get("type").and_then(Value::as_str) == Some("FeatureCollection") {
                return self
                    .collection(obj, &format!("{path}."))
                    .map_err(|e| Issue::error(path.clone(), e.to_string()));
            }
        }
        self.push(path, item, None);
        Ok(())
    }

    fn backend(&mut self, obj: &'v Map<String, Value>) -> Result<(), LoadError> {
        let Some(Value::Object(dbs)) = obj.get("dbs") else {
            return Err(LoadError::NotRGeoJson(
                "\"dbs\" of a LAR-backend response must be an object of collections".into(),
            ));
        };
        for (name, entries) in dbs {
            match entries {
                Value::Array(list) => {
                    for (i, f) in list.iter().enumerate() {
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
