//! Repeated keys, decided per feature (format §1.7). The parser keeps the last value of a key
//! that appears twice in one object and records where ([`crate::strict_json::parse`]); here each
//! repeat is given to the feature it is in. A repeat in a member that defines the restriction
//! rejects that feature (which value did the author mean?); anywhere else — a property, a foreign
//! member — the feature loads with a warning. A repeat outside every feature (in the container)
//! is a warning of the document.

use crate::error::Issue;
use crate::strict_json::{render, Repeat, Step};
use std::collections::HashMap;

/// Members that define a restriction: a repeat at or under one of them, directly in a feature
/// or a bare geometry or in a feature's `properties`, rejects the feature. Readers of other
/// formats add their members here (one list for every format).
pub const RESTRICTION_MEMBERS: &[&str] = &[
    "type",
    "geometry",
    "geometries",
    "coordinates",
    "repulsion",
    "shape",
    "time",
    "times",
    "altitude",
    super::standard::MARKER,
    // ED-318 and ED-269 zones (format §9): their identity, type and applicability (vertical
    // limits and circles are inside `geometry`).
    "identifier",
    "restriction",
    "limitedApplicability",
    "applicability",
];

/// Whether a repeat at `rel` (its path below the feature) changes what the feature restricts.
fn defines_restriction(rel: &[Step]) -> bool {
    let is = |s: &Step| matches!(s, Step::Key(k) if RESTRICTION_MEMBERS.contains(&k.as_str()));
    match rel {
        // Two `properties` objects: the time window or altitude band of one is lost.
        [Step::Key(p)] if p == "properties" => true,
        [Step::Key(p), member, ..] if p == "properties" => is(member),
        [member, ..] => is(member),
        [] => false,
    }
}

fn key_of(r: &Repeat) -> &str {
    match r.path.last() {
        Some(Step::Key(k)) => k,
        _ => "",
    }
}

/// The issue of one repeat at `rel` below its feature.
pub fn issue(r: &Repeat, rel: &[Step]) -> Issue {
    let (key, times, path) = (key_of(r), r.times, render(&r.path));
    let at = match r.positions() {
        p if p.is_empty() => String::new(),
        p => format!(" ({p})"),
    };
    if defines_restriction(rel) {
        Issue::error(
            path,
            format!("the key \"{key}\" appears {times} times{at} in one object of a member that defines the restriction; which value was meant is unknown, so the feature is rejected"),
        )
    } else {
        Issue::warning(
            path,
            format!("the key \"{key}\" appears {times} times{at} in one object; the last value is kept (as JSON.parse does)"),
        )
    }
}

/// The repeats of a document, each given to the candidate feature whose path starts it.
#[derive(Default)]
pub struct Judged {
    per_candidate: HashMap<usize, Vec<Issue>>,
    /// Warnings for repeats in no feature (the container's own members).
    pub outside: Vec<Issue>,
}

impl Judged {
    /// `paths` are the candidates' paths, in their order.
    pub fn new<'p>(repeats: &[Repeat], paths: impl Iterator<Item = &'p str>) -> Judged {
        let mut judged = Judged::default();
        if repeats.is_empty() {
            return judged;
        }
        let index: HashMap<&str, usize> = paths.enumerate().map(|(i, p)| (p, i)).collect();
        for r in repeats {
            // The longest prefix that is a candidate (candidates do not nest in each other).
            let found = (0..r.path.len())
                .rev()
                .find_map(|k| index.get(render(&r.path[..k]).as_str()).map(|&i| (i, k)));
            match found {
                Some((i, k)) => {
                    let rel = r.path.get(k..).unwrap_or(&[]);
                    judged
                        .per_candidate
                        .entry(i)
                        .or_default()
                        .push(issue(r, rel));
                }
                None => judged.outside.push(issue(r, &[])),
            }
        }
        judged
    }

    /// Candidate `i`'s warnings, or the error that rejects it.
    pub fn take(&mut self, i: usize) -> Result<Vec<Issue>, Issue> {
        let mut issues = self.per_candidate.remove(&i).unwrap_or_default();
        match issues.iter().position(Issue::is_error) {
            Some(e) => Err(issues.swap_remove(e)),
            None => Ok(issues),
        }
    }
}
