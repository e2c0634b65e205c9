//! The `solve_lcp` fuzz target's decoding and invariants.
//!
//! Shared by `fuzz/fuzz_targets/solve_lcp.rs` (through the `lcp_fuzz`
//! library) and the stable replay test `lcp/tests/fuzz_corpus_replay.rs`
//! (through `#[path]`, next to `decode.rs`, which this file uses as
//! `super::decode`). Only `lcp` and `nalgebra`.
//!
//! Layout of the input:
//!
//! ```text
//! byte 0   scaling mode = b % 8 (see `Scaling`)
//! byte 1   the factor of M: 1, 1e100, 1e-100 (b % 3), of q: (b / 3) % 3
//! then     n bytes of row exponents, n bytes of column exponents
//!          (each 2^(b % 81 - 40)), read only by the modes that use them
//! then     the rest is a `decode::decode` case (n is its first byte)
//! ```
//!
//! The base case is decoded first from the bytes after the first
//! `2 + 2 * 12` (so that the scaling bytes never shift the family's bytes);
//! the scaled problem is `LCP(cq D1 q, cM D1 M D2)`, whose solution is
//! `(cq / cM) D2^-1 z` for a solution `z` of the base case. Diagonal
//! scalings by powers of 2 are exact, so a P-matrix stays exactly a P-matrix;
//! the factors 1e+-100 round M's entries (relative 1e-16), which the
//! families' margins (diagonal dominance 1/16, PD shift >= 1) absorb.
// `!(x <= tol)` is deliberate: NaN must fail the checks.
#![allow(
    dead_code,
    clippy::neg_cmp_op_on_partial_ord,
    clippy::needless_range_loop
)]

use super::decode::{self, FuzzCase, MAX_DIM};
use lcpsolve::{Lcp, LcpReport, LcpStatus, SolveOptions};

/// Bytes before the base case.
pub const HEADER: usize = 2 + 2 * MAX_DIM;

/// How the base case is rescaled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scaling {
    /// Unchanged (only the factors of M and q).
    None,
    /// Rows: `D1 M`, `D1 q`.
    Rows,
    /// Columns: `M D2`.
    Columns,
    /// Both.
    Both,
}

/// A decoded `solve_lcp` case: the base case and its rescaled twin.
#[derive(Debug, Clone)]
pub struct SolveCase {
    /// The base case (a `decode` family).
    pub base: FuzzCase,
    /// The scaling applied.
    pub scaling: Scaling,
    /// Row factors `D1` (powers of 2).
    pub d1: Vec<f64>,
    /// Column factors `D2` (powers of 2).
    pub d2: Vec<f64>,
    /// The factor of M.
    pub c_m: f64,
    /// The factor of q.
    pub c_q: f64,
    /// The scaled M, row-major.
    pub m: Vec<f64>,
    /// The scaled q.
    pub q: Vec<f64>,
}

fn factor(b: u8) -> f64 {
    match b % 3 {
        0 => 1.0,
        1 => 1e100,
        _ => 1e-100,
    }
}

/// Decodes any byte string into a case (total).
pub fn decode(data: &[u8]) -> SolveCase {
    let at = |i: usize| data.get(i).copied().unwrap_or(0);
    let base = decode::decode(data.get(HEADER..).unwrap_or(&[]));
    let n = base.n;
    let scaling = match at(0) % 8 {
        0..=2 => Scaling::None,
        3 | 4 => Scaling::Rows,
        5 => Scaling::Columns,
        _ => Scaling::Both,
    };
    let c_m = factor(at(1));
    let c_q = factor(at(1) / 3);
    let exp = |b: u8| 2f64.powi(i32::from(b % 81) - 40);
    let d1: Vec<f64> = (0..n)
        .map(|i| match scaling {
            Scaling::Rows | Scaling::Both => exp(at(2 + i)),
            _ => 1.0,
        })
        .collect();
    let d2: Vec<f64> = (0..n)
        .map(|j| match scaling {
            Scaling::Columns | Scaling::Both => exp(at(2 + MAX_DIM + j)),
            _ => 1.0,
        })
        .collect();
    let mut m = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            m[i * n + j] = c_m * (d1[i] * base.m[i * n + j] * d2[j]);
        }
    }
    let q = (0..n).map(|i| c_q * (d1[i] * base.q[i])).collect();
    SolveCase {
        base,
        scaling,
        d1,
        d2,
        c_m,
        c_q,
        m,
        q,
    }
}

