//! Support domains: neighbour search (R-tree, `rstar`) and the local nodal
//! spacing `d_c`.
//!
//! `d_c` follows NOTES.md: the average distance to the nearest neighbours.
//! Each node gets `h_i`, the mean distance to its [`SPACING_NEIGHBOURS`]
//! nearest neighbours; at a point, `d_c` is the mean `h_i` of its
//! [`DC_NODES`] nearest nodes. The support of a point is every node within
//! `alpha_s d_c`, and at least [`MIN_SUPPORT`] nodes. On anisotropic grids
//! (e.g. 41 x 5 nodes on a 2 x 1 rectangle) `d_c` follows the short spacing
//! and that radius can hold a single row of nodes; such a support is grown by
//! next-nearest nodes until it spans the plane ([`spans_plane`]).

use crate::geometry::Point;
use rstar::primitives::GeomWithData;
use rstar::RTree;

/// Neighbours averaged for a node's spacing `h_i`.
pub const SPACING_NEIGHBOURS: usize = 4;
/// Nodes averaged for `d_c` at a point.
pub const DC_NODES: usize = 3;
/// Smallest support (so the moment matrix stays well posed for m = 3).
pub const MIN_SUPPORT: usize = 6;

/// Relative spread (RMS distance from the best-fit line over the support
/// radius) below which support nodes count as collinear: their `P_M` is
/// then rank deficient (up to round-off) and the moment matrix singular.
pub const COLLINEAR_RTOL: f64 = 1e-3;
/// Relative difference in squared distance under which nodes tie when a
/// support is grown to span the plane.
pub const SUPPORT_TIE_RTOL: f64 = 1e-9;

/// Whether `pts` do not lie on one line: the smallest eigenvalue of their
/// scatter matrix `sum (p - mean)(p - mean)^T` (the squared distances from
/// the best-fit line, summed) exceeds `(COLLINEAR_RTOL scale)^2 (n - 1)`.
/// This is rank 3 of `P_M = [1, x, y]` with a tolerance relative to the
/// local scale.
pub fn spans_plane(pts: &[Point], scale: f64) -> bool {
    let n = pts.len();
    if n < 3 {
        return false;
    }
    let nf = n as f64;
    let (mx, my) = pts
        .iter()
        .fold((0.0, 0.0), |a, p| (a.0 + p[0] / nf, a.1 + p[1] / nf));
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for p in pts {
        let (dx, dy) = ((p[0] - mx) / scale, (p[1] - my) / scale);
        sxx += dx * dx;
        syy += dy * dy;
        sxy += dx * dy;
    }
    // Smallest eigenvalue of [[sxx, sxy], [sxy, syy]].
    let half = 0.5 * (sxx + syy);
    let lmin = half - (0.25 * (sxx - syy).powi(2) + sxy * sxy).sqrt();
    lmin > COLLINEAR_RTOL * COLLINEAR_RTOL * (nf - 1.0)
}

type Entry = GeomWithData<[f64; 2], u32>;

/// Spatial index of a body's nodes.
#[derive(Debug, Clone)]
pub struct NodeIndex {
    tree: RTree<Entry>,
    points: Vec<Point>,
    /// Local spacing `h_i` of every node.
    pub spacing: Vec<f64>,
}

impl NodeIndex {
    /// Builds the index and the nodal spacings.
    pub fn new(points: &[Point]) -> Self {
        use rayon::prelude::*;
        let tree = RTree::bulk_load(
            points
                .iter()
                .enumerate()
                .map(|(i, p)| Entry::new(*p, i as u32))
                .collect(),
        );
        let spacing = points
            .par_iter()
            .map(|p| {
                let mut s = 0.0;
                let mut k = 0;
                for e in tree
                    .nearest_neighbor_iter(p)
                    .skip(1)
                    .take(SPACING_NEIGHBOURS)
                {
                    s += crate::geometry::dist(*p, *e.geom());
                    k += 1;
                }
                if k == 0 {
                    1.0
                } else {
                    s / k as f64
                }
            })
            .collect();
        Self {
            tree,
            points: points.to_vec(),
            spacing,
        }
    }

    /// Local nodal spacing `d_c` at `x`.
    pub fn d_c(&self, x: Point) -> f64 {
        let mut s = 0.0;
        let mut k = 0;
        for e in self.tree.nearest_neighbor_iter(&x).take(DC_NODES) {
            s += self.spacing[e.data as usize];
            k += 1;
        }
        s / k.max(1) as f64
    }

    /// Nodes within `radius` of `x` (at least [`MIN_SUPPORT`] nearest),
    /// grown by next-nearest nodes until they do not lie on one line (so
    /// that `P_M` has rank 3, see [`spans_plane`]), sorted by index.
    pub fn support(&self, x: Point, radius: f64) -> Vec<u32> {
        let mut v: Vec<u32> = self
            .tree
            .locate_within_distance(x, radius * radius)
            .map(|e| e.data)
            .collect();
        if v.len() < MIN_SUPPORT {
            v = self
                .tree
                .nearest_neighbor_iter(&x)
                .take(MIN_SUPPORT)
                .map(|e| e.data)
                .collect();
        }
        let pts: Vec<Point> = v.iter().map(|&k| self.points[k as usize]).collect();
        if !spans_plane(&pts, radius) {
            v = self.grow_to_plane(x, v.len(), radius);
        }
        v.sort_unstable();
        v
    }

    /// The nearest nodes of `x`, at least `min` of them, up to the first
    /// that makes them span the plane, and the nodes tied with it in
    /// distance (so a symmetric layout keeps a symmetric support).
    fn grow_to_plane(&self, x: Point, min: usize, scale: f64) -> Vec<u32> {
        let mut v = Vec::new();
        let mut p = Vec::new();
        let mut reached: Option<f64> = None;
        for e in self.tree.nearest_neighbor_iter(&x) {
            let d2 = crate::geometry::dist(x, *e.geom()).powi(2);
            if let Some(r2) = reached {
                if d2 > r2 * (1.0 + SUPPORT_TIE_RTOL) {
                    break;
                }
            }
            v.push(e.data);
            p.push(*e.geom());
            if reached.is_none() && v.len() >= min && spans_plane(&p, scale) {
                reached = Some(d2);
            }
        }
        v
    }

    /// The node nearest to `x`.
    pub fn nearest(&self, x: Point) -> Option<u32> {
        self.tree.nearest_neighbor(&x).map(|e| e.data)
    }
}
