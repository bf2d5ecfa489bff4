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

/// Sorts `(key, value)` pairs by key (`total_cmp`). One sort for every such list in the crate:
/// each distinct comparison closure is a whole sort routine in the wasm.
#[inline(never)]
pub fn sort_by_f64_key(v: &mut [(f64, u32)]) {
    v.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
}

/// Sorts `(index, value)` pairs by index, then value.
#[inline(never)]
pub fn sort_by_index(v: &mut [(usize, f64)]) {
    v.sort_unstable_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
}

/// Sorts numbers by `total_cmp` (one routine for every such sort).
#[inline(never)]
pub fn sort_f64(v: &mut [f64]) {
    v.sort_unstable_by(f64::total_cmp);
}
