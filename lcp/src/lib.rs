//! Linear complementarity problems.
//!
//! Given `M` (n x n) and `q` (n), LCP(q, M) asks for `z` with
//!
//! ```text
//! z >= 0,   w = M z + q >= 0,   z . w = 0.
//! ```
//!
//! This crate offers four methods and an exact oracle behind one
//! object-safe trait, [`LcpSolver`]:
//!
//! - [`Lemke`]: complementary pivoting with a covering vector and a
//!   lexicographic ratio test. Processes every LCP; it is proven to find a
//!   solution, or to prove that none exists, when M is copositive-plus (for
//!   instance positive semidefinite) and for P-matrices (unique solution).
//!   On other matrices a ray termination says only that this path found none.
//! - [`Dantzig`]: Cottle-Dantzig principal pivoting. Proven for P-matrices;
//!   on positive semidefinite M it may stall (`RayTermination`, no proof of
//!   infeasibility); reports `OutsideClass` when M is in neither class.
//! - [`BlockPivoting`]: block principal pivoting (Judice-Pires, with
//!   Murty's single pivot against cycling), one dense factorisation (faer's
//!   with the default `faer` feature) per
//!   active set; proven for P-matrices, the fastest exact method at large n.
//! - [`QpSolver`]: the LCP as a convex QP solved by Clarabel, for positive
//!   semidefinite M; a cross-check for the pivoting methods.
//! - [`ProjectedGaussSeidel`]: projected Gauss-Seidel / SOR, the fast
//!   approximate end, with a tolerance and a sweep limit and an honest
//!   status; not used by `auto`.
//! - [`Enumeration`] (and [`all_solutions`]): every complementary basis,
//!   for n <= [`MAX_ENUMERATION_DIM`]; an exact oracle for small problems.
//!
//! and [`solve_lcp`] / [`solve_lcp_with`], the entry point for other codes,
//! which picks a method from cheap checks on M ([`MatrixClass`]), verifies
//! the answer, and falls back when one method fails ([`AutoSolver`] is the
//! same behind the trait). [`Method`] is the one registry of the methods'
//! names (`auto`, `lemke`, `dantzig`, `bpp`, `qp`, `enumerate`), for choosing one at
//! run time from a string. [`read_siconos`] and [`to_siconos_dense`] read
//! and write the Siconos LCP file format.
//!
//! **Mixed and boxed LCPs.** [`solve_mlcp`] solves an [`Mlcp`] (free `u`,
//! complementary `v`: `A u + C v + a = 0`, `w = D u + B v + b >= 0`,
//! `v . w = 0`) by a principal pivot that eliminates `u` (the Schur
//! complement when A is invertible, a pivot on a complementary set too
//! when it is not) and [`solve_lcp_with`] on the LCP that remains, judged
//! by [`MlcpResidual`]; [`solve_boxed`] solves a [`BoxedLcp`]
//! (`lo <= z <= hi`) by block pivoting with bounds, the MLCP rewriting or
//! projected Gauss-Seidel, judged by [`BoxedResidual`]. [`read_mlcp`] and
//! [`read_relay`] read the Siconos MLCP and relay formats.
//!
//! Every answer is judged by one [`Residual`]:
//! `r = ||min(z, w)||_inf / ||q||_inf` (for `q = 0`: relative to
//! `||M||_inf ||z||_inf`), and `Solved` means `r <= tolerance`, 1e-12 by
//! default ([`SOLVED_TOLERANCE`], a setting of every method and of
//! [`SolveOptions`]), with `w = M z + q` computed in about twice the working
//! precision, so that a large z cannot pass by the luck of rounding. The bar
//! is relative with no absolute floor: on data scaled by 1e-150, `z = 0`
//! has `r = 1`, not 1e-150. A normwise `r` cannot see a row that is tiny
//! beside the others, so `Solved` also needs the row-relative error
//! [`Residual::row_relative`] (each `w_i` against the terms summed into it,
//! each `z_i` against the size that would change some `w_k`; unchanged by
//! any row or column scaling) to meet the same tolerance. The pivoting
//! methods recompute z on their final
//! basis from the original data with one LU solve and iterative refinement,
//! and walk the path a second time, carefully, when the first walk ends
//! without a certified answer. The bar is reachable when
//! `eps * ||M|| * ||z|| / ||q||` (the rounding of the best double z) is well
//! below the tolerance; our tests show it for P-matrices up to n = 500 with
//! cond(M) = 1e8 and solutions of moderate size. Beyond that expect
//! `Inaccurate` with r near that bound.
//!
//! **Equilibration.** [`solve_lcp_with`] hands every method the equivalent
//! problem `LCP(c D1 q, D1 M D2)`, whose solution is `z' = c D2^-1 z`, with
//! `D1`, `D2` (Ruiz's row and column scaling) and `c` powers of 2, so the
//! scaling and the map back are exact; PSD matrices are scaled
//! symmetrically (`D1 = D2`, which keeps them PSD), other matrices on both
//! sides (which keeps the P property). Rows, columns and q already near
//! unit size are left alone. An answer is `Solved` only when it meets the
//! bar on the equilibrated problem *and* on the original data. Scaling the
//! data by positive diagonal matrices or by 1e+-150 then gives the same z
//! (to 1e-10 relative in `tests/scaling.rs`) or an honest non-solved
//! status. Set [`SolveOptions::equilibrate`] to false to solve the data as
//! given; the methods called directly through [`LcpSolver`] do not
//! equilibrate.
//!
//! ```
//! use lcpsolve::{solve_lcp, LcpStatus};
//! let m = [2.0, 1.0, 1.0, 2.0]; // row-major
//! let q = [-5.0, -6.0];
//! let report = solve_lcp(2, &m, &q).unwrap();
//! assert_eq!(report.solution.status, LcpStatus::Solved);
//! assert!((report.solution.z[0] - 4.0 / 3.0).abs() < 1e-12);
//! ```
//!
//! Choosing a method by name:
//!
//! ```
//! use lcpsolve::{Lcp, Method};
//! let p = Lcp::from_rows(2, &[2.0, 1.0, 1.0, 2.0], &[-5.0, -6.0]).unwrap();
//! for name in Method::names() {
//!     let method = name.parse::<Method>().unwrap();
//!     if !method.is_available() {
//!         continue; // `qp` without the `qp` feature
//!     }
//!     let solver = method.solver();
//!     assert!(solver.solve(&p).unwrap().status.is_solved(), "{name}");
//! }
//! assert!("simplex".parse::<Method>().is_err());
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

