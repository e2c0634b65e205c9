//! Sparse stiffness `K = sum_j Btilde_j^T D Btilde_j A_j` (Eq. 4.18) and the
//! load vector (tractions on named edges, body force).
//!
//! Degrees of freedom are interleaved: `2k` is `u_x` of node `k`, `2k + 1`
//! is `u_y`. `K` is stored as its upper triangle in compressed columns, the
//! form faer's sparse Cholesky reads. Each node's two columns are assembled
//! independently (in parallel) from the cells whose support contains it.

use super::edge_rule;
use super::material::{Material, PlaneMode};
use super::smoothing::SmoothedStrains;
use crate::geometry::voronoi::Cells;
use crate::geometry::{Domain, Point};
use crate::rpim::ShapeValues;
use rayon::prelude::*;

/// Nodes assembled at a time ([`Stiffness::assemble`]).
const ASSEMBLY_BATCH: usize = 1 << 16;

thread_local! {
    /// Each thread's position of a node in the column being assembled
    /// (`u32::MAX`: absent), kept between columns.
    static POSITIONS: std::cell::RefCell<Vec<u32>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Upper triangle of the symmetric stiffness, compressed sparse columns.
#[derive(Debug, Clone, PartialEq)]
pub struct Stiffness {
    /// Number of degrees of freedom (2 per node).
    pub ndof: usize,
    /// Column pointers (`ndof + 1`).
    pub col_ptr: Vec<usize>,
    /// Row indices, sorted within each column, all `<=` the column.
    pub row_idx: Vec<usize>,
    /// Values.
    pub values: Vec<f64>,
    /// Total `alpha_sd` added by [`Stiffness::add_suspension`] (0 if none).
    pub suspension: f64,
}

#[allow(non_snake_case)]
fn db(D: &[[f64; 3]; 3], bx: f64, by: f64) -> [[f64; 2]; 3] {
    // D * [[bx, 0], [0, by], [by, bx]]
    let mut out = [[0.0; 2]; 3];
    for r in 0..3 {
        out[r][0] = D[r][0] * bx + D[r][2] * by;
        out[r][1] = D[r][1] * by + D[r][2] * bx;
    }
    out
}

impl Stiffness {
    /// Assembles Eq. 4.18.
    #[allow(non_snake_case)]
    pub fn assemble(strains: &SmoothedStrains, material: &Material, mode: PlaneMode) -> Self {
        let D = material.d_matrix(mode);
        let n = strains.cells.len();
        // The integration cells (the cells, and their sub-cells where the
        // scene asks for them) with their weights `A`.
        let quad = strains.integration_cells();
        // Integration cells containing each node in their strain support.
        let mut count = vec![0usize; n + 1];
        for (c, _) in &quad {
            for &k in &c.nodes {
                count[k as usize + 1] += 1;
            }
        }
        for i in 0..n {
            count[i + 1] += count[i];
        }
        let mut inv = vec![0u32; count[n]];
        let mut fill = count.clone();
        for (j, (c, _)) in quad.iter().enumerate() {
            for &k in &c.nodes {
                inv[fill[k as usize]] = j as u32;
                fill[k as usize] += 1;
            }
        }
        // Per node: the two columns 2k and 2k+1 (upper part), in batches
        // of nodes so that the per-node columns never hold more than a
        // batch's share of `K` beside it.
        let column = |pos: &mut Vec<u32>, k: usize| -> (Vec<usize>, Vec<f64>, Vec<f64>) {
            let cj = &inv[count[k]..count[k + 1]];
            let mut nb: Vec<u32> = cj
                .iter()
                .flat_map(|&j| quad[j as usize].0.nodes.iter().copied())
                .filter(|&l| l as usize <= k)
                .collect();
            nb.sort_unstable();
            nb.dedup();
            for (i, &l) in nb.iter().enumerate() {
                pos[l as usize] = i as u32;
            }
            // blocks[i] = 2x2 block K_(l,k) for l = nb[i]
            let mut blocks = vec![[[0.0f64; 2]; 2]; nb.len()];
            for &j in cj {
                let (c, area) = quad[j as usize];
                let a = c
                    .nodes
                    .binary_search(&(k as u32))
                    .expect("node in its cell support");
                let dbk = db(&D, c.bx[a], c.by[a]);
                for (b, &l) in c.nodes.iter().enumerate() {
                    if l as usize > k {
                        continue;
                    }
                    let (bx, by) = (c.bx[b] * area, c.by[b] * area);
                    let blk = &mut blocks[pos[l as usize] as usize];
                    // B_l^T (D B_k): rows of B_l^T are [bx, 0, by] and [0, by, bx].
                    for col in 0..2 {
                        blk[0][col] += bx * dbk[0][col] + by * dbk[2][col];
                        blk[1][col] += by * dbk[1][col] + bx * dbk[2][col];
                    }
                }
            }
            for &l in &nb {
                pos[l as usize] = u32::MAX;
            }
            let mut rows = Vec::with_capacity(2 * nb.len());
            let mut v0 = Vec::with_capacity(2 * nb.len());
            let mut v1 = Vec::with_capacity(2 * nb.len());
            for (i, &l) in nb.iter().enumerate() {
                let l = l as usize;
                rows.push(2 * l);
                rows.push(2 * l + 1);
                v0.push(blocks[i][0][0]);
                v0.push(blocks[i][1][0]);
                v1.push(blocks[i][0][1]);
                v1.push(blocks[i][1][1]);
            }
            (rows, v0, v1)
        };
        let mut col_ptr = Vec::with_capacity(2 * n + 1);
        col_ptr.push(0);
        let mut row_idx: Vec<usize> = Vec::new();
        let mut values: Vec<f64> = Vec::new();
        let mut start = 0;
        while start < n {
            let end = (start + ASSEMBLY_BATCH).min(n);
            let cols: Vec<(Vec<usize>, Vec<f64>, Vec<f64>)> = (start..end)
                .into_par_iter()
                .map(|k| {
                    POSITIONS.with(|p| {
                        let mut pos = p.borrow_mut();
                        if pos.len() < n {
                            *pos = vec![u32::MAX; n];
                        }
                        column(&mut pos, k)
                    })
                })
                .collect();
            let batch: usize = cols.iter().map(|c| 2 * c.0.len() - 1).sum();
            if start == 0 {
                // The first batch's density for the whole body, 10 % over.
                let total = batch as f64 * n as f64 / end as f64 * 1.1;
                row_idx.reserve(total as usize);
                values.reserve(total as usize);
            }
            for (k, (rows, v0, v1)) in (start..end).zip(cols) {
                // Column 2k: rows up to 2k (drop the last row 2k+1).
                let m = rows.len() - 1;
                row_idx.extend_from_slice(&rows[..m]);
                values.extend_from_slice(&v0[..m]);
                col_ptr.push(row_idx.len());
                row_idx.extend_from_slice(&rows);
                values.extend_from_slice(&v1);
                col_ptr.push(row_idx.len());
                debug_assert_eq!(rows[m], 2 * k + 1);
            }
            start = end;
        }
        Self {
            ndof: 2 * n,
            col_ptr,
            row_idx,
            values,
            suspension: 0.0,
        }
    }

    /// `y = K x` (using the symmetry).
    pub fn mul_vec(&self, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; self.ndof];
        for c in 0..self.ndof {
            for p in self.col_ptr[c]..self.col_ptr[c + 1] {
                let r = self.row_idx[p];
                let v = self.values[p];
                y[r] += v * x[c];
                if r != c {
                    y[c] += v * x[r];
                }
            }
        }
        y
    }

    /// `y = |K| |x|` (entry by entry; the size of the terms that make up
    /// `K x`).
    pub fn mul_abs_vec(&self, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; self.ndof];
        for c in 0..self.ndof {
            for p in self.col_ptr[c]..self.col_ptr[c + 1] {
                let r = self.row_idx[p];
                let v = self.values[p].abs();
                y[r] += v * x[c].abs();
                if r != c {
                    y[c] += v * x[r].abs();
                }
            }
        }
        y
    }

    /// Eq. 4.20 for suspended bodies: adds `alpha_sd E A_j N_j^T N_j`, which
    /// with nodal integration and the Kronecker delta property is
    /// `alpha_sd E A_j` on both diagonal entries of node `j`. `areas` are
    /// the weights `A_j` (the driver passes them as fractions of the body's
    /// area, so that the term is a stiffness in every unit system).
    #[allow(non_snake_case)]
    pub fn add_suspension(&mut self, alpha_sd: f64, E: f64, areas: &[f64]) {
        for c in 0..self.ndof {
            let last = self.col_ptr[c + 1] - 1;
            debug_assert_eq!(
                self.row_idx[last], c,
                "diagonal is the last entry of its column"
            );
            self.values[last] += alpha_sd * E * areas[c / 2];
        }
        self.suspension += alpha_sd;
    }

    /// Number of stored (upper) nonzeros.
    pub fn nnz(&self) -> usize {
        self.values.len()
    }
}

