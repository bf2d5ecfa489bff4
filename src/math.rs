//! Elementary functions from the `libm` crate on every target, so that native and wasm builds
//! give the same bits (a platform libm such as glibc differs from wasm's in the last place).
//! Square roots are exact in IEEE arithmetic and stay with `f64::sqrt`.

#[inline]
pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

#[inline]
pub fn exp_m1(x: f64) -> f64 {
    libm::expm1(x)
}

#[inline]
pub fn ln(x: f64) -> f64 {
    libm::log(x)
}

#[inline]
pub fn ln_1p(x: f64) -> f64 {
    libm::log1p(x)
}

#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}

#[inline]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}

#[inline]
pub fn tan(x: f64) -> f64 {
    libm::tan(x)
}

#[inline]
pub fn asin(x: f64) -> f64 {
    libm::asin(x)
}

#[inline]
pub fn acos(x: f64) -> f64 {
    libm::acos(x)
}

#[inline]
pub fn sinh(x: f64) -> f64 {
    libm::sinh(x)
}

#[inline]
pub fn atan(x: f64) -> f64 {
    libm::atan(x)
}

#[inline]
pub fn hypot(x: f64, y: f64) -> f64 {
    libm::hypot(x, y)
}

/// `x` limited to `[lo, hi]`, as `f64::clamp` computes it (NaN stays NaN), but without its
/// panic when `lo > hi`: that panic formats both bounds, and a formatter of `f64` is some 20 KB
/// of wasm (see [`num`]). The crate clamps floats only through this (clippy.toml).
#[inline]
pub fn clamp(x: f64, lo: f64, hi: f64) -> f64 {
    let x = if x < lo { lo } else { x };
    if x > hi {
        hi
    } else {
        x
    }
}

/// A number for messages: the shortest digits that read back as `x` (`1e-7`, `250`, `0.1`),
/// `NaN`, `inf` or `-inf`. Written by serde_json's number writer, already in the wasm: core's
/// float formatting would add some 20 KB to it, so the crate formats no `f64` otherwise.
pub fn num(x: f64) -> String {
    match serde_json::Number::from_f64(x) {
        Some(n) => {
            let s = n.to_string();
            match s.strip_suffix(".0") {
                Some(whole) => whole.to_string(),
                None => s,
            }
        }
        None if x.is_nan() => "NaN".into(),
        None if x > 0.0 => "inf".into(),
        None => "-inf".into(),
    }
}

/// Sorts a short list by `less` (insertion sort). For lists of some tens of items, where a
/// `sort_unstable_by` would add a whole sort routine (≈ 5 KB of wasm) per comparison.
pub fn sort_small_by<T>(v: &mut [T], less: impl Fn(&T, &T) -> bool) {
    for i in 1..v.len() {
        let mut j = i;
        while j > 0 && less(&v[j], &v[j - 1]) {
            v.swap(j, j - 1);
            j -= 1;
        }
    }
}

/// Sorts integers (one routine for every such sort: keys packed into a `u64`).
#[inline(never)]
pub fn sort_u64(v: &mut [u64]) {
    v.sort_unstable();
}

/// The bits of the largest `f32` not above `x ≥ 0` (NaN: infinity), as a key that sorts as
/// the numbers do: for ordering non-negative bounds through [`sort_u64`].
pub fn key_below(x: f64) -> u32 {
    if x.is_nan() {
        return f32::INFINITY.to_bits();
    }
    let f = x.max(0.0) as f32;
    let bits = f.to_bits();
    if f64::from(f) > x && bits > 0 {
        bits - 1
    } else {
        bits
    }
}

/// Sorts `(index, value)` pairs by index, equal indices in their order (indices below 2³²),
/// through [`sort_u64`].
pub fn sort_by_index(v: &mut [(usize, f64)]) {
    let mut keys: Vec<u64> = v
        .iter()
        .enumerate()
        .map(|(k, e)| ((e.0 as u64) << 32) | k as u64)
        .collect();
    sort_u64(&mut keys);
    let sorted: Vec<(usize, f64)> = keys
        .iter()
        .filter_map(|&k| v.get((k & 0xffff_ffff) as usize).copied())
        .collect();
    for (slot, e) in v.iter_mut().zip(sorted) {
        *slot = e;
    }
}

