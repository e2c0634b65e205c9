//! The solver trait, the outcome of a solve, and its status.

use std::fmt;
use std::time::Instant;

use serde::Serialize;

use crate::{Lcp, LcpError, Residual};

/// What an algorithm achieved. Only [`LcpStatus::Solved`] means the answer
/// meets the bar `r <= tolerance` (1e-12 by default, see
/// [`crate::Residual`]); every other status comes with the best candidate
/// `z` found, which the caller should not use as a solution.
///
/// ```
/// use lcpsolve::{solve_lcp, LcpStatus};
/// // M = [0], q = [-1]: no z >= 0 has w = 0 z - 1 >= 0.
/// let report = solve_lcp(1, &[0.0], &[-1.0]).unwrap();
/// match report.solution.status {
///     LcpStatus::Solved => println!("z = {:?}", report.solution.z),
///     LcpStatus::Infeasible | LcpStatus::RayTermination => {
///         println!("no solution found: {}", report.solution.status)
///     }
///     other => println!("try another method or settings: {other}"),
/// }
/// assert!(!report.solution.status.is_solved());
/// assert_eq!(LcpStatus::MaxPivots.as_str(), "max_pivots");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LcpStatus {
    /// `z` solves the problem: `r <= tolerance`. Use `z` (and `w`).
    Solved,
    /// The method found no solution: Lemke's path ended on a secondary ray
    /// (for copositive-plus M, in exact arithmetic, a proof that there is
    /// none), Dantzig's driving variable was unblocked on a PSD matrix (no
    /// proof), or enumeration found no solution on a nonsingular basis.
    /// Never reported on a proven P-matrix: there it is a
    /// [`LcpStatus::NumericalFailure`]. What to do: for copositive-plus M
    /// (e.g. PSD) from Lemke, treat the problem as having no solution;
    /// otherwise try another method (`auto` already tries them in turn).
    RayTermination,
    /// The problem was proven infeasible (no z >= 0 with M z + q >= 0).
    /// What to do: fix the model (q, M); no method will solve it.
    Infeasible,
    /// The pivot (or iteration) limit was reached. What to do: raise
    /// `SolveOptions::max_pivots` (or the method's own limit), or use
    /// `auto`, which moves on to the next method.
    MaxPivots,
    /// The algorithm met a situation that its matrix class excludes (for
    /// Dantzig: a matrix that is neither P nor positive semidefinite).
    /// What to do: use a method proven for the matrix (Lemke, or `auto`).
    OutsideClass,
    /// The algorithm ended, but its answer misses the residual bar. What to
    /// do: look at `residual`; loosen `tolerance` if that accuracy is
    /// enough for you (the bar is reachable when `eps ||M|| ||z|| / ||q||`
    /// is well below it), or rescale the problem.
    Inaccurate,
    /// A pivot or factorisation broke down in floating point. What to do:
    /// the data are near singular or badly scaled; keep equilibration on,
    /// try another method, or regularise M.
    NumericalFailure,
}

impl LcpStatus {
    /// Whether the status is [`LcpStatus::Solved`].
    pub fn is_solved(self) -> bool {
        self == LcpStatus::Solved
    }

    /// The snake_case name used in JSON and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            LcpStatus::Solved => "solved",
            LcpStatus::RayTermination => "ray_termination",
            LcpStatus::Infeasible => "infeasible",
            LcpStatus::MaxPivots => "max_pivots",
            LcpStatus::OutsideClass => "outside_class",
            LcpStatus::Inaccurate => "inaccurate",
            LcpStatus::NumericalFailure => "numerical_failure",
        }
    }
}

