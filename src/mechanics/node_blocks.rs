//! The stiffness as 2 x 2 node blocks (upper triangle, compressed node
//! columns): the conjugate gradients' `K x`.
//!
//! Both unknowns of a node couple to both of every neighbour's, so one
//! 4-byte node index per four values replaces four 8-byte row indices:
//! 9 bytes per entry instead of 16, and each iteration, which is bound by
//! the memory it reads, reads about half as much.

use super::assembly::Stiffness;
use rayon::prelude::*;

/// `K` by node blocks.
#[derive(Debug, Clone)]
pub struct NodeBlocks {
    nodes: usize,
    /// Per node column `k`, the start of its blocks (`nodes + 1`).
    col_ptr: Vec<usize>,
    /// The block's row node `l <= k`, ascending; the last is `k`.
    row_node: Vec<u32>,
    /// `K[2l + a][2k + b]` at `[2a + b]` (the diagonal block whole).
    blocks: Vec<[f64; 4]>,
}

impl NodeBlocks {
    /// The node blocks of `k`, or `None` where its pattern is not made of
    /// whole node blocks (then the caller multiplies by `k` itself).
    pub fn new(k: &Stiffness) -> Option<Self> {
        if !k.ndof.is_multiple_of(2) {
            return None;
        }
        let nodes = k.ndof / 2;
        let mut col_ptr = Vec::with_capacity(nodes + 1);
        col_ptr.push(0);
        let mut row_node = Vec::with_capacity(k.row_idx.len() / 4 + nodes);
        let mut blocks = Vec::with_capacity(k.row_idx.len() / 4 + nodes);
        for n in 0..nodes {
            let (c0, c1) = (2 * n, 2 * n + 1);
            let col0 = k.col_ptr[c0]..k.col_ptr[c0 + 1];
            let col1 = k.col_ptr[c1]..k.col_ptr[c1 + 1];
            // Column 2n: pairs (2l, 2l + 1) for l < n, then 2n; column
            // 2n + 1: pairs for l <= n.
            if col1.len() % 2 != 0 || col0.len() + 1 != col1.len() {
                return None;
            }
            for (i, p1) in col1.clone().step_by(2).enumerate() {
                let p0 = col0.start + 2 * i;
                let r = k.row_idx[p1];
                if !r.is_multiple_of(2) || k.row_idx[p1 + 1] != r + 1 || k.row_idx[p0] != r {
                    return None;
                }
                let l = r / 2;
                if l < n {
                    if k.row_idx[p0 + 1] != r + 1 {
                        return None;
                    }
                    blocks.push([
                        k.values[p0],
                        k.values[p1],
                        k.values[p0 + 1],
                        k.values[p1 + 1],
                    ]);
                } else {
                    // The diagonal block: K[2n][2n], K[2n][2n+1], K[2n+1][2n+1].
                    let (a, b, d) = (k.values[p0], k.values[p1], k.values[p1 + 1]);
                    blocks.push([a, b, b, d]);
                }
                row_node.push(l as u32);
            }
            if row_node.last() != Some(&(n as u32)) {
                return None;
            }
            col_ptr.push(row_node.len());
        }
        Some(Self {
            nodes,
            col_ptr,
            row_node,
            blocks,
        })
    }

    /// `K x`, the node columns in one block per thread, each into its own
    /// accumulator, then summed (`in_column_parts`).
    pub fn mul(&self, x: &[f64]) -> Vec<f64> {
        let n = self.nodes;
        let accumulate = |range: std::ops::Range<usize>, y: &mut [f64]| {
            for k in range {
                let (xk0, xk1) = (x[2 * k], x[2 * k + 1]);
                let (mut yk0, mut yk1) = (0.0, 0.0);
                let end = self.col_ptr[k + 1];
                for p in self.col_ptr[k]..end - 1 {
                    let l = self.row_node[p] as usize;
                    let b = &self.blocks[p];
                    let (xl0, xl1) = (x[2 * l], x[2 * l + 1]);
                    y[2 * l] += b[0] * xk0 + b[1] * xk1;
                    y[2 * l + 1] += b[2] * xk0 + b[3] * xk1;
                    yk0 += b[0] * xl0 + b[2] * xl1;
                    yk1 += b[1] * xl0 + b[3] * xl1;
                }
                let d = &self.blocks[end - 1];
                y[2 * k] += yk0 + d[0] * xk0 + d[1] * xk1;
                y[2 * k + 1] += yk1 + d[2] * xk0 + d[3] * xk1;
            }
        };
        if n < 2048 || rayon::current_num_threads() <= 1 {
            let mut y = vec![0.0; 2 * n];
            accumulate(0..n, &mut y);
            return y;
        }
        in_column_parts(2 * n, &self.col_ptr, accumulate)
    }
}

/// A symmetric product from the upper triangle's columns on every thread:
/// the columns (`col_ptr`, compressed) split into one part of about equal
/// entries per thread, `accumulate` adds each part's contribution into its
/// own vector of `len`, and the parts are summed.
pub(super) fn in_column_parts(
    len: usize,
    col_ptr: &[usize],
    accumulate: impl Fn(std::ops::Range<usize>, &mut [f64]) + Sync,
) -> Vec<f64> {
    let columns = col_ptr.len() - 1;
    let parts = rayon::current_num_threads().max(1);
    let nnz = col_ptr[columns];
    let mut bounds = vec![0];
    for b in 1..parts {
        let c = col_ptr
            .partition_point(|&p| p < nnz * b / parts)
            .min(columns);
        bounds.push(c.max(*bounds.last().unwrap_or(&0)));
    }
    bounds.push(columns);
    let partial: Vec<Vec<f64>> = (0..parts)
        .into_par_iter()
        .map(|b| {
            let mut y = vec![0.0; len];
            accumulate(bounds[b]..bounds[b + 1], &mut y);
            y
        })
        .collect();
    let mut y = vec![0.0; len];
    y.par_iter_mut().enumerate().for_each(|(i, yi)| {
        *yi = partial.iter().map(|p| p[i]).sum();
    });
    y
}
