//! Projected Gauss-Seidel / SOR for the boxed LCP: the fast, approximate
//! end. One sweep updates each unknown in turn,
//!
//! ```text
//! z_i <- mid(lo_i, hi_i, z_i - omega (q_i + M_i. z) / M_ii),
//! ```
//!
//! from the projection of 0 onto the box. It converges for symmetric
//! positive definite M and proves nothing otherwise: after every sweep the
//! residual is checked, and it reports `Solved` only when
//! [`crate::BoxedResidual`] meets the tolerance, `MaxPivots` at the sweep
//! limit, `NumericalFailure` on overflow and `OutsideClass` without a
//! positive diagonal.

use crate::{BoxedLcp, BoxedResidual, LcpStatus, PgsSettings, SOLVED_TOLERANCE};

/// The sweeps: `(status, z, sweeps)`; the status is judged on the residual.
pub(crate) fn pgs(p: &BoxedLcp, settings: &PgsSettings) -> (LcpStatus, Vec<f64>, usize) {
    let tolerance = settings.tolerance.unwrap_or(SOLVED_TOLERANCE);
    let max_sweeps = settings.sweep_limit();
    let omega = settings.relaxation;
    let n = p.dim();
    let m = p.dense();
    let (lo, hi, q) = (p.lo(), p.hi(), p.q());
    let mut z: Vec<f64> = (0..n).map(|i| 0.0_f64.clamp(lo[i], hi[i])).collect();
    if (0..n).any(|i| m[(i, i)] <= 0.0) {
        return (LcpStatus::OutsideClass, z, 0);
    }
    let solved = |z: &[f64]| BoxedResidual::of(p, z).is_solved_to(tolerance);
    if solved(&z) {
        return (LcpStatus::Solved, z, 0);
    }
    let mt = m.transpose(); // rows of M as contiguous columns
    for sweep in 1..=max_sweeps {
        for i in 0..n {
            let s: f64 = q[i] + mt.col(i).iter().zip(&z).map(|(a, b)| a * b).sum::<f64>();
            let next = z[i] - omega * s / m[(i, i)];
            if !next.is_finite() {
                return (LcpStatus::NumericalFailure, z, sweep);
            }
            z[i] = next.clamp(lo[i], hi[i]);
        }
        if solved(&z) {
            return (LcpStatus::Solved, z, sweep);
        }
    }
    (LcpStatus::MaxPivots, z, max_sweeps)
}
