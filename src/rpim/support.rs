//! Support domains: neighbour search (R-tree, `rstar`) and the local nodal
//! spacing `d_c`.
//!
//! `d_c` follows NOTES.md: the average distance to the nearest neighbours.
//! Each node gets `h_i`, the mean distance to its [`SPACING_NEIGHBOURS`]
//! nearest neighbours; at a point, `d_c` is the mean `h_i` of its
//! [`DC_NODES`] nearest nodes. The support of a point is every node within
//! `alpha_s d_c`, and at least [`MIN_SUPPORT`] nodes.

use crate::geometry::Point;
use rstar::primitives::GeomWithData;
use rstar::RTree;

/// Neighbours averaged for a node's spacing `h_i`.
pub const SPACING_NEIGHBOURS: usize = 4;
/// Nodes averaged for `d_c` at a point.
pub const DC_NODES: usize = 3;
/// Smallest support (so the moment matrix stays well posed for m = 3).
pub const MIN_SUPPORT: usize = 6;

type Entry = GeomWithData<[f64; 2], u32>;

/// Spatial index of a body's nodes.
#[derive(Debug, Clone)]
pub struct NodeIndex {
    tree: RTree<Entry>,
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
                    s += crate::geometry::body::dist(*p, *e.geom());
                    k += 1;
                }
                if k == 0 {
                    1.0
                } else {
                    s / k as f64
                }
            })
            .collect();
        Self { tree, spacing }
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
    /// sorted by index.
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
        v.sort_unstable();
        v
    }

    /// The node nearest to `x`.
    pub fn nearest(&self, x: Point) -> Option<u32> {
        self.tree.nearest_neighbor(&x).map(|e| e.data)
    }
}
