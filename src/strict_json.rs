//! JSON text → [`Value`], knowing where an object holds a key twice (format §1.7).
//!
//! `serde_json` (like `JSON.parse`) keeps the last value of a repeated key and says nothing. Here
//! the last value is kept too — so a document reads the same as text or as a parsed object —
//! but every repeat is recorded with its path and the line and column of each occurrence, for
//! the reader to decide per feature ([`parse`]);
//! or a repeat is an error at the key's line and column ([`from_str`], for inputs that are one
//! object, such as a route). Everything else is `serde_json`'s own parsing, including its
//! nesting limit of 128.

use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Number, Value};
use std::fmt;

/// One step of a path from the document root.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Step {
    Key(String),
    Index(usize),
}

/// A key that appears more than once in one object: the path of the key (from the document
/// root), how many times it appears, and where (1-based line and byte column of each
/// occurrence's opening quote). The value kept is the last.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Repeat {
    pub path: Vec<Step>,
    pub times: usize,
    pub at: Vec<(usize, usize)>,
}

impl Repeat {
    /// `line 3:5, line 4:7`: where the key is written.
    pub fn positions(&self) -> String {
        let at: Vec<String> = self
            .at
            .iter()
            .map(|(l, c)| format!("line {l}:{c}"))
            .collect();
        at.join(", ")
    }
}

/// `features[3].properties.name`, as the reader writes paths.
pub fn render(steps: &[Step]) -> String {
    let mut out = String::new();
    for step in steps {
        match step {
            Step::Key(k) => push_key(&mut out, k),
            Step::Index(i) => push_index(&mut out, *i),
        }
    }
    out
}

/// Appends member `k` to a path being written (`a` → `a.k`; the first step has no dot).
pub fn push_key(out: &mut String, k: &str) {
    if !out.is_empty() {
        out.push('.');
    }
    out.push_str(k);
}

/// Appends index `i` to a path being written (`a` → `a[i]`).
pub fn push_index(out: &mut String, i: usize) {
    out.push('[');
    out.push_str(&i.to_string());
    out.push(']');
}

/// A parsed document and its repeated keys, in document order.
pub struct Parsed {
    pub value: Value,
    pub repeats: Vec<Repeat>,
}

/// Parses `text` like `serde_json::from_str::<Value>` (the last value of a repeated key is
/// kept), recording every repeated key.
pub fn parse(text: &str) -> Result<Parsed, serde_json::Error> {
    let mut de = serde_json::Deserializer::from_str(text);
    let (value, mut repeats) = Seed { refuse: false }.deserialize(&mut de)?;
    de.end()?;
    for r in &mut repeats {
        r.path.reverse();
    }
    if !repeats.is_empty() {
        locate(text, &mut repeats);
    }
    Ok(Parsed { value, repeats })
}

/// Parses `text` like `serde_json::from_str::<Value>`, but a repeated key is an error.
pub fn from_str(text: &str) -> Result<Value, serde_json::Error> {
    let mut de = serde_json::Deserializer::from_str(text);
    let (value, _) = Seed { refuse: true }.deserialize(&mut de)?;
    de.end()?;
    Ok(value)
}

/// Repeats found under a value, their paths leaf first (the parents push their step as the
/// value returns, so the clean path costs nothing).
type Found = (Value, Vec<Repeat>);

#[derive(Clone, Copy)]
struct Seed {
    /// A repeat is an error rather than a record.
    refuse: bool,
}

