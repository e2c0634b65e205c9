//! The problem LCP(q, M): find z >= 0 with w = M z + q >= 0 and z . w = 0.

use crate::dense::{amax, Dense};
use crate::LcpError;

/// A validated dense linear complementarity problem LCP(q, M).
///
/// Built through one of the constructors, each of which rejects a `M` of
/// the wrong size, a `q` of the wrong length, non-finite entries and
/// `n = 0`; every solver may therefore assume well-formed, finite data.
///
/// | constructor | `M` given as |
/// |---|---|
/// | [`Lcp::from_rows`] | a row-major slice of n * n values |
/// | [`Lcp::from_columns`] | a column-major slice of n * n values |
/// | `Lcp::from_faer` | a `faer::MatRef` (feature `faer`) |
/// | [`Lcp::from_csc`], [`Lcp::from_csr`] | compressed sparse columns or rows (densified) |
/// | `Lcp::new`, `Lcp::from_nalgebra` | nalgebra `DMatrix` (feature `nalgebra`) |
///
/// M is stored densely, column by column ([`Lcp::m_col_major`]).
///
/// ```
/// use lcpsolve::Lcp;
/// // M = [2 1; 1 3] in three layouts.
/// let a = Lcp::from_rows(2, &[2.0, 1.0, 1.0, 3.0], &[-1.0, -1.0]).unwrap();
/// let b = Lcp::from_columns(2, &[2.0, 1.0, 1.0, 3.0], &[-1.0, -1.0]).unwrap();
/// let c = Lcp::from_csc(2, &[0, 2, 4], &[0, 1, 0, 1], &[2.0, 1.0, 1.0, 3.0], &[-1.0, -1.0]).unwrap();
/// assert_eq!(a, b);
/// assert_eq!(a, c);
/// assert_eq!(a.m_entry(1, 1), 3.0);
/// assert!(Lcp::from_rows(2, &[1.0; 3], &[0.0; 2]).is_err());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Lcp {
    m: Dense,
    q: Vec<f64>,
}

impl Lcp {
    /// Validates and wraps column-major `M` (n x n) and `q` (n).
    pub(crate) fn from_dense(m: Dense, q: Vec<f64>) -> Result<Self, LcpError> {
        let n = q.len();
        if n == 0 {
            return Err(LcpError::InvalidProblem(
                "the problem is empty (n = 0)".into(),
            ));
        }
        if m.nrows() != m.ncols() {
            return Err(LcpError::InvalidProblem(format!(
                "M must be square, it is {} x {}",
                m.nrows(),
                m.ncols()
            )));
        }
        if m.nrows() != n {
            return Err(LcpError::InvalidProblem(format!(
                "M is {0} x {0} but q has {1} entries",
                m.nrows(),
                n
            )));
        }
        if let Some(k) = m.as_slice().iter().position(|v| !v.is_finite()) {
            return Err(LcpError::InvalidProblem(format!(
                "M[{}][{}] = {} is not finite",
                k % n,
                k / n,
                m.as_slice()[k]
            )));
        }
        if let Some(i) = q.iter().position(|v| !v.is_finite()) {
            return Err(LcpError::InvalidProblem(format!(
                "q[{i}] = {} is not finite",
                q[i]
            )));
        }
        Ok(Self { m, q })
    }

    /// Wraps `M` and `q` known to be finite and of matching sizes (checked
    /// in debug builds only): the equilibrated copy of a validated problem.
    pub(crate) fn from_finite(m: Dense, q: Vec<f64>) -> Self {
        debug_assert!(m.nrows() == q.len() && m.ncols() == q.len() && !q.is_empty());
        debug_assert!(m.as_slice().iter().chain(&q).all(|v| v.is_finite()));
        Self { m, q }
    }

    /// Checks `m.len() == n * n` and `q.len() == n`.
    fn check_lengths(n: usize, m_len: usize, q: &[f64]) -> Result<(), LcpError> {
        if n.checked_mul(n) != Some(m_len) {
            return Err(LcpError::InvalidProblem(format!(
                "M needs n * n entries for n = {n}, got {m_len}"
            )));
        }
        if q.len() != n {
            return Err(LcpError::InvalidProblem(format!(
                "q needs {n} entries, got {}",
                q.len()
            )));
        }
        Ok(())
    }

    /// Builds the problem from a row-major slice of `M` (`m[i * n + j]` is
    /// `M_ij`) and a slice `q`.
    pub fn from_rows(n: usize, m_row_major: &[f64], q: &[f64]) -> Result<Self, LcpError> {
        Self::check_lengths(n, m_row_major.len(), q)?;
        Self::from_dense(
            Dense::from_fn(n, n, |i, j| m_row_major[i * n + j]),
            q.to_vec(),
        )
    }

