//! Colour ramps: Ω ∈ [0, 1] → straight (not premultiplied) RGBA8, and the lookup table by
//! `q = −ln Ω` that the renderer applies once per pixel.

use super::error::RampError;
use crate::math;

/// Fewest entries of the lookup table over `q ∈ [0, q_cut]`.
const LUT_MIN: usize = 4096;
/// Most entries; a ramp that would need more (very steep stops, steps) is coloured exactly.
const LUT_MAX: usize = 1 << 16;

/// A colour ramp with its lookup table.
#[derive(Clone, Debug, PartialEq)]
pub struct Ramp {
    kind: Kind,
    /// Beyond this `q` (Ω < e^(−q_cut)) every pixel has the colour of Ω = 0.
    q_cut: f64,
    /// `lut[k]` = colour at `q = k·q_cut/(lut.len() − 1)`, as little-endian RGBA; empty when
    /// the ramp is too steep for a table and every pixel is coloured exactly.
    lut: Vec<u32>,
    /// `(lut.len() − 1)/q_cut`.
    lut_scale: f32,
}

#[derive(Clone, Debug, PartialEq)]
enum Kind {
    /// format §4: `R = 255Ω, G = 255(1 − Ω), B = 0, A = 255Ω + 150(1 − Ω)`.
    Prototype,
    /// Linear interpolation between colour stops `(Ω, [r, g, b, a])`, Ω ascending.
    Stops(Vec<(f64, [f64; 4])>),
}

/// Rounds as `Uint8ClampedArray` does: clamp to [0, 255], ties to even.
#[inline]
pub fn clamp_u8(v: f64) -> u8 {
    if v.is_nan() {
        return 0;
    }
    math::clamp(v, 0.0, 255.0).round_ties_even() as u8
}

impl std::str::FromStr for Ramp {
    type Err = RampError;

    /// `"prototype"`, `"heat"` or `"viridis"`.
    fn from_str(name: &str) -> Result<Ramp, RampError> {
        match name {
            "prototype" => Ok(Ramp::prototype()),
            "heat" => Ok(Ramp::heat()),
            "viridis" => Ok(Ramp::viridis()),
            _ => Err(RampError::Unknown(name.to_string())),
        }
    }
}

impl Ramp {
    /// The prototype front end's red-to-green ramp (the default).
    pub fn prototype() -> Ramp {
        Ramp::build(Kind::Prototype)
    }

    /// Transparent where free, through yellow and orange to opaque red where restricted.
    pub fn heat() -> Ramp {
        Ramp::build(Kind::Stops(vec![
            (0.0, [255.0, 255.0, 178.0, 0.0]),
            (0.25, [254.0, 204.0, 92.0, 110.0]),
            (0.5, [253.0, 141.0, 60.0, 170.0]),
            (0.75, [240.0, 59.0, 32.0, 215.0]),
            (1.0, [189.0, 0.0, 38.0, 255.0]),
        ]))
    }

    /// Viridis (perceptually uniform, colour-blind safe), opaque.
    pub fn viridis() -> Ramp {
        Ramp::build(Kind::Stops(vec![
            (0.0, [68.0, 1.0, 84.0, 255.0]),
            (0.25, [59.0, 82.0, 139.0, 255.0]),
            (0.5, [33.0, 145.0, 140.0, 255.0]),
            (0.75, [94.0, 201.0, 98.0, 255.0]),
            (1.0, [253.0, 231.0, 37.0, 255.0]),
        ]))
    }

    /// A named ramp: `"prototype"`, `"heat"` or `"viridis"` (also `name.parse::<Ramp>()`).
    pub fn named(name: &str) -> Option<Ramp> {
        name.parse().ok()
    }

    /// Your own stops `(Ω, [r, g, b, a])`: at least two, Ω ascending in [0, 1], channels in
    /// [0, 255]. Below the first and above the last stop the end colours hold.
    pub fn from_stops(stops: &[(f64, [f64; 4])]) -> Result<Ramp, RampError> {
        if stops.len() < 2 {
            return Err(RampError::TooFewStops(stops.len()));
        }
        let mut before: Option<f64> = None;
        for (stop, &(value, c)) in stops.iter().enumerate() {
            if !(0.0..=1.0).contains(&value) {
                return Err(RampError::Value { stop, value });
            }
            if let Some(&channel) = c.iter().find(|ch| !(0.0..=255.0).contains(*ch)) {
                return Err(RampError::Channel { stop, channel });
            }
            if let Some(before) = before.filter(|&b| b > value) {
                return Err(RampError::NotAscending {
                    stop,
                    before,
                    value,
                });
            }
            before = Some(value);
        }
        Ok(Ramp::build(Kind::Stops(stops.to_vec())))
    }

