//! The LCP as a convex quadratic program, solved by Clarabel.
//!
//! For positive semidefinite M:
//!
//! - symmetric M: `min 1/2 z^T M z + q^T z` s.t. `z >= 0`. Its KKT
//!   conditions are the LCP, with `w` the multiplier of `z >= 0`.
//! - nonsymmetric M: `min z^T (M z + q) = 1/2 z^T (M + M^T) z + q^T z`
//!   s.t. `z >= 0`, `M z + q >= 0`. The objective is >= 0 on the feasible
//!   set, and an optimal value of 0 certifies a solution.
//!
//! An interior-point answer is accurate to about 1e-8; the active set it
//! reveals (`z_i > w_i`) is then solved exactly on the original data and
//! corrected by a few block principal pivots ("polishing"), which reaches
//! the shared residual bar whenever the active set is right or nearly so.

use std::time::Instant;

use crate::basis::polish_active_set;
use crate::dense::Dense;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

/// Block principal pivots allowed when polishing the interior-point answer.
const POLISH_ROUNDS: usize = 8;
use crate::classify::MatrixClass;
use crate::{Lcp, LcpError, LcpSolution, LcpSolver, LcpStatus};

/// Settings of [`QpSolver`].
#[derive(Debug, Clone, PartialEq)]
pub struct QpSettings {
    /// Clarabel's gap and feasibility tolerances. Default: 1e-10.
    pub tolerance: f64,
    /// Clarabel's iteration limit. Default: 200.
    pub max_iterations: u32,
    /// Polish the interior-point answer on its active set. Default: true.
    pub polish: bool,
}

impl Default for QpSettings {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_iterations: 200,
            polish: true,
        }
    }
}

impl QpSettings {
    /// Checks the settings.
    pub fn validate(&self) -> Result<(), LcpError> {
        if !(self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(LcpError::InvalidSetting {
                field: "tolerance",
                reason: format!("{} is not in (0, 1)", self.tolerance),
            });
        }
        if self.max_iterations == 0 {
            return Err(LcpError::InvalidSetting {
                field: "max_iterations",
                reason: "must be > 0".into(),
            });
        }
        Ok(())
    }
}

/// The QP cross-check (Clarabel interior point), for positive semidefinite M.
///
/// The interior-point answer's active set is solved exactly on the
/// original data ("polishing"), so a `Solved` answer meets the same bar as
/// the pivoting methods'.
///
/// ```
/// use lcpsolve::{Lcp, LcpSolver, LcpStatus, QpSolver};
/// let p = Lcp::from_rows(2, &[2.0, 1.0, 1.0, 2.0], &[-5.0, -6.0]).unwrap();
/// let sol = QpSolver::default().solve(&p).unwrap();
/// assert_eq!(sol.status, LcpStatus::Solved);
/// assert!((sol.z[0] - 4.0 / 3.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Default)]
pub struct QpSolver {
    /// The settings.
    pub settings: QpSettings,
}

impl QpSolver {
    /// The QP solver with the given settings.
    pub fn new(settings: QpSettings) -> Self {
        Self { settings }
    }
}

