//! Which solver each body's `K u = f` takes (`analysis.linear_solver`):
//! the sparse Cholesky factorisation, or conjugate gradients preconditioned
//! by the linear-triangle stiffness (`mechanics::iterative`).
//!
//! Conjugate gradients need no factor of the wide LC-RPIM stencil (its fill
//! grows as `n^1.2` per node and dominates time and memory from 10^4 nodes
//! on, docs/elastic-bench.md), but only one right-hand side at a time: the
//! contact condensation needs the factor, and the load steps reuse it. So
//! they serve the scenes without contact and without steps.

use crate::error::Error;
use crate::scene::{LinearSolverChoice, Problem};
use serde::Serialize;

/// From this many nodes `auto` takes conjugate gradients where a body
/// qualifies: measured on the elastic square at the default sub-cell
/// weight (docs/elastic-bench.md#conjugate-gradients), the two cost the
/// same at 10^3 nodes, conjugate gradients take 0.63 of the Cholesky's
/// time at 10^4 nodes, 0.47 at 3 * 10^4 and 0.33 at 10^5 (and 0.4, 0.33,
/// 0.28 of its memory).
pub const ITERATIVE_MIN_NODES: u64 = 10_000;

/// How a body is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LinearMethod {
    /// Sparse Cholesky.
    Direct,
    /// Preconditioned conjugate gradients.
    Iterative,
}

/// Why conjugate gradients cannot solve `problem`'s bodies (none: they
/// can).
pub fn iterative_excluded(problem: &Problem) -> Option<&'static str> {
    problem.has_load_steps().then_some(
        "conjugate gradients serve scenes without contact, rigid bodies or steps \
         (the contact condensation and the load steps need the factor)",
    )
}

/// The method for body `i` of `problem`, whose direct solve would need
/// `direct_bytes` and the iterative one `iterative_bytes`, against `limit`
/// bytes. `auto` takes conjugate gradients where the scene allows them and
/// the body has at least [`ITERATIVE_MIN_NODES`] nodes with a sub-cell
/// weight above 0 (at 0, the paper's SCNI lets through near-zero-energy
/// modes that the preconditioner does not see: the iterations grow as the
/// spacing shrinks), or where only they fit.
pub fn choose(
    problem: &Problem,
    i: usize,
    direct_bytes: f64,
    iterative_bytes: f64,
    limit: f64,
) -> Result<LinearMethod, Error> {
    let excluded = iterative_excluded(problem);
    match problem.linear_solver {
        LinearSolverChoice::Direct => Ok(LinearMethod::Direct),
        LinearSolverChoice::Iterative => match excluded {
            Some(why) => Err(Error::scene("analysis.linear_solver", why)),
            None => Ok(LinearMethod::Iterative),
        },
        LinearSolverChoice::Auto => {
            let b = &problem.bodies[i];
            let large = b.nodes >= ITERATIVE_MIN_NODES && b.settings.subcell_weight > 0.0;
            let only_fit = direct_bytes > limit && iterative_bytes <= limit;
            Ok(if excluded.is_none() && (large || only_fit) {
                LinearMethod::Iterative
            } else {
                LinearMethod::Direct
            })
        }
    }
}
