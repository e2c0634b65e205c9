//! Block principal pivoting (Judice and Pires 1994, after Kostreva 1978),
//! with Murty's single principal pivot as the anti-cycling fallback.
//!
//! A complementary basis is a set F of indices with `z` basic:
//!
//! ```text
//! M_FF z_F = -q_F,   z_G = 0,   w_F = 0,   w_G = M_GF z_F + q_G,   G = not F.
//! ```
//!
//! Each iteration solves that system with one dense factorisation (Cholesky
//! when M is symmetric, else LU with partial pivoting; faer's BLAS-3 ones
//! with the `faer` feature, [`crate::factor`])
//! and then exchanges every infeasible index at once: `i in F` with
//! `z_i < 0` leaves F, `i in G` with `w_i < 0` enters. Block exchanges can
//! cycle, so (Judice-Pires) when the number of infeasible indices has not
//! dropped below its best for `patience` iterations, only the largest
//! infeasible index is exchanged (Murty's rule, finite for P-matrices,
//! Cottle, Pang and Stone Sec. 4.2). The final basis is certified by the
//! shared residual; a run that reaches its iteration limit, meets a
//! singular `M_FF` or ends short of the bar says so (`MaxPivots`,
//! `NumericalFailure`, `Inaccurate`), and [`crate::solve_lcp_with`] then
//! tries Lemke.

use std::time::Instant;

use crate::basis::{polish, solve_on_basis};
use crate::classify::is_symmetric;
use crate::dense::{amax, Dense};
use crate::factor::solve_refined;
use crate::residual::validate_tolerance;
use crate::{Lcp, LcpError, LcpSolution, LcpSolver, LcpStatus, SOLVED_TOLERANCE};

/// Values of z or w above `-FEASIBILITY_ROUNDOFF` times their scale count
/// as nonnegative (round-off of a degenerate zero).
const FEASIBILITY_ROUNDOFF: f64 = 64.0 * f64::EPSILON;
/// Block exchanges allowed without a new best count of infeasibilities
/// before Murty's single pivots take over (Judice and Pires' p = 10).
const DEFAULT_PATIENCE: usize = 10;
/// The default iteration limit: block pivoting needs few iterations when
/// it works (under 20 on our random families up to n = 2000); a stall
/// is better handed to Lemke than paid for in factorisations.
const DEFAULT_MAX_ITERATIONS: usize = 100;

/// Settings of [`BlockPivoting`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BlockPivotingSettings {
    /// The iteration limit (one factorisation each). Default: `None`,
    /// meaning 100.
    pub max_pivots: Option<usize>,
    /// The bar for `Solved`: `r <= tolerance`, in (0, 1). Default: `None`,
    /// meaning [`crate::SOLVED_TOLERANCE`] (1e-12).
    pub tolerance: Option<f64>,
    /// A starting active set: `warm_start[i]` true when `z_i` is expected
    /// to be positive (basic) in the solution, for instance the previous
    /// solve's answer on a nearby problem. The iteration starts from it
    /// instead of the empty set; a wrong guess costs iterations, never the
    /// answer (the final basis is certified the same way). Must have n
    /// entries. Default: `None` (the empty set, `z = 0`).
    pub warm_start: Option<Vec<bool>>,
    /// Stop with `MaxPivots` when the block exchanges stall, instead of
    /// going on with Murty's single pivots (finite only for P-matrices,
    /// one factorisation each). [`crate::solve_lcp_with`] sets it when it
    /// tries block pivoting on a matrix not proven P, so that a stall is
    /// handed to Lemke early. Default: false.
    pub stop_at_stall: bool,
}

impl BlockPivotingSettings {
    /// Checks the settings against a problem of dimension `n` (the length
    /// of `warm_start`).
    pub fn validate_for(&self, n: usize) -> Result<(), LcpError> {
        validate_warm_start(self.warm_start.as_deref(), n)?;
        self.validate()
    }

    /// Checks the settings that do not depend on the problem.
    pub fn validate(&self) -> Result<(), LcpError> {
        if let Some(t) = self.tolerance {
            validate_tolerance("tolerance", t)?;
        }
        if self.max_pivots == Some(0) {
            return Err(LcpError::InvalidSetting {
                field: "max_pivots",
                reason: "must be > 0".into(),
            });
        }
        Ok(())
    }
}

/// Block principal pivoting with dense factorisations (faer), for
/// P-matrices; `pivots` in its solution counts factorisations.
///
/// ```
/// use lcpsolve::{BlockPivoting, Lcp, LcpSolver, LcpStatus};
/// let p = Lcp::from_rows(2, &[2.0, 1.0, 1.0, 2.0], &[-5.0, -6.0]).unwrap();
/// let sol = BlockPivoting::default().solve(&p).unwrap();
/// assert_eq!(sol.status, LcpStatus::Solved);
/// assert!((sol.z[0] - 4.0 / 3.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Default)]
pub struct BlockPivoting {
    /// The settings.
    pub settings: BlockPivotingSettings,
}

impl BlockPivoting {
    /// Block pivoting with the given settings.
    pub fn new(settings: BlockPivotingSettings) -> Self {
        Self { settings }
    }
}

impl LcpSolver for BlockPivoting {
    fn name(&self) -> &str {
        "bpp"
    }

    fn solve_warm(&self, lcp: &Lcp, warm_start: Option<&[bool]>) -> Result<LcpSolution, LcpError> {
        match warm_start {
            None => self.solve(lcp),
            Some(w) => BlockPivoting::new(BlockPivotingSettings {
                warm_start: Some(w.to_vec()),
                ..self.settings.clone()
            })
            .solve(lcp),
        }
    }