/// The upper triangle of a dense symmetric matrix, as Clarabel reads it.
fn upper_triangle_csc(p: &Dense) -> CscMatrix<f64> {
    let n = p.nrows();
    let mut colptr = Vec::with_capacity(n + 1);
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    colptr.push(0);
    for j in 0..n {
        for i in 0..=j {
            let v = p[(i, j)];
            if v != 0.0 {
                rowval.push(i);
                nzval.push(v);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(n, n, colptr, rowval, nzval)
}

/// A dense matrix in compressed-column form (all nonzeros).
fn dense_csc(a: &Dense) -> CscMatrix<f64> {
    let (m, n) = (a.nrows(), a.ncols());
    let mut colptr = Vec::with_capacity(n + 1);
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    colptr.push(0);
    for j in 0..n {
        for i in 0..m {
            let v = a[(i, j)];
            if v != 0.0 {
                rowval.push(i);
                nzval.push(v);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(m, n, colptr, rowval, nzval)
}

impl LcpSolver for QpSolver {
    fn name(&self) -> &str {
        "qp"
    }

    fn solve(&self, lcp: &Lcp) -> Result<LcpSolution, LcpError> {
        let started = Instant::now();
        self.settings.validate()?;
        let n = lcp.dim();
        let class = MatrixClass::of(lcp);
        let done = |status, z, iters| {
            Ok(LcpSolution::assemble(
                self.name(),
                lcp,
                status,
                z,
                iters,
                started,
            ))
        };
        // q >= 0: z = 0 solves it (and M may be zero, which the scaling
        // below cannot normalise).
        if lcp.q().iter().all(|&v| v >= 0.0) {
            return done(LcpStatus::Solved, vec![0.0; n], 0);
        }
        if !class.positive_semidefinite {
            return done(LcpStatus::OutsideClass, vec![0.0; n], 0);
        }
        // Interior-point tolerances are absolute: hand Clarabel the problem
        // normalised to max |M| = 1 and max |q| = 1 (z = z' ||q|| / ||M||
        // maps the answers), so the data's units do not matter.
        let m_scale = match lcp.dense().amax() {
            // M = 0 with some q_i < 0: infeasible, but let Clarabel say so.
            a if a > 0.0 => a,
            _ => 1.0,
        };
        let q_scale = lcp.q_amax();
        let q_scale = if q_scale > 0.0 { q_scale } else { 1.0 };
        let z_scale = q_scale / m_scale;
        let m_owned = Dense::from_fn(n, n, |i, j| lcp.m_entry(i, j) / m_scale);
        let m = &m_owned;
        let q: Vec<f64> = lcp.q().iter().map(|v| v / q_scale).collect();
        let (p, a, b, cones) = if class.symmetric {
            let sym = Dense::from_fn(n, n, |i, j| (m[(i, j)] + m[(j, i)]) * 0.5);
            let a = Dense::from_fn(n, n, |i, j| if i == j { -1.0 } else { 0.0 });
            (
                upper_triangle_csc(&sym),
                dense_csc(&a),
                vec![0.0; n],
                vec![SupportedConeT::NonnegativeConeT(n)],
            )
        } else {
            let sym = Dense::from_fn(n, n, |i, j| m[(i, j)] + m[(j, i)]);
            let a = Dense::from_fn(2 * n, n, |i, j| {
                if i < n {
                    if i == j {
                        -1.0
                    } else {
                        0.0
                    }
                } else {
                    -m[(i - n, j)]
                }
            });
            let mut b = vec![0.0; n];
            b.extend_from_slice(&q);
            (
                upper_triangle_csc(&sym),
                dense_csc(&a),
                b,
                vec![SupportedConeT::NonnegativeConeT(2 * n)],
            )
        };
        let tol = self.settings.tolerance;
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(self.settings.max_iterations)
            .tol_gap_abs(tol)
            .tol_gap_rel(tol)
            .tol_feas(tol)
            .build()
            .map_err(|e| LcpError::InvalidSetting {
                field: "qp",
                reason: e.to_string(),
            })?;
        let mut solver = match DefaultSolver::new(&p, &q, &a, &b, &cones, settings) {
            Ok(s) => s,
            Err(_) => return done(LcpStatus::NumericalFailure, vec![0.0; n], 0),
        };
        solver.solve();
        let sol = &solver.solution;
        let iters = sol.iterations as usize;
        let z: Vec<f64> = sol.x.iter().map(|v| v * z_scale).collect();
        let status = match sol.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => LcpStatus::Solved,
            // z >= 0, M z + q >= 0 has no point; an LCP with a P-matrix
            // always has a solution, so there it can only be round-off.
            SolverStatus::PrimalInfeasible if !class.p_matrix => LcpStatus::Infeasible,
            // Unbounded QP: for symmetric PSD M the LCP is infeasible; the
            // nonsymmetric objective is bounded below, so that is round-off.
            SolverStatus::DualInfeasible if class.symmetric && !class.p_matrix => {
                LcpStatus::Infeasible
            }
            SolverStatus::PrimalInfeasible | SolverStatus::DualInfeasible => {
                LcpStatus::NumericalFailure
            }
            // Reduced-accuracy certificates are not proofs.
            SolverStatus::AlmostPrimalInfeasible | SolverStatus::AlmostDualInfeasible => {
                LcpStatus::NumericalFailure
            }
            SolverStatus::MaxIterations | SolverStatus::MaxTime => LcpStatus::MaxPivots,
            SolverStatus::NumericalError | SolverStatus::InsufficientProgress => {
                LcpStatus::NumericalFailure
            }
            SolverStatus::Unsolved | SolverStatus::CallbackTerminated => {
                LcpStatus::NumericalFailure
            }
        };
        if status != LcpStatus::Solved {
            let z = if z.iter().all(|v| v.is_finite()) {
                z
            } else {
                vec![0.0; n]
            };
            return done(status, z, iters);
        }
        let z = if self.settings.polish {
            polish_active_set(lcp, z, POLISH_ROUNDS)
        } else {
            z
        };
        done(LcpStatus::Solved, z, iters)
    }
}
