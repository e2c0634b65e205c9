//! The problem LCP(q, M): find z >= 0 with w = M z + q >= 0 and z . w = 0.

use nalgebra::{DMatrix, DVector};

use crate::LcpError;

/// A validated dense linear complementarity problem LCP(q, M).
///
/// Built only through [`Lcp::new`], which rejects non-square `M`, a `q` of
/// the wrong length, non-finite entries and `n = 0`; every solver may
/// therefore assume well-formed, finite data.
#[derive(Debug, Clone, PartialEq)]
pub struct Lcp {
    m: DMatrix<f64>,
    q: DVector<f64>,
}

impl Lcp {
    /// Validates and wraps `M` (n x n) and `q` (n).
    pub fn new(m: DMatrix<f64>, q: DVector<f64>) -> Result<Self, LcpError> {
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
        if let Some(k) = m.iter().position(|v| !v.is_finite()) {
            return Err(LcpError::InvalidProblem(format!(
                "M[{}][{}] = {} is not finite",
                k % n,
                k / n,
                m[k]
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

    /// Builds the problem from a row-major slice of `M` and a slice `q`.
    pub fn from_rows(n: usize, m_row_major: &[f64], q: &[f64]) -> Result<Self, LcpError> {
        let Some(nn) = n.checked_mul(n).filter(|&nn| nn == m_row_major.len()) else {
            return Err(LcpError::InvalidProblem(format!(
                "M needs n * n entries for n = {n}, got {}",
                m_row_major.len()
            )));
        };
        debug_assert_eq!(nn, m_row_major.len());
        if q.len() != n {
            return Err(LcpError::InvalidProblem(format!(
                "q needs {n} entries, got {}",
                q.len()
            )));
        }
        Self::new(
            DMatrix::from_row_slice(n, n, m_row_major),
            DVector::from_column_slice(q),
        )
    }

    /// The matrix `M`.
    pub fn m(&self) -> &DMatrix<f64> {
        &self.m
    }

    /// The vector `q`.
    pub fn q(&self) -> &DVector<f64> {
        &self.q
    }

    /// The dimension n.
    pub fn dim(&self) -> usize {
        self.q.len()
    }

    /// `w = M z + q`.
    pub fn w_of(&self, z: &DVector<f64>) -> DVector<f64> {
        &self.m * z + &self.q
    }

    /// `w = M z + q` in about twice the working precision, then rounded:
    /// the `w` that every [`crate::LcpSolution`] carries and that the
    /// residual judges, so that a large `z` cannot pass by the luck of
    /// rounding.
    pub fn w_accurate(&self, z: &DVector<f64>) -> DVector<f64> {
        crate::residual::accurate_w(self, z)
    }
}
