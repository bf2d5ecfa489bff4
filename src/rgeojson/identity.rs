//! The identity of features across documents (format §1.11): two features are the same when
//! they are in the same collection and both have a non-null `id` and the ids are equal JSON
//! values, or, without an `id`, when they are equal JSON values (member order and spacing
//! aside: objects are compared member by member).
//!
//! A fingerprint (FNV-1a over the value's structure, object members in key order) groups the
//! features seen; features with equal fingerprints are compared as values, so a collision never
//! makes two different features one.

use serde_json::Value;
use std::collections::BTreeMap;

/// What a feature is compared by.
#[derive(PartialEq)]
struct Key<'v> {
    collection: Option<String>,
    by_id: bool,
    value: &'v Value,
}

impl<'v> Key<'v> {
    fn of(collection: Option<&str>, feature: &'v Value) -> Key<'v> {
        let (by_id, value) = match feature.get("id") {
            Some(id) if !id.is_null() => (true, id),
            _ => (false, feature),
        };
        Key {
            collection: collection.map(str::to_string),
            by_id,
            value,
        }
    }

    fn fingerprint(&self) -> u64 {
        let h = match &self.collection {
            Some(name) => bytes(bytes(OFFSET, b"c"), name.as_bytes()),
            None => bytes(OFFSET, b"-"),
        };
        print(bytes(h, if self.by_id { b"i" } else { b"v" }), self.value)
    }
}

/// The features of earlier documents, and those of the document being read.
#[derive(Default)]
pub struct Seen<'v> {
    earlier: BTreeMap<u64, Vec<Key<'v>>>,
    current: Vec<(u64, Key<'v>)>,
}

impl<'v> Seen<'v> {
    /// True when an earlier document held the same feature; the feature is remembered for the
    /// documents after this one (repeats inside one document are not copies).
    pub fn is_copy(&mut self, collection: Option<&str>, feature: &'v Value) -> bool {
        let key = Key::of(collection, feature);
        let print = key.fingerprint();
        if self
            .earlier
            .get(&print)
            .is_some_and(|keys| keys.contains(&key))
        {
            return true;
        }
        self.current.push((print, key));
        false
    }

    /// The next document begins: what this one held counts as earlier.
    pub fn next_document(&mut self) {
        for (print, key) in self.current.drain(..) {
            self.earlier.entry(print).or_default().push(key);
        }
    }
}

const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
const PRIME: u64 = 0x0100_0000_01b3;

/// FNV-1a of `data` (the crate's string hash: fingerprints here, the path index of repeats).
pub(super) fn fnv1a(data: &[u8]) -> u64 {
    bytes(OFFSET, data)
}

fn bytes(h: u64, data: &[u8]) -> u64 {
    data.iter()
        .fold(h, |h, b| (h ^ u64::from(*b)).wrapping_mul(PRIME))
}

/// Lengths go in with the contents, so that `["ab"]` and `["a", "b"]` differ.
fn sized(h: u64, tag: &[u8], len: usize) -> u64 {
    bytes(bytes(h, tag), &(len as u64).to_le_bytes())
}

fn print(h: u64, v: &Value) -> u64 {
    match v {
        Value::Null => bytes(h, b"n"),
        Value::Bool(b) => bytes(h, if *b { b"t" } else { b"f" }),
        Value::Number(n) => match (n.as_u64(), n.as_i64()) {
            (Some(u), _) => bytes(bytes(h, b"u"), &u.to_le_bytes()),
            (None, Some(i)) => bytes(bytes(h, b"i"), &i.to_le_bytes()),
            _ => bytes(
                bytes(h, b"d"),
                &n.as_f64().map_or(0, f64::to_bits).to_le_bytes(),
            ),
        },
        Value::String(s) => bytes(sized(h, b"s", s.len()), s.as_bytes()),
        Value::Array(items) => items.iter().fold(sized(h, b"[", items.len()), print),
        Value::Object(members) => members
            .iter()
            .fold(sized(h, b"{", members.len()), |h, (k, v)| {
                print(bytes(sized(h, b"k", k.len()), k.as_bytes()), v)
            }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn copies_are_features_of_earlier_documents() {
        let (a, spaced, other) = (
            json!({ "type": "Feature", "properties": { "n": 1 }, "geometry": null }),
            json!({ "geometry": null, "properties": { "n": 1 }, "type": "Feature" }),
            json!({ "type": "Feature", "properties": { "n": 2 }, "geometry": null }),
        );
        let mut seen = Seen::default();
        assert!(!seen.is_copy(None, &a));
        assert!(
            !seen.is_copy(None, &a),
            "a repeat inside one document is no copy"
        );
        seen.next_document();
        assert!(seen.is_copy(None, &spaced), "member order aside");
        assert!(!seen.is_copy(None, &other));
        assert!(!seen.is_copy(Some("X"), &a), "another collection");
    }

    #[test]
    fn ids_decide_when_both_have_one() {
        let (seven, moved, text) = (
            json!({ "id": 7, "geometry": 1 }),
            json!({ "id": 7, "geometry": 2 }),
            json!({ "id": "7", "geometry": 1 }),
        );
        let mut seen = Seen::default();
        assert!(!seen.is_copy(None, &seven));
        seen.next_document();
        assert!(seen.is_copy(None, &moved));
        assert!(!seen.is_copy(None, &text), "7 and \"7\" differ");
        assert_ne!(
            print(OFFSET, &json!(["ab"])),
            print(OFFSET, &json!(["a", "b"]))
        );
        assert_ne!(print(OFFSET, &json!(1)), print(OFFSET, &json!(1.0)));
    }
}
