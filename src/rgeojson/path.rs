//! JSON paths of values inside a document, built as a chain on the stack and rendered only
//! when an issue is reported (so 10⁶-element arrays cost nothing extra).

use crate::error::Issue;
use crate::strict_json::{push_index, push_key};

#[derive(Clone, Copy, Debug)]
enum Step<'a> {
    Root(&'a str),
    Key(&'a str),
    Index(usize),
}

/// A path from the document root, e.g. `features[3].geometry.coordinates[0]`.
#[derive(Clone, Copy, Debug)]
pub struct Path<'a> {
    parent: Option<&'a Path<'a>>,
    step: Step<'a>,
}

impl<'a> Path<'a> {
    /// A path starting from an already rendered prefix (`""` for the document root).
    pub fn root(prefix: &'a str) -> Path<'a> {
        Path {
            parent: None,
            step: Step::Root(prefix),
        }
    }

    pub fn key(&'a self, key: &'a str) -> Path<'a> {
        Path {
            parent: Some(self),
            step: Step::Key(key),
        }
    }

    pub fn index(&'a self, i: usize) -> Path<'a> {
        Path {
            parent: Some(self),
            step: Step::Index(i),
        }
    }

    pub fn render(&self) -> String {
        let mut steps = Vec::new();
        let mut at = Some(self);
        while let Some(p) = at {
            steps.push(p.step);
            at = p.parent;
        }
        let mut out = String::new();
        for step in steps.iter().rev() {
            match step {
                Step::Root(s) => out.push_str(s),
                Step::Key(k) => push_key(&mut out, k),
                Step::Index(i) => push_index(&mut out, *i),
            }
        }
        out
    }

    /// An issue at this path that rejects its feature.
    #[cold]
    pub fn issue(&self, message: impl Into<String>) -> Issue {
        Issue::error(self.render(), message)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn renders_keys_and_indices() {
        let r = Path::root("features[2]");
        let g = r.key("geometry");
        let c = g.key("coordinates");
        let i = c.index(1);
        assert_eq!(i.render(), "features[2].geometry.coordinates[1]");
        let bare = Path::root("");
        assert_eq!(bare.key("coordinates").index(0).render(), "coordinates[0]");
    }
}