    fn solve(&self, lcp: &Lcp) -> Result<LcpSolution, LcpError> {
        let started = Instant::now();
        self.settings.validate_for(lcp.dim())?;
        let tolerance = self.settings.tolerance.unwrap_or(SOLVED_TOLERANCE);
        let max_iterations = self.settings.max_pivots.unwrap_or(DEFAULT_MAX_ITERATIONS);
        let (status, z, active, iterations) = block_pivoting(
            lcp,
            max_iterations,
            self.settings.warm_start.as_deref(),
            self.settings.stop_at_stall,
        );
        let sol = LcpSolution::assemble(self.name(), lcp, status, z, iterations, started)
            .judged(tolerance);
        if status != LcpStatus::Solved || sol.status.is_solved() {
            return Ok(sol);
        }
        // Short of the bar: one more solve on the basis with nalgebra's LU
        // and refinement (or least squares when singular).
        let z = polish(lcp, sol.z, &active);
        Ok(
            LcpSolution::assemble(self.name(), lcp, status, z, iterations, started)
                .judged(tolerance),
        )
    }
}

/// Solves `M_FF z_F = -q_F` with one step of iterative refinement; `None`
/// when the answer is not finite (singular `M_FF`).
fn solve_on(m: &Dense, q: &[f64], f: &[usize], symmetric: bool) -> Option<Vec<f64>> {
    let k = f.len();
    if k == 0 {
        return Some(Vec::new());
    }
    let b: Vec<f64> = f.iter().map(|&i| -q[i]).collect();
    let out = solve_refined(k, |r, c| m[(f[r], f[c])], &b, symmetric)?;
    out.iter().all(|v| v.is_finite()).then_some(out)
}

/// The block pivoting iteration: `(claimed status, z, F, iterations)`.
fn block_pivoting(
    lcp: &Lcp,
    max_iterations: usize,
    warm_start: Option<&[bool]>,
    stop_at_stall: bool,
) -> (LcpStatus, Vec<f64>, Vec<usize>, usize) {
    let n = lcp.dim();
    let m = lcp.dense();
    let q = lcp.q();
    let symmetric = is_symmetric(m);
    let mut in_f = warm_start.map_or_else(|| vec![false; n], <[bool]>::to_vec);
    let mut best_count = usize::MAX;
    let mut patience = DEFAULT_PATIENCE;
    let mut z = vec![0.0; n];
    for iteration in 1..=max_iterations {
        let f: Vec<usize> = (0..n).filter(|&i| in_f[i]).collect();
        // A singular M_FF (PSD M, a face of a solution set): the
        // minimum-norm least-squares solution on that basis instead.
        let Some(z_f) = solve_on(m, q, &f, symmetric)
            .or_else(|| solve_on_basis(lcp, &f).map(|full| f.iter().map(|&i| full[i]).collect()))
        else {
            return (LcpStatus::NumericalFailure, z, f, iteration);
        };
        z.fill(0.0);
        for (r, &i) in f.iter().enumerate() {
            z[i] = z_f[r];
        }
        // w = q + M_{:,F} z_F (only the G rows matter) and, in the same
        // pass over M_{:,F}, the row-relative round-off of w_i: the size of
        // the terms summed into it, |q_i| + sum_j |M_ij| |z_j|. A normwise
        // allowance would accept a w_i < 0 in a row that is tiny beside
        // the others (badly scaled rows), and so a wrong basis.
        let mut w = q.to_vec();
        let mut w_size: Vec<f64> = q.iter().map(|v| v.abs()).collect();
        for (r, &j) in f.iter().enumerate() {
            let (a, a_abs) = (z_f[r], z_f[r].abs());
            for ((wi, si), &mij) in w.iter_mut().zip(w_size.iter_mut()).zip(m.col(j)) {
                *wi += a * mij;
                *si += a_abs * mij.abs();
            }
        }
        let z_tol = FEASIBILITY_ROUNDOFF * amax(&z);
        let infeasible: Vec<usize> = (0..n)
            .filter(|&i| {
                if in_f[i] {
                    z[i] < -z_tol
                } else {
                    w[i] < -FEASIBILITY_ROUNDOFF * w_size[i]
                }
            })
            .collect();
        if infeasible.is_empty() {
            for v in z.iter_mut() {
                *v = v.max(0.0);
            }
            return (LcpStatus::Solved, z, f, iteration);
        }
        let count = infeasible.len();
        if count < best_count {
            best_count = count;
            patience = DEFAULT_PATIENCE;
            for &i in &infeasible {
                in_f[i] = !in_f[i];
            }
        } else if patience > 0 {
            patience -= 1;
            for &i in &infeasible {
                in_f[i] = !in_f[i];
            }
        } else if stop_at_stall {
            let f = (0..n).filter(|&i| in_f[i]).collect();
            return (LcpStatus::MaxPivots, z, f, iteration);
        } else {
            // Murty's rule: exchange the largest infeasible index only.
            let i = *infeasible.last().expect("not empty");
            in_f[i] = !in_f[i];
        }
    }
    let f = (0..n).filter(|&i| in_f[i]).collect();
    (LcpStatus::MaxPivots, z, f, max_iterations)
}

/// A warm start, when given, must have one entry per index.
pub(crate) fn validate_warm_start(warm_start: Option<&[bool]>, n: usize) -> Result<(), LcpError> {
    match warm_start {
        Some(w) if w.len() != n => Err(LcpError::InvalidSetting {
            field: "warm_start",
            reason: format!("has {} entries, the problem has n = {n}", w.len()),
        }),
        _ => Ok(()),
    }
}
