//! Choosing the LCP method by name, including `auto`.

use lcp::{solve_lcp_with, Lcp, LcpError, LcpSolution, LcpSolver, SolveOptions};

/// `auto`: the `lcp` crate's own choice from cheap checks on `M`, with its
/// fallbacks (`lcp::solve_lcp_with`). The returned solution names the method
/// that produced it.
#[derive(Debug, Clone, Default)]
pub struct AutoSolver {
    /// Options handed to `solve_lcp_with` (`solver` stays `Auto`).
    pub options: SolveOptions,
}

impl LcpSolver for AutoSolver {
    fn name(&self) -> &str {
        "auto"
    }
    fn solve(&self, lcp: &Lcp) -> Result<LcpSolution, LcpError> {
        Ok(solve_lcp_with(lcp, &self.options)?.solution)
    }
}

/// A solver by its scene name: `auto`, `lemke`, `dantzig`, `qp` or
/// `enumerate` (brute force, at most `lcp::MAX_ENUMERATION_DIM` rows).
pub fn solver_by_name(name: &str) -> Result<Box<dyn LcpSolver>, LcpError> {
    match name {
        "auto" => Ok(Box::new(AutoSolver::default())),
        other => lcp::solver_by_name(other),
    }
}
