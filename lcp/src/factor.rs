//! The dense factorisations that cost O(n^3): block pivoting's principal
//! systems `M_FF z_F = -q_F`, the classification's Cholesky test of the
//! symmetric part, and the least-squares solve of a singular basis.
//!
//! With the `faer` feature (a default) they are faer's blocked,
//! multithreaded factorisations; without it the crate's own unblocked ones
//! ([`Cholesky`], [`Lu`], a one-sided Jacobi SVD), which give the same
//! answers to round-off; block pivoting takes 1.8 to 1.9 times as long
//! with them at n = 1000 (`scripts/lcp_without_faer.sh`, `lcp/README.md`,
//! "Features"). Both are compiled in either build, so the tests compare
//! them.

use crate::dense::{Dense, Lu};

/// Solves the `k x k` system `A x = b` (`A_rc = a(r, c)`) with one step of
/// iterative refinement: Cholesky when `symmetric` and it succeeds, else LU
/// with partial pivoting. Not finite (or `None`) when `A` is singular.
pub(crate) fn solve_refined(
    k: usize,
    a: impl Fn(usize, usize) -> f64,
    b: &[f64],
    symmetric: bool,
) -> Option<Vec<f64>> {
    #[cfg(feature = "faer")]
    {
        faer_solve_refined(k, a, b, symmetric)
    }
    #[cfg(not(feature = "faer"))]
    {
        own_solve_refined(k, a, b, symmetric)
    }
}

/// Whether the symmetric `a` has a Cholesky factor with every pivot
/// positive and finite (a NaN pivot does not pass).
pub(crate) fn has_cholesky(a: Dense) -> bool {
    #[cfg(feature = "faer")]
    {
        let n = a.nrows();
        match a.as_faer().llt(faer::Side::Lower) {
            // faer stops at a nonpositive pivot.
            Ok(l) => {
                let factor = l.L();
                (0..n).all(|i| factor[(i, i)].is_finite() && factor[(i, i)] > 0.0)
            }
            Err(_) => false,
        }
    }
    #[cfg(not(feature = "faer"))]
    {
        Cholesky::new(a).is_some()
    }
}

/// The minimum-norm least-squares solution of `A x = b` through the SVD,
/// singular values at or below `eps` treated as zero; `None` when the SVD
/// fails.
pub(crate) fn svd_solve(a: &Dense, b: &[f64], eps: f64) -> Option<Vec<f64>> {
    #[cfg(feature = "faer")]
    {
        faer_svd_solve(a, b, eps)
    }
    #[cfg(not(feature = "faer"))]
    {
        jacobi_svd_solve(a, b, eps)
    }
}

#[cfg(feature = "faer")]
fn faer_solve_refined(
    k: usize,
    a: impl Fn(usize, usize) -> f64,
    b: &[f64],
    symmetric: bool,
) -> Option<Vec<f64>> {
    use faer::linalg::solvers::Solve;
    use faer::{Mat, Side};
    enum Factor {
        Llt(faer::linalg::solvers::Llt<f64>),
        Lu(faer::linalg::solvers::PartialPivLu<f64>),
    }
    let a = Mat::<f64>::from_fn(k, k, a);
    let b = Mat::<f64>::from_fn(k, 1, |r, _| b[r]);
    let factor = if symmetric {
        match a.llt(Side::Lower) {
            Ok(l) => Factor::Llt(l),
            Err(_) => Factor::Lu(a.partial_piv_lu()),
        }
    } else {
        Factor::Lu(a.partial_piv_lu())
    };
    let solve = |rhs: &Mat<f64>| match &factor {
        Factor::Llt(f) => f.solve(rhs),
        Factor::Lu(f) => f.solve(rhs),
    };
    let mut x = solve(&b);
    // One refinement step: r = b - A x.
    let r = &b - &a * &x;
    x += &solve(&r);
    Some((0..k).map(|i| x[(i, 0)]).collect())
}

#[cfg(feature = "faer")]
fn faer_svd_solve(a: &Dense, b: &[f64], eps: f64) -> Option<Vec<f64>> {
    let svd = a.as_faer().to_owned().thin_svd().ok()?;
    let (u, v) = (svd.U(), svd.V());
    let s = svd.S().column_vector();
    let mut x = vec![0.0; a.ncols()];
    for r in 0..s.nrows() {
        let sr = s[r];
        if sr <= eps {
            continue;
        }
        let ub: f64 = (0..a.nrows()).map(|i| u[(i, r)] * b[i]).sum();
        let c = ub / sr;
        for (j, xj) in x.iter_mut().enumerate() {
            *xj += c * v[(j, r)];
        }
    }
    Some(x)
}

