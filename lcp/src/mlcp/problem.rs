//! The problem MLCP: free `u` (n), complementary `v` (m) with
//! `A u + C v + a = 0`, `w = D u + B v + b >= 0`, `v >= 0`, `v . w = 0`.

use crate::dense::Dense;
use crate::LcpError;

/// A validated dense mixed linear complementarity problem in the Siconos
/// form: find `u` (n, free) and `v` (m) with
///
/// ```text
/// A u + C v + a = 0,   w = D u + B v + b >= 0,   v >= 0,   v . w = 0.
/// ```
///
/// Stored as the one matrix `M = [A C; D B]` ((n + m) x (n + m)) and
/// `q = [a; b]`, with `z = (u, v)`. `n = 0` is an LCP, `m = 0` a linear
/// system; `n + m = 0`, wrong lengths and non-finite entries are an
/// [`LcpError::InvalidProblem`].
///
/// ```
/// use lcpsolve::Mlcp;
/// // A force-controlled rigid body on two springs: u free, C = [1 1].
/// // 0 u + v0 + v1 - 2 = 0,  w = [1; 1] u + diag(1, 1) v + [0; 1].
/// let p = Mlcp::from_blocks(1, 2, &[0.0], &[1.0, 1.0], &[1.0, 1.0],
///     &[1.0, 0.0, 0.0, 1.0], &[-2.0], &[0.0, 1.0]).unwrap();
/// assert_eq!((p.n(), p.m()), (1, 2));
/// assert!(Mlcp::from_blocks(1, 2, &[0.0], &[1.0], &[1.0, 1.0],
///     &[1.0, 0.0, 0.0, 1.0], &[-2.0], &[0.0, 1.0]).is_err()); // C too short
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Mlcp {
    n: usize,
    m: usize,
    mat: Dense,
    q: Vec<f64>,
}

/// Errors unless `data` has `want` finite entries; `what` names it.
fn check(what: &str, data: &[f64], want: usize) -> Result<(), LcpError> {
    if data.len() != want {
        return Err(LcpError::InvalidProblem(format!(
            "{what} has {} entries, expected {want}",
            data.len()
        )));
    }
    if let Some(k) = data.iter().position(|v| !v.is_finite()) {
        return Err(LcpError::InvalidProblem(format!(
            "{what}[{k}] = {} is not finite",
            data[k]
        )));
    }
    Ok(())
}

/// `rows * cols`, or an error when it overflows.
fn area(what: &str, rows: usize, cols: usize) -> Result<usize, LcpError> {
    rows.checked_mul(cols)
        .ok_or_else(|| LcpError::InvalidProblem(format!("{what}: {rows} x {cols} overflows")))
}

impl Mlcp {
    /// Validates and wraps the row-major blocks `A` (n x n), `C` (n x m),
    /// `D` (m x n), `B` (m x m) and the vectors `a` (n), `b` (m).
    #[allow(clippy::too_many_arguments)] // the blocks of the Siconos form
    #[allow(clippy::many_single_char_names)]
    pub fn from_blocks(
        n: usize,
        m: usize,
        a: &[f64],
        c: &[f64],
        d: &[f64],
        b: &[f64],
        a_vec: &[f64],
        b_vec: &[f64],
    ) -> Result<Self, LcpError> {
        if n.checked_add(m).is_none_or(|s| s == 0) {
            return Err(LcpError::InvalidProblem(format!(
                "n + m must be positive (n = {n}, m = {m})"
            )));
        }
        check("A", a, area("A", n, n)?)?;
        check("C", c, area("C", n, m)?)?;
        check("D", d, area("D", m, n)?)?;
        check("B", b, area("B", m, m)?)?;
        check("a", a_vec, n)?;
        check("b", b_vec, m)?;
        let size = n + m;
        area("M", size, size)?;
        let mat = Dense::from_fn(size, size, |i, j| match (i < n, j < n) {
            (true, true) => a[i * n + j],
            (true, false) => c[i * m + (j - n)],
            (false, true) => d[(i - n) * n + j],
            (false, false) => b[(i - n) * m + (j - n)],
        });
        let q = a_vec.iter().chain(b_vec).copied().collect();
        Ok(Self { n, m, mat, q })
    }

    /// Validates and wraps the whole row-major `M = [A C; D B]`
    /// ((n + m) x (n + m)) and `q = [a; b]` (n + m).
    ///
    /// ```
    /// use lcpsolve::Mlcp;
    /// let p = Mlcp::from_rows(1, 1, &[1.0, -1.0, 1.0, 1.0], &[0.0, -1.0]).unwrap();
    /// assert_eq!(p.entry(0, 1), -1.0);
    /// ```
    pub fn from_rows(n: usize, m: usize, m_row_major: &[f64], q: &[f64]) -> Result<Self, LcpError> {
        let size = n.checked_add(m).filter(|&s| s > 0).ok_or_else(|| {
            LcpError::InvalidProblem(format!("n + m must be positive (n = {n}, m = {m})"))
        })?;
        check("M", m_row_major, area("M", size, size)?)?;
        check("q", q, size)?;
        let mat = Dense::from_fn(size, size, |i, j| m_row_major[i * size + j]);
        Ok(Self {
            n,
            m,
            mat,
            q: q.to_vec(),
        })
    }

    /// Wraps checked parts (the readers and the boxed reduction).
    pub(crate) fn from_dense(
        n: usize,
        m: usize,
        mat: Dense,
        q: Vec<f64>,
    ) -> Result<Self, LcpError> {
        if n + m == 0 || mat.nrows() != n + m || mat.ncols() != n + m || q.len() != n + m {
            return Err(LcpError::InvalidProblem(format!(
                "M is {} x {} and q has {} entries, expected n + m = {}",
                mat.nrows(),
                mat.ncols(),
                q.len(),
                n + m
            )));
        }
        check("M", mat.as_slice(), (n + m) * (n + m))?;
        check("q", &q, n + m)?;
        Ok(Self { n, m, mat, q })
    }

    /// The number of free unknowns `u` (and of equality rows).
    pub fn n(&self) -> usize {
        self.n
    }

    /// The number of complementary unknowns `v` (and of rows of `w`).
    pub fn m(&self) -> usize {
        self.m
    }

    /// Entry `(i, j)` of `M = [A C; D B]`, `i, j < n + m`.
    pub fn entry(&self, i: usize, j: usize) -> f64 {
        self.mat[(i, j)]
    }

    /// `q = [a; b]`.
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// `M = [A C; D B]` row by row.
    pub fn m_row_major(&self) -> Vec<f64> {
        self.mat.transpose().as_slice().to_vec()
    }

    pub(crate) fn dense(&self) -> &Dense {
        &self.mat
    }

    /// `M z + q` for `z = (u, v)` in about twice the working precision:
    /// the equality rows `A u + C v + a` first, then `w`.
    pub fn affine_accurate(&self, u: &[f64], v: &[f64]) -> Vec<f64> {
        let z: Vec<f64> = u.iter().chain(v).copied().collect();
        crate::residual::accurate_affine(&self.mat, &z, &self.q)
    }
}
