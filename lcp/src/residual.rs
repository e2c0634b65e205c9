//! The one residual by which every solver, test, bench and frontend judges an
//! answer, so that "solved" means the same thing everywhere.

use serde::Serialize;

use crate::{Lcp, LcpError};

/// The bar for [`crate::LcpStatus::Solved`]: `r <= SOLVED_TOLERANCE`.
pub const SOLVED_TOLERANCE: f64 = 1e-12;

/// How far `z` is from solving an LCP.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Residual {
    /// `r = ||min(z, w)||_inf / ||q||_inf`: the natural-map error relative
    /// to the data (for `q = 0`, relative to `||M||_inf ||z||_inf`). Zero
    /// exactly at a solution. No absolute floor: on data scaled by 1e-150,
    /// `z = 0` does not pass.
    pub natural: f64,
    /// Siconos' measure `||min(z, w)||_2 / ||q||_2` (with `||q||_2 = 0`
    /// replaced by 1), reported for comparison with its test suite.
    pub siconos: f64,
    /// `min_i z_i` (negative means infeasible).
    pub min_z: f64,
    /// `min_i w_i` (negative means infeasible).
    pub min_w: f64,
    /// `max_i |z_i w_i|` (complementarity).
    pub max_complementarity: f64,
    /// The row-relative (componentwise) error, unchanged when rows or
    /// columns of the data are scaled: `max_i` of `w_i^- / s_i`,
    /// `z_i^- / t_i` and `min(z_i^+ / t_i, w_i^+ / s_i)`, where
    /// `s_i = |q_i| + sum_j |M_ij| |z_j|` is the size of the terms summed
    /// into `w_i` and `t_i = min_k s_k / |M_ki|` the size of `z_i` that
    /// changes no `w_k` by more than its own terms. In `[0, 1]`; it sees
    /// a component lost in a row that is tiny beside the others, which the
    /// normwise `natural` cannot.
    pub row_relative: f64,
}

impl Residual {
    /// The residual of `z` for `lcp`, with `w = M z + q` recomputed here.
    pub fn of(lcp: &Lcp, z: &[f64]) -> Self {
        let w = lcp.w_of(z);
        Self::of_pair(lcp, z, &w)
    }

    /// The residual of a pair `(z, w)`; `w` must be `M z + q`.
    pub fn of_pair(lcp: &Lcp, z: &[f64], w: &[f64]) -> Self {
        let m = lcp.dense();
        Self::of_pair_by(lcp.q(), z, w, || matrix_inf_norm(lcp), &|j: usize| m.col(j))
    }

    /// [`Residual::of_pair`] for `LCP(q, M)` with M given by `col` (column
    /// j of M, asked for only where `z_j != 0`) and `inf_norm` (`||M||_inf`,
    /// asked for only when `q = 0`).
    pub(crate) fn of_pair_by<'m>(
        q: &[f64],
        z: &[f64],
        w: &[f64],
        inf_norm: impl FnOnce() -> f64,
        col: &dyn Fn(usize) -> &'m [f64],
    ) -> Self {
        let mut inf = 0.0_f64;
        let mut two = 0.0_f64;
        let mut min_z = f64::INFINITY;
        let mut min_w = f64::INFINITY;
        let mut comp = 0.0_f64;
        // f64::max/min drop NaN: a NaN anywhere must make every measure NaN.
        let mut saw_nan = z.len() != w.len() || z.len() != q.len();
        for (&zi, &wi) in z.iter().zip(w.iter()) {
            if zi.is_nan() || wi.is_nan() {
                saw_nan = true;
                continue;
            }
            let nat = zi.min(wi);
            inf = inf.max(nat.abs());
            two += nat * nat;
            min_z = min_z.min(zi);
            min_w = min_w.min(wi);
            comp = comp.max((zi * wi).abs());
        }
        if saw_nan {
            let nan = f64::NAN;
            return Self {
                natural: nan,
                siconos: nan,
                min_z: nan,
                min_w: nan,
                max_complementarity: nan,
                row_relative: nan,
            };
        }
        let q_inf = crate::dense::amax(q);
        let q_two = crate::dense::norm2(q);
        // Relative to the data, with no absolute floor: z = 0 cannot pass
        // on tiny data. With q = 0 the scale is ||M||_inf ||z||_inf (and 1
        // when that is 0 too: then w = M z, and r = 0 unless z < 0).
        let scale = if q_inf > 0.0 {
            q_inf
        } else {
            let s = inf_norm() * crate::dense::amax(z);
            if s > 0.0 && s.is_finite() {
                s
            } else {
                1.0
            }
        };
        Self {
            natural: inf / scale,
            siconos: two.sqrt() / if q_two > 0.0 { q_two } else { 1.0 },
            min_z,
            min_w,
            max_complementarity: comp,
            row_relative: row_relative(q, z, w, col),
        }
    }

    /// The residual with `w = M z + q` computed in about twice the working
    /// precision (error-free products and sums, Ogita-Rump-Oishi Dot2), so
    /// that a huge `z` cannot pass the bar through rounding alone. Used by
    /// the enumeration oracle, which must never return a non-solution.
    pub fn of_accurate(lcp: &Lcp, z: &[f64]) -> Self {
        Self::of_pair(lcp, z, &accurate_w(lcp, z))
    }

    /// Whether the residual meets [`SOLVED_TOLERANCE`].
    pub fn is_solved(&self) -> bool {
        self.is_solved_to(SOLVED_TOLERANCE)
    }

    /// Whether the residual meets the bar: `natural <= tolerance` and
    /// `row_relative <= tolerance` (false for NaN). The second part makes
    /// the bar blind to neither a tiny row nor a tiny column: an answer
    /// that is exact for the big rows but wrong in a row 1e-22 the size of
    /// the others is not `Solved`.
    pub fn is_solved_to(&self, tolerance: f64) -> bool {
        self.natural <= tolerance && self.row_relative <= tolerance
    }
}

