//! Boxed LCPs: `solve_boxed`, its options, report and methods.
//!
//! - `bpp`: block principal pivoting with bounds (`pivoting.rs`), one LU
//!   of the free block per iteration, Murty's single exchange against
//!   cycling; exact when it ends (the final partition is recomputed from
//!   the data with refinement). Murty's rule is finite for the LCP on
//!   P-matrices; for the box no finiteness proof is claimed here: an
//!   iteration limit ends it, and `auto` then takes the `mlcp` route.
//! - `mlcp`: the problem rewritten as an MLCP (`reduce.rs`: one free
//!   unknown per doubly infinite bound, one complementary pair per finite
//!   bound) and solved by [`crate::solve_mlcp`], so by block pivoting,
//!   Lemke (processes PSD problems), Dantzig, the QP and enumeration.
//! - `pgs`: projected Gauss-Seidel / SOR, the fast approximate end.
//! - `auto`: `bpp`, then `mlcp` when `bpp` ends uncertified, then `pgs`
//!   for at most [`FALLBACK_PGS_SWEEPS`] sweeps when neither is certified;
//!   the first certified answer wins, otherwise the smallest residual.
//!
//! Every answer is judged by [`BoxedResidual`] on the original data.

mod io;
mod pgs;
mod pivoting;
pub(crate) mod problem;
mod reduce;
pub(crate) mod residual;

use std::time::Instant;

use serde::Serialize;

use crate::named::named_methods;
use crate::residual::validate_tolerance;
use crate::{solve_mlcp, LcpError, LcpStatus, MlcpOptions, PgsSettings, SOLVED_TOLERANCE};
pub use io::{parse_relay, parse_relay_with, read_relay, read_relay_with, to_siconos_relay};
pub use problem::BoxedLcp;
pub use residual::BoxedResidual;

/// The default iteration limit of `bpp` (one LU each).
const DEFAULT_MAX_ITERATIONS: usize = 100;

/// Sweeps of the projected Gauss-Seidel that `auto` tries last, where
/// neither block pivoting nor the MLCP rewriting is certified: about the
/// cost of one LU of `M` at n = 300 (`2 n^2` flops a sweep).
pub const FALLBACK_PGS_SWEEPS: usize = 200;

/// A method for a [`BoxedLcp`], by name (`auto`, `bpp`, `mlcp`, `pgs`).
///
/// ```
/// use lcpsolve::BoxedMethod;
/// assert_eq!("pgs".parse::<BoxedMethod>().unwrap(), BoxedMethod::Pgs);
/// assert!("dantzig".parse::<BoxedMethod>().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BoxedMethod {
    /// `bpp`, then `mlcp`, then a few sweeps of `pgs`. The default.
    #[default]
    Auto,
    /// Block principal pivoting with bounds.
    Bpp,
    /// The MLCP rewriting, solved by [`crate::solve_mlcp`].
    Mlcp,
    /// Projected Gauss-Seidel / SOR.
    Pgs,
}

named_methods!(BoxedMethod, 4, [
    Auto => "auto",
    Bpp => "bpp",
    Mlcp => "mlcp",
    Pgs => "pgs",
]);

/// Options of [`solve_boxed`]. Build with `..Default::default()`.
#[derive(Debug, Clone)]
pub struct BoxedOptions {
    /// The method. Default: [`BoxedMethod::Auto`].
    pub method: BoxedMethod,
    /// The bar for `Solved` on [`BoxedResidual`], in (0, 1), for every
    /// method (it replaces `pgs.tolerance` and `mlcp.tolerance`).
    /// Default: 1e-12 ([`SOLVED_TOLERANCE`]).
    pub tolerance: f64,
    /// The iteration limit of `bpp`, > 0. Default: `None`, meaning 100.
    pub max_iterations: Option<usize>,
    /// Settings of `pgs` (sweep limit, relaxation). Default: 10 000 sweeps,
    /// relaxation 1.
    pub pgs: PgsSettings,
    /// Options of the `mlcp` method. Default: `auto`.
    pub mlcp: MlcpOptions,
}

