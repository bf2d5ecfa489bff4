//! Several documents loaded as one field (format §1.9): the answers of overlapping area
//! requests (LAR-backend circles, OGC API – Features pages) or files, each parsed strictly from
//! its text, their features together.
//!
//! Paths are prefixed `documents[i]` (`documents[2].features[5].geometry`). A feature of a
//! document that is the same as one of an earlier document is loaded once (the first); features
//! are the same when they are in the same collection and
//! - both have a non-null `id`: the ids are equal (`1` and `"1"` differ), whatever else they hold;
//! - otherwise: they are equal JSON values (the same members with equal values; the order of
//!   members and the spacing aside).
//!
//! Features repeated inside one document all load, as with [`super::load_str`]. A skipped copy
//! counts neither as loaded nor as rejected (it was received once).
//!
//! Zone documents (ED-318, ED-269: named by the `format` option or each detected, format §9) are
//! loaded by the zone reader, the same identity telling their repeated zones; zone documents
//! and RGeoJSON ones are not mixed in one load.

use super::container::{self, Candidate, Contents};
use super::identity::Seen;
use super::zones::{self, Format, ZoneDocument};
use super::{check_size, json_error, load_contents, LoadOptions};
use crate::error::LoadError;
use crate::field::Field;
use crate::strict_json::{Repeat, Step};
use serde_json::Value;

/// One document's text, and the collection its features form when it names none itself (a plain
/// GeoJSON file or page; a LAR-backend answer keeps its own `dbs` names).
#[derive(Clone, Copy, Debug)]
pub struct Document<'a> {
    pub text: &'a str,
    pub collection: Option<&'a str>,
}

/// Loads `documents` as one field. Fails as [`super::load_str`] does, the message of a document
/// that is not JSON or no accepted container naming it (`documents[i]: …`); `maxBytes` bounds
/// the texts together.
pub fn load_documents(
    documents: &[Document<'_>],
    options: &LoadOptions,
) -> Result<Field, LoadError> {
    check_size(documents.iter().map(|d| d.text.len()).sum(), options)?;
    let mut values = Vec::with_capacity(documents.len());
    let mut repeats = Vec::new();
    for (i, doc) in documents.iter().enumerate() {
        let text = doc.text.strip_prefix('\u{feff}').unwrap_or(doc.text);
        let parsed =
            crate::strict_json::parse(text).map_err(|e| in_document(i, json_error(text, &e)))?;
        // Repeated keys are judged by path (format §1.7): the paths of this document's.
        let prefix = [Step::Key("documents".into()), Step::Index(i)];
        repeats.extend(parsed.repeats.into_iter().map(|mut r| {
            r.path.splice(0..0, prefix.iter().cloned());
            r
        }));
        values.push(parsed.value);
    }
    if let Some(zone_docs) = zone_documents(documents, &values, options)? {
        return load_zone_documents(&zone_docs, &repeats, options);
    }
    let mut all = Contents::default();
    let mut document_of = Vec::new();
    for (i, (doc, value)) in documents.iter().zip(&mut values).enumerate() {
        let contents = container::contents(value).map_err(|e| in_document(i, e))?;
        let prefix = format!("documents[{i}]");
        let named = |c: Option<String>| c.or_else(|| doc.collection.map(str::to_string));
        for (mut issue, collection) in contents.issues {
            issue.path = prefixed(&prefix, &issue.path);
            all.issues.push((issue, named(collection)));
        }
        for cand in contents.candidates {
            all.candidates.push(Candidate {
                path: prefixed(&prefix, &cand.path),
                value: cand.value,
                collection: named(cand.collection),
            });
            document_of.push(i);
        }
    }
    // A feature an earlier document held too is loaded once; repeats inside one document all load.
    let copies: Vec<bool> = {
        let mut seen = Seen::default();
        let mut current = 0;
        let in_documents = all.candidates.iter().zip(&document_of);
        in_documents
            .map(|(cand, &d)| {
                if d != current {
                    seen.next_document();
                    current = d;
                }
                seen.is_copy(cand.collection.as_deref(), cand.value)
            })
            .collect()
    };
    let mut copy = copies.into_iter();
    all.candidates.retain(|_| !copy.next().unwrap_or(false));
    load_contents(all, &repeats, options)
}

/// The documents as zone documents (ED-318, ED-269: format §9), when they are (named by the
/// `format` option, or each detected); `None` when they are RGeoJSON. A mix is refused.
fn zone_documents<'v>(
    documents: &[Document<'_>],
    values: &'v [Value],
    options: &LoadOptions,
) -> Result<Option<Vec<ZoneDocument<'v>>>, LoadError> {
    let formats: Vec<Format> = values
        .iter()
        .map(|v| match options.format {
            Format::Auto => zones::detect(v),
            f => f,
        })
        .collect();
    let is_zone = |f: &Format| !matches!(f, Format::RGeoJson | Format::Auto);
    let Some(first) = formats.iter().position(is_zone) else {
        return Ok(None);
    };
    if let Some(other) = formats.iter().position(|f| !is_zone(f)) {
        return Err(LoadError::NotRGeoJson(format!(
            "documents[{first}] is a zone document and documents[{other}] is not: load zone documents and RGeoJSON separately"
        )));
    }
    let docs = values
        .iter()
        .zip(formats)
        .enumerate()
        .map(|(i, (v, f))| ZoneDocument {
            collection: documents
                .get(i)
                .and_then(|d| d.collection)
                .map(str::to_string),
            ..ZoneDocument::new(v, f, &format!("documents[{i}]"))
        })
        // The `collections` option: a zone document forms one collection, read or not.
        .filter(|doc| options.reads(&doc.collection))
        .collect();
    Ok(Some(docs))
}

