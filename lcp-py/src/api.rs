//! The one module of the bindings that touches the `lcp` crate's Rust API.
//!
//! Everything here takes and returns plain Rust data (slices, `Vec<f64>`,
//! strings), so that a change of the crate's types (nalgebra vectors
//! becoming `Vec<f64>`, say) is absorbed here and nowhere else. `z` and `w`
//! are read with `.iter().copied()`, which works for both.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

use lcp::{Lcp, LcpError, Method, PgsSettings, SolveOptions};

/// Why a call failed.
#[derive(Debug)]
pub enum Failure {
    /// Bad input (a problem, a setting, a file's contents): the message
    /// names the place.
    BadInput(String),
    /// A file could not be read or written.
    Io {
        /// The operating system's error kind.
        kind: std::io::ErrorKind,
        /// The message, with the path.
        message: String,
    },
    /// A panic inside the solver, caught here (a bug).
    Internal(String),
}

impl From<LcpError> for Failure {
    fn from(e: LcpError) -> Self {
        match &e {
            LcpError::Io { source, .. } => Failure::Io {
                kind: source.kind(),
                message: e.to_string(),
            },
            _ => Failure::BadInput(e.to_string()),
        }
    }
}

/// One method tried by the solve.
#[derive(Debug, Clone)]
pub struct AttemptData {
    pub method: String,
    pub status: &'static str,
    pub residual: f64,
    pub pivots: usize,
    pub seconds: f64,
}

/// The outcome of a solve, in plain data.
#[derive(Debug, Clone)]
pub struct Outcome {
    pub z: Vec<f64>,
    pub w: Vec<f64>,
    pub status: &'static str,
    pub residual: f64,
    pub pivots: usize,
    pub method: String,
    pub seconds: f64,
    pub attempts: Vec<AttemptData>,
}

/// The names of the methods (`auto`, `lemke`, ...), as `Method` parses them.
pub fn method_names() -> Vec<&'static str> {
    Method::names().to_vec()
}

/// The names of every status, as `LcpStatus::as_str` gives them.
pub fn status_names() -> Vec<&'static str> {
    use lcp::LcpStatus::*;
    [
        Solved,
        RayTermination,
        Infeasible,
        MaxPivots,
        OutsideClass,
        Inaccurate,
        NumericalFailure,
    ]
    .iter()
    .map(|s| s.as_str())
    .collect()
}

fn catch<T>(what: &str, f: impl FnOnce() -> Result<T, Failure>) -> Result<T, Failure> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(result) => result,
        Err(payload) => {
            let text = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic without a message".into());
            Err(Failure::Internal(format!(
                "internal error in {what} (a bug in lcp, please report it): {text}"
            )))
        }
    }
}

/// What `solve` is asked besides the problem.
pub struct Settings {
    pub method: String,
    pub tolerance: f64,
    pub max_pivots: Option<usize>,
    pub equilibrate: bool,
    pub warm_start: Option<Vec<bool>>,
    /// Projected Gauss-Seidel's relaxation (`method = "pgs"` only).
    pub relaxation: f64,
}

/// Solves LCP(q, M) with `M` given row-major (n x n) through
/// `solve_lcp_with`, by any method of the registry. For projected
/// Gauss-Seidel (`"pgs"`) `max_pivots` is the sweep limit
/// (`PgsSettings::max_sweeps`) and `relaxation` its omega; it takes no warm
/// start.
pub fn solve(n: usize, m_row_major: &[f64], q: &[f64], set: Settings) -> Result<Outcome, Failure> {
    catch("solve_lcp", || {
        let lcp = Lcp::from_rows(n, m_row_major, q)?;
        if let Some(w) = &set.warm_start {
            if w.len() != n {
                return Err(LcpError::InvalidSetting {
                    field: "warm_start",
                    reason: format!("has {} entries, expected n = {n}", w.len()),
                }
                .into());
            }
        }
        let is_pgs = set.method == "pgs";
        if is_pgs && set.warm_start.is_some() {
            return Err(LcpError::InvalidSetting {
                field: "warm_start",
                reason: "pgs takes no warm start".into(),
            }
            .into());
        }
        // The Rust field is `SolveOptions::solver`; here it is `method`.
        let solver: Method = set.method.parse().map_err(|e| match e {
            LcpError::InvalidSetting { reason, .. } => LcpError::InvalidSetting {
                field: "method",
                reason,
            },
            e => e,
        })?;
        let options = SolveOptions {
            solver,
            tolerance: set.tolerance,
            max_pivots: set.max_pivots,
            equilibrate: set.equilibrate,
            warm_start: set.warm_start.clone(),
            // The sweep limit and relaxation matter to `pgs` only (and are
            // checked only then, as before).
            pgs: if is_pgs {
                PgsSettings {
                    max_sweeps: set.max_pivots,
                    relaxation: set.relaxation,
                    ..PgsSettings::default()
                }
            } else {
                PgsSettings::default()
            },
            ..SolveOptions::default()
        };
        let report = lcp::solve_lcp_with(&lcp, &options)?;
        let s = &report.solution;
        Ok(Outcome {
            z: s.z.to_vec(),
            w: s.w.to_vec(),
            status: s.status.as_str(),
            residual: s.residual.natural,
            pivots: s.pivots,
            method: s.solver.clone(),
            seconds: s.seconds,
            attempts: report
                .attempts
                .iter()
                .map(|a| AttemptData {
                    method: a.solver.clone(),
                    status: a.status.as_str(),
                    residual: a.residual,
                    pivots: a.pivots,
                    seconds: a.seconds,
                })
                .collect(),
        })
    })
}

