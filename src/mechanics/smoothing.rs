//! Smoothed strain matrices (Eq. 2.11, the [`edge_rule`]):
//! `Btilde_j = 1/(4 A_j) sum_e L_e n_e (N(x_s) + 2 N(x_m) + N(x_e))`.
//!
//! `N` is evaluated once per unique cell point (vertices and midpoints are
//! shared by neighbouring cells), in parallel.

use super::edge_rule;
use crate::error::Error;
use crate::geometry::voronoi::Cells;
use crate::rpim::{ShapeFunctions, ShapeValues};
use rayon::prelude::*;

/// The smoothed gradient of one cell: `dN_k/dx ~ bx[k]`, `dN_k/dy ~ by[k]`
/// for the listed nodes. Its strain matrix rows are
/// `[bx 0; 0 by; by bx]` per node.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CellStrain {
    /// Nodes (sorted) whose shape functions reach the cell boundary.
    pub nodes: Vec<u32>,
    /// Smoothed `dN/dx`.
    pub bx: Vec<f64>,
    /// Smoothed `dN/dy`.
    pub by: Vec<f64>,
    /// Cell area `A_j`.
    pub area: f64,
}

/// The smoothed strain matrices of all cells, plus the shape function values
/// at every cell point (reused for boundary loads).
#[derive(Debug, Clone)]
pub struct SmoothedStrains {
    /// One per cell (= node).
    pub cells: Vec<CellStrain>,
    /// `N` at every point of [`Cells::points`].
    pub point_values: Vec<ShapeValues>,
}

impl SmoothedStrains {
    /// Evaluates the shape functions at all cell points and forms Eq. 2.11.
    pub fn new(cells: &Cells, shapes: &ShapeFunctions) -> Result<Self, Error> {
        let point_values: Vec<ShapeValues> = cells
            .points
            .par_iter()
            .zip(cells.kinds.par_iter())
            .map(|(p, k)| shapes.eval_kind(*p, *k))
            .collect::<Result<_, _>>()?;
        let strains = Self::from_point_values(cells, &point_values);
        Ok(Self {
            cells: strains,
            point_values,
        })
    }

    /// Eq. 2.11 from precomputed point values.
    pub fn from_point_values(cells: &Cells, values: &[ShapeValues]) -> Vec<CellStrain> {
        cells
            .cells
            .par_iter()
            .map(|c| {
                let mut acc: Vec<(u32, f64, f64)> = Vec::new();
                for e in &c.edges {
                    let pa = cells.points[e.a as usize];
                    let pb = cells.points[e.b as usize];
                    // L n = (dy, -dx) for the cell on the left.
                    let ln = [pb[1] - pa[1], -(pb[0] - pa[0])];
                    for (pid, w) in edge_rule::points(e) {
                        let v = &values[pid as usize];
                        for (k, &nk) in v.nodes.iter().zip(&v.n) {
                            acc.push((*k, w * nk * ln[0], w * nk * ln[1]));
                        }
                    }
                }
                acc.sort_unstable_by_key(|a| a.0);
                // 1 / (4 A_j): exact for either form (4 A_j and 1/4 are exact).
                let f = edge_rule::SCALE / c.area;
                let mut out = CellStrain {
                    area: c.area,
                    ..Default::default()
                };
                for (k, x, y) in acc {
                    if out.nodes.last() == Some(&k) {
                        *out.bx.last_mut().unwrap() += f * x;
                        *out.by.last_mut().unwrap() += f * y;
                    } else {
                        out.nodes.push(k);
                        out.bx.push(f * x);
                        out.by.push(f * y);
                    }
                }
                out
            })
            .collect()
    }

    /// Smoothed strain `[exx, eyy, gxy]` of every cell for nodal
    /// displacements `u` (interleaved `ux, uy`).
    pub fn strains(&self, u: &[f64]) -> Vec<[f64; 3]> {
        self.cells
            .par_iter()
            .map(|c| {
                let mut e = [0.0; 3];
                for ((k, bx), by) in c.nodes.iter().zip(&c.bx).zip(&c.by) {
                    let (ux, uy) = (u[2 * *k as usize], u[2 * *k as usize + 1]);
                    e[0] += bx * ux;
                    e[1] += by * uy;
                    e[2] += by * ux + bx * uy;
                }
                e
            })
            .collect()
    }
}
