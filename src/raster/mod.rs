//! Rasterisation of a field into straight-RGBA8 images: Web Mercator tiles (`lonlat`) and
//! arbitrary rectangles (either mode), sampled at pixel centres (format §4).

mod blocks;
mod error;
mod grid;
mod options;
mod ramp;
mod scan;

pub use error::{RampError, RenderError};
pub use grid::{mercator_lat, mercator_y, PixelGrid, MAX_SIZE, MAX_ZOOM};
pub use options::{RampSpec, RenderInput, RENDER_OPTIONS};
pub use ramp::{clamp_u8, Ramp};

use crate::field::{Combine, Field};
use crate::geo::{Aabb, CoordMode};
use crate::math;
use glam::DVec2;

/// With [`Combine::Union`] a unit is skipped only where σ < 1e-5 (many faint units add up).
const UNION_Q_CUT: f64 = 11.512_925_464_970_229;

/// Reusable buffers of the renderer (so that a long session does not allocate per tile).
#[derive(Debug, Default)]
pub struct Scratch {
    q: Vec<f32>,
    acc: Vec<f32>,
    candidates: Vec<u32>,
    keys: Vec<u64>,
    xs: Vec<f64>,
    blocks: blocks::BlockScratch,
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
        out.clear();
        out.resize(4 * n, 0);
        match self.combine {
            Combine::Max => {
                let q_cut = ramp.q_cut();
                let mut q = std::mem::take(&mut scratch.q);
                self.min_q_grid(grid, q_cut, scratch, &mut q);
                scratch.q = q;
                let cut = q_cut as f32;
                let background = ramp.lut(cut);
                for (px, &q) in out.chunks_exact_mut(4).zip(&scratch.q) {
                    let c = if q >= cut { background } else { ramp.lut(q) };
                    px.copy_from_slice(&c.to_le_bytes());
                }
            }
            Combine::Union => self.render_union(grid, ramp, scratch, out),
        }
    }

    /// The smallest `q` of any part at every pixel centre (row-major, top row first), `q_cut`
    /// where none is below it; `Combine::Max` fields (the union rule does not reduce to a
    /// minimum). The scan of [`Field::render_grid`], for other users of a gridded field.
    pub(crate) fn min_q_grid(
        &self,
        grid: &PixelGrid,
        q_cut: f64,
        scratch: &mut Scratch,
        q: &mut Vec<f32>,
    ) {
        self.candidates(grid, q_cut, &mut scratch.candidates);
        q.clear();
        q.resize(grid.width * grid.height(), q_cut as f32);
        blocks::scan_max(
            self,
            &scratch.candidates,
            grid,
            q_cut,
            q,
            &mut scratch.xs,
            &mut scratch.blocks,
        );
    }

    /// Parts that can reach the grid with `q < q_cut`, each once.
    fn candidates(&self, grid: &PixelGrid, q_cut: f64, out: &mut Vec<u32>) {
        let area = grid.centres();
        if let (Some(near), true) = (&self.near, q_cut <= crate::field::NEAR_Q) {
            near.query_box(area, out);
        } else if q_cut <= self.cutoff_q {
            self.index.query_box(area, out);
        } else {
            out.clear();
            out.extend(0..self.parts.len() as u32);
        }
        // (Every part, for a cut beyond the index's: removed temporary parts are out too.)
        out.retain(|&i| {
            self.parts
                .get(i as usize)
                .is_some_and(|p| p.is_live() && p.reach(q_cut).intersects(area))
        });
    }

    /// Union: per unit, the minimum q over its parts, then `Ω = 1 − ∏(1 − σ)` through a
    /// per-pixel sum of `ln(1 − σ)`.
    fn render_union(&self, grid: &PixelGrid, ramp: &Ramp, scratch: &mut Scratch, out: &mut [u8]) {
        let n = grid.width * grid.height();
        self.candidates(grid, UNION_Q_CUT, &mut scratch.candidates);
        // Parts of a unit are contiguous: sorted candidates group by unit.
        scratch.keys.clear();
        scratch
            .keys
            .extend(scratch.candidates.iter().map(|&i| u64::from(i)));
        math::sort_u64(&mut scratch.keys);
        scratch.candidates.clear();
        scratch
            .candidates
            .extend(scratch.keys.iter().map(|&k| k as u32));
        scratch.acc.clear();
        scratch.acc.resize(n, 0.0);
        scratch.q.clear();
        scratch.q.resize(n, UNION_Q_CUT as f32);
        let w = grid.width;
        let cands = &scratch.candidates;
        let unit_of = |k: usize| {
            cands
                .get(k)
                .and_then(|&i| self.parts.get(i as usize))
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
                if let Some(p) = self.parts.get(i as usize) {
                    scan::scan_part(p, grid, UNION_Q_CUT, &mut scratch.q, &mut scratch.xs);
                    let r = p.reach(UNION_Q_CUT);
                    reach = Some(reach.map_or(r, |b| b.union(r)));
                }
            }
            let Some(r) = reach else { continue };
            let c0 = ((r.min.x - grid.x0) / grid.dx).ceil().max(0.0) as usize;
            let c1 = (((r.max.x - grid.x0) / grid.dx).floor() + 1.0).clamp(0.0, w as f64) as usize;
            for j in grid.rows_between(r.min.y, r.max.y) {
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
