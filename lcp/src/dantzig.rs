//! Cottle-Dantzig principal pivoting.
//!
//! Starts from `z = 0`, `w = q`. While some basic variable is negative, it
//! takes the most negative one as the *distinguished* variable and drives
//! its complement up. Basic variables that are nonnegative stay so (they
//! block by the ratio test); when another basic variable blocks, it leaves
//! and its complement becomes the new driving variable; when the
//! distinguished variable reaches zero it leaves and the major cycle ends
//! with one negative variable fewer.
//!
//! Guarantees (Cottle, Pang and Stone, Sec. 4.5): for a P-matrix every
//! major cycle ends and the method finds the unique solution; for positive
//! semidefinite M it is finite, and ends at a solution or with an unblocked
//! driving variable, reported as [`LcpStatus::RayTermination`] (not as a
//! proof of infeasibility: with other negative basic variables present the
//! stall does not prove it, and Siconos' `lcp_inf_sol_perturbed` is a
//! solvable PSD problem on which it stalls). On a matrix with a negative
//! diagonal entry, or an unblocked ray on a matrix that is not PSD, it
//! reports [`LcpStatus::OutsideClass`] rather than guessing.

use std::time::Instant;

use crate::basis::polish;
use crate::classify::is_positive_semidefinite;
use crate::residual::validate_tolerance;
use crate::tableau::{
    pivot_limits, solve_in_two_passes, validate_pivot_limits, PivotRule, Tableau, Var,
};
use crate::{Lcp, LcpError, LcpSolution, LcpSolver, LcpStatus, SOLVED_TOLERANCE};

/// Basic values above `-FEASIBILITY_TOLERANCE * ||values||_inf` count as
/// nonnegative.
const FEASIBILITY_TOLERANCE: f64 = 1e-12;

/// Settings of [`Dantzig`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DantzigSettings {
    /// The pivot limit. Default: `None`, meaning `50 n + 1000`.
    pub max_pivots: Option<usize>,
    /// Recompute `B^-1` from scratch every this many pivots. Default:
    /// `None`, meaning `max(n, 100)`.
    pub refactor_every: Option<usize>,
    /// The bar for `Solved`: `r <= tolerance`, in (0, 1). Default: `None`,
    /// meaning [`crate::SOLVED_TOLERANCE`] (1e-12).
    pub tolerance: Option<f64>,
}

impl DantzigSettings {
    /// Checks the settings.
    pub fn validate(&self) -> Result<(), LcpError> {
        if let Some(t) = self.tolerance {
            validate_tolerance("tolerance", t)?;
        }
        validate_pivot_limits(self.max_pivots, self.refactor_every)
    }
}

/// The Cottle-Dantzig principal pivoting method.
///
/// Proven for P-matrices; on positive semidefinite M it may stall
/// (`RayTermination`, no proof of infeasibility); `OutsideClass` when M is
/// in neither class.
///
/// ```
/// use lcpsolve::{Dantzig, Lcp, LcpSolver, LcpStatus};
/// let p = Lcp::from_rows(2, &[2.0, 1.0, 1.0, 2.0], &[-5.0, -6.0]).unwrap();
/// let sol = Dantzig::default().solve(&p).unwrap();
/// assert_eq!(sol.status, LcpStatus::Solved);
/// assert!(sol.residual.natural <= lcpsolve::SOLVED_TOLERANCE);
///
/// // A negative diagonal entry: neither P nor PSD.
/// let outside = Lcp::from_rows(1, &[-1.0], &[-1.0]).unwrap();
/// let status = Dantzig::default().solve(&outside).unwrap().status;
/// assert_eq!(status, LcpStatus::OutsideClass);
/// ```
#[derive(Debug, Clone, Default)]
pub struct Dantzig {
    /// The settings.
    pub settings: DantzigSettings,
}

impl Dantzig {
    /// Dantzig with the given settings.
    pub fn new(settings: DantzigSettings) -> Self {
        Self { settings }
    }
}

impl LcpSolver for Dantzig {
    fn name(&self) -> &str {
        "dantzig"
    }

