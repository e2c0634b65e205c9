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
//! - [`Dantzig`]: Cottle-Dantzig principal pivoting. Proven for P-matrices
//!   and for positive semidefinite M; reports `OutsideClass` otherwise.
//! - [`QpSolver`]: the LCP as a convex QP solved by Clarabel, for positive
//!   semidefinite M; a cross-check for the pivoting methods.
//!
//! and [`solve_lcp`], the entry point for other codes, which picks a method
//! from cheap checks on M, verifies the answer, and falls back when one
//! method fails.
//!
//! Every answer is judged by one [`Residual`]:
//! `r = ||min(z, w)||_inf / max(1, ||q||_inf)`, and `Solved` means
//! `r <= 1e-12` ([`SOLVED_TOLERANCE`]). The pivoting methods recompute z on
//! their final basis from the original data with one LU solve and iterative
//! refinement, so that this bar holds for well-posed problems (P-matrices
//! up to n = 500 with cond(M) <= 1e8 in our tests). Beyond that the attainable
//! `r` is about `eps * ||M|| * ||z|| / max(1, ||q||)`: the rounding of `w`
//! itself, which no method can beat in double precision.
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