/// [`solve_refined`] with the crate's own [`Cholesky`] and [`Lu`].
#[cfg_attr(feature = "faer", allow(dead_code))]
fn own_solve_refined(
    k: usize,
    a: impl Fn(usize, usize) -> f64,
    b: &[f64],
    symmetric: bool,
) -> Option<Vec<f64>> {
    let a = Dense::from_fn(k, k, a);
    let cholesky = if symmetric {
        Cholesky::new(a.clone())
    } else {
        None
    };
    let lu = cholesky.is_none().then(|| Lu::new(a.clone()));
    let solve = |rhs: &[f64]| -> Option<Vec<f64>> {
        match (&cholesky, &lu) {
            (Some(c), _) => Some(c.solve(rhs)),
            (None, Some(lu)) => lu.solve(rhs),
            (None, None) => None,
        }
    };
    let mut x = solve(b)?;
    let ax = a.mul_vec(&x);
    let r: Vec<f64> = b.iter().zip(&ax).map(|(bi, ai)| bi - ai).collect();
    for (xi, di) in x.iter_mut().zip(solve(&r)?) {
        *xi += di;
    }
    Some(x)
}

/// `A = L L^T` for a symmetric positive definite `A` (the lower triangle is
/// read), column by column (left-looking, unblocked).
#[cfg_attr(feature = "faer", allow(dead_code))]
pub(crate) struct Cholesky {
    l: Dense,
}

#[cfg_attr(feature = "faer", allow(dead_code))]
impl Cholesky {
    /// The factor, or `None` at a pivot that is not positive and finite.
    pub(crate) fn new(mut a: Dense) -> Option<Self> {
        let n = a.nrows();
        for j in 0..n {
            // a[j.., j] -= L[j.., ..j] L[j, ..j]^T
            for p in 0..j {
                let ljp = a[(j, p)];
                if ljp != 0.0 {
                    for i in j..n {
                        let lip = a[(i, p)];
                        a[(i, j)] -= lip * ljp;
                    }
                }
            }
            let d = a[(j, j)];
            if !(d.is_finite() && d > 0.0) {
                return None;
            }
            let root = d.sqrt();
            for i in j..n {
                a[(i, j)] /= root;
            }
            for i in 0..j {
                a[(i, j)] = 0.0;
            }
        }
        Some(Self { l: a })
    }

    /// `A^-1 b`.
    pub(crate) fn solve(&self, b: &[f64]) -> Vec<f64> {
        let n = self.l.nrows();
        let mut x = b.to_vec();
        for j in 0..n {
            x[j] /= self.l[(j, j)];
            let xj = x[j];
            let col = &self.l.col(j)[j + 1..];
            for (xi, l) in x[j + 1..].iter_mut().zip(col) {
                *xi -= l * xj;
            }
        }
        for j in (0..n).rev() {
            let col = &self.l.col(j)[j + 1..];
            let dot: f64 = col.iter().zip(&x[j + 1..]).map(|(l, x)| l * x).sum();
            x[j] = (x[j] - dot) / self.l[(j, j)];
        }
        x
    }
}

/// Sweeps of the one-sided Jacobi SVD before it is said to have failed.
const JACOBI_MAX_SWEEPS: usize = 60;

