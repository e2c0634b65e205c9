//! Recomputing the answer of a complementary basis from the original data.
//!
//! A complementary basis fixes the set `a` of indices with `z_i` basic; then
//! `z_a` solves `M_aa z_a = -q_a` and `z_i = 0` elsewhere. Solving that
//! system once with LU plus one step of iterative refinement removes the
//! round-off that many tableau updates accumulate.

use crate::dense::{amax, Dense, Lu};
use crate::factor::svd_solve;
use crate::{Lcp, Residual};

/// Singular values below this times `max |M_aa|` are treated as zero.
const SINGULAR_RELATIVE_TOLERANCE: f64 = 1e-12;
/// Basic `z_i` in `(-SNAP * ||z||_inf, 0)` are round-off of a zero.
const SNAP_RELATIVE_TOLERANCE: f64 = 16.0 * f64::EPSILON;

/// `z` for the complementary basis with `z` basic on `active`, or `None`
/// when `M_aa` is numerically singular.
pub(crate) fn solve_on_basis(lcp: &Lcp, active: &[usize]) -> Option<Vec<f64>> {
    solve_on_basis_near(lcp, active, None)
}

/// As [`solve_on_basis`]; when `M_aa` is singular, the solution of the
/// basis nearest to `start` (default: the minimum-norm one).
pub(crate) fn solve_on_basis_near(
    lcp: &Lcp,
    active: &[usize],
    start: Option<&[f64]>,
) -> Option<Vec<f64>> {
    let m = lcp.dense();
    solve_on_basis_by(lcp.q(), |i, j| m[(i, j)], active, start)
}

/// [`solve_on_basis_near`] for `LCP(q, M)` with `m(i, j) = M_ij` (asked
/// for only on `active x active`).
pub(crate) fn solve_on_basis_by(
    q: &[f64],
    m: impl Fn(usize, usize) -> f64,
    active: &[usize],
    start: Option<&[f64]>,
) -> Option<Vec<f64>> {
    let n = q.len();
    let k = active.len();
    let mut z = vec![0.0; n];
    if k == 0 {
        return Some(z);
    }
    let m_aa = Dense::from_fn(k, k, |r, c| m(active[r], active[c]));
    let rhs: Vec<f64> = active.iter().map(|&i| -q[i]).collect();
    let residual_of = |x: &[f64]| -> Vec<f64> {
        let ax = m_aa.mul_vec(x);
        rhs.iter().zip(&ax).map(|(b, a)| b - a).collect()
    };
    let lu = Lu::new(m_aa.clone());
    let mut x = match lu.solve(&rhs) {
        Some(x) if x.iter().all(|v| v.is_finite()) => {
            // One step of iterative refinement.
            let r = residual_of(&x);
            match lu.solve(&r) {
                Some(dx) if dx.iter().all(|v| v.is_finite()) => {
                    x.iter().zip(&dx).map(|(a, b)| a + b).collect()
                }
                _ => x,
            }
        }
        // A singular M_aa (a face of a solution continuum): the minimum-norm
        // least-squares solution, which is a solution whenever one exists
        // on this basis with z_a in the row space.
        _ => {
            let eps = SINGULAR_RELATIVE_TOLERANCE * m_aa.amax().max(f64::MIN_POSITIVE);
            let x0: Vec<f64> = match start {
                Some(s) => active.iter().map(|&i| s[i]).collect(),
                None => vec![0.0; k],
            };
            let r = residual_of(&x0);
            let dx = svd_solve(&m_aa, &r, eps)?;
            x0.iter().zip(&dx).map(|(a, b)| a + b).collect()
        }
    };
    if !x.iter().all(|v| v.is_finite()) {
        return None;
    }
    // Snap round-off negatives of a degenerate basic variable to zero.
    let snap = SNAP_RELATIVE_TOLERANCE * amax(&x);
    for v in x.iter_mut() {
        if *v < 0.0 && *v > -snap {
            *v = 0.0;
        }
    }
    for (r, &i) in active.iter().enumerate() {
        z[i] = x[r];
    }
    Some(z)
}

/// Whichever of the tableau's `z` and the basis recomputation has the
/// smaller residual (the recomputation wins ties).
pub(crate) fn polish(lcp: &Lcp, tableau_z: Vec<f64>, active: &[usize]) -> Vec<f64> {
    let Some(recomputed) = solve_on_basis_near(lcp, active, Some(&tableau_z)) else {
        return tableau_z;
    };
    let r_new = Residual::of(lcp, &recomputed).natural;
    let r_old = Residual::of(lcp, &tableau_z).natural;
    if r_new <= r_old || r_old.is_nan() {
        recomputed
    } else {
        tableau_z
    }
}

/// Polishes an approximate answer `start` (from an interior-point method):
/// the active set `z_i > w_i` is solved exactly on the data, then corrected
/// by block principal pivots (indices with `z_i < 0` leave, indices with
/// `w_i < 0` enter; Judice and Pires 1994) for at most `max_rounds`. Returns
/// the answer with the smallest residual seen, `start` included.
#[cfg(feature = "qp")]
pub(crate) fn polish_active_set(lcp: &Lcp, start: Vec<f64>, max_rounds: usize) -> Vec<f64> {
    let n = lcp.dim();
    let w0 = lcp.w_of(&start);
    let mut active: Vec<bool> = (0..n).map(|i| start[i] > w0[i]).collect();
    let mut best_r = Residual::of(lcp, &start).natural;
    let mut best = start;
    for _ in 0..max_rounds {
        let set: Vec<usize> = (0..n).filter(|&i| active[i]).collect();
        let Some(z) = solve_on_basis_near(lcp, &set, Some(&best)) else {
            break;
        };
        let w = lcp.w_of(&z);
        let r = Residual::of_pair(lcp, &z, &w).natural;
        if r < best_r || best_r.is_nan() {
            best_r = r;
            best = z.clone();
        }
        if Residual::of_pair(lcp, &z, &w).is_solved() {
            break;
        }
        let mut changed = false;
        for i in 0..n {
            let flip = if active[i] { z[i] < 0.0 } else { w[i] < 0.0 };
            if flip {
                active[i] = !active[i];
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    best
}