impl Default for BoxedOptions {
    fn default() -> Self {
        Self {
            method: BoxedMethod::Auto,
            tolerance: SOLVED_TOLERANCE,
            max_iterations: None,
            pgs: PgsSettings::default(),
            mlcp: MlcpOptions::default(),
        }
    }
}

impl BoxedOptions {
    /// Checks every setting.
    pub fn validate(&self) -> Result<(), LcpError> {
        validate_tolerance("tolerance", self.tolerance)?;
        if self.max_iterations == Some(0) {
            return Err(LcpError::InvalidSetting {
                field: "max_iterations",
                reason: "must be > 0".into(),
            });
        }
        self.pgs.validate()?;
        // The MLCP's m is not known before the reduction: the LCP settings
        // that depend on it (a warm start) are checked by solve_mlcp.
        self.mlcp.validate(0)
    }
}

/// One method's outcome in [`solve_boxed`].
#[derive(Debug, Clone, Serialize)]
pub struct BoxedAttempt {
    /// `bpp`, `mlcp` or `pgs`.
    pub method: String,
    /// Its status.
    pub status: LcpStatus,
    /// [`BoxedResidual::natural`] of its answer.
    pub residual: f64,
    /// [`BoxedResidual::row_relative`] of its answer.
    pub residual_row_relative: f64,
    /// Iterations, sweeps or the MLCP's LCP pivots.
    pub pivots: usize,
    /// Wall-clock seconds.
    pub seconds: f64,
}

/// What [`solve_boxed`] found.
#[derive(Debug, Clone, Serialize)]
pub struct BoxedReport {
    /// The method of the chosen answer.
    pub method: String,
    /// The status; `Solved` only when `residual` meets the bar.
    pub status: LcpStatus,
    /// The answer (the best candidate when not solved).
    pub z: Vec<f64>,
    /// `w = M z + q`, recomputed in about twice the working precision.
    pub w: Vec<f64>,
    /// The certificate, from the original data.
    pub residual: BoxedResidual,
    /// Iterations, sweeps or pivots of the chosen answer.
    pub pivots: usize,
    /// Every attempt, in order.
    pub attempts: Vec<BoxedAttempt>,
    /// Wall-clock seconds of the whole solve.
    pub seconds: f64,
}

/// Judges and keeps one method's answer: `(method, claimed, z, pivots,
/// start)`; true when it is certified.
type Record<'a> = dyn FnMut(&str, LcpStatus, Vec<f64>, usize, Instant) -> bool + 'a;