impl SolveCase {
    /// The scaled problem (always valid: finite, n >= 1).
    pub fn lcp(&self) -> Lcp {
        Lcp::from_rows(self.base.n, &self.m, &self.q).expect("a decoded case is a valid LCP")
    }

    /// The scaled data as a `FuzzCase` (for the shared accurate `w`).
    fn scaled(&self) -> FuzzCase {
        FuzzCase {
            family: self.base.family,
            n: self.base.n,
            m: self.m.clone(),
            q: self.q.clone(),
        }
    }
}

/// The residual as the crate defines it (`|min(z, w)|_inf / |q|_inf`, for
/// q = 0 relative to `|M|_inf |z|_inf`), recomputed here on `data` with an
/// accurate `w`.
pub fn residual_on(data: &FuzzCase, z: &[f64]) -> f64 {
    let w = decode::accurate_w(data, z);
    let mut r = 0.0_f64;
    for (zi, wi) in z.iter().zip(&w) {
        let v = zi.min(*wi);
        if v.is_nan() || zi.is_nan() || wi.is_nan() {
            return f64::NAN;
        }
        r = r.max(v.abs());
    }
    r / decode::residual_scale(data, z)
}

/// The row-relative error as the crate defines it
/// (`Residual::row_relative`), recomputed here on `data` with an accurate
/// `w`: each `w_i` against `s_i = |q_i| + sum_j |M_ij| |z_j|`, each `z_i`
/// against `t_i = min_k s_k / |M_ki|`.
pub fn row_relative_on(data: &FuzzCase, z: &[f64]) -> f64 {
    let n = data.n;
    let w = decode::accurate_w(data, z);
    let s: Vec<f64> = (0..n)
        .map(|i| {
            data.q[i].abs()
                + (0..n)
                    .map(|j| (data.m[i * n + j] * z[j]).abs())
                    .sum::<f64>()
        })
        .collect();
    let ratio = |x: f64, size: f64| if x > 0.0 { x / size } else { 0.0 };
    let mut worst = 0.0_f64;
    for i in 0..n {
        let mut t = f64::INFINITY;
        for k in 0..n {
            let a = data.m[k * n + i].abs();
            if a != 0.0 {
                t = t.min(s[k] / a);
            }
        }
        let e = ratio(-w[i], s[i])
            .max(ratio(-z[i], t))
            .max(ratio(z[i], t).min(ratio(w[i], s[i])));
        if e.is_nan() {
            return f64::NAN;
        }
        worst = worst.max(e.min(1.0));
    }
    worst
}

/// The rounding of the accurate `w` itself, relative as the residual: the
/// allowance between our residual and the crate's.
fn accurate_rounding(data: &FuzzCase, z: &[f64]) -> f64 {
    let n = data.n;
    let q_inf = data.q.iter().fold(0.0_f64, |a, &v| a.max(v.abs()));
    let big = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| (data.m[i * n + j] * z[j]).abs())
                .sum::<f64>()
                + data.q[i].abs()
        })
        .fold(0.0_f64, f64::max);
    let nn = (n * n) as f64;
    8.0 * nn * f64::EPSILON * f64::EPSILON * big / q_inf.max(f64::MIN_POSITIVE)
}

fn fail(case: &SolveCase, report: Option<&LcpReport>, what: String) -> ! {
    let detail = report
        .map(|r| {
            format!(
                "status = {:?} by {}, residual = {:e}, z = {:?}\nattempts = {:?}",
                r.solution.status,
                r.solution.solver,
                r.solution.residual.natural,
                r.solution.z.as_slice(),
                r.attempts
                    .iter()
                    .map(|a| (a.solver.clone(), a.status, a.residual))
                    .collect::<Vec<_>>()
            )
        })
        .unwrap_or_default();
    panic!(
        "solve_lcp invariant violated: {what}\n{detail}\nscaling = {:?}, c_m = {:e}, c_q = {:e}, d1 = {:?}, d2 = {:?}\nbase: {:?}",
        case.scaling, case.c_m, case.c_q, case.d1, case.d2, case.base
    );
}