/// Lists up to this long are sorted in place, without keys.
const SMALL: usize = 20;

/// The key of `x` that orders as `f64::total_cmp` orders the numbers: the sign bit flipped for
/// positive numbers, every bit for negative ones.
fn total_key(x: f64) -> u64 {
    let b = x.to_bits();
    if b >> 63 == 1 {
        !b
    } else {
        b | 1 << 63
    }
}

/// The number of a [`total_key`], bit for bit.
fn from_total_key(k: u64) -> f64 {
    f64::from_bits(if k >> 63 == 1 { k & !(1 << 63) } else { !k })
}

/// Sorts numbers by `total_cmp`: short lists in place, longer ones through [`sort_u64`] on their
/// [`total_key`]s (held in `keys`, a buffer the caller may reuse).
pub fn sort_f64_with(v: &mut [f64], keys: &mut Vec<u64>) {
    if v.len() <= SMALL {
        sort_small_by(v, |a, b| a.total_cmp(b).is_lt());
        return;
    }
    keys.clear();
    keys.extend(v.iter().map(|&x| total_key(x)));
    sort_u64(keys);
    for (x, &k) in v.iter_mut().zip(keys.iter()) {
        *x = from_total_key(k);
    }
}

/// Sorts numbers by `total_cmp` (one routine for every sort of the crate: [`sort_f64_with`]).
pub fn sort_f64(v: &mut [f64]) {
    sort_f64_with(v, &mut Vec::new());
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_below_sort_as_their_numbers_and_never_exceed_them() {
        let xs = [
            0.0,
            1e-300,
            0.1,
            0.3,
            1.0 / 3.0,
            1.0,
            8.0,
            27.6,
            1e30,
            1e39,
            f64::MAX,
            f64::INFINITY,
        ];
        for w in xs.windows(2) {
            assert!(key_below(w[0]) <= key_below(w[1]), "{} {}", w[0], w[1]);
        }
        for &x in &xs {
            assert!(f64::from(f32::from_bits(key_below(x))) <= x, "{x}");
        }
        assert_eq!(key_below(f64::NAN), f32::INFINITY.to_bits());
        let mut v = vec![(3, 0.5), (1, 2.0), (3, 0.25), (1, 1.0)];
        sort_by_index(&mut v);
        assert_eq!(
            v,
            vec![(1, 2.0), (1, 1.0), (3, 0.5), (3, 0.25)],
            "by index, ties in order"
        );
        let mut w = vec![5, 1, 4, 2];
        sort_small_by(&mut w, |a, b| a < b);
        assert_eq!(w, vec![1, 2, 4, 5]);
        assert_eq!(num(250.0), "250");
        assert_eq!(num(0.1), "0.1");
        assert_eq!(num(f64::NEG_INFINITY), "-inf");
    }

    #[test]
    fn sort_f64_orders_bit_for_bit_as_total_cmp() {
        let special = [
            f64::NAN,
            -f64::NAN,
            f64::from_bits(0x7ff0_0000_0000_0001),
            f64::from_bits(0xfff8_0000_0000_0123),
            0.0,
            -0.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MIN_POSITIVE / 3.0,
            -f64::MIN_POSITIVE / 7.0,
            f64::from_bits(1),
            -f64::from_bits(1),
            f64::MAX,
            f64::MIN,
        ];
        let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let mut keys = Vec::new();
        for round in 0..200 {
            let n = (next() % 96) as usize;
            let v: Vec<f64> = (0..n)
                .map(|_| match next() % 4 {
                    0 => special[(next() % special.len() as u64) as usize],
                    1 => f64::from_bits(next()),
                    2 => (next() % 7) as f64 - 3.0,
                    _ => (next() as f64 / u64::MAX as f64 - 0.5) * 1e3,
                })
                .collect();
            let mut want = v.clone();
            want.sort_by(f64::total_cmp);
            let mut got = v.clone();
            if round % 2 == 0 {
                sort_f64(&mut got);
            } else {
                sort_f64_with(&mut got, &mut keys);
            }
            let bits = |w: &[f64]| w.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&got), bits(&want), "{v:?}");
        }
    }
}