/// Zone documents as one field, a zone an earlier document held loaded once.
fn load_zone_documents<'v>(
    docs: &[ZoneDocument<'v>],
    repeats: &[Repeat],
    options: &LoadOptions,
) -> Result<Field, LoadError> {
    let mut seen = Seen::default();
    let mut current = 0;
    zones::load_zones(docs, repeats, options, &mut |d, zone| {
        if d != current {
            // Only later documents' copies are skipped: repeats inside one all load.
            seen.next_document();
            current = d;
        }
        seen.is_copy(docs.get(d).and_then(|doc| doc.collection.as_deref()), zone)
    })
}

/// `documents[i]` joined with a path inside the document (`""`, `[3]`, `features[2]`).
fn prefixed(prefix: &str, path: &str) -> String {
    if path.is_empty() || path.starts_with('[') {
        format!("{prefix}{path}")
    } else {
        format!("{prefix}.{path}")
    }
}

/// The error of one document, saying which.
fn in_document(i: usize, e: LoadError) -> LoadError {
    match e {
        LoadError::NotJson(m) => LoadError::NotJson(format!("documents[{i}]: {m}")),
        LoadError::NotRGeoJson(m) => LoadError::NotRGeoJson(format!("documents[{i}]: {m}")),
        LoadError::Limit(m) => LoadError::Limit(format!("documents[{i}]: {m}")),
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load(texts: &[(&str, Option<&str>)]) -> Result<Field, LoadError> {
        let docs: Vec<Document> = texts
            .iter()
            .map(|&(text, collection)| Document { text, collection })
            .collect();
        load_documents(&docs, &LoadOptions::default())
    }

    const A: &str = r#"{"type":"Feature","properties":{"name":"a"},"geometry":{"type":"Point","coordinates":[0,0]}}"#;
    const A_SPACED: &str = r#"{ "geometry": {"coordinates": [0, 0], "type": "Point"}, "properties": {"name": "a"}, "type": "Feature" }"#;
    const B: &str = r#"{"type":"Feature","properties":{"name":"b"},"geometry":{"type":"Point","coordinates":[0.01,0]}}"#;

    #[test]
    fn identical_features_of_later_documents_load_once() -> Result<(), LoadError> {
        let fc = format!(r#"{{"type":"FeatureCollection","features":[{A},{B}]}}"#);
        let field = load(&[(&fc, Some("X")), (A_SPACED, Some("X"))])?;
        assert_eq!(field.units().len(), 2);
        assert_eq!(field.units()[0].path, "documents[0].features[0]");
        assert_eq!(field.units()[1].path, "documents[0].features[1]");
        assert_eq!(field.units()[0].collection.as_deref(), Some("X"));
        // In another collection it is another feature.
        assert_eq!(load(&[(A, Some("X")), (A, Some("Y"))])?.units().len(), 2);
        // Repeated inside one document: both load.
        assert_eq!(load(&[(&format!("[{A},{A}]"), None)])?.units().len(), 2);
        Ok(())
    }

    #[test]
    fn features_with_an_id_are_the_same_by_id() -> Result<(), LoadError> {
        let one = r#"{"type":"Feature","id":7,"properties":{},"geometry":{"type":"Point","coordinates":[0,0]}}"#;
        let moved = r#"{"type":"Feature","id":7,"properties":{},"geometry":{"type":"Point","coordinates":[1,0]}}"#;
        let text_id = r#"{"type":"Feature","id":"7","properties":{},"geometry":{"type":"Point","coordinates":[1,0]}}"#;
        let field = load(&[(one, None), (moved, None), (text_id, None)])?;
        let paths: Vec<_> = field.units().iter().map(|u| u.path.as_str()).collect();
        assert_eq!(paths, ["documents[0]", "documents[2]"]);
        Ok(())
    }

    #[test]
    fn lar_answers_keep_their_collections_and_issues_name_the_document() -> Result<(), LoadError> {
        let lar = format!(r#"{{"dbs":{{"HOSPITALS":[{A}],"SCHOOLS":[{B},{{"geometry":null}}]}}}}"#);
        let field = load(&[(B, Some("FILE")), (&lar, Some("IGNORED"))])?;
        let names: Vec<_> = field
            .units()
            .iter()
            .map(|u| u.collection.as_deref().unwrap_or(""))
            .collect();
        assert_eq!(names, ["FILE", "HOSPITALS", "SCHOOLS"]);
        assert_eq!(field.issues().len(), 1);
        assert_eq!(
            field.issues()[0].path,
            "documents[1].dbs.SCHOOLS[1].geometry"
        );
        Ok(())
    }

    #[test]
    fn a_document_that_is_not_json_is_named() {
        let Err(e) = load(&[(A, None), (r#"{"type": "Feature", "#, None)]) else {
            panic!("a cut-off document must fail the load");
        };
        assert_eq!(e.kind(), "json");
        assert!(e.to_string().contains("documents[1]: "), "{e}");
        let Err(e) = load(&[(A, None), ("42", None)]) else {
            panic!("a number is no document");
        };
        assert_eq!(e.kind(), "not-rgeojson");
        assert!(e.to_string().contains("documents[1]: "), "{e}");
    }

    #[test]
    fn zone_documents_load_as_zones_a_repeated_zone_once() -> Result<(), LoadError> {
        const ED318: &str = include_str!("../../tests/fixtures/geozones/ed318.json");
        let one = load(&[(ED318, None)])?;
        let root: Value =
            serde_json::from_str(ED318).map_err(|e| LoadError::NotJson(e.to_string()))?;
        let again =
            serde_json::json!({ "type": "FeatureCollection", "features": [root["features"][0]] });
        let page = again.to_string();
        let both = load(&[(ED318, Some("Z")), (&page, Some("Z"))])?;
        assert!(both
            .units()
            .iter()
            .all(|u| u.collection.as_deref() == Some("Z")));
        assert_eq!(
            one.units()[0].collection,
            None,
            "a document without one: unnamed"
        );
        assert!(!one.units().is_empty());
        assert_eq!(
            both.units().len(),
            one.units().len(),
            "the repeated zone loads once"
        );
        assert!(both.units()[0].path.starts_with("documents[0].features[0]"));
        // A zone document beside an RGeoJSON one is refused, naming both.
        let Err(e) = load(&[(ED318, None), (A, None)]) else {
            panic!("a mix must fail");
        };
        assert!(
            e.to_string()
                .contains("documents[0] is a zone document and documents[1] is not"),
            "{e}"
        );
        Ok(())
    }

    #[test]
    fn repeated_keys_are_judged_in_their_document() -> Result<(), LoadError> {
        let repeated = r#"{"type":"Feature","properties":{"name":"a","name":"b"},"geometry":{"type":"Point","coordinates":[1,0]}}"#;
        let field = load(&[(A, None), (repeated, None)])?;
        assert_eq!(
            field.units().len(),
            2,
            "a repeat in properties: the feature loads"
        );
        let paths: Vec<_> = field.issues().iter().map(|i| i.path.as_str()).collect();
        assert_eq!(paths, ["documents[1].properties.name"]);
        Ok(())
    }

    #[test]
    fn max_bytes_bounds_the_texts_together() {
        let options = LoadOptions {
            max_bytes: A.len() + B.len() - 1,
            ..LoadOptions::default()
        };
        let docs = [A, B].map(|text| Document {
            text,
            collection: None,
        });
        assert!(matches!(
            load_documents(&docs, &options),
            Err(LoadError::Limit(_))
        ));
    }
}
