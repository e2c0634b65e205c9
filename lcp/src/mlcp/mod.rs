//! Mixed LCPs: `solve_mlcp`, its options, report and methods.
//!
//! Both methods turn the MLCP into an LCP by a principal pivot on the free
//! rows and columns plus a set `J` of complementary ones (see
//! `pivot.rs`), solve that LCP with [`crate::solve_lcp_with`] (block
//! pivoting, Lemke, Dantzig, the QP, enumeration, each certified), map its
//! answer back, recompute `(u, v)` on the final complementary basis from
//! the original data with iterative refinement, and judge the result by
//! [`MlcpResidual`]:
//!
//! - `schur`: `J = {}`, needs A invertible (LU, condition estimate
//!   `||A||_inf ||A^-1||_inf` at most [`MlcpOptions::max_condition`]);
//!   the LCP is `(b - D A^-1 a, B - D A^-1 C)`.
//! - `pivot`: `J` grown greedily until `[A C_J; D_J B_JJ]` is nonsingular
//!   and conditioned (A singular: `A = 0` with C of full row rank, the
//!   force-controlled rigid body). This is Lemke's method (and block
//!   pivoting) on the whole system after the pivots that make `u` basic,
//!   which any complementary pivoting method on the MLCP must do first;
//!   doing them once, explicitly, lets the LCP methods keep their proofs
//!   (the transform keeps P and PSD) and their certificates.
//! - `auto`: `schur` when A passes the check, then `pivot` from the
//!   active set of the best answer so far, then `pivot` on every index;
//!   it stops at the first certified answer and otherwise reports the
//!   strongest status (solved, then a proof of infeasibility, then the
//!   smallest residual).

mod io;
mod pivot;
pub(crate) mod problem;
pub(crate) mod residual;

use std::time::Instant;

use serde::Serialize;

use crate::named::named_methods;
use crate::residual::validate_tolerance;
use crate::{solve_lcp_with, LcpError, LcpStatus, SolveOptions, SOLVED_TOLERANCE};
pub(crate) use io::{dense_matrix, with_file};
pub use io::{parse_mlcp, parse_mlcp_with, read_mlcp, read_mlcp_with, to_siconos_mlcp, ReadLimits};
use pivot::{choose, solve_on_active, Pivoted};
pub use problem::Mlcp;
pub use residual::MlcpResidual;

/// The default limit of [`MlcpOptions::max_condition`].
pub const MAX_PIVOT_CONDITION: f64 = 1e12;

/// A method for an [`Mlcp`], chosen by name (`auto`, `schur`, `pivot`).
///
/// ```
/// use lcpsolve::MlcpMethod;
/// assert_eq!("pivot".parse::<MlcpMethod>().unwrap(), MlcpMethod::Pivot);
/// assert!("lemke".parse::<MlcpMethod>().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MlcpMethod {
    /// `schur`, then `pivot` (see the module docs). The default.
    #[default]
    Auto,
    /// Eliminate `u` through an LU of A; needs A invertible.
    Schur,
    /// Pivot on the free rows and a set of complementary ones; works when
    /// A is singular.
    Pivot,
}

named_methods!(MlcpMethod, 3, [
    Auto => "auto",
    Schur => "schur",
    Pivot => "pivot",
]);

/// Options of [`solve_mlcp`]. Build with `..Default::default()`.
#[derive(Debug, Clone)]
pub struct MlcpOptions {
    /// The method. Default: [`MlcpMethod::Auto`].
    pub method: MlcpMethod,
    /// The bar for `Solved` on [`MlcpResidual`], in (0, 1); also the
    /// reduced LCP's tolerance. Default: 1e-12 ([`SOLVED_TOLERANCE`]).
    pub tolerance: f64,
    /// The largest condition estimate `||K||_inf ||K^-1||_inf` of the
    /// pivot block (A for `schur`) that is accepted, > 1. Default: 1e12
    /// ([`MAX_PIVOT_CONDITION`]).
    pub max_condition: f64,
    /// The options of the reduced LCP's solve (its `tolerance` is replaced
    /// by `tolerance` above). Default: `auto`.
    pub lcp: SolveOptions,
}

impl Default for MlcpOptions {
    fn default() -> Self {
        Self {
            method: MlcpMethod::Auto,
            tolerance: SOLVED_TOLERANCE,
            max_condition: MAX_PIVOT_CONDITION,
            lcp: SolveOptions::default(),
        }
    }
}

