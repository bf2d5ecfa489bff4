//! Repeated keys, decided per feature (format §1.7). The parser keeps the last value of a key
//! that appears twice in one object and records where ([`crate::strict_json::parse`]); here each
//! repeat is given to the feature it is in. A repeat in a member that defines the restriction
//! rejects that feature (which value did the author mean?); anywhere else — a property, a foreign
//! member — the feature loads with a warning. A repeat outside every feature (in the container)
//! is a warning of the document.

use super::identity::fnv1a;
use crate::error::Issue;
use crate::math::sort_u64;
use crate::strict_json::{render, Repeat, Step};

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
    /// Per candidate, its repeats' issues (empty when the document has no repeat).
    per_candidate: Vec<Vec<Issue>>,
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
        let paths: Vec<&str> = paths.collect();
        let index = PathIndex::new(&paths);
        judged.per_candidate = vec![Vec::new(); paths.len()];
        for r in repeats {
            // The longest prefix that is a candidate (candidates do not nest in each other).
            let found = (0..r.path.len())
                .rev()
                .find_map(|k| index.find(&render(&r.path[..k])).map(|i| (i, k)));
            match found.and_then(|(i, k)| Some((judged.per_candidate.get_mut(i)?, k))) {
                Some((issues, k)) => issues.push(issue(r, r.path.get(k..).unwrap_or(&[]))),
                None => judged.outside.push(issue(r, &[])),
            }
        }
        judged
    }

    /// Candidate `i`'s warnings, or the error that rejects it.
    pub fn take(&mut self, i: usize) -> Result<Vec<Issue>, Issue> {
        let mut issues = self
            .per_candidate
            .get_mut(i)
            .map(std::mem::take)
            .unwrap_or_default();
        match issues.iter().position(Issue::is_error) {
            Some(e) => Err(issues.swap_remove(e)),
            None => Ok(issues),
        }
    }
}

/// The candidates' paths by their FNV-1a fingerprint (the crate's string hash,
/// [`super::identity`]) in one sorted list of `fingerprint << 32 | index`: a path is looked up
/// by binary search and compared with the candidates of its fingerprint, so that a collision
/// never finds a wrong one. (No hash map: its table and hasher would be code of their own in the
/// wasm; this sorts with the crate's one integer sort.)
struct PathIndex<'a, 'p> {
    paths: &'a [&'p str],
    keys: Vec<u64>,
}

impl<'a, 'p> PathIndex<'a, 'p> {
    fn new(paths: &'a [&'p str]) -> PathIndex<'a, 'p> {
        // A key keeps 32 bits of the index: the wasm cannot hold 2^32 candidates (each is
        // bytes of a document in its 4 GiB), and a native document of that many would have its
        // candidates past 2^32 found in none (their repeats warnings of the document).
        let mut keys: Vec<u64> = (0..=u32::MAX)
            .zip(paths)
            .map(|(i, p)| Self::print(p) | u64::from(i))
            .collect();
        sort_u64(&mut keys);
        PathIndex { paths, keys }
    }

    /// The fingerprint of `path`, in the high 32 bits.
    fn print(path: &str) -> u64 {
        fnv1a(path.as_bytes()) & !0xffff_ffff
    }

    /// The index of the candidate at `path`, if one is.
    fn find(&self, path: &str) -> Option<usize> {
        let print = Self::print(path);
        let from = self.keys.partition_point(|&k| k < print);
        self.keys
            .get(from..)?
            .iter()
            .take_while(|&&k| k & !0xffff_ffff == print)
            .map(|&k| (k & 0xffff_ffff) as usize)
            .find(|&i| self.paths.get(i) == Some(&path))
    }
}

#[cfg(test)]
mod tests {
    use super::PathIndex;

    /// Every candidate is found at its index, nothing else is; two paths of one fingerprint
    /// (a collision, made by hand) are told apart by their text.
    #[test]
    fn the_path_index_finds_each_candidate_and_only_them() {
        let owned: Vec<String> = (0..1000)
            .map(|i| format!("features[{i}]"))
            .chain(["dbs.A[0]".to_string(), "documents[1].features[2]".into()])
            .collect();
        let paths: Vec<&str> = owned.iter().map(String::as_str).collect();
        let index = PathIndex::new(&paths);
        for (i, p) in paths.iter().enumerate() {
            assert_eq!(index.find(p), Some(i), "{p}");
        }
        for p in ["", "features", "features[1000]", "dbs.A", "documents[1]"] {
            assert_eq!(index.find(p), None, "{p}");
        }
        let pair = ["features[0]", "features[1]"];
        let print = PathIndex::print(pair[1]);
        let collided = PathIndex {
            paths: &pair,
            keys: vec![print, print | 1],
        };
        assert_eq!(collided.find(pair[1]), Some(1));
        assert_eq!(collided.find(pair[0]), None);
    }
}
