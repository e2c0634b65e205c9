//! The principal pivot that turns an MLCP into an LCP.
//!
//! Let `E` be the free indices (u) and `J` a set of complementary ones,
//! `P = E + J`, `R` the other complementary indices, and `y = M z + q`
//! (`y_E = 0`, `y_R = w_R`, `y_J = w_J`). When `K = M_PP` is nonsingular,
//!
//! ```text
//! z_P = K^-1 (y_P - M_PR v_R - q_P)
//! w_R = M_RP z_P + M_RR v_R + q_R
//! ```
//!
//! expresses the basic `(u, v_J, w_R)` through `(w_J, v_R)`: an LCP of
//! size m in the pairs `(w_J, v_J)` and `(v_R, w_R)` (Cottle, Pang and
//! Stone Sec. 2.3, the principal pivot transform). `J = {}` is the Schur
//! complement `B - D A^-1 C`; when A is singular (A = 0 with C of full
//! row rank: a force-controlled rigid body) some `J` with `|J| >= n`
//! makes `K` nonsingular. The transform keeps the P property, and keeps
//! positive semidefiniteness when `M` is PSD up to the sign of the free
//! rows and columns (for instance `[0 C; C^T B]` with B PSD: negate the
//! equality rows), so the LCP methods keep their guarantees.

use crate::dense::{amax, Dense, Lu};
use crate::residual::accurate_affine;
use crate::{Lcp, Mlcp};

/// Steps of iterative refinement (residuals in about double precision)
/// when recovering `z_P`.
const REFINEMENT_STEPS: usize = 3;
/// Pivots at or below this times `max |K|` count as zero when estimating
/// the rank of `K` (choosing `J`).
const RANK_TOLERANCE: f64 = 1e3 * f64::EPSILON;
/// Indices `J` beyond `n` that the greedy choice may add.
const EXTRA_ADDITIONS: usize = 8;

/// An MLCP pivoted on `P = E + J`, with the LCP that remains.
pub(crate) struct Pivoted {
    /// `in_j[k]`: complementary index k is in J.
    pub(crate) in_j: Vec<bool>,
    /// The full indices of P (0..n, then n + k for k in J).
    p_idx: Vec<usize>,
    /// `K = M_PP`.
    k: Dense,
    lu: Lu,
    /// `||K||_inf ||K^-1||_inf`.
    pub(crate) condition: f64,
    /// The LCP in `(w_J, v_R)`; `None` when m = 0.
    pub(crate) lcp: Option<Lcp>,
}

/// `K = M_PP` factorised, with its condition estimate.
fn factor(p: &Mlcp, p_idx: &[usize]) -> (Dense, Lu, f64) {
    let mat = p.dense();
    let k = Dense::from_fn(p_idx.len(), p_idx.len(), |r, c| mat[(p_idx[r], p_idx[c])]);
    let lu = Lu::new(k.clone());
    let inv_norm = lu.inverse().map_or(f64::INFINITY, |inv| inf_norm(&inv));
    let condition = if p_idx.is_empty() {
        1.0
    } else {
        inf_norm(&k) * inv_norm
    };
    (k, lu, condition)
}

fn inf_norm(a: &Dense) -> f64 {
    crate::residual::matrix_inf_norm_of(a, 0..a.nrows(), 0..a.ncols())
}

/// The full indices of `P = E + J`.
fn p_indices(n: usize, in_j: &[bool]) -> Vec<usize> {
    (0..n)
        .chain(
            in_j.iter()
                .enumerate()
                .filter(|(_, &b)| b)
                .map(|(k, _)| n + k),
        )
        .collect()
}

