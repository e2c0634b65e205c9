//! The certificate of an MLCP answer, recomputed from the original data:
//! the equality residual `e = A u + C v + a` and the complementarity error
//! of `(v, w)`, each normwise and row by row (componentwise), in the
//! spirit of [`crate::Residual`] and with the same bar.

use serde::Serialize;

use crate::dense::amax;
use crate::residual::matrix_inf_norm_of;
use crate::{Mlcp, SOLVED_TOLERANCE};

/// How far `(u, v)` is from solving an [`Mlcp`].
///
/// `Solved` needs `natural <= tolerance` and `row_relative <= tolerance`
/// (1e-12 by default, [`crate::SOLVED_TOLERANCE`]), as for the LCP.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MlcpResidual {
    /// `max(equality, complementarity)`.
    pub natural: f64,
    /// `||A u + C v + a||_inf / (||a||_inf + ||A||_inf ||u||_inf +
    /// ||C||_inf ||v||_inf)` (0 / 0 is 0): the equality residual relative
    /// to the size of its terms.
    pub equality: f64,
    /// `||min(v, w)||_inf / s` with `s = max(||b||_inf, ||D||_inf
    /// ||u||_inf)` (u enters w as a part of its constant term), or
    /// `||B||_inf ||v||_inf` when that is 0, or 1: for `n = 0` exactly the
    /// LCP's [`crate::Residual::natural`].
    pub complementarity: f64,
    /// The row-relative error: each equality row `|e_i|` against the sum
    /// of the absolute values of its terms, and for the complementarity
    /// rows the measure of [`crate::Residual::row_relative`] (each `w_i`
    /// against its terms, each `v_i` against the size that changes no row
    /// by more than its terms). In `[0, 1]`.
    pub row_relative: f64,
    /// Siconos' `mlcp_compute_error` measure (the larger of the equality
    /// error `||e||_2 / (1 + ||a||_2)` and the complementarity error
    /// `sum (v^-, w^-, v^+ w^+) / (1 + ||w||_2)`, each divided by one plus
    /// its norm once more, as Siconos does), for comparison with its suite.
    pub siconos: f64,
    /// `min_i v_i` (`+inf` for m = 0).
    pub min_v: f64,
    /// `min_i w_i` (`+inf` for m = 0).
    pub min_w: f64,
    /// `max_i |v_i w_i|`.
    pub max_complementarity: f64,
}

impl MlcpResidual {
    /// The residual of `(u, v)` with `A u + C v + a` and `w` recomputed in
    /// about twice the working precision.
    pub fn of(p: &Mlcp, u: &[f64], v: &[f64]) -> Self {
        if u.len() != p.n() || v.len() != p.m() || u.iter().chain(v).any(|x| !x.is_finite()) {
            let nan = f64::NAN;
            return Self {
                natural: nan,
                equality: nan,
                complementarity: nan,
                row_relative: nan,
                siconos: nan,
                min_v: nan,
                min_w: nan,
                max_complementarity: nan,
            };
        }
        let y = p.affine_accurate(u, v);
        Self::of_values(p, u, v, &y)
    }

    /// The residual from `y = M z + q` (equality rows, then w).
    pub(crate) fn of_values(p: &Mlcp, u: &[f64], v: &[f64], y: &[f64]) -> Self {
        let (n, m) = (p.n(), p.m());
        let mat = p.dense();
        let q = p.q();
        let (e, w) = y.split_at(n);
        // Block norms.
        let block_norm =
            |r0: usize, r1: usize, c0: usize, c1: usize| matrix_inf_norm_of(mat, r0..r1, c0..c1);
        let norm_a = block_norm(0, n, 0, n);
        let norm_c = block_norm(0, n, n, n + m);
        let norm_d = block_norm(n, n + m, 0, n);
        let norm_b = block_norm(n, n + m, n, n + m);
        let (u_inf, v_inf) = (amax(u), amax(v));
        let ratio = |x: f64, s: f64| if x > 0.0 { x / s } else { 0.0 };
        let eq_scale = amax(&q[..n]) + norm_a * u_inf + norm_c * v_inf;
        let equality = ratio(amax(e), eq_scale);
        let mut nat = 0.0_f64;
        let (mut min_v, mut min_w, mut comp) = (f64::INFINITY, f64::INFINITY, 0.0_f64);
        for (&vi, &wi) in v.iter().zip(w) {
            nat = nat.max(vi.min(wi).abs());
            min_v = min_v.min(vi);
            min_w = min_w.min(wi);
            comp = comp.max((vi * wi).abs());
        }
        let mut c_scale = amax(&q[n..]).max(norm_d * u_inf);
        if !(c_scale > 0.0 && c_scale.is_finite()) {
            c_scale = norm_b * v_inf;
        }
        if !(c_scale > 0.0 && c_scale.is_finite()) {
            c_scale = 1.0;
        }
        let complementarity = nat / c_scale;
        Self {
            natural: equality.max(complementarity),
            equality,
            complementarity,
            row_relative: row_relative(p, u, v, y),
            siconos: siconos_error(q, n, e, v, w),
            min_v,
            min_w,
            max_complementarity: comp,
        }
    }

