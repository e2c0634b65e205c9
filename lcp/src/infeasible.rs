//! Problems that `solve_lcp` can call infeasible without solving them: a
//! row that no `z >= 0` can make feasible, found in one O(n^2) pass, and
//! the strongest status its attempts proved.

use std::time::Instant;

use crate::{Attempt, Lcp, LcpReport, LcpSolution, LcpStatus};

/// The name under which [`crate::solve_lcp_with`] reports a problem that its
/// O(n^2) screen found infeasible.
pub const INFEASIBLE_SCREEN: &str = "screen";

/// The first row `i` that no `z >= 0` can make feasible: `q_i < 0` and no
/// positive entry in row `i` of M, so that `w_i = q_i + sum_j M_ij z_j <=
/// q_i < 0` for every `z >= 0` (the largest `(M z)_i` over `z >= 0` is 0
/// exactly when the row has no positive entry, else it is unbounded).
/// O(n^2), one pass over M.
pub fn infeasible_row(lcp: &Lcp) -> Option<usize> {
    infeasible_row_of(lcp, &crate::scan::ColumnScan::of(lcp.dense()).raisable)
}

/// [`infeasible_row`] given which rows have a positive entry.
fn infeasible_row_of(lcp: &Lcp, raisable: &[bool]) -> Option<usize> {
    (0..lcp.dim()).find(|&i| lcp.q()[i] < 0.0 && !raisable[i])
}

/// The report of a problem [`infeasible_row`] proves infeasible: status
/// `infeasible`, `z = 0`, one attempt named [`INFEASIBLE_SCREEN`].
/// `raisable[i]`: whether row i of M has a positive entry.
pub(crate) fn trivially_infeasible(
    lcp: &Lcp,
    raisable: &[bool],
    started: Instant,
) -> Option<LcpReport> {
    infeasible_row_of(lcp, raisable)?;
    let mut solution = LcpSolution::assemble(
        INFEASIBLE_SCREEN,
        lcp,
        LcpStatus::Infeasible,
        vec![0.0; lcp.dim()],
        0,
        started,
    );
    solution.seconds = started.elapsed().as_secs_f64();
    Some(LcpReport {
        attempts: vec![Attempt {
            solver: solution.solver.clone(),
            status: solution.status,
            residual: solution.residual.natural,
            residual_equilibrated: None,
            pivots: 0,
            seconds: solution.seconds,
            method_seconds: solution.seconds,
        }],
        solution,
        class: None,
        cross_check: None,
        equilibrated: false,
        residual_equilibrated: None,
    })
}

/// The status to report when the best answer has status `best`: when none
/// solved the problem, an attempt that proved it infeasible (the QP's
/// certificate) says more than the best residual's `inaccurate` or
/// `max_pivots`.
pub(crate) fn strongest_status(best: LcpStatus, attempts: &[Attempt]) -> LcpStatus {
    if !best.is_solved() && attempts.iter().any(|a| a.status == LcpStatus::Infeasible) {
        LcpStatus::Infeasible
    } else {
        best
    }
}
