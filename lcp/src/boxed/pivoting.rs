//! Block principal pivoting with bounds (Judice and Pires' method for the
//! box-constrained LCP), with a single-index exchange against cycling.
//!
//! Each index is at its lower bound (`L`), at its upper bound (`U`) or
//! free (`F`). For a partition,
//!
//! ```text
//! M_FF z_F = -(q_F + M_FL lo_L + M_FU hi_U),   z_L = lo_L,   z_U = hi_U,
//! ```
//!
//! and every infeasible index changes state at once: `i in F` below `lo_i`
//! goes to `L`, above `hi_i` to `U`; `i in L` with `w_i < 0` and `i in U`
//! with `w_i > 0` become free. When the number of infeasible indices has
//! not dropped below its best for `PATIENCE` iterations, only the largest
//! infeasible index changes (Murty's rule). An index with `lo_i = hi_i`
//! stays at its bound; one with both bounds infinite stays free. The
//! final partition is recomputed from the data with refinement and judged
//! by [`crate::BoxedResidual`]; an iteration limit, a singular `M_FF` or
//! an answer short of the bar is said so.

use crate::dense::{Dense, Lu};
use crate::residual::accurate_affine;
use crate::{BoxedLcp, LcpStatus};

/// Values within this times their scale of a bound count as on it.
const FEASIBILITY_ROUNDOFF: f64 = 64.0 * f64::EPSILON;
/// Block exchanges allowed without a new best before single exchanges.
const PATIENCE: usize = 10;
/// Steps of iterative refinement of `z_F`.
const REFINEMENT_STEPS: usize = 2;

/// The state of an index.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum State {
    Lower,
    Upper,
    Free,
}

/// The starting state: at a finite bound (the lower first), else free. A
/// bound whose product with the largest entry of its column of M, times n,
/// would overflow is no place to start (`+-1e308` written for "no bound":
/// `w` there is not finite, and the walk never left it): such an index
/// starts free.
fn start_state(lo: f64, hi: f64, (col_max, n): (f64, usize)) -> State {
    let usable = |b: f64| b.is_finite() && b.abs() * col_max * n as f64 <= 0.5 * f64::MAX;
    if usable(lo) {
        State::Lower
    } else if usable(hi) {
        State::Upper
    } else {
        State::Free
    }
}

/// `z` of a partition, `z_F` solved with refinement; `None` when `M_FF` is
/// singular.
pub(crate) fn solve_partition(p: &BoxedLcp, state: &[State]) -> Option<Vec<f64>> {
    let n = p.dim();
    let m = p.dense();
    let mut z: Vec<f64> = (0..n)
        .map(|i| match state[i] {
            State::Lower => p.lo()[i],
            State::Upper => p.hi()[i],
            State::Free => 0.0,
        })
        .collect();
    let f: Vec<usize> = (0..n).filter(|&i| state[i] == State::Free).collect();
    if f.is_empty() {
        return Some(z);
    }
    // rhs = -(q_F + M_F,N z_N), in about double precision.
    let w0 = accurate_affine(m, &z, p.q());
    let rhs: Vec<f64> = f.iter().map(|&i| -w0[i]).collect();
    let k = Dense::from_fn(f.len(), f.len(), |r, c| m[(f[r], f[c])]);
    let lu = Lu::new(k.clone());
    let mut x = lu.solve(&rhs)?;
    let minus: Vec<f64> = rhs.iter().map(|v| -v).collect();
    for _ in 0..REFINEMENT_STEPS {
        let r: Vec<f64> = accurate_affine(&k, &x, &minus).iter().map(|v| -v).collect();
        let dx = lu.solve(&r)?;
        for (xi, di) in x.iter_mut().zip(&dx) {
            *xi += di;
        }
    }
    if !x.iter().all(|v| v.is_finite()) {
        return None;
    }
    for (r, &i) in f.iter().enumerate() {
        z[i] = x[r];
    }
    Some(z)
}

/// The iteration: `(claimed status, z, iterations)`.
pub(crate) fn block_pivoting(p: &BoxedLcp, max_iterations: usize) -> (LcpStatus, Vec<f64>, usize) {
    let n = p.dim();
    let m = p.dense();
    let (lo, hi) = (p.lo(), p.hi());
    let mut state: Vec<State> = (0..n)
        .map(|i| {
            let col_max = crate::dense::amax(m.col(i));
            start_state(lo[i], hi[i], (col_max, n))
        })
        .collect();
    let mut best_count = usize::MAX;
    let mut patience = PATIENCE;
    let mut z = vec![0.0; n];
    for iteration in 1..=max_iterations {
        let Some(zn) = solve_partition(p, &state) else {
            return (LcpStatus::NumericalFailure, z, iteration);
        };
        z = zn;
        let w = accurate_affine(m, &z, p.q());
        // The size of the terms of w_i, and of z for the bound tests.
        let mut w_size: Vec<f64> = p.q().iter().map(|v| v.abs()).collect();
        for (j, &zj) in z.iter().enumerate() {
            for (si, mij) in w_size.iter_mut().zip(m.col(j)) {
                *si += mij.abs() * zj.abs();
            }
        }
        let z_tol = FEASIBILITY_ROUNDOFF * crate::dense::amax(&z);
        let infeasible: Vec<(usize, State)> = (0..n)
            .filter_map(|i| {
                let w_tol = FEASIBILITY_ROUNDOFF * w_size[i];
                match state[i] {
                    State::Free if z[i] < lo[i] - z_tol => Some((i, State::Lower)),
                    State::Free if z[i] > hi[i] + z_tol => Some((i, State::Upper)),
                    State::Lower if lo[i] < hi[i] && w[i] < -w_tol => Some((i, State::Free)),
                    State::Upper if lo[i] < hi[i] && w[i] > w_tol => Some((i, State::Free)),
                    _ => None,
                }
            })
            .collect();
        if infeasible.is_empty() {
            for i in 0..n {
                z[i] = z[i].clamp(lo[i], hi[i]);
            }
            return (LcpStatus::Solved, z, iteration);
        }
        let count = infeasible.len();
        if count < best_count || patience > 0 {
            if count < best_count {
                best_count = count;
                patience = PATIENCE;
            } else {
                patience -= 1;
            }
            for &(i, s) in &infeasible {
                state[i] = s;
            }
        } else {
            let (i, s) = *infeasible.last().expect("not empty");
            state[i] = s;
        }
    }
    (LcpStatus::MaxPivots, z, max_iterations)
}
