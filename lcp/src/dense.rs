//! A small column-major dense matrix, the crate's own storage, and the LU
//! factorisation with partial pivoting that the pivoting methods use to
//! recompute a basis (row by row the same arithmetic as the textbook
//! right-looking elimination, so results do not depend on a linear-algebra
//! crate's blocking).

use std::ops::{Index, IndexMut};

/// A dense matrix stored column by column.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Dense {
    rows: usize,
    cols: usize,
    data: Vec<f64>,
}

impl Dense {
    /// `rows x cols` zeros.
    pub(crate) fn zeros(rows: usize, cols: usize) -> Self {
        Self {
            rows,
            cols,
            data: vec![0.0; rows * cols],
        }
    }

    /// The `n x n` identity.
    pub(crate) fn identity(n: usize) -> Self {
        let mut m = Self::zeros(n, n);
        for i in 0..n {
            m[(i, i)] = 1.0;
        }
        m
    }

    /// Entry `(i, j)` is `f(i, j)`.
    pub(crate) fn from_fn(rows: usize, cols: usize, f: impl Fn(usize, usize) -> f64) -> Self {
        let mut data = Vec::with_capacity(rows * cols);
        for j in 0..cols {
            for i in 0..rows {
                data.push(f(i, j));
            }
        }
        Self { rows, cols, data }
    }

    /// Wraps column-major data (`data.len() == rows * cols`).
    pub(crate) fn from_col_major(rows: usize, cols: usize, data: Vec<f64>) -> Self {
        debug_assert_eq!(data.len(), rows * cols);
        Self { rows, cols, data }
    }

    /// The column-major data, taken.
    pub(crate) fn into_data(self) -> Vec<f64> {
        self.data
    }

    pub(crate) fn nrows(&self) -> usize {
        self.rows
    }

    pub(crate) fn ncols(&self) -> usize {
        self.cols
    }

    /// The column-major data.
    pub(crate) fn as_slice(&self) -> &[f64] {
        &self.data
    }

    /// Column `j`.
    pub(crate) fn col(&self, j: usize) -> &[f64] {
        &self.data[j * self.rows..(j + 1) * self.rows]
    }

    /// Column `j`, mutable.
    pub(crate) fn col_mut(&mut self, j: usize) -> &mut [f64] {
        &mut self.data[j * self.rows..(j + 1) * self.rows]
    }

    /// `max |a_ij|` (0 for an empty matrix).
    pub(crate) fn amax(&self) -> f64 {
        amax(&self.data)
    }

    /// `A x`, accumulated column by column.
    pub(crate) fn mul_vec(&self, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; self.rows];
        for (j, &xj) in x.iter().enumerate() {
            // A zero x_j adds zeros (finite data): skipped.
            if xj != 0.0 {
                axpy(&mut y, xj, self.col(j));
            }
        }
        y
    }

    /// The transpose.
    pub(crate) fn transpose(&self) -> Self {
        Self::from_fn(self.cols, self.rows, |i, j| self[(j, i)])
    }

    /// The matrix as a faer view.
    #[cfg(feature = "faer")]
    pub(crate) fn as_faer(&self) -> faer::MatRef<'_, f64> {
        faer::MatRef::from_column_major_slice(&self.data, self.rows, self.cols)
    }
}

impl Index<(usize, usize)> for Dense {
    type Output = f64;
    #[inline]
    fn index(&self, (i, j): (usize, usize)) -> &f64 {
        debug_assert!(i < self.rows && j < self.cols);
        &self.data[j * self.rows + i]
    }
}

impl IndexMut<(usize, usize)> for Dense {
    #[inline]
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut f64 {
        debug_assert!(i < self.rows && j < self.cols);
        &mut self.data[j * self.rows + i]
    }
}

/// `max |x_i|` (0 for an empty slice).
pub(crate) fn amax(x: &[f64]) -> f64 {
    x.iter().fold(0.0_f64, |a, v| a.max(v.abs()))
}

/// `y += a x`.
#[inline]
pub(crate) fn axpy(y: &mut [f64], a: f64, x: &[f64]) {
    for (yi, &xi) in y.iter_mut().zip(x) {
        *yi += a * xi;
    }
}