impl fmt::Display for LcpStatus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The outcome of one solve: the answer, its status and diagnostics.
#[derive(Debug, Clone, Serialize)]
pub struct LcpSolution {
    /// The name of the solver that produced `z`.
    pub solver: String,
    /// What the solver achieved.
    pub status: LcpStatus,
    /// The candidate answer (the last iterate when not solved).
    pub z: Vec<f64>,
    /// `w = M z + q`, recomputed from the original data in about twice the
    /// working precision and then rounded.
    pub w: Vec<f64>,
    /// Pivots (Lemke, Dantzig) or interior-point iterations (QP).
    pub pivots: usize,
    /// The shared residual of `z`.
    pub residual: Residual,
    /// Wall-clock seconds spent in the solve.
    pub seconds: f64,
}

impl LcpSolution {
    /// Packs `z` with its recomputed `w` ([`Lcp::w_accurate`]) and residual.
    /// A status the algorithm claims as `Solved` is downgraded to
    /// `Inaccurate` when the residual misses the bar: no solver can report a
    /// wrong answer as solved. Public for implementors of [`LcpSolver`];
    /// `started` is when the solve began (for [`LcpSolution::seconds`]).
    pub fn assemble(
        solver: &str,
        lcp: &Lcp,
        claimed: LcpStatus,
        z: Vec<f64>,
        pivots: usize,
        started: Instant,
    ) -> Self {
        // w in about double precision: a large z must not pass the bar by
        // the luck of rounding.
        let w = lcp.w_accurate(&z);
        let residual = Residual::of_pair(lcp, &z, &w);
        let status = match claimed {
            LcpStatus::Solved if !residual.is_solved() => LcpStatus::Inaccurate,
            other => other,
        };
        Self {
            solver: solver.to_string(),
            status,
            z,
            w,
            pivots,
            residual,
            seconds: started.elapsed().as_secs_f64(),
        }
    }
}

impl LcpSolution {
    /// The solution judged by the bar `r <= tolerance` instead of
    /// [`crate::SOLVED_TOLERANCE`]: an answer the algorithm finished with
    /// (`Solved` or `Inaccurate`) is `Solved` exactly when its residual
    /// meets `tolerance`; every other status is kept.
    pub fn judged(mut self, tolerance: f64) -> Self {
        if matches!(self.status, LcpStatus::Solved | LcpStatus::Inaccurate) {
            self.status = if self.residual.is_solved_to(tolerance) {
                LcpStatus::Solved
            } else {
                LcpStatus::Inaccurate
            };
        }
        self
    }

    /// Whether `self` is a better answer than `other`: solved beats not
    /// solved, then the smaller residual wins; a NaN residual always loses.
    pub(crate) fn is_better_than(&self, other: &LcpSolution) -> bool {
        match (self.status.is_solved(), other.status.is_solved()) {
            (true, false) => true,
            (false, true) => false,
            _ => match (
                self.residual.natural.is_nan(),
                other.residual.natural.is_nan(),
            ) {
                (false, true) => true,
                (true, _) => false,
                (false, false) => self.residual.natural < other.residual.natural,
            },
        }
    }
}

/// A method for LCP(q, M), chosen at run time (`Box<dyn LcpSolver>`).
pub trait LcpSolver {
    /// A short name: `"lemke"`, `"dantzig"`, `"qp"`.
    fn name(&self) -> &str;

    /// Solves `lcp`. `Err` only for bad settings; an algorithm that fails
    /// returns `Ok` with a status other than `Solved`.
    fn solve(&self, lcp: &Lcp) -> Result<LcpSolution, LcpError>;

    /// Solves `lcp` starting from an active set (`warm_start[i]` true when
    /// `z_i` is expected to be positive, n entries), for a method that can
    /// use one: block pivoting ([`crate::BlockPivoting`], and
    /// [`crate::AutoSolver`] for `auto` and `bpp`). The default, used by
    /// Lemke, Dantzig, the QP, PGS and enumeration, ignores the warm start
    /// and calls [`LcpSolver::solve`]. A warm start changes the work, not
    /// the certification: a wrong guess still gives a certified answer.
    fn solve_warm(&self, lcp: &Lcp, warm_start: Option<&[bool]>) -> Result<LcpSolution, LcpError> {
        let _ = warm_start;
        self.solve(lcp)
    }
}
