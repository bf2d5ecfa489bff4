//! One-dimensional minimisation and sub-level sets of a function that is not quadratic: `q`
//! outside an ellipse, and `−Ω` of the union combination.
//!
//! Robust rather than clever: the function is sampled on a fine grid of the interval plus any
//! points the caller knows to be special (piece boundaries, minima of other terms); every local
//! minimum of the samples is refined by golden-section search on its bracket to machine
//! precision, and every crossing of the threshold between neighbouring samples is located by
//! bisection. A minimum narrower than the grid spacing that no special point marks could be
//! missed; the callers pass the closed-form minima of the pieces as special points.

// `!(a <= b)` is meant: it is also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

/// Golden-section search for a minimum of `f` on `[a, b]`, to machine precision.
pub fn golden(f: &mut dyn FnMut(f64) -> f64, mut a: f64, mut b: f64) -> (f64, f64) {
    const R: f64 = 0.618_033_988_749_894_8;
    let mut c = b - R * (b - a);
    let mut d = a + R * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..200 {
        if !(b - a > 4.0 * f64::EPSILON * (a.abs() + b.abs()) + f64::MIN_POSITIVE) {
            break;
        }
        if fc <= fd {
            b = d;
            d = c;
            fd = fc;
            c = b - R * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + R * (b - a);
            fd = f(d);
        }
    }
    if fc <= fd {
        (c, fc)
    } else {
        (d, fd)
    }
}

/// The point in `[a, b]` where `f` crosses `thresh`, given `f(a) ≤ thresh < f(b)` (or the
/// reverse), by bisection to machine precision; returns the side where `f ≤ thresh`.
pub fn crossing(f: &mut dyn FnMut(f64) -> f64, mut a: f64, mut b: f64, thresh: f64) -> f64 {
    // Invariant: f(a) ≤ thresh, f(b) > thresh.
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if m == a || m == b {
            break;
        }
        if f(m) <= thresh {
            a = m;
        } else {
            b = m;
        }
    }
    a
}

/// What [`analyse`] found.
#[derive(Clone, Debug, Default)]
pub struct Analysis {
    /// The smallest value and where.
    pub t_min: f64,
    pub f_min: f64,
    /// Maximal intervals where `f ≤ thresh`, in order.
    pub below: Vec<Below>,
}

/// One interval where `f ≤ thresh`, with the smallest value in it and where.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Below {
    pub lo: f64,
    pub hi: f64,
    pub t_min: f64,
    pub f_min: f64,
}

/// Minimum of `f` on `[t0, t1]` and the intervals where `f ≤ thresh`, from `n` grid steps and
/// the special points `extra` (those outside `[t0, t1]` are ignored).
pub fn analyse(
    f: &mut dyn FnMut(f64) -> f64,
    t0: f64,
    t1: f64,
    n: usize,
    extra: &[f64],
    thresh: f64,
) -> Analysis {
    let n = n.max(2);
    let mut ts: Vec<f64> = (0..=n)
        .map(|i| t0 + (t1 - t0) * (i as f64 / n as f64))
        .collect();
    ts.extend(extra.iter().copied().filter(|t| *t > t0 && *t < t1));
    crate::math::sort_f64(&mut ts);
    ts.dedup();
    let mut s: Vec<(f64, f64)> = ts.iter().map(|&t| (t, f(t))).collect();
    // Refine every local minimum of the samples on its bracket.
    let mut refined = Vec::new();
    for i in 0..s.len() {
        let fi = s[i].1;
        let left = i.checked_sub(1).map(|k| s[k]);
        let right = s.get(i + 1).copied();
        if left.is_some_and(|l| l.1 < fi) || right.is_some_and(|r| r.1 < fi) {
            continue;
        }
        let (a, b) = (left.map_or(s[i].0, |l| l.0), right.map_or(s[i].0, |r| r.0));
        if a < b {
            refined.push(golden(f, a, b));
        }
    }
    s.extend(refined);
    // Sorted samples with a few refinements appended: nearly sorted, and short.
    crate::math::sort_small_by(&mut s, |a, b| a.0 < b.0);
    let mut out = Analysis {
        t_min: t0,
        f_min: f64::INFINITY,
        below: Vec::new(),
    };
    for &(t, v) in &s {
        if v < out.f_min {
            out.t_min = t;
            out.f_min = v;
        }
    }
    // The open run: its start and its smallest sample.
    let mut run: Option<Below> = None;
    for (k, &(t, v)) in s.iter().enumerate() {
        let prev = k.checked_sub(1).and_then(|j| s.get(j)).copied();
        match (v <= thresh, run.as_mut()) {
            (true, None) => {
                let lo = match prev {
                    Some((tp, _)) => crossing(f, t, tp, thresh),
                    None => t,
                };
                run = Some(Below {
                    lo,
                    hi: t,
                    t_min: t,
                    f_min: v,
                });
            }
            (true, Some(r)) => {
                if v < r.f_min {
                    r.t_min = t;
                    r.f_min = v;
                }
            }
            (false, Some(r)) => {
                let tp = prev.map_or(t, |p| p.0);
                r.hi = crossing(f, tp, t, thresh);
                out.below.push(*r);
                run = None;
            }
            (false, None) => {}
        }
    }
    if let (Some(mut r), Some(&(t, _))) = (run, s.last()) {
        r.hi = t;
        out.below.push(r);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn golden_finds_a_parabola_vertex() {
        let (t, v) = golden(&mut |t: f64| (t - 0.3).powi(2) + 1.0, 0.0, 1.0);
        assert!((t - 0.3).abs() < 1e-7 && (v - 1.0).abs() < 1e-14);
    }

    #[test]
    fn analyse_finds_two_dips_and_their_intervals() {
        let mut f = |t: f64| ((t - 0.2) * (t - 0.7)).abs();
        let a = analyse(&mut f, 0.0, 1.0, 16, &[], 0.01);
        assert!(a.f_min < 1e-12);
        assert_eq!(a.below.len(), 2, "{:?}", a.below);
        for (b, c) in a.below.iter().zip([0.2, 0.7]) {
            assert!(b.lo < c && b.hi > c && (b.t_min - c).abs() < 1e-7);
            assert!(f(b.lo) <= 0.01 && f(b.hi) <= 0.01);
            assert!(f(b.lo - 1e-9) > 0.01 && f(b.hi + 1e-9) > 0.01);
        }
    }
}
