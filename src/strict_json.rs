//! JSON text → [`Value`], knowing where an object holds a key twice (format §1.7).
//!
//! `serde_json` (like `JSON.parse`) keeps the last value of a repeated key and says nothing. Here
//! the last value is kept too — so a document reads the same as text or as a parsed object —
//! but every repeat is recorded with its path, for the reader to decide per feature ([`parse`]);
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
/// root) and how many times it appears. The value kept is the last.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Repeat {
    pub path: Vec<Step>,
    pub times: usize,
}

/// `features[3].properties.name`, as the reader writes paths.
pub fn render(steps: &[Step]) -> String {
    let mut out = String::new();
    for step in steps {
        match step {
            Step::Key(k) => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(k);
            }
            Step::Index(i) => {
                out.push('[');
                out.push_str(&i.to_string());
                out.push(']');
            }
        }
    }
    out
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
    }
}