    fn build(kind: Kind) -> Ramp {
        let mut ramp = Ramp {
            kind,
            q_cut: 0.0,
            lut: Vec::new(),
            lut_scale: 0.0,
        };
        ramp.q_cut = crate::math::ln(ramp.invisible_below().recip());
        // Nearest-entry error in colour is at most s·Ω·Δq/2 on a segment of slope s ending at
        // Ω: keep it under half a level (so that the table stays within ±1 of exact).
        let need = ramp.q_cut
            * ramp
                .segments()
                .map(|(_, v1, s)| s * v1)
                .fold(255.0, f64::max);
        if need.is_finite() && need < LUT_MAX as f64 {
            let size = (need.ceil() as usize + 1).max(LUT_MIN);
            let step = ramp.q_cut / (size - 1) as f64;
            ramp.lut_scale = (1.0 / step) as f32;
            ramp.lut = (0..size)
                .map(|k| u32::from_le_bytes(ramp.colour(crate::math::exp(-(k as f64) * step))))
                .collect();
        }
        ramp
    }

    /// `(start, end, steepest channel slope)` of every piece of the ramp (∞ for a step).
    fn segments(&self) -> impl Iterator<Item = (f64, f64, f64)> + '_ {
        let stops: &[(f64, [f64; 4])] = match &self.kind {
            Kind::Prototype => &[
                (0.0, [0.0, 255.0, 0.0, 150.0]),
                (1.0, [255.0, 0.0, 0.0, 255.0]),
            ],
            Kind::Stops(s) => s,
        };
        stops.windows(2).map(|w| {
            let ((v0, c0), (v1, c1)) = (w[0], w[1]);
            let dc = (0..4).map(|i| (c1[i] - c0[i]).abs()).fold(0.0, f64::max);
            let slope = if dc == 0.0 {
                0.0
            } else if v1 > v0 {
                dc / (v1 - v0)
            } else {
                f64::INFINITY
            };
            (v0, v1, slope)
        })
    }

    /// An Ω below which the 8-bit colour equals that of Ω = 0: just under `1/(2·s)` for the
    /// steepest channel slope `s` of the pieces below it (taken ≥ 255.5, so never above
    /// ≈ 1/512), and below any step of the ramp above 0.
    fn invisible_below(&self) -> f64 {
        let mut t = 0.499 / 255.5;
        for (v0, _, slope) in self.segments() {
            if v0 < t && slope > 0.0 {
                if slope.is_finite() {
                    t = t.min(0.499 / slope);
                } else if v0 > 0.0 {
                    t = t.min(0.999 * v0);
                }
            }
        }
        t.max(1e-300)
    }

    /// The exact colour of Ω (f64 arithmetic, rounded as `Uint8ClampedArray` rounds).
    pub fn colour(&self, omega: f64) -> [u8; 4] {
        let w = if omega.is_nan() {
            0.0
        } else {
            math::clamp(omega, 0.0, 1.0)
        };
        match &self.kind {
            Kind::Prototype => [
                clamp_u8(255.0 * w),
                clamp_u8(255.0 * (1.0 - w)),
                0,
                clamp_u8(255.0 * w + 150.0 * (1.0 - w)),
            ],
            Kind::Stops(stops) => {
                let k = stops.partition_point(|(v, _)| *v <= w);
                let c = match (k.checked_sub(1).and_then(|i| stops.get(i)), stops.get(k)) {
                    (Some((v0, c0)), Some((v1, c1))) if v1 > v0 => {
                        let t = (w - v0) / (v1 - v0);
                        [0, 1, 2, 3].map(|i| c0[i] + t * (c1[i] - c0[i]))
                    }
                    (Some((_, c0)), _) => *c0,
                    (None, Some((_, c1))) => *c1,
                    (None, None) => [0.0; 4],
                };
                c.map(clamp_u8)
            }
        }
    }

    /// The `q` beyond which a unit cannot change a pixel.
    pub fn q_cut(&self) -> f64 {
        self.q_cut
    }

    /// Colours every `q` of `qs` into `out` (four bytes each, little-endian RGBA, as
    /// [`Ramp::lut`]), straight into the output: four pixels at or above the cut (the
    /// background, most of a sparse scene) in one test and one store, others one look-up each.
    pub fn colour_all(&self, qs: &[f32], out: &mut [u8]) {
        let cut = self.q_cut as f32;
        let background = self.lut(cut).to_le_bytes();
        let mut four = [0u8; 16];
        for c in four.chunks_exact_mut(4) {
            c.copy_from_slice(&background);
        }
        // (The same number of pixels on both sides, so that the tails line up.)
        let n = qs.len().min(out.len() / 4);
        let (Some(qs), Some(out)) = (qs.get(..n), out.get_mut(..4 * n)) else {
            return;
        };
        let (qs4, tail) = qs.as_chunks::<4>();
        let (out16, out_tail) = out.as_chunks_mut::<16>();
        for (px, q) in out16.iter_mut().zip(qs4) {
            // (`&`, not `&&`: one test of four lanes, no branch per lane.)
            if (q[0] >= cut) & (q[1] >= cut) & (q[2] >= cut) & (q[3] >= cut) {
                *px = four;
            } else {
                for (p, &q) in px.chunks_exact_mut(4).zip(q) {
                    p.copy_from_slice(&self.lut(q).to_le_bytes());
                }
            }
        }
        for (px, &q) in out_tail.chunks_exact_mut(4).zip(tail) {
            px.copy_from_slice(&self.lut(q).to_le_bytes());
        }
    }

    /// The colour of `q = −ln Ω` from the table (within ±1 of [`Ramp::colour`]), as
    /// little-endian RGBA.
    #[inline]
    pub fn lut(&self, q: f32) -> u32 {
        if self.lut.is_empty() {
            return u32::from_le_bytes(self.colour(crate::math::exp(-f64::from(q))));
        }
        // i32 conversion (saturating, NaN → 0) is one instruction; usize is not.
        let k = ((q * self.lut_scale + 0.5) as i32).clamp(0, self.lut.len() as i32 - 1);
        self.lut.get(k as usize).copied().unwrap_or(0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prototype_end_colours() {
        let r = Ramp::prototype();
        assert_eq!(r.colour(0.0), [0, 255, 0, 150]);
        assert_eq!(r.colour(1.0), [255, 0, 0, 255]);
        // 255·0.5 = 127.5 rounds to even (128); 150 + 52.5 = 202.5 → 202.
        assert_eq!(r.colour(0.5), [128, 128, 0, 202]);
    }

    #[test]
    fn cut_off_is_invisible() {
        for r in [Ramp::prototype(), Ramp::heat(), Ramp::viridis()] {
            let at_cut = r.colour((-r.q_cut()).exp());
            assert_eq!(at_cut, r.colour(0.0));
            assert!(r.q_cut() >= 512f64.ln());
        }
    }

    #[test]
    fn lut_within_one_of_exact() {
        for r in [Ramp::prototype(), Ramp::heat(), Ramp::viridis()] {
            for k in 0..20_000 {
                let q = k as f64 * r.q_cut() / 20_000.0;
                let exact = r.colour((-q).exp());
                let fast = r.lut(q as f32).to_le_bytes();
                for c in 0..4 {
                    assert!(
                        (exact[c] as i32 - fast[c] as i32).abs() <= 1,
                        "q {q}: {exact:?} vs {fast:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn names_parse() {
        assert_eq!("heat".parse::<Ramp>(), Ok(Ramp::heat()));
        assert_eq!("viridis".parse::<Ramp>(), Ok(Ramp::viridis()));
        assert_eq!("prototype".parse::<Ramp>(), Ok(Ramp::prototype()));
        let e = "hot".parse::<Ramp>().unwrap_err();
        assert_eq!(e, RampError::Unknown("hot".into()));
        assert_eq!(e.kind(), "option");
        assert!(e
            .to_string()
            .starts_with("unknown ramp \"hot\"; expected \"prototype\""));
    }

    #[test]
    fn stops_validate() {
        let e = |stops: &[(f64, [f64; 4])]| Ramp::from_stops(stops).unwrap_err();
        assert_eq!(e(&[(0.0, [0.0; 4])]), RampError::TooFewStops(1));
        assert_eq!(
            e(&[(0.5, [0.0; 4]), (0.2, [0.0; 4])]).to_string(),
            "invalid ramp: stop 1: values must be ascending (0.5 then 0.2)"
        );
        assert_eq!(
            e(&[(0.0, [0.0; 4]), (1.0, [300.0, 0.0, 0.0, 0.0])]),
            RampError::Channel {
                stop: 1,
                channel: 300.0
            }
        );
        assert_eq!(
            e(&[(0.0, [0.0; 4]), (f64::NAN, [0.0; 4])]).to_string(),
            "invalid ramp: stop 1: value NaN is outside [0, 1]"
        );
        let r = Ramp::from_stops(&[
            (0.0, [0.0, 0.0, 0.0, 0.0]),
            (1.0, [255.0, 255.0, 255.0, 255.0]),
        ])
        .unwrap();
        assert_eq!(r.colour(0.5), [128, 128, 128, 128]);
    }
}