/// Solves `K x = rhs` with refinement; `None` when not finite.
fn solve_refined(k: &Dense, lu: &Lu, rhs: &[f64]) -> Option<Vec<f64>> {
    let mut x = lu.solve(rhs)?;
    let minus: Vec<f64> = rhs.iter().map(|v| -v).collect();
    for _ in 0..REFINEMENT_STEPS {
        // r = K x - rhs, in about double precision.
        let r = accurate_affine(k, &x, &minus);
        if amax(&r) == 0.0 {
            break;
        }
        let neg: Vec<f64> = r.iter().map(|v| -v).collect();
        let dx = lu.solve(&neg)?;
        for (xi, di) in x.iter_mut().zip(&dx) {
            *xi += di;
        }
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

impl Pivoted {
    /// Pivots `p` on `E + J`; refused when `K` is singular or its
    /// condition estimate exceeds `max_condition`.
    pub(crate) fn new(p: &Mlcp, in_j: &[bool], max_condition: f64) -> Option<Self> {
        let (n, m) = (p.n(), p.m());
        let p_idx = p_indices(n, in_j);
        let (k, lu, condition) = factor(p, &p_idx);
        if condition.is_nan() || condition > max_condition {
            return None;
        }
        let mat = p.dense();
        let q = p.q();
        let mut pos = vec![usize::MAX; m];
        for (t, &i) in p_idx.iter().enumerate().skip(n) {
            pos[i - n] = t;
        }
        let np = p_idx.len();
        // Row i of M restricted to P, times y.
        let row_dot = |i: usize, y: &[f64]| -> f64 {
            p_idx.iter().zip(y).map(|(&c, yc)| mat[(i, c)] * yc).sum()
        };
        let mut red = Dense::zeros(m, m);
        for g in 0..m {
            let rhs: Vec<f64> = if in_j[g] {
                (0..np)
                    .map(|t| if t == pos[g] { 1.0 } else { 0.0 })
                    .collect()
            } else {
                p_idx.iter().map(|&r| mat[(r, n + g)]).collect()
            };
            let y = solve_refined(&k, &lu, &rhs)?;
            for i in 0..m {
                red[(i, g)] = match (in_j[i], in_j[g]) {
                    (true, true) => y[pos[i]],
                    (true, false) => -y[pos[i]],
                    (false, true) => row_dot(n + i, &y),
                    (false, false) => mat[(n + i, n + g)] - row_dot(n + i, &y),
                };
            }
        }
        let q_p: Vec<f64> = p_idx.iter().map(|&r| q[r]).collect();
        let yq = solve_refined(&k, &lu, &q_p)?;
        let red_q: Vec<f64> = (0..m)
            .map(|i| {
                if in_j[i] {
                    -yq[pos[i]]
                } else {
                    q[n + i] - row_dot(n + i, &yq)
                }
            })
            .collect();
        let lcp = if m == 0 {
            None
        } else {
            Some(Lcp::from_dense(red, red_q).ok()?)
        };
        Some(Self {
            in_j: in_j.to_vec(),
            p_idx,
            k,
            lu,
            condition,
            lcp,
        })
    }

    /// `(u, v)` from the LCP's answer `z'` (empty for m = 0), with
    /// `z_P` recomputed from the original data.
    pub(crate) fn recover(&self, p: &Mlcp, z: &[f64]) -> Option<(Vec<f64>, Vec<f64>)> {
        let (n, m) = (p.n(), p.m());
        let mat = p.dense();
        let q = p.q();
        // v_R = z'_R; y_P = (0, w_J) with w_J = z'_J.
        let v_r: Vec<(usize, f64)> = (0..m)
            .filter(|&k| !self.in_j[k])
            .map(|k| (n + k, z[k].max(0.0)))
            .collect();
        let rhs: Vec<f64> = self
            .p_idx
            .iter()
            .map(|&r| {
                let y = if r >= n { z[r - n].max(0.0) } else { 0.0 };
                y - q[r] - v_r.iter().map(|&(c, vc)| mat[(r, c)] * vc).sum::<f64>()
            })
            .collect();
        let x_p = solve_refined(&self.k, &self.lu, &rhs)?;
        let mut u = vec![0.0; n];
        let mut v = vec![0.0; m];
        for (&r, &x) in self.p_idx.iter().zip(&x_p) {
            if r < n {
                u[r] = x;
            } else {
                v[r - n] = x;
            }
        }
        for (c, vc) in v_r {
            v[c - n] = vc;
        }
        Some((u, v))
    }
}

/// `(u, v)` of the complementary basis with `v` basic on `in_j` (and
/// `w_J = 0`, `v_R = 0`), solved from the original data with refinement;
/// `None` when `K` is singular.
pub(crate) fn solve_on_active(p: &Mlcp, in_j: &[bool]) -> Option<(Vec<f64>, Vec<f64>)> {
    let (n, m) = (p.n(), p.m());
    let p_idx = p_indices(n, in_j);
    let (k, lu, _) = factor(p, &p_idx);
    let rhs: Vec<f64> = p_idx.iter().map(|&r| -p.q()[r]).collect();
    let x = solve_refined(&k, &lu, &rhs)?;
    let mut u = vec![0.0; n];
    let mut v = vec![0.0; m];
    for (&r, &xr) in p_idx.iter().zip(&x) {
        if r < n {
            u[r] = xr;
        } else {
            v[r - n] = xr.max(0.0);
        }
    }
    Some((u, v))
}

/// The rank deficiency `|P| - rank(K)` of the pivot set `in_j`.
fn deficiency(p: &Mlcp, in_j: &[bool]) -> usize {
    let p_idx = p_indices(p.n(), in_j);
    let mat = p.dense();
    let k = Dense::from_fn(p_idx.len(), p_idx.len(), |r, c| mat[(p_idx[r], p_idx[c])]);
    let tol = RANK_TOLERANCE * k.amax().max(f64::MIN_POSITIVE);
    p_idx.len() - Lu::new(k).pivots_above(tol)
}

/// A pivot set that makes `K` nonsingular and conditioned below
/// `max_condition`: `start` itself when it does, otherwise `start` grown
/// greedily (each time by the index that lowers the rank deficiency of
/// `K` most, at most `n + 8` additions), then every index.
pub(crate) fn choose(p: &Mlcp, start: &[bool], max_condition: f64) -> Option<Pivoted> {
    let m = p.m();
    let mut in_j = start.to_vec();
    if let Some(piv) = Pivoted::new(p, &in_j, max_condition) {
        return Some(piv);
    }
    for _ in 0..p.n() + EXTRA_ADDITIONS {
        let mut best: Option<(usize, usize)> = None;
        for g in 0..m {
            if in_j[g] {
                continue;
            }
            in_j[g] = true;
            let d = deficiency(p, &in_j);
            in_j[g] = false;
            if best.is_none_or(|(_, bd)| d < bd) {
                best = Some((g, d));
            }
        }
        let Some((g, d)) = best else { break };
        in_j[g] = true;
        if d == 0 {
            if let Some(piv) = Pivoted::new(p, &in_j, max_condition) {
                return Some(piv);
            }
        }
    }
    Pivoted::new(p, &vec![true; m], max_condition)
}