/// Checks a "solved" tolerance: finite and in (0, 1). `field` names the
/// setting in the error.
pub(crate) fn validate_tolerance(field: &'static str, tolerance: f64) -> Result<(), LcpError> {
    if tolerance > 0.0 && tolerance < 1.0 {
        Ok(())
    } else {
        Err(LcpError::InvalidSetting {
            field,
            reason: format!("{tolerance} is not in (0, 1)"),
        })
    }
}

/// [`Residual::row_relative`] of `(z, w)` (finite, `w = M z + q`).
/// `col(j)` is column j of M, asked for only where `z_j != 0`.
fn row_relative<'m>(q: &[f64], z: &[f64], w: &[f64], col: &dyn Fn(usize) -> &'m [f64]) -> f64 {
    let n = q.len();
    // s_i = |q_i| + sum_j |M_ij| |z_j|, column by column (contiguous).
    let mut s: Vec<f64> = q.iter().map(|v| v.abs()).collect();
    for (j, &zj) in z.iter().enumerate() {
        let a = zj.abs();
        if a > 0.0 {
            for (si, mij) in s.iter_mut().zip(col(j)) {
                *si += mij.abs() * a;
            }
        }
    }
    // 0 / 0 (an empty row, or z_i = 0 in an empty column) is 0.
    let ratio = |x: f64, size: f64| if x > 0.0 { x / size } else { 0.0 };
    // w_i^- / s_i first: it needs no t_i.
    let mut worst = w
        .iter()
        .zip(&s)
        .map(|(&wi, &si)| ratio(-wi, si).min(1.0))
        .fold(0.0_f64, f64::max);
    for i in 0..n {
        let (zi, wi) = (z[i], w[i]);
        // t_i (a pass over column i) matters only for z_i < 0, or for
        // z_i > 0 when w_i^+ / s_i could raise the worst so far.
        if zi < 0.0 || (zi > 0.0 && ratio(wi, s[i]) > worst) {
            let t = col(i)
                .iter()
                .zip(&s)
                .filter(|(mki, _)| **mki != 0.0)
                .map(|(mki, sk)| sk / mki.abs())
                .fold(f64::INFINITY, f64::min);
            let e = ratio(-zi, t).max(ratio(zi, t).min(ratio(wi, s[i])));
            worst = worst.max(e.min(1.0));
        }
    }
    worst
}