    /// Builds the problem from a column-major slice of `M` (`m[j * n + i]`
    /// is `M_ij`, the layout of Fortran, LAPACK, nalgebra and faer) and a
    /// slice `q`.
    pub fn from_columns(n: usize, m_col_major: &[f64], q: &[f64]) -> Result<Self, LcpError> {
        Self::check_lengths(n, m_col_major.len(), q)?;
        Self::from_dense(
            Dense::from_col_major(n, n, m_col_major.to_vec()),
            q.to_vec(),
        )
    }

    /// Builds the problem from a faer matrix (any strides) and a slice `q`
    /// (feature `faer`).
    #[cfg(feature = "faer")]
    pub fn from_faer(m: faer::MatRef<'_, f64>, q: &[f64]) -> Result<Self, LcpError> {
        if m.nrows() != m.ncols() || m.nrows() != q.len() {
            return Err(LcpError::InvalidProblem(format!(
                "M is {} x {} and q has {} entries: M must be n x n with n = len(q)",
                m.nrows(),
                m.ncols(),
                q.len()
            )));
        }
        let n = q.len();
        Self::from_dense(Dense::from_fn(n, n, |i, j| m[(i, j)]), q.to_vec())
    }

    /// Builds the problem from `M` in compressed sparse column form: the
    /// row indices and values of column `j` are
    /// `row_idx[col_ptr[j]..col_ptr[j + 1]]` and the same range of
    /// `values`. Entries not given are zero; M is stored densely.
    ///
    /// Checked, with an error naming the place: `col_ptr` has `n + 1`
    /// entries, starts at 0, never decreases and ends at
    /// `row_idx.len() == values.len()`; every row index is below n; within
    /// a column the row indices are **strictly increasing** (sorted, no
    /// duplicates: a duplicate is refused, not summed); every value is
    /// finite (explicit zeros are allowed).
    ///
    /// ```
    /// // M = [4 0; 1 5]
    /// let p = lcpsolve::Lcp::from_csc(2, &[0, 2, 3], &[0, 1, 1], &[4.0, 1.0, 5.0], &[-1.0, -1.0]).unwrap();
    /// assert_eq!(p.m_row_major(), vec![4.0, 0.0, 1.0, 5.0]);
    /// let dup = lcpsolve::Lcp::from_csc(2, &[0, 2, 3], &[1, 1, 1], &[4.0, 1.0, 5.0], &[-1.0, -1.0]);
    /// assert!(dup.unwrap_err().to_string().contains("column 0"));
    /// ```
    pub fn from_csc(
        n: usize,
        col_ptr: &[usize],
        row_idx: &[usize],
        values: &[f64],
        q: &[f64],
    ) -> Result<Self, LcpError> {
        let m = densify(n, col_ptr, row_idx, values, q, "column", "row")?;
        Self::from_dense(m, q.to_vec())
    }

    /// Builds the problem from `M` in compressed sparse row form: the
    /// column indices and values of row `i` are
    /// `col_idx[row_ptr[i]..row_ptr[i + 1]]` and the same range of
    /// `values`. The same checks as [`Lcp::from_csc`], with rows and
    /// columns exchanged (column indices strictly increasing within a
    /// row).
    ///
    /// ```
    /// // M = [4 0; 1 5]
    /// let p = lcpsolve::Lcp::from_csr(2, &[0, 1, 3], &[0, 0, 1], &[4.0, 1.0, 5.0], &[-1.0, -1.0]).unwrap();
    /// assert_eq!(p.m_row_major(), vec![4.0, 0.0, 1.0, 5.0]);
    /// ```
    pub fn from_csr(
        n: usize,
        row_ptr: &[usize],
        col_idx: &[usize],
        values: &[f64],
        q: &[f64],
    ) -> Result<Self, LcpError> {
        let t = densify(n, row_ptr, col_idx, values, q, "row", "column")?;
        Self::from_dense(t.transpose(), q.to_vec())
    }

    /// `M_ij`.
    pub fn m_entry(&self, i: usize, j: usize) -> f64 {
        self.m[(i, j)]
    }