/// Solves `p` with the given options.
///
/// ```
/// use lcpsolve::{solve_boxed, BoxedLcp, BoxedOptions, LcpStatus};
/// let inf = f64::INFINITY;
/// // z0 in [0, 1] (at its upper bound), z1 free (a linear equation).
/// let p = BoxedLcp::from_rows(2, &[2.0, 1.0, 1.0, 2.0], &[-5.0, 0.0],
///     &[0.0, -inf], &[1.0, inf]).unwrap();
/// let r = solve_boxed(&p, &BoxedOptions::default()).unwrap();
/// assert_eq!(r.status, LcpStatus::Solved);
/// assert_eq!(r.z[0], 1.0);
/// assert!((r.z[1] + 0.5).abs() < 1e-15 && r.w[0] < 0.0);
/// ```
pub fn solve_boxed(p: &BoxedLcp, options: &BoxedOptions) -> Result<BoxedReport, LcpError> {
    let started = Instant::now();
    options.validate()?;
    let tolerance = options.tolerance;
    let mut attempts: Vec<BoxedAttempt> = Vec::new();
    let mut best: Option<(String, LcpStatus, Vec<f64>, BoxedResidual, usize)> = None;
    let mut record = |method: &str, claimed: LcpStatus, z: Vec<f64>, pivots, t0: Instant| {
        let residual = BoxedResidual::of(p, &z);
        let status = if residual.is_solved_to(tolerance) {
            LcpStatus::Solved
        } else if claimed.is_solved() {
            LcpStatus::Inaccurate
        } else {
            claimed
        };
        attempts.push(BoxedAttempt {
            method: method.to_string(),
            status,
            residual: residual.natural,
            residual_row_relative: residual.row_relative,
            pivots,
            seconds: t0.elapsed().as_secs_f64(),
        });
        let score = |r: &BoxedResidual, s: LcpStatus| {
            let x = r.natural.max(r.row_relative);
            (!s.is_solved(), if x.is_nan() { f64::INFINITY } else { x })
        };
        if best
            .as_ref()
            .is_none_or(|b| score(&residual, status) < score(&b.3, b.1))
        {
            best = Some((method.to_string(), status, z, residual, pivots));
        }
        status.is_solved()
    };
    let run_bpp = |record: &mut Record<'_>| {
        let t0 = Instant::now();
        let max = options.max_iterations.unwrap_or(DEFAULT_MAX_ITERATIONS);
        let (status, z, it) = pivoting::block_pivoting(p, max);
        record("bpp", status, z, it, t0)
    };
    let run_mlcp = |record: &mut Record<'_>| -> Result<bool, LcpError> {
        let t0 = Instant::now();
        // `p` is valid, so an invalid reduced problem is one whose data
        // overflowed (`q + M lo` with bounds near the largest double): a
        // numerical failure of this method, not an error of the input.
        let overflowed = |record: &mut Record<'_>| {
            let z = (0..p.dim())
                .map(|i| 0.0_f64.clamp(p.lo()[i], p.hi()[i]))
                .collect();
            record("mlcp", LcpStatus::NumericalFailure, z, 0, t0)
        };
        let reduced = match reduce::Reduced::new(p) {
            Ok(r) => r,
            Err(LcpError::InvalidProblem(_)) => return Ok(overflowed(record)),
            Err(e) => return Err(e),
        };
        let (status, z, pivots) = match &reduced.mlcp {
            None => (LcpStatus::Solved, reduced.z_of(p, &[], &[]), 0),
            Some(mlcp) => {
                let o = MlcpOptions {
                    tolerance,
                    ..options.mlcp.clone()
                };
                let r = match solve_mlcp(mlcp, &o) {
                    Ok(r) => r,
                    Err(LcpError::InvalidProblem(_)) => return Ok(overflowed(record)),
                    Err(e) => return Err(e),
                };
                (r.status, reduced.z_of(p, &r.u, &r.v), r.pivots)
            }
        };
        Ok(record("mlcp", status, z, pivots, t0))
    };
    match options.method {
        BoxedMethod::Bpp => {
            run_bpp(&mut record);
        }
        BoxedMethod::Mlcp => {
            run_mlcp(&mut record)?;
        }
        BoxedMethod::Pgs => {
            let t0 = Instant::now();
            let settings = PgsSettings {
                tolerance: Some(tolerance),
                ..options.pgs.clone()
            };
            let (status, z, sweeps) = pgs::pgs(p, &settings);
            record("pgs", status, z, sweeps, t0);
        }
        BoxedMethod::Auto => {
            if !run_bpp(&mut record) && !run_mlcp(&mut record)? {
                // Singular M with a bound far from the answer: the MLCP's
                // shift `z = lo + z'` loses `|lo| eps`, and block pivoting
                // needs nonsingular principal blocks, where the sweeps
                // stay on the data as given (a review, 2026-12-25: M = 0,
                // lo = -1e16 ended `inaccurate` with z = 0 for z = hi = 1).
                let t0 = Instant::now();
                let settings = PgsSettings {
                    tolerance: Some(tolerance),
                    max_sweeps: Some(FALLBACK_PGS_SWEEPS),
                    ..options.pgs.clone()
                };
                let (status, z, sweeps) = pgs::pgs(p, &settings);
                record("pgs", status, z, sweeps, t0);
            }
        }
    }
    let (method, status, z, residual, pivots) = best.expect("one method always runs");
    Ok(BoxedReport {
        method,
        status,
        w: p.w_accurate(&z),
        z,
        residual,
        pivots,
        attempts,
        seconds: started.elapsed().as_secs_f64(),
    })
}