impl MlcpOptions {
    /// Checks the settings for a problem with `m` complementary unknowns.
    pub fn validate(&self, m: usize) -> Result<(), LcpError> {
        validate_tolerance("tolerance", self.tolerance)?;
        if !(self.max_condition > 1.0 && self.max_condition.is_finite()) {
            return Err(LcpError::InvalidSetting {
                field: "max_condition",
                reason: format!("{} is not a finite number > 1", self.max_condition),
            });
        }
        if self.lcp.warm_start.is_some() {
            return Err(LcpError::InvalidSetting {
                field: "lcp.warm_start",
                reason: "the reduced LCP's variables depend on the pivot set: not supported".into(),
            });
        }
        self.lcp.validate(m)
    }
}

/// One method's outcome in [`solve_mlcp`].
#[derive(Debug, Clone, Serialize)]
pub struct MlcpAttempt {
    /// `schur` or `pivot`.
    pub method: String,
    /// The LCP method that solved the reduced problem, if one ran.
    pub lcp_solver: Option<String>,
    /// The size of the pivot set J.
    pub pivot_set: usize,
    /// The pivot block's condition estimate, when it was accepted.
    pub condition: Option<f64>,
    /// The status.
    pub status: LcpStatus,
    /// [`MlcpResidual::natural`] of its answer.
    pub residual: f64,
    /// [`MlcpResidual::row_relative`] of its answer.
    pub residual_row_relative: f64,
    /// Pivots or iterations of the LCP solve.
    pub pivots: usize,
    /// Wall-clock seconds.
    pub seconds: f64,
}

/// What [`solve_mlcp`] found.
#[derive(Debug, Clone, Serialize)]
pub struct MlcpReport {
    /// The method of the chosen answer (`schur` or `pivot`).
    pub method: String,
    /// The LCP method that solved its reduced problem (`None` for m = 0).
    pub lcp_solver: Option<String>,
    /// The status; `Solved` only when `residual` meets the bar.
    pub status: LcpStatus,
    /// The free unknowns (n).
    pub u: Vec<f64>,
    /// The complementary unknowns (m).
    pub v: Vec<f64>,
    /// `w = D u + B v + b`, recomputed in about twice the working precision.
    pub w: Vec<f64>,
    /// `A u + C v + a`, recomputed the same way.
    pub equality: Vec<f64>,
    /// The certificate, from the original data.
    pub residual: MlcpResidual,
    /// Pivots or iterations of the chosen answer's LCP solve.
    pub pivots: usize,
    /// Every attempt, in order.
    pub attempts: Vec<MlcpAttempt>,
    /// Wall-clock seconds of the whole solve.
    pub seconds: f64,
}

/// One candidate answer.
struct Candidate {
    method: &'static str,
    lcp_solver: Option<String>,
    status: LcpStatus,
    u: Vec<f64>,
    v: Vec<f64>,
    residual: MlcpResidual,
    pivots: usize,
}

impl Candidate {
    /// Solved first, then a proof of infeasibility, then the smaller residual.
    fn rank(&self) -> (u8, f64) {
        let class = match self.status {
            LcpStatus::Solved => 0,
            LcpStatus::Infeasible => 1,
            _ => 2,
        };
        let r = self.residual.natural.max(self.residual.row_relative);
        (class, if r.is_nan() { f64::INFINITY } else { r })
    }
}

