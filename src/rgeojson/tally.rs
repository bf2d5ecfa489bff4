//! What a load did with each feature it received: loaded (with its warnings) or rejected (with
//! its error), counted per collection (format §1.7). received = loaded + rejected, where the
//! rejected are the issues of severity `error`, one per feature.

use crate::error::Issue;
use crate::field::CollectionCount;

/// The issues and per-collection counts of one load, in document order.
#[derive(Default)]
pub struct Tally {
    pub issues: Vec<Issue>,
    pub counts: Vec<CollectionCount>,
}

impl Tally {
    /// The count of collection `name`, added on its first use.
    fn slot(&mut self, name: &Option<String>) -> &mut CollectionCount {
        let i = match self.counts.iter().position(|c| &c.name == name) {
            Some(i) => i,
            None => {
                self.counts.push(CollectionCount {
                    name: name.clone(),
                    ..CollectionCount::default()
                });
                self.counts.len() - 1
            }
        };
        &mut self.counts[i]
    }

    /// A feature of `collection` loaded; `warnings` say what was repaired or ignored in it.
    pub fn loaded(&mut self, collection: &Option<String>, warnings: Vec<Issue>) {
        debug_assert!(warnings.iter().all(|w| !w.is_error()));
        self.slot(collection).loaded += 1;
        self.issues.extend(warnings);
    }

    /// A feature of `collection` was rejected for `error`.
    pub fn rejected(&mut self, collection: &Option<String>, error: Issue) {
        debug_assert!(error.is_error());
        self.slot(collection).rejected += 1;
        self.issues.push(error);
    }

    /// A feature of `collection` was not read (the load option `collections` leaves it out).
    pub fn excluded(&mut self, collection: &Option<String>) {
        self.slot(collection).excluded += 1;
    }

    /// How many features were rejected.
    pub fn rejected_count(&self) -> usize {
        self.counts.iter().map(|c| c.rejected).sum()
    }
}
