//! Errors and per-feature issues.
//!
//! Two concerns, two types: [`LoadError`] is fatal for a whole document (not JSON, nothing
//! usable in it, bad options); [`Issue`] records one feature's problem while the others load:
//! with [`Severity::Error`] the feature was rejected, with [`Severity::Warning`] it loaded and
//! the issue says what was repaired or ignored (format §1.7).
//!
//! ## Kinds
//!
//! Every error type of the crate has a `kind()`: a stable name that applications branch on
//! (JavaScript gets it as the `kind` property of the `Error` thrown; format §6). Messages are
//! for people and may change; kinds do not.
//!
//! | kind             | meaning                                                                |
//! |------------------|------------------------------------------------------------------------|
//! | `json`           | a text given as JSON is not JSON (a document, a route, a position)     |
//! | `not-rgeojson`   | JSON, but none of the accepted containers                              |
//! | `nothing-loaded` | every feature of the document was rejected (the message says why)      |
//! | `option`         | an option is unknown, of the wrong type, out of range, or combined with one it excludes |
//! | `limit`          | a resource limit was reached (`maxBytes`, `maxFeatures`, `maxCells`)   |
//! | `input`          | an argument other than the options is unusable: a route or position, tile coordinates, an area, a time, a temporary feature (JSON or not) |
//! | `no-route`       | the plan found no compliant route (start or goal restricted, goal walled off) |
//! | `not-compliant`  | the best route found still reaches the limit (union rule only)         |
//! | `cancelled`      | `onProgress` returned `false` or threw                                 |
//! | `internal`       | a result could not be handed over (a bug: please report it)            |

use std::fmt;

/// Whether an [`Issue`] rejected its feature (format §1.7).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    /// The feature was rejected: it is not in the field.
    Error,
    /// The feature loaded; the issue says what was repaired or ignored.
    Warning,
}

impl Severity {
    /// `"error"` or `"warning"`, as in JavaScript's `field.issues[i].severity`.
    pub fn name(self) -> &'static str {
        match self {
            Severity::Error => "error",
            Severity::Warning => "warning",
        }
    }
}

/// One feature's problem: where it is in the input, what is wrong, and whether the feature was
/// rejected for it.
///
/// `path` is a JSON path from the document root, e.g. `features[3].geometry.coordinates[1]`
/// or `dbs.HOSPITALS[0]`; `message` says what was expected and what was found. A document's
/// rejected features are its issues of severity [`Severity::Error`], one each.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Issue {
    /// JSON path of the offending value (the most specific one known).
    pub path: String,
    /// A sentence a person can act on.
    pub message: String,
    /// `error`: the feature was rejected; `warning`: it loaded.
    pub severity: Severity,
}

impl Issue {
    /// An issue that rejects its feature.
    #[cold]
    pub fn error(path: impl Into<String>, message: impl Into<String>) -> Issue {
        Issue {
            path: path.into(),
            message: message.into(),
            severity: Severity::Error,
        }
    }

    /// An issue of a feature that loaded anyway (something was repaired or ignored).
    #[cold]
    pub fn warning(path: impl Into<String>, message: impl Into<String>) -> Issue {
        Issue {
            path: path.into(),
            message: message.into(),
            severity: Severity::Warning,
        }
    }

    /// Whether the feature was rejected for this issue.
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }

    /// `"input"`, as the error of a temporary feature that cannot be loaded (see the
    /// [module notes](self)).
    pub fn kind(&self) -> &'static str {
        "input"
    }
}

impl fmt::Display for Issue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.path.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{}: {}", self.path, self.message)
        }
    }
}

/// An error that makes a whole document or call unusable.
#[derive(Clone, Debug, PartialEq)]
pub enum LoadError {
    /// The text is not JSON (or not UTF-8); carries the parser's position.
    NotJson(String),
    /// The document is JSON but not any accepted container (FeatureCollection, Feature,
    /// geometry, array, LAR-backend response).
    NotRGeoJson(String),
    /// Every feature was rejected; the issues say why (the warnings of none, since nothing
    /// loaded, are only its errors).
    NothingLoaded(Vec<Issue>),
    /// A load option is invalid.
    BadOption(String),
    /// A configured resource limit was exceeded.
    Limit(String),
    /// A load option cannot be read or is invalid.
    Options(crate::options::OptionError),
}

impl LoadError {
    /// The error's kind (see the [module notes](self)).
    pub fn kind(&self) -> &'static str {
        match self {
            LoadError::NotJson(_) => "json",
            LoadError::NotRGeoJson(_) => "not-rgeojson",
            LoadError::NothingLoaded(_) => "nothing-loaded",
            LoadError::BadOption(_) | LoadError::Options(_) => "option",
            LoadError::Limit(_) => "limit",
        }
    }
}

impl From<crate::options::OptionError> for LoadError {
    fn from(e: crate::options::OptionError) -> LoadError {
        LoadError::Options(e)
    }
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LoadError::NotJson(m) => write!(f, "input is not valid JSON: {m}"),
            LoadError::NotRGeoJson(m) => write!(f, "input is not RGeoJSON: {m}"),
            LoadError::NothingLoaded(issues) => {
                let rejected = issues.iter().filter(|i| i.is_error()).count();
                write!(f, "no feature could be loaded ({rejected} rejected)")?;
                for (k, issue) in issues.iter().take(3).enumerate() {
                    let sep = if k == 0 { ": " } else { "; " };
                    write!(f, "{sep}{issue}")?;
                }
                if issues.len() > 3 {
                    write!(f, "; and {} more", issues.len() - 3)?;
                }
                Ok(())
            }
            LoadError::BadOption(m) => write!(f, "invalid option: {m}"),
            LoadError::Limit(m) => write!(f, "limit exceeded: {m}"),
            LoadError::Options(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for LoadError {}

/// A string quoted for a message (quotes, backslashes and control characters escaped as in
/// JSON), shortened when long.
pub(crate) fn quoted(s: &str) -> String {
    const MAX_CHARS: usize = 60;
    let mut out = String::from("\"");
    for (k, c) in s.chars().enumerate() {
        if k == MAX_CHARS {
            out.push('…');
            break;
        }
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => out.push_str(&format!("\\u{:04x}", u32::from(c))),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::options::OptionError;

    #[test]
    fn every_load_error_has_its_kind() {
        let option = OptionError::invalid("combine", "\"min\"");
        let cases = [
            (LoadError::NotJson("x".into()), "json"),
            (LoadError::NotRGeoJson("x".into()), "not-rgeojson"),
            (LoadError::NothingLoaded(Vec::new()), "nothing-loaded"),
            (LoadError::BadOption("x".into()), "option"),
            (LoadError::Limit("x".into()), "limit"),
            (LoadError::from(option.clone()), "option"),
        ];
        for (e, kind) in cases {
            assert_eq!(e.kind(), kind, "{e}");
        }
        assert_eq!(
            LoadError::from(option.clone()).to_string(),
            option.to_string()
        );
        let issue = Issue::error("upsert[\"a\"]", "m");
        assert_eq!(issue.kind(), "input");
    }

    #[test]
    fn severities_serialize_by_name() {
        for (issue, name) in [
            (Issue::error("p", "m"), "error"),
            (Issue::warning("p", "m"), "warning"),
        ] {
            let json = serde_json::to_value(&issue).unwrap();
            assert_eq!(json["severity"], name);
            assert_eq!(issue.severity.name(), name);
            assert_eq!(issue.is_error(), name == "error");
        }
    }
}
