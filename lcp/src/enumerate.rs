//! An exact oracle for small problems: enumerate all 2^n complementary
//! bases, solve each on the original data and keep those that solve the LCP.
//!
//! It finds every solution that lies on a nonsingular complementary basis
//! and meets the shared bar in double precision (all solutions of a
//! well-conditioned P-matrix or nondegenerate LCP). Solutions that exist
//! only on singular bases (a continuum, some degenerate problems), or whose
//! best double representation misses the bar, can be missed; it never
//! returns an answer that misses the bar: a candidate must meet it
//! with `w` computed both in working and in about double precision
//! ([`Residual::of_accurate`]), so a huge `z` from a near-singular basis
//! cannot pass through rounding alone.

use std::time::Instant;

use crate::basis::solve_on_basis;
use crate::{Lcp, LcpError, LcpSolution, LcpSolver, LcpStatus, Residual};

/// The largest n the oracle accepts (2^n bases).
pub const MAX_ENUMERATION_DIM: usize = 16;

/// Every solution on a nonsingular complementary basis, in the order of the
/// bases' bit patterns (bit i set: `z_i` basic). Duplicates (a degenerate
/// solution on several bases) appear once. An exact oracle for n <= 16
/// ([`MAX_ENUMERATION_DIM`]); it can miss solutions that lie only on
/// singular bases, and never returns one that misses the residual bar.
///
/// ```
/// // Not a P-matrix: three solutions.
/// let p = lcpsolve::Lcp::from_rows(2, &[1.0, 2.0, 2.0, 1.0], &[-1.0, -1.0]).unwrap();
/// let all = lcpsolve::all_solutions(&p).unwrap();
/// assert_eq!(all.len(), 3);
/// assert!(all.iter().any(|z| (z[0] - 1.0 / 3.0).abs() < 1e-12 && (z[1] - 1.0 / 3.0).abs() < 1e-12));
/// ```
pub fn all_solutions(lcp: &Lcp) -> Result<Vec<Vec<f64>>, LcpError> {
    let n = lcp.dim();
    if n > MAX_ENUMERATION_DIM {
        return Err(LcpError::InvalidSetting {
            field: "n",
            reason: format!("enumeration is limited to n <= {MAX_ENUMERATION_DIM}, got {n}"),
        });
    }
    let mut found: Vec<Vec<f64>> = Vec::new();
    for mask in 0u32..(1u32 << n) {
        let active: Vec<usize> = (0..n).filter(|&i| mask & (1 << i) != 0).collect();
        let Some(z) = solve_on_basis(lcp, &active) else {
            continue;
        };
        if !Residual::of(lcp, &z).is_solved() || !Residual::of_accurate(lcp, &z).is_solved() {
            continue;
        }
        let scale = crate::dense::amax(&z).max(1.0);
        let differs = |f: &Vec<f64>| {
            f.iter()
                .zip(&z)
                .fold(0.0_f64, |a, (x, y)| a.max((x - y).abs()))
        };
        if !found.iter().any(|f| differs(f) <= 1e-9 * scale) {
            found.push(z);
        }
    }
    Ok(found)
}

/// Enumeration as a solver: the first solution found, for n <= 16
/// ([`MAX_ENUMERATION_DIM`]; an [`LcpError::InvalidSetting`] beyond).
///
/// ```
/// use lcpsolve::{Enumeration, Lcp, LcpSolver, LcpStatus};
/// let p = Lcp::from_rows(2, &[2.0, 1.0, 1.0, 2.0], &[-5.0, -6.0]).unwrap();
/// let sol = Enumeration.solve(&p).unwrap();
/// assert_eq!(sol.status, LcpStatus::Solved);
/// assert_eq!(sol.pivots, 4); // bases examined
///
/// let big = Lcp::from_rows(17, &vec![0.0; 17 * 17], &[1.0; 17]).unwrap();
/// assert!(Enumeration.solve(&big).is_err());
/// ```
#[derive(Debug, Clone, Default)]
pub struct Enumeration;

impl LcpSolver for Enumeration {
    fn name(&self) -> &str {
        "enumerate"
    }

    fn solve(&self, lcp: &Lcp) -> Result<LcpSolution, LcpError> {
        let started = Instant::now();
        let n = lcp.dim();
        let solutions = all_solutions(lcp)?;
        let bases = 1usize << n;
        Ok(match solutions.into_iter().next() {
            Some(z) => {
                LcpSolution::assemble(self.name(), lcp, LcpStatus::Solved, z, bases, started)
            }
            // Not a proof of infeasibility: singular bases were skipped.
            None => LcpSolution::assemble(
                self.name(),
                lcp,
                LcpStatus::RayTermination,
                vec![0.0; n],
                bases,
                started,
            ),
        })
    }
}
