//! Projected Gauss-Seidel / SOR: the fast, approximate end.
//!
//! One sweep updates each unknown in turn,
//!
//! ```text
//! z_i <- max(0, z_i - omega (q_i + M_i. z) / M_ii),     omega in (0, 2),
//! ```
//!
//! using the newest values (omega = 1 is projected Gauss-Seidel, other
//! values SOR). It converges for symmetric positive definite M (Cottle,
//! Pang and Stone Sec. 5.2) and may stall or diverge otherwise. After every
//! sweep the shared residual is checked; the method reports `Solved` only
//! when it meets the tolerance, `MaxPivots` when the sweep limit comes
//! first, `NumericalFailure` when the iterate overflows and `OutsideClass`
//! without a positive diagonal. It is [`crate::Method::Pgs`] (`pgs`) but not
//! one of `auto`'s methods: it proves nothing, and at the default tolerance
//! 1e-12 it is rarely the fastest; pass a looser `tolerance` to trade
//! accuracy for time.

use std::time::Instant;

use crate::residual::validate_tolerance;
use crate::{Lcp, LcpError, LcpSolution, LcpSolver, LcpStatus, Residual, SOLVED_TOLERANCE};

/// The default sweep limit.
const DEFAULT_MAX_SWEEPS: usize = 10_000;

/// Settings of [`ProjectedGaussSeidel`].
#[derive(Debug, Clone, PartialEq)]
pub struct PgsSettings {
    /// The bar for `Solved` and the stopping test: `r <= tolerance`, in
    /// (0, 1). Default: `None`, meaning [`crate::SOLVED_TOLERANCE`] (1e-12).
    pub tolerance: Option<f64>,
    /// The sweep limit (the sweeps are reported in `pivots`, and running
    /// out of them is the status `MaxPivots`). Default: `None`, meaning
    /// 10 000.
    pub max_sweeps: Option<usize>,
    /// The sweep limit's former name, honoured when `max_sweeps` is `None`.
    #[deprecated(note = "PGS counts sweeps, not pivots: use `max_sweeps`")]
    pub max_pivots: Option<usize>,
    /// The relaxation omega, in (0, 2). Default: 1 (Gauss-Seidel).
    pub relaxation: f64,
}

#[allow(deprecated)] // sets `max_pivots`, the former name
impl Default for PgsSettings {
    fn default() -> Self {
        Self {
            tolerance: None,
            max_sweeps: None,
            max_pivots: None,
            relaxation: 1.0,
        }
    }
}

impl PgsSettings {
    /// The sweep limit in force: `max_sweeps`, else the deprecated
    /// `max_pivots`, else 10 000.
    pub fn sweep_limit(&self) -> usize {
        #[allow(deprecated)]
        let former = self.max_pivots;
        self.max_sweeps.or(former).unwrap_or(DEFAULT_MAX_SWEEPS)
    }

    /// Checks the settings.
    pub fn validate(&self) -> Result<(), LcpError> {
        if let Some(t) = self.tolerance {
            validate_tolerance("tolerance", t)?;
        }
        #[allow(deprecated)]
        let former = self.max_pivots;
        for (field, limit) in [("max_sweeps", self.max_sweeps), ("max_pivots", former)] {
            if limit == Some(0) {
                return Err(LcpError::InvalidSetting {
                    field,
                    reason: "must be > 0".into(),
                });
            }
        }
        if !(self.relaxation > 0.0 && self.relaxation < 2.0) {
            return Err(LcpError::InvalidSetting {
                field: "relaxation",
                reason: format!("{} is not in (0, 2)", self.relaxation),
            });
        }
        Ok(())
    }
}

/// Projected Gauss-Seidel / SOR with a tolerance and a sweep limit.
///
/// ```
/// use lcpsolve::{Lcp, LcpSolver, LcpStatus, PgsSettings, ProjectedGaussSeidel};
/// let p = Lcp::from_rows(2, &[2.0, 1.0, 1.0, 2.0], &[-5.0, -6.0]).unwrap();
/// let sol = ProjectedGaussSeidel::default().solve(&p).unwrap();
/// assert_eq!(sol.status, LcpStatus::Solved);
/// assert!((sol.z[0] - 4.0 / 3.0).abs() < 1e-11);
/// // Two sweeps are not enough for 1e-12: said so.
/// let short = ProjectedGaussSeidel::new(PgsSettings {
///     max_sweeps: Some(2),
///     ..Default::default()
/// });
/// assert_eq!(short.solve(&p).unwrap().status, LcpStatus::MaxPivots);
/// ```
#[derive(Debug, Clone, Default)]
pub struct ProjectedGaussSeidel {
    /// The settings.
    pub settings: PgsSettings,
}

