//! How unit values combine into the shared field Ω.

/// The combination rule of a field.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Combine {
    /// `Ω = maxᵢ σᵢ` (the paper's rule).
    #[default]
    Max,
    /// Probabilistic union `Ω = 1 − ∏ᵢ (1 − σᵢ)`: overlapping restrictions reinforce each other;
    /// never below `Max`, equal to it where only one unit reaches.
    Union,
}

impl Combine {
    /// Parses `"max"` or `"union"` (as `FromStr` does, in `rgeojson/options.rs`).
    pub fn parse(name: &str) -> Option<Combine> {
        name.parse().ok()
    }
}
