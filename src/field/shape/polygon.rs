//! Polygon unit (as in Larp): `g = 0` inside (even–odd rule over all rings, so holes are
//! outside); outside, every edge of every ring is a segment unit and the smallest `q` wins.

use super::super::metric::Metric;
use super::segment::Segment;
use crate::geo::Aabb;
use glam::DVec2;

#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    /// Every edge of every ring (rings are closed implicitly).
    pub edges: Vec<Segment>,
    pub bounds: Aabb,
}

impl Polygon {
    /// From rings of local positions; each ring needs at least three positions (a closing
    /// position equal to the first is optional). Returns `None` for no ring at all.
    pub fn new(rings: &[Vec<DVec2>]) -> Option<Polygon> {
        let bounds = Aabb::of_points(rings.iter().flatten().copied())?;
        let mut edges = Vec::new();
        for ring in rings {
            let n = ring.len();
            for (i, &a) in ring.iter().enumerate() {
                let b = ring[(i + 1) % n];
                if a != b {
                    edges.push(Segment::new(a, b));
                }
            }
        }
        Some(Polygon { edges, bounds })
    }

    /// Even–odd point-in-polygon test over all edges (crossings of a ray towards +x).
    #[inline]
    pub fn contains(&self, l: DVec2) -> bool {
        if !self.bounds.contains(l) {
            return false;
        }
        let mut inside = false;
        for e in &self.edges {
            let a = e.a;
            let b = e.a + e.d;
            if (a.y > l.y) != (b.y > l.y) {
                let x = a.x + (l.y - a.y) / (b.y - a.y) * (b.x - a.x);
                if l.x < x {
                    inside = !inside;
                }
            }
        }
        inside
    }

    /// The edge with the smallest `q` and that `q` (`None` without edges).
    fn nearest_edge(&self, l: DVec2, m: &Metric) -> Option<(&Segment, f64)> {
        self.edges
            .iter()
            .map(|e| (e, e.q(l, m)))
            .min_by(|x, y| x.1.total_cmp(&y.1))
    }

    #[inline]
    pub fn q(&self, l: DVec2, m: &Metric) -> f64 {
        if self.contains(l) {
            return 0.0;
        }
        self.nearest_edge(l, m).map_or(f64::INFINITY, |(_, q)| q)
    }

    #[inline]
    pub fn q_grad(&self, l: DVec2, m: &Metric) -> (f64, DVec2) {
        if self.contains(l) {
            return (0.0, DVec2::ZERO);
        }
        match self.nearest_edge(l, m) {
            Some((e, _)) => e.q_grad(l, m),
            None => (f64::INFINITY, DVec2::ZERO),
        }
    }
}