/// The examples of the crate's README, run as doctests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

/// The Rust quick start of the workspace's README (its only ```rust block),
/// run as a doctest from the repository. Outside the repository (the
/// packaged crate) `cfg(doctest)` is never set by a build, so the path is not
/// read.
#[cfg(doctest)]
#[doc = include_str!("../../README.md")]
pub struct WorkspaceReadmeDoctests;

mod auto;
mod basis;
mod boxed;
mod bpp;
mod classify;
mod dantzig;
mod dense;
mod enumerate;
mod equilibrate;
mod error;
mod factor;
mod guess;
mod infeasible;
mod io;
mod lemke;
mod memory;
mod method;
mod mlcp;
mod named;
mod options;
mod pgs;
mod problem;
#[cfg(feature = "qp")]
mod qp;
mod residual;
mod scan;
mod solver;
mod tableau;

#[cfg(feature = "nalgebra")]
pub use auto::solve_lcp_dense;
pub use auto::{solve_lcp, solve_lcp_with, Attempt, AutoSolver, CrossCheck, LcpReport};
pub use boxed::{
    parse_relay, parse_relay_with, read_relay, read_relay_with, solve_boxed, to_siconos_relay,
    BoxedAttempt, BoxedLcp, BoxedMethod, BoxedOptions, BoxedReport, BoxedResidual,
};
pub use bpp::{BlockPivoting, BlockPivotingSettings};
pub use classify::MatrixClass;
pub use dantzig::{Dantzig, DantzigSettings};
pub use enumerate::{all_solutions, Enumeration, MAX_ENUMERATION_DIM};
pub use error::LcpError;
pub use infeasible::{infeasible_row, INFEASIBLE_SCREEN};
pub use io::{
    parse_siconos, parse_siconos_within, read_siconos, to_siconos_dense, to_siconos_sparse_block,
};
pub use lemke::{Lemke, LemkeSettings};
pub use memory::{
    check_dense_memory, dense_bytes, memory_limit, DENSE_COPIES, UNCHECKED_DENSE_BYTES,
};
pub use method::Method;
pub use mlcp::{
    parse_mlcp, parse_mlcp_with, read_mlcp, read_mlcp_with, solve_mlcp, to_siconos_mlcp, Mlcp,
    MlcpAttempt, MlcpMethod, MlcpOptions, MlcpReport, MlcpResidual, ReadLimits,
    MAX_PIVOT_CONDITION,
};
pub use options::SolveOptions;
pub use pgs::{PgsSettings, ProjectedGaussSeidel};
pub use problem::Lcp;
#[cfg(feature = "qp")]
pub use qp::{QpSettings, QpSolver};
pub use residual::{Residual, SOLVED_TOLERANCE};
pub use solver::{LcpSolution, LcpSolver, LcpStatus};