impl<'de> DeserializeSeed<'de> for Seed {
    type Value = Found;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Found, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Seed {
    type Value = Found;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("any JSON value")
    }
    fn visit_bool<E>(self, v: bool) -> Result<Found, E> {
        Ok((Value::Bool(v), Vec::new()))
    }
    fn visit_i64<E>(self, v: i64) -> Result<Found, E> {
        Ok((Value::Number(v.into()), Vec::new()))
    }
    fn visit_u64<E>(self, v: u64) -> Result<Found, E> {
        Ok((Value::Number(v.into()), Vec::new()))
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Found, E> {
        Number::from_f64(v)
            .map(|n| (Value::Number(n), Vec::new()))
            .ok_or_else(|| E::custom(format!("number {} is not finite", crate::math::num(v))))
    }
    fn visit_str<E>(self, v: &str) -> Result<Found, E> {
        Ok((Value::String(v.to_owned()), Vec::new()))
    }
    fn visit_string<E>(self, v: String) -> Result<Found, E> {
        Ok((Value::String(v), Vec::new()))
    }
    fn visit_unit<E>(self) -> Result<Found, E> {
        Ok((Value::Null, Vec::new()))
    }
    fn visit_none<E>(self) -> Result<Found, E> {
        Ok((Value::Null, Vec::new()))
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Found, A::Error> {
        let mut v = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(4096));
        let mut repeats = Vec::new();
        while let Some((x, mut under)) = seq.next_element_seed(self)? {
            for r in &mut under {
                r.path.push(Step::Index(v.len()));
            }
            repeats.append(&mut under);
            v.push(x);
        }
        Ok((Value::Array(v), repeats))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Found, A::Error> {
        let mut m = Map::new();
        let mut repeats: Vec<Repeat> = Vec::new();
        while let Some(key) = map.next_key::<String>()? {
            if m.contains_key(&key) {
                if self.refuse {
                    return Err(de::Error::custom(format!(
                        "the key \"{key}\" appears twice in one object"
                    )));
                }
                let here = [Step::Key(key.clone())];
                // What was found under the value replaced goes with it.
                repeats.retain(|r| r.path.len() == 1 || r.path.last() != here.last());
                match repeats.iter_mut().find(|r| r.path == here) {
                    Some(r) => r.times += 1,
                    None => repeats.push(Repeat {
                        path: here.to_vec(),
                        times: 2,
                        at: Vec::new(),
                    }),
                }
            }
            let (v, mut under) = map.next_value_seed(self)?;
            for r in &mut under {
                r.path.push(Step::Key(key.clone()));
            }
            repeats.append(&mut under);
            m.insert(key, v);
        }
        Ok((Value::Object(m), repeats))
    }
}

/// An open container while `locate` scans: an object and its current key, or an array and the
/// index of its current element.
enum Open {
    Object {
        key: Option<String>,
        expect_key: bool,
    },
    Array(usize),
}

/// Fills in where each repeated key is written, scanning `text` (valid JSON: `parse` read it)
/// once with the path of every key; only called when there are repeats. When a repeated
/// object's parent was itself repeated, the last `times` occurrences (those of the value kept)
/// are kept.
fn locate(text: &str, repeats: &mut [Repeat]) {
    let b = text.as_bytes();
    let (mut line, mut line_start) = (1usize, 0usize);
    let mut stack: Vec<Open> = Vec::new();
    let mut i = 0;
    while let Some(&c) = b.get(i) {
        match c {
            b'\n' => {
                line += 1;
                line_start = i + 1;
            }
            b'{' => stack.push(Open::Object {
                key: None,
                expect_key: true,
            }),
            b'[' => stack.push(Open::Array(0)),
            b'}' | b']' => {
                stack.pop();
            }
            b',' => match stack.last_mut() {
                Some(Open::Object { expect_key, .. }) => *expect_key = true,
                Some(Open::Array(n)) => *n += 1,
                None => {}
            },
            b'"' => {
                let end = string_end(b, i);
                if let Some(Open::Object { key, expect_key }) = stack.last_mut() {
                    if *expect_key {
                        *expect_key = false;
                        let decoded = text.get(i..end).and_then(|s| serde_json::from_str(s).ok());
                        *key = decoded;
                        let path = path_of(&stack);
                        for r in repeats.iter_mut().filter(|r| r.path == path) {
                            r.at.push((line, i - line_start + 1));
                        }
                    }
                }
                i = end;
                continue;
            }
            _ => {}
        }
        i += 1;
    }
    for r in repeats {
        let extra = r.at.len().saturating_sub(r.times);
        r.at.drain(..extra);
    }
}

/// The index just past the string starting at `b[start] == '"'`.
fn string_end(b: &[u8], start: usize) -> usize {
    let mut i = start + 1;
    while let Some(&c) = b.get(i) {
        match c {
            b'\\' => i += 2,
            b'"' => return i + 1,
            _ => i += 1,
        }
    }
    b.len()
}

/// The path of the innermost open container's current key or element.
fn path_of(stack: &[Open]) -> Vec<Step> {
    stack
        .iter()
        .map(|o| match o {
            Open::Object { key, .. } => Step::Key(key.clone().unwrap_or_default()),
            Open::Array(n) => Step::Index(*n),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_like_serde_json() {
        let text = r#"{"a": [1, -2, 3.5, 1e300, "x", null, true, {"b": {}}], "c": -0.0}"#;
        let want = serde_json::from_str::<Value>(text).unwrap();
        assert_eq!(from_str(text).unwrap(), want);
        let parsed = parse(text).unwrap();
        assert_eq!(parsed.value, want);
        assert!(parsed.repeats.is_empty());
        assert!(parse("{} x").is_err(), "trailing characters");
    }

    #[test]
    fn a_repeated_key_is_an_error_at_its_place_when_refused() {
        let e = from_str("{\"type\": \"Point\",\n \"type\": \"LineString\"}").unwrap_err();
        assert!(e.to_string().contains("\"type\" appears twice"), "{e}");
        assert_eq!(e.line(), 2);
        // The same key in two objects is fine.
        assert!(from_str(r#"[{"a": 1}, {"a": 2}]"#).is_ok());
    }

    #[test]
    fn repeats_are_recorded_with_their_paths_and_the_last_value_kept() {
        let text = r#"{"f": [{"p": {"n": 1, "n": 2, "n": 3}}, {"a": {"x": 1, "x": 2}, "a": {"y": 1}}],
                       "g": {"k": 0}}"#;
        let parsed = parse(text).unwrap();
        assert_eq!(parsed.value["f"][0]["p"]["n"], 3, "the last value");
        assert_eq!(parsed.value["f"][1]["a"], serde_json::json!({"y": 1}));
        let found: Vec<(String, usize)> = parsed
            .repeats
            .iter()
            .map(|r| (render(&r.path), r.times))
            .collect();
        // The repeat inside the replaced "a" went with it.
        assert_eq!(
            found,
            [("f[0].p.n".to_string(), 3), ("f[1].a".to_string(), 2)]
        );
        assert_eq!(parsed.repeats[0].at, [(1, 15), (1, 23), (1, 31)]);
        assert_eq!(parsed.repeats[1].positions(), "line 1:42, line 1:65");
    }

    #[test]
    fn positions_are_found_past_escapes_and_across_lines() {
        // A key inside a string is no key; "k\u0031" is "k1".
        let text = "[\"{\\\"k\\\": 1}\", {\"k\\u0031\": 1,\n  \"k1\": [2, {\"x\": 0, \"x\": 1}]}]";
        let parsed = parse(text).unwrap();
        let found: Vec<(String, Vec<(usize, usize)>)> = parsed
            .repeats
            .iter()
            .map(|r| (render(&r.path), r.at.clone()))
            .collect();
        assert_eq!(
            found,
            [
                ("[1].k1".to_string(), vec![(1, 17), (2, 3)]),
                ("[1].k1[1].x".to_string(), vec![(2, 14), (2, 22)]),
            ]
        );
    }
}