/// Solves `p` with the given options.
///
/// ```
/// use lcpsolve::{solve_mlcp, Mlcp, MlcpOptions, LcpStatus};
/// // A = 0 (a free rigid body), C = [1 1]: v0 + v1 = 2, w = u + v + (0, 1).
/// let p = Mlcp::from_blocks(1, 2, &[0.0], &[1.0, 1.0], &[1.0, 1.0],
///     &[1.0, 0.0, 0.0, 1.0], &[-2.0], &[0.0, 1.0]).unwrap();
/// let r = solve_mlcp(&p, &MlcpOptions::default()).unwrap();
/// assert_eq!(r.status, LcpStatus::Solved);
/// assert_eq!(r.method, "pivot"); // A = 0: no Schur complement
/// assert!((r.v[0] - 1.5).abs() < 1e-14 && (r.v[1] - 0.5).abs() < 1e-14);
/// assert!((r.u[0] + 1.5).abs() < 1e-14);
/// ```
pub fn solve_mlcp(p: &Mlcp, options: &MlcpOptions) -> Result<MlcpReport, LcpError> {
    let started = Instant::now();
    options.validate(p.m())?;
    let mut attempts = Vec::new();
    let mut best: Option<Candidate> = None;
    let mut tried: Vec<Vec<bool>> = Vec::new();
    let empty = vec![false; p.m()];
    let mut run = |method: &'static str,
                   start: Vec<bool>,
                   best: &mut Option<Candidate>|
     -> Result<bool, LcpError> {
        let t0 = Instant::now();
        let piv = match method {
            "schur" => Pivoted::new(p, &start, options.max_condition),
            _ => choose(p, &start, options.max_condition),
        };
        if let Some(pv) = &piv {
            if tried.contains(&pv.in_j) {
                return Ok(false);
            }
            tried.push(pv.in_j.clone());
        }
        let cand = attempt(p, method, piv.as_ref(), options)?;
        attempts.push(MlcpAttempt {
            method: method.to_string(),
            lcp_solver: cand.lcp_solver.clone(),
            pivot_set: piv
                .as_ref()
                .map_or(0, |pv| pv.in_j.iter().filter(|b| **b).count()),
            condition: piv.as_ref().map(|pv| pv.condition),
            status: cand.status,
            residual: cand.residual.natural,
            residual_row_relative: cand.residual.row_relative,
            pivots: cand.pivots,
            seconds: t0.elapsed().as_secs_f64(),
        });
        let solved = cand.status.is_solved();
        if best.as_ref().is_none_or(|b| cand.rank() < b.rank()) {
            *best = Some(cand);
        }
        Ok(solved)
    };
    match options.method {
        MlcpMethod::Schur => {
            run("schur", empty, &mut best)?;
        }
        MlcpMethod::Pivot => {
            run("pivot", empty, &mut best)?;
        }
        MlcpMethod::Auto => {
            let done = run("schur", empty.clone(), &mut best)? || run("pivot", empty, &mut best)?;
            if !done {
                let b = best.as_ref().expect("an attempt ran");
                let w = &p.affine_accurate(&b.u, &b.v)[p.n()..];
                let active: Vec<bool> = b.v.iter().zip(w).map(|(v, w)| v > w).collect();
                if !run("pivot", active, &mut best)? {
                    run("pivot", vec![true; p.m()], &mut best)?;
                }
            }
        }
    }
    let b = best.expect("at least one attempt runs");
    let y = p.affine_accurate(&b.u, &b.v);
    let (e, w) = y.split_at(p.n());
    Ok(MlcpReport {
        method: b.method.to_string(),
        lcp_solver: b.lcp_solver,
        status: b.status,
        equality: e.to_vec(),
        w: w.to_vec(),
        u: b.u,
        v: b.v,
        residual: b.residual,
        pivots: b.pivots,
        attempts,
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// Solves the LCP of one pivot set and judges the answer.
fn attempt(
    p: &Mlcp,
    method: &'static str,
    piv: Option<&Pivoted>,
    options: &MlcpOptions,
) -> Result<Candidate, LcpError> {
    let tolerance = options.tolerance;
    // Where the method has no answer, zero: solved where its certificate
    // says so (A = 0 with a = 0 and b >= 0, which no pivot set factorises).
    let zero = |status| {
        let residual = MlcpResidual::of(p, &vec![0.0; p.n()], &vec![0.0; p.m()]);
        Candidate {
            method,
            lcp_solver: None,
            status: if residual.is_solved_to(tolerance) {
                LcpStatus::Solved
            } else {
                status
            },
            u: vec![0.0; p.n()],
            v: vec![0.0; p.m()],
            residual,
            pivots: 0,
        }
    };
    let Some(piv) = piv else {
        // No pivot set passed the check: A (or every K tried) is singular
        // or too badly conditioned.
        return Ok(zero(LcpStatus::NumericalFailure));
    };
    let (claimed, lcp_solver, pivots, z) = match &piv.lcp {
        None => (LcpStatus::Solved, None, 0, Vec::new()),
        Some(lcp) => {
            let lcp_options = SolveOptions {
                tolerance,
                ..options.lcp.clone()
            };
            let report = solve_lcp_with(lcp, &lcp_options)?;
            let s = report.solution;
            (s.status, Some(s.solver), s.pivots, s.z)
        }
    };
    let Some((u, v)) = piv.recover(p, &z) else {
        return Ok(zero(LcpStatus::NumericalFailure));
    };
    let mut residual = MlcpResidual::of(p, &u, &v);
    let (mut u, mut v) = (u, v);
    // The final complementary basis, solved once more from the original
    // data: it removes the round-off of the transform.
    if !residual.is_solved_to(tolerance) || p.m() > 0 {
        let w = &p.affine_accurate(&u, &v)[p.n()..];
        let active: Vec<bool> = v.iter().zip(w).map(|(vi, wi)| vi > wi).collect();
        if let Some((u2, v2)) = solve_on_active(p, &active) {
            let r2 = MlcpResidual::of(p, &u2, &v2);
            if r2.natural.max(r2.row_relative) < residual.natural.max(residual.row_relative) {
                (u, v, residual) = (u2, v2, r2);
            }
        }
    }
    let status = if residual.is_solved_to(tolerance) {
        LcpStatus::Solved
    } else if claimed.is_solved() {
        LcpStatus::Inaccurate
    } else {
        claimed
    };
    Ok(Candidate {
        method,
        lcp_solver,
        status,
        u,
        v,
        residual,
        pivots,
    })
}
