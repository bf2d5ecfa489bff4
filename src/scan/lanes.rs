//! The inner loop of every scan: `span[k] = min(span[k], q(k))`, four lanes at a time (what
//! `f32x4` does natively and with simd128), with no scalar tail.
//!
//! A span whose length is not a multiple of four ends with one chunk that overlaps the one
//! before: its lanes are computed again, to the same values, and `min` is idempotent. A span
//! shorter than four goes through a four-lane buffer. (A tail loop of its own would be
//! vectorised by LLVM with a prologue that costs more than the lanes.)

/// Lowers `span` to `q(k)` at every lane `k` (its index in the span, as f32).
#[inline(always)]
pub fn min_lanes(span: &mut [f32], q: impl Fn(f32) -> f32) {
    let n = span.len();
    if n >= 4 {
        chunks(span, &q);
    } else {
        let mut buf = [f32::INFINITY; 4];
        let (Some(b), Some(s)) = (buf.get_mut(..n), span.get_mut(..n)) else {
            return;
        };
        b.copy_from_slice(s);
        chunks(&mut buf, &q);
        span.copy_from_slice(buf.get(..n).unwrap_or(&[]));
    }
}

/// Chunks of four lanes over `span` (at least four long), the last one overlapping the one
/// before when the length is not a multiple of four: one loop, one copy of the lane code.
#[inline(always)]
fn chunks(span: &mut [f32], q: &impl Fn(f32) -> f32) {
    let n = span.len();
    for j in 0..n.div_ceil(4) {
        let s = (4 * j).min(n.saturating_sub(4));
        let Some(c) = span.get_mut(s..s + 4) else {
            return;
        };
        let k0 = s as f32;
        let k = [k0, k0 + 1.0, k0 + 2.0, k0 + 3.0];
        for (v, k) in c.iter_mut().zip(k) {
            let q = q(k);
            *v = if q < *v { q } else { *v };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_lane_once_or_again_to_the_same_value() {
        for n in 0..13 {
            let mut span: Vec<f32> = (0..n)
                .map(|k| if k % 3 == 0 { 0.5 } else { 99.0 })
                .collect();
            min_lanes(&mut span, |k| k);
            for (k, &v) in span.iter().enumerate() {
                let want = if k % 3 == 0 {
                    (k as f32).min(0.5)
                } else {
                    k as f32
                };
                assert_eq!(v, want, "n {n} k {k}");
            }
        }
    }
}