    /// `M` as a faer view (column-major, no copy); index it as `m[(i, j)]`
    /// (feature `faer`).
    #[cfg(feature = "faer")]
    pub fn m(&self) -> faer::MatRef<'_, f64> {
        self.m.as_faer()
    }

    /// `M` column by column (`[j * n + i]` is `M_ij`), no copy.
    pub fn m_col_major(&self) -> &[f64] {
        self.m.as_slice()
    }

    /// `M` row by row (`[i * n + j]` is `M_ij`), a copy.
    pub fn m_row_major(&self) -> Vec<f64> {
        let n = self.dim();
        (0..n * n).map(|k| self.m[(k / n, k % n)]).collect()
    }

    /// The internal storage of M.
    pub(crate) fn dense(&self) -> &Dense {
        &self.m
    }

    /// Whether every diagonal entry of M is positive (projected
    /// Gauss-Seidel divides by them).
    pub(crate) fn has_positive_diagonal(&self) -> bool {
        let m = self.dense();
        (0..self.dim()).all(|i| m[(i, i)] > 0.0)
    }

    /// The vector `q`.
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// The dimension n.
    pub fn dim(&self) -> usize {
        self.q.len()
    }

    /// `||q||_inf`.
    pub(crate) fn q_amax(&self) -> f64 {
        amax(&self.q)
    }

    /// `w = M z + q` (`z` has n entries).
    pub fn w_of(&self, z: &[f64]) -> Vec<f64> {
        let mut w = self.m.mul_vec(z);
        for (wi, qi) in w.iter_mut().zip(&self.q) {
            *wi += qi;
        }
        w
    }

    /// `w = M z + q` in about twice the working precision, then rounded:
    /// the `w` that every [`crate::LcpSolution`] carries and that the
    /// residual judges, so that a large `z` cannot pass by the luck of
    /// rounding.
    pub fn w_accurate(&self, z: &[f64]) -> Vec<f64> {
        crate::residual::accurate_w(self, z)
    }
}

/// The dense matrix whose "major" lines (columns for CSC) are given by
/// `ptr`, `idx` and `values`, checked; `major`/`minor` name the lines in
/// errors.
fn densify(
    n: usize,
    ptr: &[usize],
    idx: &[usize],
    values: &[f64],
    q: &[f64],
    major: &str,
    minor: &str,
) -> Result<Dense, LcpError> {
    let bad = |s: String| Err(LcpError::InvalidProblem(s));
    if q.len() != n {
        return bad(format!("q needs {n} entries, got {}", q.len()));
    }
    if n == 0 {
        return bad("the problem is empty (n = 0)".into());
    }
    if ptr.len() != n + 1 {
        return bad(format!(
            "the {major} pointers need n + 1 = {} entries, got {}",
            n + 1,
            ptr.len()
        ));
    }
    if idx.len() != values.len() {
        return bad(format!(
            "{} {minor} indices but {} values",
            idx.len(),
            values.len()
        ));
    }
    if ptr[0] != 0 {
        return bad(format!("{major} pointer 0 is {}, must be 0", ptr[0]));
    }
    if ptr[n] != idx.len() {
        return bad(format!(
            "the last {major} pointer ({major} pointer {n}) is {}, must equal the number of entries {}",
            ptr[n],
            idx.len()
        ));
    }
    if let Some(k) = (0..n).find(|&k| ptr[k + 1] < ptr[k]) {
        return bad(format!(
            "{major} pointer {} = {} is below {major} pointer {k} = {}: pointers must not decrease",
            k + 1,
            ptr[k + 1],
            ptr[k]
        ));
    }
    let mut m = Dense::zeros(n, n);
    for a in 0..n {
        let mut previous: Option<usize> = None;
        for k in ptr[a]..ptr[a + 1] {
            let b = idx[k];
            if b >= n {
                return bad(format!(
                    "entry {k} ({major} {a}) has {minor} index {b}, not below n = {n}"
                ));
            }
            if let Some(p) = previous {
                if b == p {
                    return bad(format!(
                        "entry {k}: {major} {a} gives {minor} {b} twice (duplicates are refused, not summed)"
                    ));
                }
                if b < p {
                    return bad(format!(
                        "entry {k}: in {major} {a}, {minor} index {b} follows {p}: indices must be strictly increasing within a {major}"
                    ));
                }
            }
            let v = values[k];
            if !v.is_finite() {
                return bad(format!(
                    "entry {k} ({major} {a}, {minor} {b}) is {v}, not finite"
                ));
            }
            // Column-major storage of the major-by-minor matrix: for CSC
            // that is M itself, for CSR its transpose.
            m[(b, a)] = v;
            previous = Some(b);
        }
    }
    Ok(m)
}

#[cfg(feature = "nalgebra")]
mod nalgebra_conversions {
    use nalgebra::{DMatrix, DMatrixView, DVector, DVectorView};

