//! Linear complementarity problems.
//!
//! Given `M` (n x n) and `q` (n), LCP(q, M) asks for `z` with
//!
//! ```text
//! z >= 0,   w = M z + q >= 0,   z . w = 0.
//! ```
//!
//! This crate offers three methods behind one object-safe trait,
//! [`LcpSolver`]:
//!
//! - [`Lemke`]: complementary pivoting with a covering vector and a
//!   lexicographic ratio test. Processes every LCP; it is proven to find a
//!   solution, or to prove that none exists, when M is copositive-plus (for
//!   instance positive semidefinite) and for P-matrices (unique solution).
//!   On other matrices a ray termination says only that this path found none.
//! - [`Dantzig`]: Cottle-Dantzig principal pivoting. Proven for P-matrices;
//!   on positive semidefinite M it may stall (`RayTermination`, no proof of
//!   infeasibility); reports `OutsideClass` when M is in neither class.
//! - [`QpSolver`]: the LCP as a convex QP solved by Clarabel, for positive
//!   semidefinite M; a cross-check for the pivoting methods.
//!
//! and [`solve_lcp`], the entry point for other codes, which picks a method
//! from cheap checks on M, verifies the answer, and falls back when one
//! method fails.
//!
//! Every answer is judged by one [`Residual`]:
//! `r = ||min(z, w)||_inf / max(1, ||q||_inf)`, and `Solved` means
//! `r <= 1e-12` ([`SOLVED_TOLERANCE`]), with `w = M z + q` computed in
//! about twice the working precision, so that a large z cannot pass by the
//! luck of rounding. The pivoting methods recompute z on their final basis
//! from the original data with one LU solve and iterative refinement, and
//! walk the path a second time, carefully, when the first walk ends without
//! a certified answer. The bar is reachable when
//! `eps * ||M|| * ||z|| / max(1, ||q||)` (the rounding of the best double z)
//! is well below 1e-12; our tests show it for P-matrices up to n = 500 with
//! cond(M) = 1e8 and solutions of moderate size. Beyond that expect
//! `Inaccurate` with r near that bound. For `||q||_inf < 1` the bar is
//! absolute, so a problem whose data are all below 1e-12 is "solved" by
//! z = 0: scale such data first.
//!
//! ```
//! use lcp::{solve_lcp, LcpStatus};
//! let m = [2.0, 1.0, 1.0, 2.0]; // row-major
//! let q = [-5.0, -6.0];
//! let report = solve_lcp(2, &m, &q).unwrap();
//! assert_eq!(report.solution.status, LcpStatus::Solved);
//! assert!((report.solution.z[0] - 4.0 / 3.0).abs() < 1e-12);
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod error;
pub mod problem;
pub mod residual;
pub mod solver;

pub use error::LcpError;
pub use problem::Lcp;
pub use residual::{Residual, SOLVED_TOLERANCE};
pub use solver::{LcpSolution, LcpSolver, LcpStatus};
pub mod auto;
pub mod basis;
pub mod classify;
pub mod dantzig;
pub mod enumerate;
pub mod io;
pub mod lemke;
pub mod qp;
mod tableau;
pub use tableau::TieBreak;

pub use auto::{
    solve_lcp, solve_lcp_dense, solve_lcp_with, solver_by_name, Attempt, CrossCheck, LcpReport,
    SolveOptions, SolverChoice,
};
pub use classify::MatrixClass;
pub use dantzig::{Dantzig, DantzigSettings};
pub use enumerate::{all_solutions, Enumeration};
pub use lemke::{Lemke, LemkeSettings};
pub use qp::{QpSettings, QpSolver};
