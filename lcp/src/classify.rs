//! Cheap checks on M that decide which methods are proven for it.

use serde::Serialize;

use crate::dense::Dense;
use crate::Lcp;

/// Entries of `M - M^T` below this times `max |M|` count as symmetric.
pub(crate) const SYMMETRY_TOLERANCE: f64 = 1e-12;
/// The symmetric part may be negative by this times `n max |M|` and still
/// count as positive semidefinite (round-off in data built by other codes).
pub(crate) const PSD_TOLERANCE: f64 = 1e-13;

/// What the cheap checks found out about M.
///
/// ```
/// let p = lcp::Lcp::from_rows(2, &[2.0, 1.0, 1.0, 2.0], &[-1.0, 1.0]).unwrap();
/// let c = lcp::MatrixClass::of(&p);
/// assert!(c.symmetric && c.positive_definite && c.p_matrix);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct MatrixClass {
    /// `M = M^T`: entries of `M - M^T` at most `1e-12 max |M|`.
    pub symmetric: bool,
    /// `M + M^T` positive semidefinite, allowing a negative part down to
    /// `-1e-13 n max |M|` (round-off in data built by other codes).
    pub positive_semidefinite: bool,
    /// `M + M^T` positive definite with a margin: its Cholesky succeeds
    /// after shifting by `-1e-13 n max |M|`.
    pub positive_definite: bool,
    /// M is proven a P-matrix: positive definite, or positive diagonal with
    /// strict row diagonal dominance, or triangular with positive diagonal.
    pub p_matrix: bool,
    /// Every diagonal entry is >= 0 (necessary for P and for PSD).
    pub nonnegative_diagonal: bool,
}

impl MatrixClass {
    /// Classifies the problem's M in O(n^3) at most (one Cholesky).
    pub fn of(lcp: &Lcp) -> Self {
        Self::of_dense(lcp.dense())
    }

    /// Classifies `m` (square, finite).
    pub(crate) fn of_dense(m: &Dense) -> Self {
        let n = m.nrows();
        let scale = m.amax();
        let symmetric = is_symmetric(m);
        let nonnegative_diagonal = (0..n).all(|i| m[(i, i)] >= 0.0);
        let positive_diagonal = (0..n).all(|i| m[(i, i)] > 0.0);
        let (positive_semidefinite, positive_definite) = if nonnegative_diagonal {
            let shift = PSD_TOLERANCE * (n as f64) * scale.max(f64::MIN_POSITIVE);
            // Definite only with a margin above round-off: an unshifted
            // Cholesky succeeds on some exactly singular matrices.
            let pd = shifted_cholesky_succeeds(m, -shift);
            let psd = pd || shifted_cholesky_succeeds(m, shift);
            (psd, pd)
        } else {
            (false, false)
        };
        let dominant = positive_diagonal
            && (0..n).all(|i| {
                let off: f64 = (0..n).filter(|&j| j != i).map(|j| m[(i, j)].abs()).sum();
                m[(i, i)] > off
            });
        let triangular = positive_diagonal
            && ((0..n).all(|i| (i + 1..n).all(|j| m[(i, j)] == 0.0))
                || (0..n).all(|i| (0..i).all(|j| m[(i, j)] == 0.0)));
        Self {
            symmetric,
            positive_semidefinite,
            positive_definite,
            p_matrix: positive_definite || dominant || triangular,
            nonnegative_diagonal,
        }
    }
}

/// Whether `(M + M^T) / 2 + shift I` has a Cholesky factor (faer's
/// blocked factorisation: this is the O(n^3) part of the classification).
fn shifted_cholesky_succeeds(m: &Dense, shift: f64) -> bool {
    let n = m.nrows();
    let a = faer::Mat::<f64>::from_fn(n, n, |i, j| {
        let v = 0.5 * (m[(i, j)] + m[(j, i)]);
        if i == j {
            v + shift
        } else {
            v
        }
    });
    match a.llt(faer::Side::Lower) {
        // faer stops at a nonpositive pivot; a NaN pivot must not pass.
        Ok(l) => {
            let factor = l.L();
            (0..n).all(|i| factor[(i, i)].is_finite() && factor[(i, i)] > 0.0)
        }
        Err(_) => false,
    }
}

/// `M = M^T` within [`SYMMETRY_TOLERANCE`] relative to `max |M|`.
pub(crate) fn is_symmetric(m: &Dense) -> bool {
    let n = m.nrows();
    let tol = SYMMETRY_TOLERANCE * m.amax();
    (0..n).all(|i| (0..i).all(|j| (m[(i, j)] - m[(j, i)]).abs() <= tol))
}

/// `M + M^T` positive semidefinite within [`PSD_TOLERANCE`].
pub(crate) fn is_positive_semidefinite(m: &Dense) -> bool {
    MatrixClass::of_dense(m).positive_semidefinite
}
