//! Rasterisation of a field into straight-RGBA8 images: Web Mercator tiles (`lonlat`) and
//! arbitrary rectangles (either mode), sampled at pixel centres (format §4).
//!
//! The smallest `q` at every pixel (the maximum rule) comes from the scan layer (`crate::scan`),
//! which the route planner's grid shares; here are the image requests, the colours and the
//! union rule's accumulation.

mod error;
mod grid;
mod options;
mod ramp;

pub use crate::scan::PixelGrid;
pub use error::{RampError, RenderError};
pub use grid::{MAX_SIZE, MAX_ZOOM};
pub use options::{RampSpec, RenderInput, RENDER_OPTIONS};
pub use ramp::{clamp_u8, Ramp};

use crate::field::{Combine, Field};
use crate::geo::{Aabb, CoordMode};
use crate::math;
use crate::scan::{self, ScanScratch};
use glam::DVec2;

/// With [`Combine::Union`] a unit is skipped only where σ < 1e-5 (many faint units add up).
const UNION_Q_CUT: f64 = 11.512_925_464_970_229;

/// Reusable buffers of the renderer (so that a long session does not allocate per tile).
#[derive(Debug, Default)]
pub struct Scratch {
    q: Vec<f32>,
    acc: Vec<f32>,
    keys: Vec<u64>,
    scan: ScanScratch,
}

impl Field {
    /// Renders Web Mercator tile `z/x/y` (`size` pixels square, e.g. 256, or 512 for
    /// devicePixelRatio 2) into straight RGBA, row-major. `lonlat` fields only.
    pub fn render_tile(
        &self,
        z: u32,
        x: u32,
        y: u32,
        size: usize,
        ramp: &Ramp,
    ) -> Result<Vec<u8>, RenderError> {
        if self.mode() != CoordMode::LonLat {
            return Err(RenderError::NotLonLat);
        }
        let grid = PixelGrid::tile(z, x, y, size)?;
        let mut out = Vec::new();
        self.render_grid(&grid, ramp, &mut Scratch::default(), &mut out);
        Ok(out)
    }

    /// Renders rectangle `bounds` (input coordinates, max y at the top) into `width × height`.
    pub fn render_area(
        &self,
        bounds: Aabb,
        width: usize,
        height: usize,
        ramp: &Ramp,
    ) -> Result<Vec<u8>, RenderError> {
        let grid = PixelGrid::area(bounds, width, height)?;
        let mut out = Vec::new();
        self.render_grid(&grid, ramp, &mut Scratch::default(), &mut out);
        Ok(out)
    }

    /// Renders any pixel grid into `out` (resized to `4·width·height`), reusing `scratch`.
    /// Each byte is within ±1 of [`Field::render_reference`].
    pub fn render_grid(
        &self,
        grid: &PixelGrid,
        ramp: &Ramp,
        scratch: &mut Scratch,
        out: &mut Vec<u8>,
    ) {
        let n = grid.width * grid.height();
        // Every byte is written below (both rules colour every pixel): a buffer of the right
        // length from the last render is not zeroed first.
        out.resize(4 * n, 0);
        match self.combine() {
            Combine::Max => {
                let q_cut = ramp.q_cut();
                scan::min_q_grid(self, grid, q_cut, &mut scratch.scan, &mut scratch.q);
                // (No pixel is above the cut, where the table ends at the background colour.)
                ramp.colour_all(&scratch.q, out);
            }
            Combine::Union => self.render_union(grid, ramp, scratch, out),
        }
    }

    /// Union: per unit, the minimum q over its parts, then `Ω = 1 − ∏(1 − σ)` through a
    /// per-pixel sum of `ln(1 − σ)`.
    fn render_union(&self, grid: &PixelGrid, ramp: &Ramp, scratch: &mut Scratch, out: &mut [u8]) {
        let n = grid.width * grid.height();
        let cands = &mut scratch.scan.candidates;
        scan::candidates(self, grid, UNION_Q_CUT, cands);
        // Parts of a unit are contiguous: sorted candidates group by unit.
        scratch.keys.clear();
        scratch.keys.extend(cands.iter().map(|&i| u64::from(i)));
        math::sort_u64(&mut scratch.keys);
        cands.clear();
        cands.extend(scratch.keys.iter().map(|&k| k as u32));
        scratch.acc.clear();
        scratch.acc.resize(n, 0.0);
        scratch.q.clear();
        scratch.q.resize(n, UNION_Q_CUT as f32);
        let w = grid.width;
        let (cands, xs) = (&scratch.scan.candidates, &mut scratch.scan.xs);
        let parts = self.parts();
        let unit_of = |k: usize| {
            cands
                .get(k)
                .and_then(|&i| parts.get(i as usize))
                .map(|p| p.unit)
        };
        let mut k = 0;
        while k < cands.len() {
            let start = k;
            let unit = unit_of(k);
            while k < cands.len() && unit_of(k) == unit {
                k += 1;
            }
            let group = &cands[start..k];
            let mut reach: Option<Aabb> = None;
            for &i in group {
                if let Some(p) = parts.get(i as usize) {
                    scan::scan_part(p, grid, UNION_Q_CUT, &mut scratch.q, xs);
                    let r = p.reach(UNION_Q_CUT);
                    reach = Some(reach.map_or(r, |b| b.union(r)));
                }
            }
            let Some(r) = reach else { continue };
            // A point's rows are written in whole four-lane chunks (up to 4 columns past its
            // reach) and taken within a relative 1e-9 of it in y: the reset covers both.
            let c0 = (((r.min.x - grid.x0) / grid.dx).ceil() - 5.0).max(0.0) as usize;
            let c1 =
                math::clamp(((r.max.x - grid.x0) / grid.dx).floor() + 6.0, 0.0, w as f64) as usize;
            let slack = 1e-8 * r.size().y.abs();
            for j in grid.rows_between(r.min.y - slack, r.max.y + slack) {
                let (Some(acc), Some(q)) = (
                    scratch.acc.get_mut(j * w + c0..j * w + c1.max(c0)),
                    scratch.q.get_mut(j * w + c0..j * w + c1.max(c0)),
                ) else {
                    continue;
                };
                for (a, q) in acc.iter_mut().zip(q.iter_mut()) {
                    if *q < UNION_Q_CUT as f32 {
                        *a += math::ln_1p(-math::exp(-f64::from(*q))) as f32;
                        *q = UNION_Q_CUT as f32;
                    }
                }
            }
        }
        for (px, &a) in out.chunks_exact_mut(4).zip(&scratch.acc) {
            px.copy_from_slice(&ramp.colour(-math::exp_m1(f64::from(a))));
        }
    }

    /// The slow, plain reference: the exact colour of [`Field::value_at`] at every pixel centre.
    pub fn render_reference(&self, grid: &PixelGrid, ramp: &Ramp) -> Vec<u8> {
        let mut out = Vec::with_capacity(4 * grid.width * grid.height());
        for &y in &grid.rows {
            for i in 0..grid.width {
                out.extend_from_slice(&ramp.colour(self.value_at(DVec2::new(grid.x(i), y))));
            }
        }
        out
    }
}