/// Runs `solve_lcp_with` (default options: auto, equilibration on, bpp
/// first on P and PSD matrices) on the scaled problem and on the base case,
/// and panics with a reproduction when an invariant fails:
///
/// - `Ok` on this valid input (an `Err` only for invalid input);
/// - a `Solved` answer meets the bar on the ORIGINAL (scaled, as given) data,
///   with `w` recomputed here in about twice the working precision: the
///   normwise residual and the row-relative error;
/// - on a P-matrix by construction the status is `Solved`, or `Inaccurate`
///   only where the bar is below the rounding floor of `w` in double;
/// - invariance: on a P-matrix, when both are solved, the scaled answer
///   mapped back (`(cM / cq) D2 z`) equals the base answer to 1e-10
///   relative (the solution is unique).
pub fn check(case: &SolveCase) -> LcpReport {
    let lcp = case.lcp();
    let options = SolveOptions::default();
    let report = match lcpsolve::solve_lcp_with(&lcp, &options) {
        Ok(r) => r,
        Err(e) => fail(case, None, format!("Err({e}) on valid input")),
    };
    let n = case.base.n;
    let sol = &report.solution;
    if sol.z.len() != n || sol.w.len() != n {
        fail(case, Some(&report), "z or w has the wrong length".into());
    }
    let data = case.scaled();
    let z = sol.z.as_slice();
    if sol.status == LcpStatus::Solved {
        let r = residual_on(&data, z);
        let allowance = accurate_rounding(&data, z);
        if !(r <= options.tolerance * (1.0 + 1e-6) + allowance) {
            fail(
                case,
                Some(&report),
                format!("Solved, but the residual on the original data is {r:e}"),
            );
        }
        // The row-relative part of the bar; w's own rounding is about
        // eps relative to each s_i, far below the tolerance.
        let rho = row_relative_on(&data, z);
        if !(rho <= options.tolerance * (1.0 + 1e-6) + 4.0 * f64::EPSILON) {
            fail(
                case,
                Some(&report),
                format!("Solved, but the row-relative error on the original data is {rho:e}"),
            );
        }
    }
    let p_matrix = case.base.family.is_p_matrix();
    if p_matrix && sol.status != LcpStatus::Solved {
        let floor = decode::rounding_floor(&data, z);
        let excused = sol.status == LcpStatus::Inaccurate
            && floor >= 0.1 * options.tolerance
            && sol.residual.natural <= 100.0 * floor;
        if !excused {
            fail(
                case,
                Some(&report),
                format!("not Solved on a P-matrix (rounding floor of w: {floor:e})"),
            );
        }
    }
    if p_matrix && sol.status == LcpStatus::Solved && case.scaling_is_nontrivial() {
        let base_report = match lcpsolve::solve_lcp_with(&case.base.lcp(), &options) {
            Ok(r) => r,
            Err(e) => fail(case, None, format!("Err({e}) on the base case")),
        };
        if base_report.solution.status == LcpStatus::Solved {
            let z0 = base_report.solution.z.as_slice();
            let back: Vec<f64> = (0..n)
                .map(|j| (z[j] * case.c_m) / case.c_q * case.d2[j])
                .collect();
            let size = z0.iter().chain(&back).fold(0.0_f64, |a, &v| a.max(v.abs()));
            let diff = z0
                .iter()
                .zip(&back)
                .fold(0.0_f64, |a, (x, y)| a.max((x - y).abs()));
            if !(diff <= 1e-10 * size) {
                fail(
                    case,
                    Some(&report),
                    format!(
                        "scaling changed the answer: |z0 - back|_inf = {diff:e} (|z| = {size:e}), z0 = {z0:?}, back = {back:?}"
                    ),
                );
            }
        }
    }
    report
}

impl SolveCase {
    fn scaling_is_nontrivial(&self) -> bool {
        self.scaling != Scaling::None || self.c_m != 1.0 || self.c_q != 1.0
    }
}

/// Decodes and checks.
pub fn check_bytes(data: &[u8]) {
    check(&decode(data));
}