/// `||M||_inf`, the largest row sum of `|M_ij|`.
pub(crate) fn matrix_inf_norm(lcp: &Lcp) -> f64 {
    let m = lcp.dense();
    (0..lcp.dim())
        .map(|i| (0..lcp.dim()).map(|j| m[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// The largest row sum of `|m_ij|` over the block `rows x cols` of `m`.
pub(crate) fn matrix_inf_norm_of(
    m: &crate::dense::Dense,
    rows: std::ops::Range<usize>,
    cols: std::ops::Range<usize>,
) -> f64 {
    rows.map(|i| cols.clone().map(|j| m[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// `w = M z + q` in about twice the working precision, then rounded.
pub(crate) fn accurate_w(lcp: &Lcp, z: &[f64]) -> Vec<f64> {
    accurate_affine(lcp.dense(), z, lcp.q())
}

/// `m x + q` (`m` of any shape, `x` of `m.ncols()`, `q` of `m.nrows()`
/// entries) in about twice the working precision, then rounded.
///
/// The error of each product `a z_j` is `fma(a, z_j, -p)`, or the same
/// number by Dekker's exact product (Veltkamp's split into 26-bit halves)
/// where the target has no FMA instruction and `mul_add` would be a
/// library call per entry: both are exactly `a z_j - fl(a z_j)` whenever
/// the split does not overflow and the product does not underflow (below
/// about 2^-969, where both round the error term at the subnormal level).
/// An overflowing split shows as a non-finite sum, and the FMA form is then
/// used for the whole vector.
pub(crate) fn accurate_affine(m: &crate::dense::Dense, z: &[f64], q: &[f64]) -> Vec<f64> {
    if !cfg!(target_feature = "fma") {
        let w = dot2_columns::<true>(m, z, q);
        if w.iter().all(|v| v.is_finite()) {
            return w;
        }
    }
    dot2_columns::<false>(m, z, q)
}

/// Veltkamp's split of `x` into a high part of 26 bits and the rest.
#[inline]
fn split(x: f64) -> (f64, f64) {
    const FACTOR: f64 = 134_217_729.0; // 2^27 + 1
    let c = FACTOR * x;
    let hi = c - (c - x);
    (hi, x - hi)
}

/// [`accurate_affine`] with the product errors by Dekker's split
/// (`DEKKER`) or by `mul_add`.
fn dot2_columns<const DEKKER: bool>(m: &crate::dense::Dense, z: &[f64], q: &[f64]) -> Vec<f64> {
    let n = m.nrows();
    // Every row's Dot2 sum advanced column by column (M is column-major, so
    // the reads are contiguous); for each row the operations and their order
    // over j are those of a row-wise loop, hence the same result.
    let mut s: Vec<f64> = q.to_vec();
    let mut c = vec![0.0_f64; n];
    // A zero z_j adds nothing (products and error terms are zeros), so its
    // column is skipped: O(n nnz(z)) work, e.g. for contact answers with a
    // few active rows.
    for (j, &zj) in z.iter().enumerate().take(m.ncols()) {
        if zj == 0.0 {
            continue;
        }
        let (zh, zl) = split(zj);
        for (si, (ci, &a)) in s.iter_mut().zip(c.iter_mut().zip(m.col(j))) {
            let p = a * zj;
            let pe = if DEKKER {
                let (ah, al) = split(a);
                al * zl - (((p - ah * zh) - al * zh) - ah * zl)
            } else {
                a.mul_add(zj, -p)
            };
            let t = *si + p;
            let bp = t - *si;
            let se = (*si - (t - bp)) + (p - bp);
            *si = t;
            *ci += pe + se;
        }
    }
    s.iter().zip(&c).map(|(si, ci)| si + ci).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// LCP(q, M) with M = [[2, 1], [1, 2]] (solution z = (4/3, 7/3)) and
    /// its second row scaled by `d`.
    fn scaled(d: f64) -> Lcp {
        Lcp::from_rows(2, &[2.0, 1.0, d, 2.0 * d], &[-5.0, -6.0 * d]).unwrap()
    }

    #[test]
    fn row_relative_sees_a_lost_component_in_a_tiny_row() {
        let exact = [4.0 / 3.0, 7.0 / 3.0];
        // z_1 lost: row 1 is 1e-22 of row 0, so the normwise r is tiny;
        // w_1 = -3.5e-22 against s_1 = 8.5e-22: row-relative 0.41.
        let lost = [2.5, 0.0];
        let tiny = scaled(1e-22);
        let r = Residual::of_accurate(&tiny, &lost);
        assert!(r.natural < 1e-20, "{:e}", r.natural);
        assert!(r.row_relative > 0.4, "{:e}", r.row_relative);
        assert!(!r.is_solved());
        assert!(Residual::of_accurate(&tiny, &exact).is_solved());
    }

    #[test]
    fn row_relative_is_unchanged_by_row_and_column_scaling() {
        let z = [1.3, 2.4];
        let base = Residual::of_accurate(&scaled(1.0), &z).row_relative;
        // Rows scaled by 2^-70, columns by 2^40 (z by 2^-40): exact in f64.
        let (d, c) = (2f64.powi(-70), 2f64.powi(40));
        let lcp = Lcp::from_rows(
            2,
            &[2.0 * c, 1.0 * c, d * c, 2.0 * d * c],
            &[-5.0, -6.0 * d],
        )
        .unwrap();
        let zs = [z[0] / c, z[1] / c];
        let other = Residual::of_accurate(&lcp, &zs).row_relative;
        assert!(base > 0.0);
        assert!(
            (other - base).abs() <= 1e-15 * base,
            "{other:e} vs {base:e}"
        );
    }

    #[test]
    fn dekker_and_fma_product_errors_agree_bit_for_bit() {
        let n = 7;
        let m = crate::dense::Dense::from_fn(n, n, |i, j| {
            let k = (i * 13 + j * 7 + 3) % 17;
            (k as f64 - 8.0) / 3.0 * 10f64.powi((i as i32 % 5) * 20 - 40)
        });
        let z: Vec<f64> = (0..n).map(|j| (j as f64 + 0.1) / 7.0).collect();
        let q: Vec<f64> = (0..n).map(|i| -(i as f64) / 11.0).collect();
        let a = dot2_columns::<true>(&m, &z, &q);
        let b = dot2_columns::<false>(&m, &z, &q);
        assert_eq!(a, b);
        // A split that overflows falls back to the FMA form.
        let big = crate::dense::Dense::from_fn(1, 1, |_, _| 1e300);
        let w = accurate_affine(&big, &[2.0], &[0.0]);
        assert_eq!(w, vec![2e300]);
    }

    #[test]
    fn a_z_of_the_wrong_length_is_nan_not_a_panic() {
        let r = Residual::of_pair(&scaled(1.0), &[1.0], &[1.0]);
        assert!(r.natural.is_nan() && r.row_relative.is_nan());
    }
}