/// The Euclidean norm.
pub(crate) fn norm2(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// An LU factorisation `P A = L U` with partial pivoting (the largest
/// entry of the column, first among equals). A column without a nonzero
/// pivot candidate is skipped, and [`Lu::solve`] then reports the matrix
/// singular.
pub(crate) struct Lu {
    lu: Dense,
    /// Row swaps `(i, piv)` in the order they were made.
    swaps: Vec<(usize, usize)>,
}

impl Lu {
    /// Factorises the square matrix `a`.
    pub(crate) fn new(mut a: Dense) -> Self {
        let n = a.nrows();
        debug_assert_eq!(n, a.ncols());
        let mut swaps = Vec::new();
        for i in 0..n {
            let mut piv = i;
            let mut best = a[(i, i)].abs();
            for r in i + 1..n {
                let v = a[(r, i)].abs();
                if v > best {
                    best = v;
                    piv = r;
                }
            }
            let diag = a[(piv, i)];
            if diag == 0.0 {
                continue;
            }
            if piv != i {
                swaps.push((i, piv));
                for c in 0..n {
                    a.data.swap(c * n + i, c * n + piv);
                }
            }
            let inv_pivot = 1.0 / diag;
            for r in i + 1..n {
                a[(r, i)] *= inv_pivot;
            }
            for k in i + 1..n {
                let p = a[(i, k)];
                let (left, right) = a.data.split_at_mut(k * n);
                let coeffs = &left[i * n + i + 1..i * n + n];
                let down = &mut right[i + 1..n];
                for (d, &c) in down.iter_mut().zip(coeffs) {
                    *d += -p * c;
                }
            }
        }
        Self { lu: a, swaps }
    }

    /// Whether every pivot is nonzero.
    pub(crate) fn is_invertible(&self) -> bool {
        (0..self.lu.nrows()).all(|i| self.lu[(i, i)] != 0.0)
    }

    /// The number of pivots `|U_ii|` above `tol` (an estimate of the rank).
    pub(crate) fn pivots_above(&self, tol: f64) -> usize {
        (0..self.lu.nrows())
            .filter(|&i| self.lu[(i, i)].abs() > tol)
            .count()
    }

    /// Solves `A x = b` in place; false when a pivot is zero.
    fn solve_mut(&self, b: &mut [f64]) -> bool {
        let n = self.lu.nrows();
        for &(i, p) in &self.swaps {
            b.swap(i, p);
        }
        for i in 0..n {
            let coeff = b[i];
            let col = &self.lu.col(i)[i + 1..];
            for (bj, &l) in b[i + 1..].iter_mut().zip(col) {
                *bj += -coeff * l;
            }
        }
        for i in (0..n).rev() {
            let diag = self.lu[(i, i)];
            if diag == 0.0 {
                return false;
            }
            let coeff = b[i] / diag;
            b[i] = coeff;
            let col = &self.lu.col(i)[..i];
            for (bj, &u) in b[..i].iter_mut().zip(col) {
                *bj += -coeff * u;
            }
        }
        true
    }

    /// `A^-1 b`, or `None` when a pivot is zero.
    pub(crate) fn solve(&self, b: &[f64]) -> Option<Vec<f64>> {
        let mut x = b.to_vec();
        self.solve_mut(&mut x).then_some(x)
    }

    /// `A^-1`, or `None` when a pivot is zero.
    pub(crate) fn inverse(&self) -> Option<Dense> {
        if !self.is_invertible() {
            return None;
        }
        let n = self.lu.nrows();
        let mut inv = Dense::identity(n);
        for j in 0..n {
            if !self.solve_mut(inv.col_mut(j)) {
                return None;
            }
        }
        Some(inv)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lu_solves_and_inverts() {
        let a = Dense::from_fn(3, 3, |i, j| {
            [[0.0, 2.0, 1.0], [1.0, 1.0, 0.0], [3.0, 0.0, 1.0]][i][j]
        });
        let lu = Lu::new(a.clone());
        let x = lu.solve(&[3.0, 2.0, 4.0]).unwrap();
        let b = a.mul_vec(&x);
        for (bi, want) in b.iter().zip([3.0, 2.0, 4.0]) {
            assert!((bi - want).abs() < 1e-14);
        }
        let inv = lu.inverse().unwrap();
        for i in 0..3 {
            let e = a.mul_vec(inv.col(i));
            for (r, v) in e.iter().enumerate() {
                assert!((v - if r == i { 1.0 } else { 0.0 }).abs() < 1e-14);
            }
        }
        let singular = Dense::from_fn(2, 2, |i, _| i as f64);
        assert!(Lu::new(singular).solve(&[1.0, 1.0]).is_none());
    }
}
