//! Scan conversion of a field onto a grid of points: the smallest `q = −ln σ` of any part at
//! every pixel centre, shared by the renderer (`raster`) and the planner's grid (`route`).
//!
//! [`part`] scans one part (closed-form spans of row quadratics); [`blocks`] prunes whole
//! blocks of pixels where a part cannot be the minimum, for the maximum combination; [`reach`]
//! says where a part can still matter.

mod blocks;
mod lanes;
mod part;
mod pixels;
mod reach;
mod segment;

pub(crate) use part::scan_part;
pub use pixels::PixelGrid;

use crate::field::{Field, NEAR_Q};

/// Reusable buffers of a scan (so that a long session does not allocate per grid).
#[derive(Debug, Default)]
pub struct ScanScratch {
    /// Parts that can reach the grid (see [`candidates`]).
    pub(crate) candidates: Vec<u32>,
    /// Row crossings of polygon edges.
    pub(crate) xs: Vec<f64>,
    blocks: blocks::BlockScratch,
}

/// The smallest `q` of any part at every pixel centre (row-major, top row first), `q_cut`
/// where none is below it, into `q`; `Combine::Max` fields (the union rule does not reduce to
/// a minimum). Exact to `f32`: the block bounds only skip parts that cannot be the minimum.
pub(crate) fn min_q_grid(
    field: &Field,
    grid: &PixelGrid,
    q_cut: f64,
    scratch: &mut ScanScratch,
    q: &mut Vec<f32>,
) {
    candidates(field, grid, q_cut, &mut scratch.candidates);
    q.clear();
    q.resize(grid.width * grid.height(), q_cut as f32);
    blocks::scan_max(
        field,
        &scratch.candidates,
        grid,
        q_cut,
        q,
        &mut scratch.xs,
        &mut scratch.blocks,
    );
}

/// Parts that can reach the grid with `q < q_cut`, each once, into `out`.
pub(crate) fn candidates(field: &Field, grid: &PixelGrid, q_cut: f64, out: &mut Vec<u32>) {
    let area = grid.centres();
    let parts = field.parts();
    if let (Some(near), true) = (field.near_index(), q_cut <= NEAR_Q) {
        near.query_box(area, out);
    } else if q_cut <= field.cutoff_q() {
        field.index().query_box(area, out);
    } else {
        out.clear();
        out.extend(0..parts.len() as u32);
    }
    // (Every part, for a cut beyond the index's: removed temporary parts are out too.)
    out.retain(|&i| {
        parts
            .get(i as usize)
            .is_some_and(|p| p.is_live() && p.reach(q_cut).intersects(area))
    });
}