/// A problem as plain data: n, `M` row-major, `q`.
pub struct Problem {
    pub n: usize,
    pub m_row_major: Vec<f64>,
    pub q: Vec<f64>,
}

/// Reads a Siconos LCP file (dense or sparse-block storage).
pub fn read_siconos(path: &Path) -> Result<Problem, Failure> {
    catch("read_siconos", || {
        let lcp = lcp::read_siconos(path)?;
        let n = lcp.dim();
        let m = lcp.m();
        let mut m_row_major = Vec::with_capacity(n * n);
        for i in 0..n {
            for j in 0..n {
                m_row_major.push(m[(i, j)]);
            }
        }
        Ok(Problem {
            n,
            m_row_major,
            q: lcp.q().to_vec(),
        })
    })
}

/// Writes LCP(q, M) (`M` row-major) as a dense Siconos file whose values
/// round-trip exactly.
pub fn write_siconos(path: &Path, n: usize, m_row_major: &[f64], q: &[f64]) -> Result<(), Failure> {
    let text = catch("write_siconos", || {
        Ok(lcp::to_siconos_dense(&Lcp::from_rows(n, m_row_major, q)?))
    })?;
    std::fs::write(path, text).map_err(|e| Failure::Io {
        kind: e.kind(),
        message: format!("{}: {e}", path.display()),
    })
}

/// The outcome of `solve_mlcp`, in plain data.
#[derive(Debug, Clone)]
pub struct MlcpOutcome {
    pub u: Vec<f64>,
    pub v: Vec<f64>,
    pub w: Vec<f64>,
    pub status: &'static str,
    pub residual: f64,
    pub residual_row_relative: f64,
    pub pivots: usize,
    pub method: String,
    pub seconds: f64,
}

/// Solves the MLCP of the row-major blocks (`lcp::solve_mlcp`).
#[allow(clippy::too_many_arguments)]
pub fn solve_mlcp(
    n: usize,
    m: usize,
    blocks: [&[f64]; 6],
    method: &str,
    tolerance: f64,
) -> Result<MlcpOutcome, Failure> {
    catch("solve_mlcp", || {
        let [a, c, d, b, av, bv] = blocks;
        let p = lcp::Mlcp::from_blocks(n, m, a, c, d, b, av, bv)?;
        let options = lcp::MlcpOptions {
            method: method.parse()?,
            tolerance,
            ..Default::default()
        };
        let r = lcp::solve_mlcp(&p, &options)?;
        Ok(MlcpOutcome {
            status: r.status.as_str(),
            residual: r.residual.natural,
            residual_row_relative: r.residual.row_relative,
            pivots: r.pivots,
            method: r.method,
            seconds: r.seconds,
            u: r.u,
            v: r.v,
            w: r.w,
        })
    })
}

/// Solves the boxed LCP `lo <= z <= hi` (`lcp::solve_boxed`), `M` row-major.
pub fn solve_boxed(
    n: usize,
    m_row_major: &[f64],
    q: &[f64],
    bounds: (&[f64], &[f64]),
    method: &str,
    tolerance: f64,
) -> Result<Outcome, Failure> {
    catch("solve_boxed", || {
        let p = lcp::BoxedLcp::from_rows(n, m_row_major, q, bounds.0, bounds.1)?;
        let options = lcp::BoxedOptions {
            method: method.parse()?,
            tolerance,
            ..Default::default()
        };
        let r = lcp::solve_boxed(&p, &options)?;
        Ok(Outcome {
            status: r.status.as_str(),
            residual: r.residual.natural,
            pivots: r.pivots,
            method: r.method,
            seconds: r.seconds,
            attempts: r
                .attempts
                .iter()
                .map(|a| AttemptData {
                    method: a.method.clone(),
                    status: a.status.as_str(),
                    residual: a.residual,
                    pivots: a.pivots,
                    seconds: a.seconds,
                })
                .collect(),
            z: r.z,
            w: r.w,
        })
    })
}