    /// Whether the residual meets [`SOLVED_TOLERANCE`].
    pub fn is_solved(&self) -> bool {
        self.is_solved_to(SOLVED_TOLERANCE)
    }

    /// Whether `natural <= tolerance` and `row_relative <= tolerance`
    /// (false for NaN).
    pub fn is_solved_to(&self, tolerance: f64) -> bool {
        self.natural <= tolerance && self.row_relative <= tolerance
    }
}

/// Siconos' `mlcp_compute_error` (with blocks `[0, n, n + m]`).
fn siconos_error(q: &[f64], n: usize, e: &[f64], v: &[f64], w: &[f64]) -> f64 {
    let norm2 = crate::dense::norm2;
    let error_e = norm2(e);
    let norm_e = 1.0 + norm2(&q[..n]);
    let mut error_i = 0.0;
    for (&zi, &wi) in v.iter().zip(w) {
        if zi < 0.0 {
            error_i += -zi;
            if wi < 0.0 {
                error_i += zi * wi;
            }
        }
        if wi < 0.0 {
            error_i += -wi;
        }
        if zi > 0.0 && wi > 0.0 {
            error_i += zi * wi;
        }
    }
    let norm_i = 1.0 + norm2(w);
    if error_i / norm_i >= error_e / norm_e {
        error_i / (1.0 + norm_i)
    } else {
        error_e / (1.0 + norm_e)
    }
}

/// [`MlcpResidual::row_relative`].
fn row_relative(p: &Mlcp, u: &[f64], v: &[f64], y: &[f64]) -> f64 {
    let (n, m) = (p.n(), p.m());
    let mat = p.dense();
    let z: Vec<f64> = u.iter().chain(v).copied().collect();
    // s_i = |q_i| + sum_j |M_ij| |z_j|, column by column.
    let mut s: Vec<f64> = p.q().iter().map(|x| x.abs()).collect();
    for (j, &zj) in z.iter().enumerate() {
        let a = zj.abs();
        if a > 0.0 {
            for (si, mij) in s.iter_mut().zip(mat.col(j)) {
                *si += mij.abs() * a;
            }
        }
    }
    let ratio = |x: f64, size: f64| if x > 0.0 { (x / size).min(1.0) } else { 0.0 };
    let mut worst = (0..n)
        .map(|i| ratio(y[i].abs(), s[i]))
        .fold(0.0_f64, f64::max);
    for k in 0..m {
        let (i, vi, wi) = (n + k, v[k], y[n + k]);
        worst = worst.max(ratio(-wi, s[i]));
        if vi < 0.0 || (vi > 0.0 && ratio(wi, s[i]) > worst) {
            // t_i: the size of v_i that changes no row by more than its terms.
            let t = mat
                .col(i)
                .iter()
                .zip(&s)
                .filter(|(mki, _)| **mki != 0.0)
                .map(|(mki, sk)| sk / mki.abs())
                .fold(f64::INFINITY, f64::min);
            let e = ratio(-vi, t).max(ratio(vi, t).min(ratio(wi, s[i])));
            worst = worst.max(e);
        }
    }
    worst
}