/// [`svd_solve`] by the one-sided Jacobi SVD (Hestenes): plane rotations
/// make the columns of `A V` orthogonal; their norms are the singular
/// values and the normalised columns `U`.
#[cfg_attr(feature = "faer", allow(dead_code))]
fn jacobi_svd_solve(a: &Dense, b: &[f64], eps: f64) -> Option<Vec<f64>> {
    let (m, n) = (a.nrows(), a.ncols());
    let mut w = a.clone();
    let mut v = Dense::identity(n);
    let mut converged = false;
    for _ in 0..JACOBI_MAX_SWEEPS {
        let mut rotated = false;
        for p in 0..n {
            for q in p + 1..n {
                let dot =
                    |x: &[f64], y: &[f64]| -> f64 { x.iter().zip(y).map(|(a, b)| a * b).sum() };
                let alpha = dot(w.col(p), w.col(p));
                let beta = dot(w.col(q), w.col(q));
                let gamma = dot(w.col(p), w.col(q));
                if gamma == 0.0 || gamma.abs() <= f64::EPSILON * (alpha * beta).sqrt() {
                    continue;
                }
                rotated = true;
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = c * t;
                rotate(&mut w, p, q, c, s);
                rotate(&mut v, p, q, c, s);
            }
        }
        if !rotated {
            converged = true;
            break;
        }
    }
    if !converged {
        return None;
    }
    let mut x = vec![0.0; n];
    for r in 0..n {
        let sr = crate::dense::norm2(w.col(r));
        if sr.is_nan() || sr <= eps {
            continue;
        }
        // u_r = w_r / s_r, so (u_r . b) / s_r = (w_r . b) / s_r^2.
        let wb: f64 = (0..m).map(|i| w[(i, r)] * b[i]).sum();
        let c = wb / (sr * sr);
        for (j, xj) in x.iter_mut().enumerate() {
            *xj += c * v[(j, r)];
        }
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Columns `p` and `q` of `a` rotated: `(c a_p - s a_q, s a_p + c a_q)`.
#[cfg_attr(feature = "faer", allow(dead_code))]
fn rotate(a: &mut Dense, p: usize, q: usize, c: f64, s: f64) {
    for i in 0..a.nrows() {
        let (x, y) = (a[(i, p)], a[(i, q)]);
        a[(i, p)] = c * x - s * y;
        a[(i, q)] = s * x + c * y;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A reproducible pseudo-random matrix (no rand in the dependencies).
    fn matrix(rows: usize, cols: usize, seed: u64) -> Dense {
        let mut s = seed;
        let data = (0..rows * cols)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
            })
            .collect();
        Dense::from_col_major(rows, cols, data)
    }

    fn spd(n: usize, seed: u64) -> Dense {
        let b = matrix(n, n, seed);
        Dense::from_fn(n, n, |i, j| {
            (0..n).map(|k| b[(i, k)] * b[(j, k)]).sum::<f64>() + if i == j { 1.0 } else { 0.0 }
        })
    }

    fn max_diff(a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    }

    #[test]
    fn own_and_chosen_factorisations_agree() {
        for (n, seed) in [(1, 1), (7, 2), (40, 3), (120, 4)] {
            let b: Vec<f64> = matrix(n, 1, seed + 100).into_data();
            let s = spd(n, seed);
            let g = matrix(n, n, seed + 7);
            for (a, symmetric) in [(&s, true), (&g, false), (&s, false)] {
                let own = own_solve_refined(n, |r, c| a[(r, c)], &b, symmetric).unwrap();
                let chosen = solve_refined(n, |r, c| a[(r, c)], &b, symmetric).unwrap();
                let residual = max_diff(&a.mul_vec(&own), &b);
                assert!(residual < 1e-11, "n {n}: residual {residual:e}");
                assert!(max_diff(&own, &chosen) < 1e-9 * (1.0 + crate::dense::amax(&own)));
            }
            assert!(has_cholesky(s.clone()) && Cholesky::new(s).is_some());
        }
    }

    #[test]
    fn cholesky_refuses_what_is_not_positive_definite() {
        let indefinite = Dense::from_fn(2, 2, |i, j| [[1.0, 2.0], [2.0, 1.0]][i][j]);
        let semidefinite = Dense::from_fn(2, 2, |_, _| 1.0);
        let nan = Dense::from_fn(2, 2, |i, j| if i == j { f64::NAN } else { 0.0 });
        for a in [indefinite, semidefinite, nan] {
            assert!(Cholesky::new(a.clone()).is_none());
            assert!(!has_cholesky(a));
        }
    }

    #[test]
    fn svd_gives_the_minimum_norm_solution() {
        // [1 1; 1 1] x = [2; 2]: x = (1, 1).
        let a = Dense::from_fn(2, 2, |_, _| 1.0);
        for x in [
            svd_solve(&a, &[2.0, 2.0], 1e-12).unwrap(),
            jacobi_svd_solve(&a, &[2.0, 2.0], 1e-12).unwrap(),
        ] {
            assert!((x[0] - 1.0).abs() < 1e-14 && (x[1] - 1.0).abs() < 1e-14);
        }
    }

    #[test]
    fn jacobi_svd_gives_the_minimum_norm_least_squares_solution() {
        // Rank 2 of 3: column 3 = column 1 + column 2; b in the range.
        let a = Dense::from_fn(3, 3, |i, j| {
            [[1.0, 0.0, 1.0], [0.0, 1.0, 1.0], [1.0, 1.0, 2.0]][i][j]
        });
        let b = [1.0, 2.0, 3.0];
        let own = jacobi_svd_solve(&a, &b, 1e-12).unwrap();
        let chosen = svd_solve(&a, &b, 1e-12).unwrap();
        assert!(max_diff(&a.mul_vec(&own), &b) < 1e-12);
        // The minimum-norm solution is orthogonal to the null space (1, 1, -1).
        assert!((own[0] + own[1] - own[2]).abs() < 1e-12);
        assert!(max_diff(&own, &chosen) < 1e-12);
        let g = matrix(30, 30, 9);
        let b = matrix(30, 1, 10).into_data();
        let x = jacobi_svd_solve(&g, &b, 1e-14).unwrap();
        assert!(max_diff(&g.mul_vec(&x), &b) < 1e-9);
    }
}
