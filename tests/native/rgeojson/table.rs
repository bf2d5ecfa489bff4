//! A small reader of the case tables in `tests/fixtures/` (the bad-input catalogue):
//!
//! ```text
//! # comment lines, only before the first case
//! == what the case is
//! key: value            (any number of fields; a key may repeat)
//! the document, verbatim, up to the next "==" line
//! ```
//!
//! Blank lines at the end of a document are dropped (no lines is the empty text). A field
//! line is `key: value` with a key of lower-case letters from the caller's list; the first
//! other line starts the document. A malformed table fails naming its file and line.

use std::path::Path;

/// One case of a table.
pub struct Case {
    pub what: String,
    /// Where the case starts (`FILE:LINE`), for messages.
    pub at: String,
    fields: Vec<(String, String)>,
    pub document: String,
}

impl Case {
    /// Every value of `key`, in order.
    pub fn all(&self, key: &str) -> Vec<&str> {
        let values = self.fields.iter().filter(|(k, _)| k == key);
        values.map(|(_, v)| v.as_str()).collect()
    }

    /// The one value of `key`; a missing or repeated key fails naming the case.
    pub fn one(&self, key: &str) -> &str {
        match self.all(key)[..] {
            [value] => value,
            ref found => panic!(
                "{} ({}): expected one \"{key}:\" field, found {}",
                self.at,
                self.what,
                found.len()
            ),
        }
    }
}

/// A field line `key: value` whose key is one of `keys`.
fn field<'a>(line: &'a str, keys: &[&str]) -> Option<(&'a str, &'a str)> {
    let (key, value) = line.split_once(": ")?;
    keys.contains(&key).then_some((key, value))
}

/// Reads the table at `path` (relative to the crate root) whose fields are `keys`.
pub fn read(path: &str, keys: &[&str]) -> Vec<Case> {
    let full = Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    let text = std::fs::read_to_string(&full)
        .unwrap_or_else(|e| panic!("cannot read the table {}: {e}", full.display()));
    parse(path, &text, keys)
}

/// Parses a table's text; `name` is used in messages.
pub fn parse(name: &str, text: &str, keys: &[&str]) -> Vec<Case> {
    let mut cases: Vec<Case> = Vec::new();
    let mut document: Vec<&str> = Vec::new();
    let finish = |cases: &mut Vec<Case>, document: &mut Vec<&str>| {
        while document.last() == Some(&"") {
            document.pop();
        }
        if let Some(case) = cases.last_mut() {
            case.document = document.join("\n");
        }
        document.clear();
    };
    for (k, line) in text.lines().enumerate() {
        let at = format!("{name}:{}", k + 1);
        if let Some(what) = line.strip_prefix("== ") {
            finish(&mut cases, &mut document);
            let what = what.trim().to_string();
            assert!(!what.is_empty(), "{at}: a case without a name");
            cases.push(Case {
                what,
                at,
                fields: Vec::new(),
                document: String::new(),
            });
            continue;
        }
        let Some(case) = cases.last_mut() else {
            let preamble = line.is_empty() || line.starts_with('#');
            assert!(
                preamble,
                "{at}: only comments may come before the first case"
            );
            continue;
        };
        match field(line, keys) {
            Some((key, value)) if document.is_empty() => {
                case.fields.push((key.to_string(), value.to_string()))
            }
            _ => document.push(line),
        }
    }
    finish(&mut cases, &mut document);
    let mut names: Vec<&str> = cases.iter().map(|c| c.what.as_str()).collect();
    names.sort_unstable();
    if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
        panic!("{name}: two cases named {:?}", w[0]);
    }
    cases
}

#[test]
fn the_reader_keeps_documents_verbatim_and_fields_in_order() {
    let text = "# a comment\n\n== first\nsays: a\nsays: b\nmode: planar\n{\"x\":\n  1}\n\n\n\
                == empty\nsays: c\n== last\n[1]";
    let cases = parse("t", text, &["says", "mode"]);
    assert_eq!(cases.len(), 3);
    assert_eq!(cases[0].what, "first");
    assert_eq!(cases[0].at, "t:3");
    assert_eq!(cases[0].all("says"), ["a", "b"]);
    assert_eq!(cases[0].one("mode"), "planar");
    assert_eq!(cases[0].document, "{\"x\":\n  1}");
    assert_eq!(cases[1].document, "");
    assert_eq!(cases[2].document, "[1]");
}

#[test]
#[should_panic(expected = "t:2: only comments may come before the first case")]
fn text_before_the_first_case_is_refused() {
    parse("t", "# c\nmode: planar\n== x\n", &["mode"]);
}

#[test]
#[should_panic(expected = "expected one \"mode:\" field, found 0")]
fn a_missing_field_names_the_case() {
    parse("t", "== x\n{}", &["mode"])[0].one("mode");
}
