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

/// Sorts `(key, value)` pairs by key (`total_cmp`). One sort for every such list in the crate:
/// each distinct comparison closure is a whole sort routine in the wasm.
#[inline(never)]
pub fn sort_by_f64_key(v: &mut [(f64, u32)]) {
    v.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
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

/// Sorts numbers by `total_cmp` (one routine for every such sort).
#[inline(never)]
pub fn sort_f64(v: &mut [f64]) {
    v.sort_unstable_by(f64::total_cmp);
}
