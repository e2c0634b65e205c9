//! One pass over M for the facts that `solve_lcp` screens for: the largest
//! entry, the off-diagonal row sums of `|m_ij|` (diagonal dominance), the
//! row and column maxima (the first round of equilibration) and which rows
//! have a positive entry (the infeasibility screen). Before this pass each
//! of those read M on its own.

use crate::dense::Dense;

/// What one pass over the columns of M found.
#[derive(Debug, Clone)]
pub(crate) struct ColumnScan {
    /// `max |m_ij|`.
    pub(crate) amax: f64,
    /// `sum_{j != i} |m_ij|` for each row i, summed in the order of j (the
    /// rounding of a row-wise sum).
    pub(crate) off_row_sum: Vec<f64>,
    /// `max_j |m_ij|` for each row.
    pub(crate) row_max: Vec<f64>,
    /// `max_i |m_ij|` for each column.
    pub(crate) col_max: Vec<f64>,
    /// Whether row i has a positive entry.
    pub(crate) raisable: Vec<bool>,
}

impl ColumnScan {
    /// The scan of `m` (square).
    pub(crate) fn of(m: &Dense) -> Self {
        let n = m.nrows();
        let mut scan = Self::empty(n);
        for j in 0..n {
            scan.add_column(j, m.col(j));
        }
        scan.finish()
    }

    /// A scan of an n x n matrix before its first column.
    pub(crate) fn empty(n: usize) -> Self {
        Self {
            amax: 0.0,
            off_row_sum: vec![0.0; n],
            row_max: vec![0.0; n],
            col_max: vec![0.0; n],
            raisable: vec![false; n],
        }
    }

    /// Adds column `j` (columns in the order 0, 1, ...), so that a pass
    /// writing a matrix can scan each column while it is in cache. Simple
    /// loops, one per fact, so that each vectorises (the data are finite:
    /// `a > r` is the maximum).
    pub(crate) fn add_column(&mut self, j: usize, col: &[f64]) {
        let (below, diag) = (0..j, j);
        self.visit(below, col, true);
        self.visit(diag..diag + 1, col, false);
        self.visit(j + 1..col.len(), col, true);
        self.col_max[j] = abs_max(col);
    }

    /// One loop over the rows `range` of a column: maxima, positive
    /// entries and (when `off`) the off-diagonal sums.
    #[inline]
    fn visit(&mut self, range: std::ops::Range<usize>, col: &[f64], off: bool) {
        let rows = self.row_max[range.clone()]
            .iter_mut()
            .zip(&mut self.raisable[range.clone()])
            .zip(&mut self.off_row_sum[range.clone()]);
        for (((r, up), o), &v) in rows.zip(&col[range]) {
            let a = v.abs();
            *r = if a > *r { a } else { *r };
            *up |= v > 0.0;
            if off {
                *o += a;
            }
        }
    }

    /// The scan once every column is in.
    pub(crate) fn finish(mut self) -> Self {
        self.amax = self.col_max.iter().fold(0.0_f64, |a, &v| a.max(v));
        self
    }
}

/// `max |x_i|` of finite values in four running maxima (a reduction the
/// compiler can vectorise).
fn abs_max(x: &[f64]) -> f64 {
    let mut acc = [0.0_f64; 4];
    let chunks = x.chunks_exact(4);
    let tail = chunks.remainder();
    for c in chunks {
        for (a, &v) in acc.iter_mut().zip(c) {
            let b = v.abs();
            *a = if b > *a { b } else { *a };
        }
    }
    let mut m = acc.iter().fold(0.0_f64, |a, &b| if b > a { b } else { a });
    for &v in tail {
        let b = v.abs();
        m = if b > m { b } else { m };
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_scan_matches_the_separate_passes() {
        let m = Dense::from_fn(5, 5, |i, j| {
            ((i * 7 + j * 3) % 5) as f64 - 2.0 + 0.1 * j as f64
        });
        let s = ColumnScan::of(&m);
        assert_eq!(s.amax, m.amax());
        for i in 0..5 {
            let off: f64 = (0..5).filter(|&j| j != i).map(|j| m[(i, j)].abs()).sum();
            assert_eq!(s.off_row_sum[i], off);
            let rmax = (0..5).map(|j| m[(i, j)].abs()).fold(0.0, f64::max);
            let cmax = (0..5).map(|k| m[(k, i)].abs()).fold(0.0, f64::max);
            assert_eq!((s.row_max[i], s.col_max[i]), (rmax, cmax));
            assert_eq!(s.raisable[i], (0..5).any(|j| m[(i, j)] > 0.0));
        }
    }
}
