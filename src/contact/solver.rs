//! Choosing the LCP method by name, including `auto`: the names are the
//! `lcp` crate's one registry, [`lcp::Method`].

use lcp::{LcpError, LcpSolver, Method};

/// `auto`: the `lcp` crate's own choice from cheap checks on `M`, with its
/// fallbacks (`lcp::solve_lcp_with`). The returned solution names the method
/// that produced it.
pub use lcp::AutoSolver;

/// A solver by its scene name, one of [`Method::names`]: `auto`, `lemke`,
/// `dantzig`, `qp` or `enumerate` (brute force, at most
/// `lcp::MAX_ENUMERATION_DIM` rows). An unknown name is an error that lists
/// the valid ones.
pub fn solver_by_name(name: &str) -> Result<Box<dyn LcpSolver>, LcpError> {
    Ok(name.parse::<Method>()?.solver())
}
