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
//!
//! On regular grids these choices tie exactly: a point is often equidistant
//! from several nodes, and nodes lie exactly on the support radius. Every
//! choice is therefore made with the relative tolerance [`TIE_RTOL`] on
//! squared distances and includes or weighs tied nodes alike, so that
//! round-off (a translation, a change of units, a 1e-13 perturbation) does
//! not decide it and a symmetric layout keeps symmetric supports.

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
/// Relative difference in squared distance under which two nodes are
/// equidistant from a point: far above round-off (1e-16 .. 1e-13), far
/// below any real difference of distances in a node layout.
pub const TIE_RTOL: f64 = 1e-9;

/// Whether squared distance `d2` is within the squared radius `r2`, ties
/// included, among nodes whose coordinates reach `magnitude`.
pub fn within(d2: f64, r2: f64, magnitude: f64) -> bool {
    d2 <= tied_radius2(r2, magnitude)
}

/// The squared radius `r2` with its ties: [`TIE_RTOL`] of it, and the
/// rounding of coordinates as large as `magnitude` (a few ulps each, so
/// that a squared distance of nodes far from the origin is uncertain by
/// `2 r` times that): a regular grid at 1e7 from the origin has its nodes
/// 1e-8 of a spacing off the grid, and the ties decided by that rounding
/// changed its stresses by 1.6e-3.
pub fn tied_radius2(r2: f64, magnitude: f64) -> f64 {
    r2 * (1.0 + TIE_RTOL) + 2.0 * r2.sqrt() * POSITION_ROUNDOFF * magnitude
}

/// The rounding of a coordinate relative to its magnitude (a generator's
/// `origin + i h` and the reading of a node file: a few ulps).
const POSITION_ROUNDOFF: f64 = 16.0 * f64::EPSILON;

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
    /// The largest coordinate magnitude of the nodes (for `within`).
    pub magnitude: f64,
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
        let magnitude = points
            .iter()
            .fold(0.0_f64, |m, p| m.max(p[0].abs()).max(p[1].abs()));
        Self {
            tree,
            points: points.to_vec(),
            spacing,
            magnitude,
        }
    }

    /// Local nodal spacing `d_c` at `x`: the mean spacing of its
    /// `DC_NODES` nearest nodes, where the nodes tied with the last of
    /// them ([`Self::nearest_weighted`]) share its weight.
    pub fn d_c(&self, x: Point) -> f64 {
        let (mut s, mut w) = (0.0, 0.0);
        for (k, wk) in self.nearest_weighted(x, DC_NODES) {
            s += wk * self.spacing[k as usize];
            w += wk;
        }
        if w > 0.0 {
            s / w
        } else {
            1.0
        }
    }

    /// The `k` nearest nodes of `x` with weights summing to `k` (fewer if
    /// there are fewer nodes): weight 1 for the nodes nearer than the
    /// `k`-th distance, and the nodes tied with it (within `TIE_RTOL`,
    /// on either side) share what is left equally. So the result does not
    /// depend on how round-off orders equidistant nodes.
    pub fn nearest_weighted(&self, x: Point, k: usize) -> Vec<(u32, f64)> {
        let mut list: Vec<(u32, f64)> = Vec::with_capacity(k + 4);
        let mut kth: Option<f64> = None;
        for e in self.tree.nearest_neighbor_iter(&x) {
            let d2 = crate::geometry::dist2(x, *e.geom());
            if let Some(r2) = kth {
                if !within(d2, r2, self.magnitude) {
                    break;
                }
            }
            list.push((e.data, d2));
            if list.len() == k {
                kth = Some(d2);
            }
        }
        let Some(r2) = kth else {
            return list.into_iter().map(|(i, _)| (i, 1.0)).collect();
        };
        let tied = |d2: f64| within(r2, d2, self.magnitude);
        let nearer = list.iter().filter(|a| !tied(a.1)).count();
        let share = (k - nearer) as f64 / (list.len() - nearer) as f64;
        list.into_iter()
            .map(|(i, d2)| (i, if tied(d2) { share } else { 1.0 }))
            .collect()
    }

    /// The `k` nearest nodes of `x` and every node tied with the `k`-th
    /// (within [`TIE_RTOL`]).
    fn nearest_with_ties(&self, x: Point, k: usize) -> Vec<u32> {
        self.nearest_weighted(x, k)
            .into_iter()
            .map(|a| a.0)
            .collect()
    }

    /// Nodes within `radius` of `x` (nodes on the radius up to
    /// `TIE_RTOL` included; at least the `MIN_SUPPORT` nearest and the
    /// nodes tied with the last of them), grown by next-nearest nodes until
    /// they do not lie on one line (so that `P_M` has rank 3, see
    /// [`spans_plane`]), sorted by index.
    pub fn support(&self, x: Point, radius: f64) -> Vec<u32> {
        let r2 = tied_radius2(radius * radius, self.magnitude);
        let mut v: Vec<u32> = self
            .tree
            .locate_within_distance(x, r2)
            .map(|e| e.data)
            .collect();
        if v.len() < MIN_SUPPORT {
            v = self.nearest_with_ties(x, MIN_SUPPORT);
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
            let d2 = crate::geometry::dist2(x, *e.geom());
            if let Some(r2) = reached {
                if !within(d2, r2, self.magnitude) {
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
