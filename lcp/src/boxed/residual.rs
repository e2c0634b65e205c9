//! The certificate of a boxed LCP answer, in the spirit of
//! [`crate::Residual`] and with the same bar.

use serde::Serialize;

use crate::dense::amax;
use crate::residual::matrix_inf_norm_of;
use crate::{BoxedLcp, SOLVED_TOLERANCE};

/// How far `z` is from solving a [`BoxedLcp`].
///
/// `Solved` needs `natural <= tolerance` and `row_relative <= tolerance`
/// (1e-12 by default). For `lo = 0`, `hi = +inf` both are exactly those
/// of [`crate::Residual`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BoxedResidual {
    /// `||z - mid(lo, hi, z - w)||_inf / ||q||_inf` (the natural map of
    /// the box; for `q = 0` relative to `||M||_inf ||z||_inf`, then 1).
    pub natural: f64,
    /// The row-relative error: for each i the smallest of the relative
    /// moves that would satisfy its condition, each `w_i` against the
    /// terms summed into it (`s_i = |q_i| + sum_j |M_ij| |z_j|`) and each
    /// distance of `z_i` to a bound against `t_i = min_k s_k / |M_ki|`:
    /// a bound violation `/ t_i`; `w_i > 0` above `lo_i`:
    /// `min(w_i / s_i, (z_i - lo_i) / t_i)`; `w_i < 0` below `hi_i`:
    /// `min(-w_i / s_i, (hi_i - z_i) / t_i)`. In `[0, 1]`.
    pub row_relative: f64,
    /// Siconos' `relay_compute_error`:
    /// `||mid(lo, hi, z - w) - z||_2 / (||q||_2 + 1)`.
    pub siconos: f64,
    /// The largest violation of a bound, `max(lo - z, z - hi, 0)`.
    pub bound_violation: f64,
}

impl BoxedResidual {
    /// The residual of `z`, with `w` recomputed in about twice the
    /// working precision.
    pub fn of(p: &BoxedLcp, z: &[f64]) -> Self {
        if z.len() != p.dim() || z.iter().any(|v| !v.is_finite()) {
            let nan = f64::NAN;
            return Self {
                natural: nan,
                row_relative: nan,
                siconos: nan,
                bound_violation: nan,
            };
        }
        let w = p.w_accurate(z);
        if w.iter().any(|v| !v.is_finite()) {
            // `M z` overflowed (bounds near the largest double): no
            // certificate, whatever the clamps below would say of inf.
            let inf = f64::INFINITY;
            return Self {
                natural: inf,
                row_relative: inf,
                siconos: inf,
                bound_violation: 0.0,
            };
        }
        let (lo, hi) = (p.lo(), p.hi());
        let mut nat = 0.0_f64;
        let mut two = 0.0_f64;
        let mut viol = 0.0_f64;
        for i in 0..z.len() {
            // `z - mid(lo, hi, z - w)` as `-mid(lo - z, hi - z, -w)`: the
            // same in exact arithmetic, but `z - w` rounds to `z` where
            // |z| is 2^53 times |w| (a bound of 1e17 against w = -1), and
            // the residual of a wrong bound read 0.
            let r = -(-w[i]).clamp(lo[i] - z[i], hi[i] - z[i]);
            nat = nat.max(r.abs());
            two += r * r;
            viol = viol.max(lo[i] - z[i]).max(z[i] - hi[i]);
        }
        let q_inf = amax(p.q());
        let scale = if q_inf > 0.0 {
            q_inf
        } else {
            let n = p.dim();
            let s = matrix_inf_norm_of(p.dense(), 0..n, 0..n) * amax(z);
            if s > 0.0 && s.is_finite() {
                s
            } else {
                1.0
            }
        };
        Self {
            natural: nat / scale,
            row_relative: row_relative(p, z, &w),
            siconos: two.sqrt() / (crate::dense::norm2(p.q()) + 1.0),
            bound_violation: viol,
        }
    }

    /// Whether the residual meets [`SOLVED_TOLERANCE`].
    pub fn is_solved(&self) -> bool {
        self.is_solved_to(SOLVED_TOLERANCE)
    }

    /// Whether `natural <= tolerance` and `row_relative <= tolerance`.
    pub fn is_solved_to(&self, tolerance: f64) -> bool {
        self.natural <= tolerance && self.row_relative <= tolerance
    }
}

/// [`BoxedResidual::row_relative`].
fn row_relative(p: &BoxedLcp, z: &[f64], w: &[f64]) -> f64 {
    let n = p.dim();
    let m = p.dense();
    let mut s: Vec<f64> = p.q().iter().map(|v| v.abs()).collect();
    for (j, &zj) in z.iter().enumerate() {
        let a = zj.abs();
        if a > 0.0 {
            for (si, mij) in s.iter_mut().zip(m.col(j)) {
                *si += mij.abs() * a;
            }
        }
    }
    // x / size for x > 0 (0 / 0 and x / inf are 0), at most 1.
    let ratio = |x: f64, size: f64| if x > 0.0 { (x / size).min(1.0) } else { 0.0 };
    let t_of = |i: usize| {
        m.col(i)
            .iter()
            .zip(&s)
            .filter(|(mki, _)| **mki != 0.0)
            .map(|(mki, sk)| sk / mki.abs())
            .fold(f64::INFINITY, f64::min)
    };
    let (lo, hi) = (p.lo(), p.hi());
    let mut worst = 0.0_f64;
    for i in 0..n {
        let (zi, wi) = (z[i], w[i]);
        let below = lo[i] - zi;
        let above = zi - hi[i];
        let e = if below > 0.0 || above > 0.0 {
            ratio(below.max(above), t_of(i))
        } else if wi > 0.0 {
            let e_w = ratio(wi, s[i]);
            if e_w <= worst {
                continue;
            }
            e_w.min(ratio(zi - lo[i], t_of(i)))
        } else if wi < 0.0 {
            let e_w = ratio(-wi, s[i]);
            if e_w <= worst {
                continue;
            }
            e_w.min(ratio(hi[i] - zi, t_of(i)))
        } else {
            0.0
        };
        worst = worst.max(e);
    }
    worst
}
