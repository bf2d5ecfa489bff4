//! The tests' one deterministic generator (xorshift64), used by every test that draws
//! pseudo-random cases (`use crate::common::rng::Rng;` in the native tests).

/// xorshift64; seed with any non-zero value.
pub struct Rng(pub u64);

#[allow(dead_code)] // each test file uses some of these
impl Rng {
    /// A generator from a small seed (1, 2, …): spread over 64 bits first, since xorshift's
    /// first outputs from a small state are small too.
    pub fn seeded(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    /// Uniform in `0..n` (0 for `n = 0`).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }

    /// Uniform in `[lo, hi)`.
    pub fn f(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next() >> 11) as f64 / (1u64 << 53) as f64)
    }

    pub fn pick<'a, T>(&mut self, v: &'a [T]) -> &'a T {
        &v[self.below(v.len())]
    }
}