impl ProjectedGaussSeidel {
    /// PGS/SOR with the given settings.
    pub fn new(settings: PgsSettings) -> Self {
        Self { settings }
    }
}

impl LcpSolver for ProjectedGaussSeidel {
    fn name(&self) -> &str {
        "pgs"
    }

    fn solve(&self, lcp: &Lcp) -> Result<LcpSolution, LcpError> {
        let started = Instant::now();
        self.settings.validate()?;
        let tolerance = self.settings.tolerance.unwrap_or(SOLVED_TOLERANCE);
        let max_sweeps = self.settings.sweep_limit();
        let omega = self.settings.relaxation;
        let n = lcp.dim();
        let m = lcp.dense();
        let q = lcp.q();
        let done = |status, z, sweeps| {
            LcpSolution::assemble(self.name(), lcp, status, z, sweeps, started).judged(tolerance)
        };
        if !lcp.has_positive_diagonal() {
            return Ok(done(LcpStatus::OutsideClass, vec![0.0; n], 0));
        }
        let mt = m.transpose(); // rows of M as contiguous columns
        let mut z = vec![0.0; n];
        if Residual::of(lcp, &z).is_solved_to(tolerance) {
            return Ok(done(LcpStatus::Solved, z, 0));
        }
        for sweep in 1..=max_sweeps {
            for i in 0..n {
                let s = q[i] + dot(mt.col(i), &z);
                z[i] = (z[i] - omega * s / m[(i, i)]).max(0.0);
            }
            if !z.iter().all(|v| v.is_finite()) {
                return Ok(done(LcpStatus::NumericalFailure, vec![0.0; n], sweep));
            }
            if Residual::of(lcp, &z).is_solved_to(tolerance) {
                // Judged again with w in double-double by `assemble`.
                return Ok(done(LcpStatus::Solved, z, sweep));
            }
        }
        Ok(done(LcpStatus::MaxPivots, z, max_sweeps))
    }
}

/// `x . y`, accumulated in eight interleaved partial sums (the order of
/// nalgebra's `dot`, which this method used before).
fn dot(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len();
    let mut acc = [0.0_f64; 8];
    let chunks = n / 8;
    for c in 0..chunks {
        for (k, a) in acc.iter_mut().enumerate() {
            let i = c * 8 + k;
            *a += x[i] * y[i];
        }
    }
    let mut res = 0.0;
    res += acc[0] + acc[4];
    res += acc[1] + acc[5];
    res += acc[2] + acc[6];
    res += acc[3] + acc[7];
    for i in chunks * 8..n {
        res += x[i] * y[i];
    }
    res
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spd() -> Lcp {
        Lcp::from_rows(2, &[2.0, 1.0, 1.0, 2.0], &[-5.0, -6.0]).unwrap()
    }

    #[test]
    fn the_sweep_limit_is_max_sweeps_and_the_former_name_still_works() {
        let short = PgsSettings {
            max_sweeps: Some(2),
            ..Default::default()
        };
        assert_eq!(short.sweep_limit(), 2);
        let s = ProjectedGaussSeidel::new(short).solve(&spd()).unwrap();
        assert_eq!((s.status, s.pivots), (LcpStatus::MaxPivots, 2));
        #[allow(deprecated)]
        let former = PgsSettings {
            max_pivots: Some(3),
            ..Default::default()
        };
        assert_eq!(former.sweep_limit(), 3);
        let s = ProjectedGaussSeidel::new(former.clone())
            .solve(&spd())
            .unwrap();
        assert_eq!((s.status, s.pivots), (LcpStatus::MaxPivots, 3));
        // The new name wins when both are given.
        let both = PgsSettings {
            max_sweeps: Some(2),
            ..former
        };
        assert_eq!(both.sweep_limit(), 2);
        assert_eq!(PgsSettings::default().sweep_limit(), DEFAULT_MAX_SWEEPS);
    }

    #[test]
    fn a_zero_sweep_limit_is_refused_under_either_name() {
        let zero = PgsSettings {
            max_sweeps: Some(0),
            ..Default::default()
        };
        let e = zero.validate().unwrap_err();
        assert!(
            matches!(
                e,
                LcpError::InvalidSetting {
                    field: "max_sweeps",
                    ..
                }
            ),
            "{e}"
        );
        #[allow(deprecated)]
        let zero = PgsSettings {
            max_pivots: Some(0),
            ..Default::default()
        };
        let e = zero.validate().unwrap_err();
        assert!(
            matches!(
                e,
                LcpError::InvalidSetting {
                    field: "max_pivots",
                    ..
                }
            ),
            "{e}"
        );
    }
}
