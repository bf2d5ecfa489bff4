//! The pieces of a segment: which parts can matter along `p0 → p1`, profiled in closed form.
//!
//! Candidates come from the field's grid index; each gets a lower bound of its `q` over the
//! segment's box from its culling box alone (`lb`, no frame transform). For [`Combine::Max`]
//! the parts are profiled in increasing `lb` and the search stops once `lb` exceeds an upper
//! bound `U` of the envelope `min q` on the segment (and the limit): such a part has
//! `q > U ≥ min q` all along the segment, so it is never the maximum and adds nothing to the
//! integrals (Ω is a max, not a sum), nor can it reach the limit. The near index (`q ≤ NEAR_Q`)
//! is asked first; it suffices when `U ≤ NEAR_Q`.

use super::profile::{profile, q_of, Kind, Line, Piece};
use super::segment::{piece_min, Limit, Scratch};
use crate::field::{Combine, Field, Part, NEAR_Q};
use crate::geo::Aabb;
use glam::DVec2;

/// A lower bound of `part`'s `q` over box `b` (input coordinates).
#[inline]
fn box_lower_bound(part: &Part, b: Aabb) -> f64 {
    let d = (part.bounds.min - b.max)
        .max(b.min - part.bounds.max)
        .max(DVec2::ZERO)
        / part.grow;
    let m = d.max_element();
    m * m
}

/// An upper bound of a part's `q` over `[0, 1]`: its pieces cover the interval and each
/// `Linear` piece is convex, so the largest end value bounds it (`∞` with an ellipse piece).
fn part_upper(field: &Field, pieces: &[Piece]) -> f64 {
    let mut u: f64 = 0.0;
    for p in pieces {
        let (Kind::Linear { .. }, Some(part)) = (p.kind, field.parts().get(p.part as usize)) else {
            return f64::INFINITY;
        };
        for t in [p.t0, p.t1] {
            u = u.max(q_of(&p.kind, t, &part.shape, &part.metric));
        }
    }
    u
}

/// Profiles part `i` along the segment, keeping the pieces within the cut-off; returns the
/// part's upper bound on the segment.
fn add_part(field: &Field, i: u32, p0: DVec2, p1: DVec2, s: &mut Scratch) -> f64 {
    let Some(part) = field.parts().get(i as usize) else {
        return f64::INFINITY;
    };
    let start = s.pieces.len();
    profile(
        part,
        i,
        Line::in_part(part, p0, p1 - p0, 0.0, 1.0),
        &mut s.pieces,
    );
    let upper = s
        .pieces
        .get(start..)
        .map_or(f64::INFINITY, |new| part_upper(field, new));
    // Keep the pieces that come within the cut-off (the others are invisible to value_at).
    let mut k = start;
    while k < s.pieces.len() {
        let m = piece_min(field, &s.pieces[k]);
        if m.1 <= field.cutoff_q() {
            s.minima.push(m);
            k += 1;
        } else {
            s.pieces.swap_remove(k);
        }
    }
    upper
}

/// Profiles the candidates in `s.cands` with `lb ≤ q_reach`; with `prune` (max rule) only
/// those with `lb ≤ max(U, q_keep)`, in increasing `lb`. Returns `U`.
fn add_parts(
    field: &Field,
    (p0, p1): (DVec2, DVec2),
    bbox: Aabb,
    q_reach: f64,
    prune: Option<f64>,
    s: &mut Scratch,
) -> f64 {
    s.bounds.clear();
    for &i in &s.cands {
        if let Some(part) = field.parts().get(i as usize) {
            let lb = box_lower_bound(part, bbox);
            if lb <= q_reach {
                s.bounds.push((lb, i));
            }
        }
    }
    let mut upper = f64::INFINITY;
    let Some(q_keep) = prune else {
        for k in 0..s.bounds.len() {
            let i = s.bounds[k].1;
            upper = upper.min(add_part(field, i, p0, p1, s));
        }
        return upper;
    };
    profile_in_order(field, (p0, p1), q_keep, true, upper, s)
}

/// Profiles the candidates in `s.bounds` in increasing bound while the bound does not exceed
/// `max(U, q_keep)`, starting from `upper` (with `pick_first`, the candidate with the smallest
/// bound first: it usually sets a tight U at once). Returns `U`.
fn profile_in_order(
    field: &Field,
    (p0, p1): (DVec2, DVec2),
    q_keep: f64,
    pick_first: bool,
    mut upper: f64,
    s: &mut Scratch,
) -> f64 {
    if pick_first {
        if let Some(k) =
            (0..s.bounds.len()).min_by(|&a, &b| s.bounds[a].0.total_cmp(&s.bounds[b].0))
        {
            let (_, i) = s.bounds.swap_remove(k);
            upper = add_part(field, i, p0, p1, s);
        }
    }
    let cap = |u: f64| u.max(q_keep);
    s.bounds.retain(|e| e.0 <= cap(upper));
    // In increasing bound, by keys of the bounds rounded down to f32 (with the position):
    // the crate's one integer sort. Past a key above the cap every bound is above it too.
    s.keys.clear();
    s.keys.extend(
        s.bounds
            .iter()
            .enumerate()
            .map(|(k, e)| (u64::from(crate::math::key_below(e.0)) << 32) | k as u64),
    );
    crate::math::sort_u64(&mut s.keys);
    for j in 0..s.keys.len() {
        let key = s.keys[j];
        if f64::from(f32::from_bits((key >> 32) as u32)) > cap(upper) {
            break;
        }
        let Some(&(lb, i)) = s.bounds.get((key & 0xffff_ffff) as usize) else {
            continue;
        };
        if lb <= cap(upper) {
            upper = upper.min(add_part(field, i, p0, p1, s));
        }
    }
    upper
}