/// The load vector `F`, interleaved like the degrees of freedom.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadVector {
    /// Values.
    pub f: Vec<f64>,
}

impl LoadVector {
    /// Zero loads for `nodes` nodes.
    pub fn zeros(nodes: usize) -> Self {
        Self {
            f: vec![0.0; 2 * nodes],
        }
    }

    /// Adds `int N^T t dGamma` over the named edge `edge`, with the same
    /// three-point rule (`super::edge_rule`, Eq. 2.11) on the same boundary cell
    /// edges as the smoothed strains, so that uniform-stress states are
    /// reproduced exactly. `traction(x, n)` gets the point and the outward
    /// unit normal.
    pub fn add_traction(
        &mut self,
        domain: &Domain,
        cells: &Cells,
        values: &[ShapeValues],
        edge: usize,
        traction: &dyn Fn(Point, Point) -> [f64; 2],
    ) {
        let segs = domain.segments();
        for c in &cells.cells {
            for e in &c.edges {
                let Some(s) = e.segment else { continue };
                if segs[s as usize].edge != edge {
                    continue;
                }
                let pa = cells.points[e.a as usize];
                let pb = cells.points[e.b as usize];
                let l = ((pb[0] - pa[0]).powi(2) + (pb[1] - pa[1]).powi(2)).sqrt();
                if l == 0.0 {
                    continue;
                }
                let n = [(pb[1] - pa[1]) / l, -(pb[0] - pa[0]) / l];
                for (pid, w) in edge_rule::points(e) {
                    let t = traction(cells.points[pid as usize], n);
                    let v = &values[pid as usize];
                    let wl = edge_rule::weight(l, w);
                    for (k, nk) in v.nodes.iter().zip(&v.n) {
                        self.f[2 * *k as usize] += wl * nk * t[0];
                        self.f[2 * *k as usize + 1] += wl * nk * t[1];
                    }
                }
            }
        }
    }

    /// Adds a uniform body force `b` (per unit area) by nodal integration:
    /// `F_k += b A_k` (Kronecker delta at the nodes).
    pub fn add_body_force(&mut self, cells: &Cells, b: [f64; 2]) {
        for (k, c) in cells.cells.iter().enumerate() {
            self.f[2 * k] += b[0] * c.area;
            self.f[2 * k + 1] += b[1] * c.area;
        }
    }
}