    fn solve(&self, lcp: &Lcp) -> Result<LcpSolution, LcpError> {
        let started = Instant::now();
        self.settings.validate()?;
        let n = lcp.dim();
        let (max_pivots, refactor_every) =
            pivot_limits(self.settings.max_pivots, self.settings.refactor_every, n);
        let assemble =
            |status, z, pivots| LcpSolution::assemble(self.name(), lcp, status, z, pivots, started);
        // Both classes need a nonnegative diagonal.
        if (0..n).any(|i| lcp.m_entry(i, i) < 0.0) {
            return Ok(assemble(LcpStatus::OutsideClass, vec![0.0; n], 0));
        }
        let tolerance = self.settings.tolerance.unwrap_or(SOLVED_TOLERANCE);
        let run = |budget, refactor, rule| principal_pivoting(lcp, budget, refactor, rule);
        Ok(
            solve_in_two_passes(self.name(), lcp, started, max_pivots, refactor_every, &run)
                .judged(tolerance),
        )
    }
}

/// One run of the Cottle-Dantzig method.
fn principal_pivoting(
    lcp: &Lcp,
    max_pivots: usize,
    refactor_every: usize,
    rule: PivotRule,
) -> (LcpStatus, Vec<f64>, usize) {
    let n = lcp.dim();
    let done = |status, z, pivots| (status, z, pivots);
    {
        let mut t = Tableau::new(lcp, None);
        let mut pivots = 0;
        loop {
            let scale = crate::dense::amax(t.values());
            let feasible = -FEASIBILITY_TOLERANCE * scale;
            // The most negative basic variable is the distinguished one.
            let (d_row, d_val) =
                t.values()
                    .iter()
                    .copied()
                    .enumerate()
                    .fold(
                        (0, f64::INFINITY),
                        |acc, (i, v)| if v < acc.1 { (i, v) } else { acc },
                    );
            if d_val >= feasible {
                let z = polish(lcp, t.z(), &t.z_basic());
                return done(LcpStatus::Solved, z, pivots);
            }
            let distinguished = t.basic()[d_row];
            let mut entering = distinguished.complement();
            // Minor cycles: drive `entering` until the distinguished leaves.
            loop {
                if pivots >= max_pivots {
                    return done(LcpStatus::MaxPivots, t.z(), pivots);
                }
                if pivots > 0 && pivots % refactor_every == 0 && !t.refactor() {
                    return done(LcpStatus::NumericalFailure, t.z(), pivots);
                }
                let col = t.column(entering);
                let tol = t.pivot_thresholds(entering, &col, rule);
                let d_row = t
                    .row_of(distinguished)
                    .expect("the distinguished variable is basic");
                let values = t.values();
                // Nonnegative basic variables block when they would decrease.
                let rows: Vec<usize> = (0..n)
                    .filter(|&i| i != d_row && values[i] >= feasible && col[i] > tol[i])
                    .collect();
                let blocking = t.lexicographic_min_ratio(&col, &rows, None);
                // The distinguished variable rises to zero when col < 0.
                let d_ratio = if col[d_row] < -tol[d_row] {
                    Some(values[d_row] / col[d_row])
                } else {
                    None
                };
                let row = match (blocking, d_ratio) {
                    (None, None) => {
                        // Unblocked. For a P-matrix this cannot happen, so M
                        // is outside the class unless it is PSD; for PSD M
                        // the most-negative rule can stall on a solvable
                        // problem (Siconos' lcp_inf_sol_perturbed), so no
                        // infeasibility is claimed.
                        let status = if is_positive_semidefinite(lcp.dense()) {
                            LcpStatus::RayTermination
                        } else {
                            LcpStatus::OutsideClass
                        };
                        return done(status, t.z(), pivots);
                    }
                    (None, Some(_)) => d_row,
                    (Some(b), None) => b,
                    (Some(b), Some(dr)) => {
                        let rb = (values[b] / col[b]).max(0.0);
                        // The distinguished variable wins ties: the major
                        // cycle ends as early as it can.
                        if dr <= rb * (1.0 + crate::tableau::RATIO_TIE_TOLERANCE) {
                            d_row
                        } else {
                            b
                        }
                    }
                };
                let leaving = t.basic()[row];
                t.pivot(row, entering, &col);
                pivots += 1;
                if leaving == distinguished {
                    break;
                }
                entering = leaving.complement();
                if entering == Var::Artificial {
                    unreachable!("Dantzig has no artificial variable");
                }
            }
        }
    }
}
