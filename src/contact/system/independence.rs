//! Which contact components of `S = G K^-1 G^T` (Eq. 4.23) are
//! independent: the pivoted partial Cholesky that names a dependent normal
//! component and drops dependent tangential ones, and the bound that proves
//! every component independent from `S^-1` alone.
#![allow(non_snake_case)]

use nalgebra::DMatrix;

use crate::contact::condense::{faer_inverse, Layout};
use crate::contact::law::PairForm;
use crate::contact::ContactError;

/// A pivot below this fraction of its diagonal entry marks a component of
/// `S` as dependent on the ones before it.
pub const DEPENDENT_PIVOT_RTOL: f64 = 1e-9;

/// From this many components [`independent_components`] first tries
/// [`sure_inverse`]: the pivoted partial Cholesky below is unblocked and
/// single-threaded (minutes at 10^4 components), faer's blocked Cholesky
/// takes seconds there.
pub const FAST_INDEPENDENCE_MIN: usize = 1000;

/// `S^-1` when the components of `S` are independent beyond doubt, else
/// `None` (which says nothing: the pivoted elimination decides). With the
/// unit-diagonal `A = D^-1/2 S D^-1/2` factorised and inverted by faer
/// ([`faer_inverse`]), `lambda_min(A) >= 1 / ||A^-1||_inf`, and every
/// pivot of every elimination order of `A` (the relative pivots of
/// [`independent_components`]) is at least `lambda_min(A)` (a pivot is
/// `1 / (A_k^-1)_kk` of a leading block `A_k`, whose eigenvalues interlace
/// `A`'s). Sure when that bound is at least four times
/// [`DEPENDENT_PIVOT_RTOL`] (twice for the inverse's own round-off): the
/// pivoted elimination would keep every component. The inverse is the
/// one the condensation needs, so the test costs nothing more.
pub(crate) fn sure_inverse(S: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let (S_inv, norm) = faer_inverse(S)?;
    (norm * 4.0 * DEPENDENT_PIVOT_RTOL <= 1.0).then_some(S_inv)
}

/// Pivoted partial Cholesky of `S`: every normal component first, each
/// time the one with the largest pivot relative to its diagonal (a normal
/// component left with a relative pivot at or below
/// [`DEPENDENT_PIVOT_RTOL`] is an error naming its pair: two pairs on one
/// motion, or supports that leave fewer free unknowns under the pairs than
/// pairs; pivoting makes the test rank-revealing, whereas in natural order
/// a near-null vector with a small entry on the last pair slips through),
/// then the tangential ones the same way; the tangential components left
/// when the best relative pivot falls below [`DEPENDENT_PIVOT_RTOL`] are
/// dependent and marked `false`. Choosing by largest pivot drops the pairs
/// whose slip the supports fix most (on a symmetry line), not an arbitrary
/// one.
/// Returns the kept components, and `S^-1` where [`sure_inverse`] decided.
pub(super) fn independent_components(
    S: &DMatrix<f64>,
    layout: &Layout,
) -> Result<(Vec<bool>, Option<DMatrix<f64>>), ContactError> {
    let n = S.nrows();
    // (pair, component) of every normal component.
    let mut normals: Vec<(usize, usize)> = (0..layout.pairs())
        .map(|p| (p, layout.comp_offset[p]))
        .collect();
    let mut tangentials: Vec<usize> = (0..layout.pairs())
        .filter(|&p| layout.forms[p] == PairForm::Full)
        .map(|p| layout.comp_offset[p] + 1)
        .collect();
    for &(p, c) in &normals {
        if S[(c, c)].is_nan() || S[(c, c)] <= 0.0 {
            return Err(ContactError::SingularPair {
                pair: p,
                reason: "its normal gap moves with no free unknown (its rows touch only \
                         supported unknowns or a rigid body)"
                    .into(),
            });
        }
    }
    let mut keep = vec![false; n];
    if n >= FAST_INDEPENDENCE_MIN {
        if let Some(S_inv) = sure_inverse(S) {
            return Ok((vec![true; n], Some(S_inv)));
        }
    }
    let mut d: Vec<f64> = (0..n).map(|i| S[(i, i)]).collect();
    let mut L = DMatrix::<f64>::zeros(n, n);
    let mut k = 0;
    // Right-looking step: eliminate pivot `c` from every component not yet
    // eliminated (`keep` marks the eliminated ones).
    let accept = |c: usize, keep: &[bool], d: &mut Vec<f64>, L: &mut DMatrix<f64>, k: usize| {
        let lc = d[c].sqrt();
        L[(c, k)] = lc;
        for i in 0..n {
            if i == c || keep[i] {
                continue;
            }
            let mut v = S[(i, c)];
            for j in 0..k {
                v -= L[(i, j)] * L[(c, j)];
            }
            L[(i, k)] = v / lc;
            d[i] -= L[(i, k)] * L[(i, k)];
        }
    };
    let rel = |d: &[f64], c: usize| {
        if S[(c, c)] > 0.0 {
            d[c] / S[(c, c)]
        } else {
            0.0
        }
    };
    while !normals.is_empty() {
        let (pos, best) = normals
            .iter()
            .enumerate()
            .map(|(i, &(_, c))| (i, rel(&d, c)))
            .fold((0, f64::NEG_INFINITY), |b, x| if x.1 > b.1 { x } else { b });
        // The weakest normal component left: if even the best is dependent,
        // every one left is; name the last in pair order for a stable message.
        if best.is_nan() || best <= DEPENDENT_PIVOT_RTOL {
            let (p, c) = normals[pos];
            return Err(ContactError::SingularPair {
                pair: p,
                reason: format!(
                    "its normal gap depends on the other pairs' (relative pivot {:.1e} of \
                     S = G K^-1 G^T): two pairs constrain the same motion, or the supports \
                     leave fewer free unknowns under the pairs than there are pairs",
                    rel(&d, c).max(0.0)
                ),
            });
        }
        let (_, c) = normals.swap_remove(pos);
        accept(c, &keep, &mut d, &mut L, k);
        keep[c] = true;
        k += 1;
    }
    while !tangentials.is_empty() {
        let (pos, best) = tangentials
            .iter()
            .enumerate()
            .map(|(i, &c)| (i, rel(&d, c)))
            .fold((0, f64::NEG_INFINITY), |b, x| if x.1 > b.1 { x } else { b });
        if best <= DEPENDENT_PIVOT_RTOL {
            break;
        }
        let c = tangentials.swap_remove(pos);
        accept(c, &keep, &mut d, &mut L, k);
        keep[c] = true;
        k += 1;
    }
    Ok((keep, None))
}
