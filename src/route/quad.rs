//! Adaptive Gauss–Kronrod quadrature (G7K15) of a pair of integrands over `[t0, t1]` with given
//! breakpoints: the interval with the largest error estimate is halved until the summed
//! estimate `|K15 − G7|` of each component is within `rel_tol` of its integral (or below
//! `abs_tol`), or `MAX_INTERVALS` is reached.

use std::collections::BinaryHeap;

/// Kronrod nodes on [0, 1] half-width form (positive half, the centre last) and weights.
const XK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
const WK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_728_,
];
/// Gauss weights of the nodes XK[1], XK[3], XK[5], XK[7].
const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// Most intervals one integral may use.
pub const MAX_INTERVALS: usize = 4000;

/// The result of [`integrate`]: integrals and error estimates of both components.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Integral {
    pub value: [f64; 2],
    pub error: [f64; 2],
}

struct Span {
    a: f64,
    b: f64,
    value: [f64; 2],
    error: [f64; 2],
    key: f64,
}

impl PartialEq for Span {
    fn eq(&self, o: &Self) -> bool {
        self.key == o.key
    }
}
impl Eq for Span {}
impl PartialOrd for Span {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Span {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.key.total_cmp(&o.key)
    }
}

fn gk15(f: &mut impl FnMut(f64) -> [f64; 2], a: f64, b: f64, scale: [f64; 2]) -> Span {
    let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
    let mut k = [0.0; 2];
    let mut g = [0.0; 2];
    for (i, (&x, &w)) in XK.iter().zip(&WK).enumerate() {
        let pts: &[f64] = if x == 0.0 { &[0.0] } else { &[x, -x] };
        for &s in pts {
            let v = f(c + h * s);
            for j in 0..2 {
                k[j] += w * v[j];
                if i % 2 == 1 {
                    g[j] += WG[i / 2] * v[j];
                }
            }
        }
    }
    let value = [k[0] * h, k[1] * h];
    let error = [((k[0] - g[0]) * h).abs(), ((k[1] - g[1]) * h).abs()];
    Span {
        a,
        b,
        value,
        error,
        key: error[0] * scale[0] + error[1] * scale[1],
    }
}

/// `∫ f` over `[breaks[0], breaks[last]]` (breaks sorted), both components at once.
pub fn integrate(
    f: &mut impl FnMut(f64) -> [f64; 2],
    breaks: &[f64],
    rel_tol: f64,
    abs_tol: [f64; 2],
) -> Integral {
    // Errors are compared in units of each component's tolerance (updated as integrals grow).
    let scale = [1.0 / abs_tol[0].max(1e-300), 1.0 / abs_tol[1].max(1e-300)];
    let mut heap = BinaryHeap::new();
    let mut total = Integral::default();
    for w in breaks.windows(2) {
        if w[1] > w[0] {
            let s = gk15(f, w[0], w[1], scale);
            for j in 0..2 {
                total.value[j] += s.value[j];
                total.error[j] += s.error[j];
            }
            heap.push(s);
        }
    }
    let done =
        |t: &Integral| (0..2).all(|j| t.error[j] <= (rel_tol * t.value[j].abs()).max(abs_tol[j]));
    while !done(&total) && heap.len() < MAX_INTERVALS {
        let Some(s) = heap.pop() else { break };
        let m = 0.5 * (s.a + s.b);
        if s.key < 0.0 || !(m > s.a && m < s.b) {
            // The worst interval cannot be split further: this is as good as it gets.
            heap.push(Span { key: -1.0, ..s });
            break;
        }
        let (l, r) = (gk15(f, s.a, m, scale), gk15(f, m, s.b, scale));
        for j in 0..2 {
            total.value[j] += l.value[j] + r.value[j] - s.value[j];
            total.error[j] += l.error[j] + r.error[j] - s.error[j];
        }
        heap.push(l);
        heap.push(r);
    }
    // Re-add from the pieces: the running sums may have lost digits.
    let mut exact = Integral::default();
    for s in heap.iter() {
        for j in 0..2 {
            exact.value[j] += s.value[j];
            exact.error[j] += s.error[j];
        }
    }
    exact
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrates_a_gaussian_and_a_peak() {
        let mut f = |t: f64| [(-(t * t)).exp(), 1.0 / (1e-6 + t * t)];
        let r = integrate(&mut f, &[-5.0, 0.0, 5.0], 1e-10, [1e-15, 1e-15]);
        let g = std::f64::consts::PI.sqrt() * libm::erf(5.0);
        assert!((r.value[0] - g).abs() < 1e-10 * g, "{}", r.value[0]);
        let p = 2.0 / 1e-3 * (5.0f64 / 1e-3).atan();
        assert!((r.value[1] - p).abs() < 1e-9 * p, "{} vs {p}", r.value[1]);
    }
}