    use super::Lcp;
    use crate::dense::Dense;
    use crate::LcpError;

    impl Lcp {
        /// Validates and wraps nalgebra `M` (n x n) and `q` (n) (feature
        /// `nalgebra`; no copy of M: nalgebra is column-major too).
        pub fn new(m: DMatrix<f64>, q: DVector<f64>) -> Result<Self, LcpError> {
            let (r, c) = m.shape();
            Self::from_dense(Dense::from_col_major(r, c, m.data.into()), q.data.into())
        }

        /// As [`Lcp::new`], from borrowed nalgebra data (a copy).
        pub fn from_nalgebra(m: &DMatrix<f64>, q: &DVector<f64>) -> Result<Self, LcpError> {
            Self::new(m.clone(), q.clone())
        }

        /// `M` as a nalgebra view (feature `nalgebra`, no copy).
        pub fn m_nalgebra(&self) -> DMatrixView<'_, f64> {
            let n = self.dim();
            DMatrixView::from_slice(self.m_col_major(), n, n)
        }

        /// `q` as a nalgebra view (feature `nalgebra`, no copy).
        pub fn q_nalgebra(&self) -> DVectorView<'_, f64> {
            DVectorView::from_slice(self.q(), self.dim())
        }
    }

    impl crate::LcpSolution {
        /// `z` as a nalgebra view (feature `nalgebra`, no copy).
        pub fn z_nalgebra(&self) -> DVectorView<'_, f64> {
            DVectorView::from_slice(&self.z, self.z.len())
        }

        /// `w` as a nalgebra view (feature `nalgebra`, no copy).
        pub fn w_nalgebra(&self) -> DVectorView<'_, f64> {
            DVectorView::from_slice(&self.w, self.w.len())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q2() -> [f64; 2] {
        [-1.0, -1.0]
    }

    #[test]
    #[allow(clippy::type_complexity)] // a table of cases
    fn sparse_inputs_are_checked_with_the_place_named() {
        let cases: [(&[usize], &[usize], &[f64], &str); 7] = [
            (&[0, 2], &[0, 1], &[1.0, 1.0], "n + 1 = 3"),
            (&[1, 2, 2], &[0, 1], &[1.0, 1.0], "pointer 0 is 1"),
            (&[0, 2, 1], &[0, 1], &[1.0, 1.0], "pointer 2"),
            (&[0, 2, 2], &[0, 2], &[1.0, 1.0], "index 2, not below n = 2"),
            (&[0, 2, 2], &[1, 0], &[1.0, 1.0], "strictly increasing"),
            (&[0, 2, 2], &[0, 1], &[1.0, f64::NAN], "entry 1"),
            (&[0, 2, 2], &[0, 1], &[1.0], "2 row indices but 1 values"),
        ];
        for (ptr, idx, val, want) in cases {
            let e = Lcp::from_csc(2, ptr, idx, val, &q2())
                .unwrap_err()
                .to_string();
            assert!(e.contains(want), "{e} (wanted `{want}`)");
        }
        let e = Lcp::from_csr(2, &[0, 2, 2], &[1, 1], &[1.0, 1.0], &q2())
            .unwrap_err()
            .to_string();
        assert!(e.contains("row 0 gives column 1 twice"), "{e}");
    }

    #[test]
    fn csc_and_csr_agree_with_the_dense_layouts() {
        // M = [1 0 2; 0 3 0; 4 0 5]
        let rows = [1.0, 0.0, 2.0, 0.0, 3.0, 0.0, 4.0, 0.0, 5.0];
        let q = [1.0, -1.0, 0.5];
        let dense = Lcp::from_rows(3, &rows, &q).unwrap();
        let csc = Lcp::from_csc(
            3,
            &[0, 2, 3, 5],
            &[0, 2, 1, 0, 2],
            &[1.0, 4.0, 3.0, 2.0, 5.0],
            &q,
        )
        .unwrap();
        let csr = Lcp::from_csr(
            3,
            &[0, 2, 3, 5],
            &[0, 2, 1, 0, 2],
            &[1.0, 2.0, 3.0, 4.0, 5.0],
            &q,
        )
        .unwrap();
        assert_eq!(dense, csc);
        assert_eq!(dense, csr);
        let cols: Vec<f64> = dense.m_col_major().to_vec();
        assert_eq!(Lcp::from_columns(3, &cols, &q).unwrap(), dense);
        #[cfg(feature = "faer")]
        assert_eq!(Lcp::from_faer(dense.m(), &q).unwrap(), dense);
        assert_eq!(dense.m_row_major(), rows.to_vec());
    }
}