/// Gathers the pieces of every part that can matter along `p0 → p1` into the scratch
/// buffers, in part order (the pieces of a unit adjacent), with their minima.
///
/// For `Combine::Max`, a piece whose minimum exceeds the bound `U` is dropped too — unless it
/// reaches the limit, so that every unit's violations are still reported.
pub fn gather(field: &Field, p0: DVec2, p1: DVec2, lim: Limit, s: &mut Scratch) {
    let bbox = Aabb::point(p0).union(Aabb::point(p1));
    let max = field.combine() == Combine::Max;
    // Parts whose q may still reach the limit are always profiled (exp(−q) rounds to the
    // limit a little above q_lim).
    let q_keep = lim.q_lim * (1.0 + 1e-12) + 1e-12;
    let prune = max.then_some(q_keep);
    s.pieces.clear();
    s.minima.clear();
    let mut upper = f64::INFINITY;
    let mut done = false;
    if let (true, Some(near)) = (max && q_keep <= NEAR_Q, field.near_index()) {
        upper = if s.chunk.margin > 0.0 {
            let inside = s
                .chunk
                .bbox
                .is_some_and(|c| c.contains(bbox.min) && c.contains(bbox.max));
            if !inside {
                let c = bbox.grow(DVec2::splat(s.chunk.margin * bbox.size().max_element()));
                near.query_box(c, &mut s.cands);
                s.chunk.cands.clear();
                for &i in &s.cands {
                    if let Some(part) = field.parts().get(i as usize) {
                        let lb = box_lower_bound(part, c);
                        if lb <= NEAR_Q {
                            s.chunk.cands.push((lb, i));
                        }
                    }
                }
                s.chunk.bbox = Some(c);
            }
            add_chunk_parts(field, (p0, p1), bbox, q_keep, s)
        } else {
            near.query_box(bbox, &mut s.cands);
            add_parts(field, (p0, p1), bbox, NEAR_Q, prune, s)
        };
        done = upper <= NEAR_Q;
    }
    if !done {
        s.pieces.clear();
        s.minima.clear();
        field.index().query_box(bbox, &mut s.cands);
        upper = add_parts(field, (p0, p1), bbox, field.cutoff_q(), prune, s);
    }
    let keep = |m: &(f64, f64)| !max || m.1 <= upper || lim.reached(m.1);
    s.order.clear();
    s.order
        .extend((0..s.pieces.len()).filter(|&k| s.minima.get(k).is_some_and(keep)));
    let (pieces, minima) = (&s.pieces, &s.minima);
    // By part, then position: one u64 key (a plain integer sort, shared in the binary).
    s.keys.clear();
    s.keys.extend(
        s.order
            .iter()
            .map(|&k| (u64::from(pieces[k].part) << 32) | k as u64),
    );
    crate::math::sort_u64(&mut s.keys);
    s.order.clear();
    s.order
        .extend(s.keys.iter().map(|&key| (key & 0xffff_ffff) as usize));
    s.kept_pieces.clear();
    s.kept_minima.clear();
    for &k in &s.order {
        s.kept_pieces.push(pieces[k]);
        s.kept_minima.push(minima[k]);
    }
    std::mem::swap(&mut s.pieces, &mut s.kept_pieces);
    std::mem::swap(&mut s.minima, &mut s.kept_minima);
    s.chunk.prev = s
        .pieces
        .iter()
        .zip(&s.minima)
        .min_by(|a, b| a.1 .1.total_cmp(&b.1 .1))
        .map(|(p, _)| p.part);
}

/// [`add_parts`] (max rule, near index) over the chunk's candidates: the previous segment's
/// nearest part first, then every candidate whose bound over the chunk's box (a lower bound of
/// its bound over the segment's) does not exceed `max(U, q_keep)`, in increasing bound.
/// The same parts are profiled as by `add_parts`, but most are passed over at one comparison.
fn add_chunk_parts(
    field: &Field,
    (p0, p1): (DVec2, DVec2),
    bbox: Aabb,
    q_keep: f64,
    s: &mut Scratch,
) -> f64 {
    let mut upper = f64::INFINITY;
    let first = s.chunk.prev.filter(|&i| {
        field
            .parts()
            .get(i as usize)
            .is_some_and(|p| box_lower_bound(p, bbox) <= NEAR_Q)
    });
    if let Some(i) = first {
        upper = add_part(field, i, p0, p1, s);
    }
    let cap = |u: f64| u.max(q_keep);
    s.bounds.clear();
    for &(lb_chunk, i) in &s.chunk.cands {
        if lb_chunk > cap(upper) || Some(i) == first {
            continue;
        }
        if let Some(part) = field.parts().get(i as usize) {
            let lb = box_lower_bound(part, bbox);
            if lb <= NEAR_Q {
                s.bounds.push((lb, i));
            }
        }
    }
    profile_in_order(field, (p0, p1), q_keep, first.is_none(), upper, s)
}
