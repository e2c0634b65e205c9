//! A guess of the active set for block pivoting: a few sweeps of projected
//! Gauss-Seidel from `z = 0`, by columns.
//!
//! `auto` tries block pivoting first on matrices that may be P or PSD;
//! from the empty set it needs 2-4 dense factorisations on our random
//! families, and the last of them is the only one that the answer needs.
//! A sweep costs one pass over M (about n^2 multiply-adds, less than a
//! factorisation of a free set of n / 2 indices by a factor of n / 24 to
//! n / 12),
//! and on well-conditioned problems the indices with `z_i > 0` settle
//! after a few sweeps, long before the values are accurate. Block pivoting
//! then starts from that set; a wrong guess costs iterations, never the
//! answer (the final basis is certified the same way), and `auto` goes on
//! from the empty set when the guessed start fails.

use crate::dense::axpy;
use crate::Lcp;

/// The sweep limit of the guess.
const MAX_SWEEPS: usize = 8;
/// The guess is taken when the set has not changed for this many sweeps.
const SETTLED_SWEEPS: usize = 2;

/// The indices with `z_i > 0` after at most [`MAX_SWEEPS`] projected
/// Gauss-Seidel sweeps on `lcp` (stopping once the set has been the same
/// for [`SETTLED_SWEEPS`] sweeps), or `None` when M has a diagonal entry
/// that is not positive, the iterate is not finite, or the set is empty.
///
/// The sweep keeps `w = q + M z` and, when `z_i` changes by `d`, adds
/// `d M_{:,i}` to it: the reads are M's columns (contiguous), and each
/// update sees the newest `w_i`, as in the row-wise method.
pub(crate) fn pgs_active_set(lcp: &Lcp) -> Option<Vec<bool>> {
    let n = lcp.dim();
    let m = lcp.dense();
    if !lcp.has_positive_diagonal() {
        return None;
    }
    let diag: Vec<f64> = (0..n).map(|i| m[(i, i)]).collect();
    let mut z = vec![0.0; n];
    let mut w = lcp.q().to_vec();
    let mut active = vec![false; n];
    let mut unchanged = 0;
    for _ in 0..MAX_SWEEPS {
        for i in 0..n {
            let zi = (z[i] - w[i] / diag[i]).max(0.0);
            let d = zi - z[i];
            if d != 0.0 {
                axpy(&mut w, d, m.col(i));
                z[i] = zi;
            }
        }
        if !z.iter().all(|v| v.is_finite()) {
            return None;
        }
        let mut changed = false;
        for (a, &zi) in active.iter_mut().zip(&z) {
            changed |= *a != (zi > 0.0);
            *a = zi > 0.0;
        }
        unchanged = if changed { 0 } else { unchanged + 1 };
        if unchanged >= SETTLED_SWEEPS {
            break;
        }
    }
    active.iter().any(|&a| a).then_some(active)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_guess_is_the_active_set_of_a_small_spd_problem() {
        // M = [2 1; 1 2], q = (-5, 6): z = (2.5, 0), w = (0, 8.5).
        let lcp = Lcp::from_rows(2, &[2.0, 1.0, 1.0, 2.0], &[-5.0, 6.0]).unwrap();
        assert_eq!(pgs_active_set(&lcp), Some(vec![true, false]));
        // q >= 0: z = 0, nothing to guess.
        let zero = Lcp::from_rows(2, &[2.0, 1.0, 1.0, 2.0], &[5.0, 6.0]).unwrap();
        assert_eq!(pgs_active_set(&zero), None);
        // A zero diagonal: no sweep.
        let z = Lcp::from_rows(2, &[0.0, 1.0, 1.0, 2.0], &[-5.0, 6.0]).unwrap();
        assert_eq!(pgs_active_set(&z), None);
    }
}
