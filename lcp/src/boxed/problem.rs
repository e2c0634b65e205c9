//! The boxed LCP: find `lo <= z <= hi` with `w = M z + q` and
//! `w >= 0` where `z = lo`, `w <= 0` where `z = hi`, `w = 0` between.

use crate::dense::Dense;
use crate::LcpError;

/// A validated dense boxed LCP (Siconos' relay problem, the friction
/// bounds of robotics and game engines).
///
/// Find `z` with `lo <= z <= hi` and `w = M z + q` such that for each i
/// `w_i >= 0` if `z_i = lo_i`, `w_i <= 0` if `z_i = hi_i`, `w_i = 0` if
/// `lo_i < z_i < hi_i` (`-w` is in the normal cone of the box at `z`).
/// Bounds may be infinite (`lo = 0`, `hi = +inf` is the LCP; both
/// infinite is a linear equation) and equal (`z_i` fixed, `w_i` free).
/// Sizes, NaN, infinite `M` or `q`, `lo_i = +inf`, `hi_i = -inf` and
/// `lo_i > hi_i` are an [`LcpError::InvalidProblem`].
///
/// ```
/// use lcpsolve::BoxedLcp;
/// let inf = f64::INFINITY;
/// let p = BoxedLcp::from_rows(2, &[2.0, 1.0, 1.0, 2.0], &[-5.0, 6.0],
///     &[0.0, -1.0], &[1.0, inf]).unwrap();
/// assert_eq!(p.dim(), 2);
/// assert!(BoxedLcp::from_rows(1, &[1.0], &[0.0], &[1.0], &[0.0]).is_err()); // lo > hi
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct BoxedLcp {
    m: Dense,
    q: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
}

impl BoxedLcp {
    /// Validates and wraps row-major `M` (n x n), `q`, `lo` and `hi` (n).
    pub fn from_rows(
        n: usize,
        m_row_major: &[f64],
        q: &[f64],
        lo: &[f64],
        hi: &[f64],
    ) -> Result<Self, LcpError> {
        let want = n
            .checked_mul(n)
            .ok_or_else(|| LcpError::InvalidProblem(format!("n = {n}: n * n overflows")))?;
        if m_row_major.len() != want {
            return Err(LcpError::InvalidProblem(format!(
                "M has {} entries, expected n * n = {want}",
                m_row_major.len()
            )));
        }
        let m = Dense::from_fn(n, n, |i, j| m_row_major[i * n + j]);
        Self::from_dense(m, q.to_vec(), lo.to_vec(), hi.to_vec())
    }

    /// Validates checked-size parts (the reader, `from_rows`).
    pub(crate) fn from_dense(
        m: Dense,
        q: Vec<f64>,
        lo: Vec<f64>,
        hi: Vec<f64>,
    ) -> Result<Self, LcpError> {
        let n = m.nrows();
        let bad = |s: String| Err(LcpError::InvalidProblem(s));
        if n == 0 {
            return bad("n = 0: the problem is empty".into());
        }
        for (name, v) in [("q", &q), ("lo", &lo), ("hi", &hi)] {
            if v.len() != n {
                return bad(format!("{name} has {} entries, expected n = {n}", v.len()));
            }
        }
        if let Some(k) = m.as_slice().iter().position(|v| !v.is_finite()) {
            return bad(format!("M[{}][{}] is not finite", k % n, k / n));
        }
        if let Some(i) = q.iter().position(|v| !v.is_finite()) {
            return bad(format!("q[{i}] = {} is not finite", q[i]));
        }
        for i in 0..n {
            let (l, h) = (lo[i], hi[i]);
            if l.is_nan() || h.is_nan() {
                return bad(format!("bound {i} is NaN (lo = {l}, hi = {h})"));
            }
            if l == f64::INFINITY || h == f64::NEG_INFINITY {
                return bad(format!("bound {i}: lo = {l}, hi = {h} leave no room"));
            }
            if l > h {
                return bad(format!("bound {i}: lo = {l} > hi = {h}"));
            }
        }
        Ok(Self { m, q, lo, hi })
    }

    /// The dimension n.
    pub fn dim(&self) -> usize {
        self.q.len()
    }

    /// Entry `(i, j)` of M.
    pub fn m_entry(&self, i: usize, j: usize) -> f64 {
        self.m[(i, j)]
    }

    /// `q`.
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// The lower bounds (may be `-inf`).
    pub fn lo(&self) -> &[f64] {
        &self.lo
    }

    /// The upper bounds (may be `+inf`).
    pub fn hi(&self) -> &[f64] {
        &self.hi
    }

    pub(crate) fn dense(&self) -> &Dense {
        &self.m
    }

    /// `w = M z + q` in about twice the working precision.
    pub fn w_accurate(&self, z: &[f64]) -> Vec<f64> {
        crate::residual::accurate_affine(&self.m, z, &self.q)
    }
}
