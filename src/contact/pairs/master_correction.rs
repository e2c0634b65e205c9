//! The dual pairs' master correction ([`corrected_master`]): the smallest
//! change `E` of the pairs' exact master rows that gives a uniform traction
//! the master loads of the transfer rows and keeps each row's sum and its
//! measure of a field linear along the edge.
//!
//! "Smallest" is weighed by the size of each entry: `E` minimises
//! `sum_kj E_kj^2 / c_kj` with `c_kj = |ex_kj| + |tr_kj|` over the row's
//! largest, so `E_kj = c_kj (l_k alpha_j + beta_k + gamma_k s_kj)` on each
//! pair's pattern (`l_k = L_k / mean L_c`, `s_kj` the arc from pair `k`'s
//! node to master node `j` over the mean `L_c`). An entry of the rows'
//! geometric tails (the dual functions reach along the whole interface,
//! decaying geometrically) gets a correction as small as itself, so where
//! the tails are cut does not matter (at 1e-17, 1e-14 or 1e-12 of a row:
//! 2e-12 on `benches/two-blocks-friction-481`). Unweighted, the least-norm
//! answer spread over every entry the rows reached, so it changed by
//! 0.7-1.4 % with the cut and the rows had to be global (`O(n^2)`).
//!
//! The conditions are the symmetric positive semi-definite system
//! `A (alpha, beta, gamma) = r`, `A = sum_kj c_kj h_kj h_kj^T` with
//! `h_kj = l_k e_alpha_j + e_beta_k + s_kj e_gamma_k`. `A` is singular: on
//! every connected stretch of pairs (pairs joined through shared master
//! nodes) the vectors
//!
//! - `alpha_j = 1, beta_k = -l_k, gamma_k = 0` and
//! - `alpha_j = t_j, beta_k = -l_k t_k, gamma_k = -l_k` (`t` the arc
//!   coordinate along the stretch, `s_kj = t_j - t_k`)
//!
//! give `h_kj^T v = 0` on every entry. `r` need not be orthogonal to the
//! second (the transfer and exact rows measure a linear field differently),
//! so the answer is the least-squares one, `A lambda = P r` with `P` the
//! projection onto the range of `A`; `E` does not depend on which such
//! `lambda` is taken (the null space of `A` is that of the `h^T`).
//!
//! [`CorrectionSystem::by_elimination`] solves it in `O(n b^2)`: `r` is
//! projected off the null vectors above, each pair's `(beta_k, gamma_k)`
//! (a 2 x 2 block) is eliminated, leaving a system in `alpha` that is banded
//! in arc order; the null directions are fixed by setting `alpha` to zero
//! at the stretch's two ends, a banded Cholesky solves the rest, and two
//! steps of refinement on the defect follow. Where any step of that is not
//! sure (a pair whose pattern does not span two arc positions, a pivot that
//! is not clearly positive, a residual that is not at round-off: a null
//! space other than the one above), [`CorrectionSystem::by_svd`] solves the
//! dense system (`O((nj + 2 nk)^3)`: 31-37 s at 481 pairs).

use std::collections::BTreeMap;

use crate::contact::pairs::band::Band;
use crate::error::Error;
use crate::geometry::edge::ArcMap;
use crate::geometry::{Domain, Point};

/// A pair's master side before [`corrected_master`]: the transfer row
/// `tr` and the exact row `ex` (master node -> coefficient, both adding up
/// to 1), `L_c` and the slave node.
pub(super) type MasterRows = (BTreeMap<u32, f64>, BTreeMap<u32, f64>, f64, Point);

/// A Cholesky pivot below this fraction of its diagonal entry means the
/// pinned system is singular (a null direction the elimination does not
/// know): the SVD decides.
const PIVOT_RTOL: f64 = 1e-10;

/// A pair's 2 x 2 block `(beta_k, gamma_k)` with a determinant below this
/// fraction of `n_k sum s_kj^2` (its offsets all but equal) is singular:
/// the SVD decides.
const BLOCK_DET_RTOL: f64 = 1e-12;

/// The residual `||A lambda - P r||_inf` the elimination must reach,
/// relative to `||r||_inf`; otherwise the SVD decides.
const RESIDUAL_RTOL: f64 = 1e-10;

/// Refinement steps of each stretch's solve (each one solve with the same
/// system on the defect).
const REFINEMENTS: usize = 2;

/// The arc coordinates `t` of a stretch are consistent (`s_kj = t_j - t_k`)
/// to this fraction of the stretch's extent (round-off of the walk).
const ARC_RTOL: f64 = 1e-9;

/// The dual pairs' master side: each pair's exact row
/// `ex_kj = sum_p w_p psi_k(x_p) N_j(x_p') / L_c` (the master's shape
/// functions at the projections `x_p'` of the slave points) plus the
/// smallest correction `E` (least squares over the rows' joint pattern,
/// each entry weighed by its size: module docs) such that
///
/// - `sum_k L_k (ex + E)_kj = sum_k L_k tr_kj` for every master node `j`:
///   under a uniform traction the master gets the loads of the transfer
///   rows `tr` (the overlap transfer to its own cell-edge points, so its
///   own three-point rule where the edges coincide: a uniform pressure
///   stays exact with non-matching nodes);
/// - `sum_j E_kj = 0` and `sum_j E_kj s_j = 0` (`s_j` the master node's
///   arc length): a row still adds up to 1 (translations) and measures a
///   field linear along the edge as the exact row does.
///
/// The exact rows alone measure the master's motion where the slave
/// points are, but give a uniform pressure errors of 2 to 3.6 % on
/// non-matching nodes (the slave points' quadrature of the master's shape
/// functions is not the master's rule); the transfer rows alone sample the
/// master at its own cell points, off by up to half a master piece, which
/// a bending master turns into a beat of the two spacings
/// (`scenes/plate-hole-sandwich.toml`: 3.5 % against 0.8 % here). The
/// conditions are one symmetric, rank-deficient system (module docs).
pub(super) fn corrected_master(
    mrows: &[MasterRows],
    mnodes: &[Point],
    arc: &ArcMap,
    md: &Domain,
    me: usize,
) -> Result<Vec<BTreeMap<u32, f64>>, Error> {
    let system = CorrectionSystem::new(mrows, mnodes, arc, md, me);
    let correction = match system.by_elimination() {
        Some(e) => e,
        None => system.by_svd()?,
    };
    let out: Vec<BTreeMap<u32, f64>> = mrows
        .iter()
        .zip(&system.pattern)
        .zip(&correction)
        .map(|(((_, ex, _, _), pattern), e)| {
            let mut out = ex.clone();
            for (&j, &ekj) in pattern.iter().zip(e) {
                *out.entry(system.node_ids[j]).or_insert(0.0) += ekj;
            }
            out
        })
        .collect();
    Ok(out)
}

/// The correction's system in scale-free unknowns (lengths over the mean
/// `L_c`, arc lengths over the same).
pub(super) struct CorrectionSystem {
    /// The master node of each `alpha` unknown.
    node_ids: Vec<u32>,
    /// Per pair, its `alpha` unknowns (indices into `node_ids`), sorted.
    pattern: Vec<Vec<usize>>,
    /// Per pair and pattern entry, `s_kj`.
    offsets: Vec<Vec<f64>>,
    /// Per pair, `l_k`.
    weight: Vec<f64>,
    /// Per pair and pattern entry, the weight `c_kj` of the entry in the
    /// least-norm objective (`E_kj = c_kj (...)`).
    capacity: Vec<Vec<f64>>,
    /// The `alpha` part of `r`, `-sum_k l_k (ex - tr)_kj` (its `beta` and
    /// `gamma` parts are zero).
    rhs: Vec<f64>,
}

impl CorrectionSystem {
    fn new(mrows: &[MasterRows], mnodes: &[Point], arc: &ArcMap, md: &Domain, me: usize) -> Self {
        Self::from_rows(
            mrows,
            mnodes,
            |x| arc.of_point(md, me, x),
            |a, b| arc.centred_delta(a, b),
        )
    }

    /// The system of `mrows` with the arc length of a point `arc_of` and the
    /// arc from `a` to `b` `delta(a, b)`.
    fn from_rows(
        mrows: &[MasterRows],
        mnodes: &[Point],
        arc_of: impl Fn(Point) -> f64,
        delta: impl Fn(f64, f64) -> f64,
    ) -> Self {
        let nk = mrows.len();
        // Per row, its entries and their weights `|ex_kj| + |tr_kj|` over
        // the row's largest (entries of weight zero are not in the
        // pattern).
        let entries: Vec<Vec<(u32, f64)>> = mrows
            .iter()
            .map(|(tr, ex, _, _)| {
                let mut ids: Vec<u32> = tr.keys().chain(ex.keys()).copied().collect();
                ids.sort_unstable();
                ids.dedup();
                let c: Vec<(u32, f64)> = ids
                    .iter()
                    .map(|j| {
                        let size =
                            ex.get(j).map_or(0.0, |v| v.abs()) + tr.get(j).map_or(0.0, |v| v.abs());
                        (*j, size)
                    })
                    .filter(|e| e.1 > 0.0)
                    .collect();
                let top = c.iter().fold(0.0f64, |m, e| m.max(e.1));
                c.into_iter().map(|(j, v)| (j, v / top)).collect()
            })
            .collect();
        let mut local: BTreeMap<u32, usize> = BTreeMap::new();
        let mut node_ids = Vec::new();
        for row in &entries {
            for &(j, _) in row {
                local.entry(j).or_insert_with(|| {
                    node_ids.push(j);
                    node_ids.len() - 1
                });
            }
        }
        let lbar = mrows.iter().map(|r| r.2).sum::<f64>() / nk.max(1) as f64;
        let node_arc: Vec<f64> = node_ids
            .iter()
            .map(|&j| arc_of(mnodes[j as usize]))
            .collect();
        let mut pattern = Vec::with_capacity(nk);
        let mut offsets = Vec::with_capacity(nk);
        let mut capacity = Vec::with_capacity(nk);
        for (row, e) in mrows.iter().zip(&entries) {
            let sk = arc_of(row.3);
            let p: Vec<usize> = e.iter().map(|(j, _)| local[j]).collect();
            offsets.push(p.iter().map(|&j| delta(sk, node_arc[j]) / lbar).collect());
            capacity.push(e.iter().map(|x| x.1).collect());
            pattern.push(p);
        }
        // Entries of weight zero are zero in both rows: only pattern nodes
        // have a right-hand side.
        let mut rhs = vec![0.0; node_ids.len()];
        for (tr, ex, l, _) in mrows {
            for (j, c) in ex {
                if let Some(&i) = local.get(j) {
                    rhs[i] -= l / lbar * c;
                }
            }
            for (j, c) in tr {
                if let Some(&i) = local.get(j) {
                    rhs[i] += l / lbar * c;
                }
            }
        }
        let weight = mrows.iter().map(|r| r.2 / lbar).collect();
        CorrectionSystem {
            node_ids,
            pattern,
            offsets,
            weight,
            capacity,
            rhs,
        }
    }

    /// `E_kj` from the unknowns `(alpha, beta, gamma)`.
    fn correction(&self, alpha: &[f64], beta: &[f64], gamma: &[f64]) -> Vec<Vec<f64>> {
        (0..self.pattern.len())
            .map(|k| {
                self.pattern[k]
                    .iter()
                    .zip(&self.offsets[k])
                    .zip(&self.capacity[k])
                    .map(|((&j, &s), &c)| c * (self.weight[k] * alpha[j] + beta[k] + gamma[k] * s))
                    .collect()
            })
            .collect()
    }

    /// The dense system solved by SVD (the fallback, and the oracle of the
    /// tests): `O((nj + 2 nk)^3)`.
    pub(super) fn by_svd(&self) -> Result<Vec<Vec<f64>>, Error> {
        let (nj, nk) = (self.node_ids.len(), self.pattern.len());
        if nk == 0 {
            return Ok(Vec::new());
        }
        let n = nj + 2 * nk;
        let mut rhs = nalgebra::DVector::<f64>::zeros(n);
        rhs.rows_mut(0, nj).copy_from_slice(&self.rhs);
        let mut a = nalgebra::DMatrix::<f64>::zeros(n, n);
        for k in 0..nk {
            for ((&j, &s), &cap) in self.pattern[k]
                .iter()
                .zip(&self.offsets[k])
                .zip(&self.capacity[k])
            {
                let c = [(j, self.weight[k]), (nj + k, 1.0), (nj + nk + k, s)];
                for &(r, rw) in &c {
                    for &(q, qw) in &c {
                        a[(r, q)] += cap * rw * qw;
                    }
                }
            }
        }
        let svd = a.svd(true, true);
        let smax = svd.singular_values.max();
        let sol = svd
            .solve(&rhs, 1e-12 * smax)
            .map_err(|e| Error::numerical(format!("interface: dual master rows: {e}")))?;
        let (alpha, rest) = sol.as_slice().split_at(nj);
        let (beta, gamma) = rest.split_at(nk);
        Ok(self.correction(alpha, beta, gamma))
    }

    /// The system by elimination onto `alpha`, stretch by stretch (module
    /// docs); `None` where that is not sure, and the SVD decides.
    pub(super) fn by_elimination(&self) -> Option<Vec<Vec<f64>>> {
        let (nj, nk) = (self.node_ids.len(), self.pattern.len());
        if nk == 0 {
            return Some(Vec::new());
        }
        let mut alpha = vec![0.0; nj];
        let (mut beta, mut gamma) = (vec![0.0; nk], vec![0.0; nk]);
        let stretches: Vec<Stretch> = self
            .stretches()
            .into_iter()
            .map(|pairs| self.stretch(pairs))
            .collect::<Option<_>>()?;
        for st in &stretches {
            // r projected off the null vectors, solved, then refined (a long
            // stretch's pinned system is conditioned like a 1D Laplacian).
            let mut r = StretchVector {
                alpha: st.nodes.iter().map(|&j| self.rhs[j]).collect(),
                beta: vec![0.0; st.pairs.len()],
                gamma: vec![0.0; st.pairs.len()],
            };
            st.project_off_null(&mut r);
            let mut x = self.solve_stretch(st, &r)?;
            for _ in 0..REFINEMENTS {
                let mut defect = r.clone();
                defect.axpy(-1.0, &self.apply_on_stretch(st, &x));
                st.project_off_null(&mut defect);
                x.axpy(1.0, &self.solve_stretch(st, &defect)?);
            }
            for (i, &j) in st.nodes.iter().enumerate() {
                alpha[j] = x.alpha[i];
            }
            for (p, &k) in st.pairs.iter().enumerate() {
                (beta[k], gamma[k]) = (x.beta[p], x.gamma[p]);
            }
        }
        let r_norm = self.rhs.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let residual = self.projected_residual(&stretches, &alpha, &beta, &gamma);
        (residual <= RESIDUAL_RTOL * r_norm.max(f64::MIN_POSITIVE))
            .then(|| self.correction(&alpha, &beta, &gamma))
    }

    /// Solves one stretch's part of `A lambda = P r` into `alpha`, `beta`
    /// and `gamma`; `None` where the elimination is not sure.
    fn solve_stretch(&self, st: &Stretch, r: &StretchVector) -> Option<StretchVector> {
        let (nodes, pairs, order) = (&st.nodes, &st.pairs, &st.order);
        let np = pairs.len();
        // Pinned (alpha = 0): the stretch's ends (two null vectors) or its
        // first node (one); the rest are the unknowns, in arc order.
        let pinned: Vec<usize> = match st.basis.len() {
            1 => vec![order[0]],
            _ => vec![order[0], *order.last()?],
        };
        if pinned.len() == 2 && pinned[0] == pinned[1] {
            return None;
        }
        let mut reduced = vec![usize::MAX; nodes.len()];
        let mut m = 0;
        for &i in order {
            if !pinned.contains(&i) {
                reduced[i] = m;
                m += 1;
            }
        }
        let unknown = |j: usize| Some(reduced[st.position(j)]).filter(|&i| i != usize::MAX);
        // The inverses of the 2 x 2 blocks of (beta_k, gamma_k).
        let mut blocks = Vec::with_capacity(np);
        for &k in pairs {
            let s = &self.offsets[k];
            let c = &self.capacity[k];
            let n0 = c.iter().sum::<f64>();
            let s1 = s.iter().zip(c).map(|(v, c)| c * v).sum::<f64>();
            let s2 = s.iter().zip(c).map(|(v, c)| c * v * v).sum::<f64>();
            let det = n0 * s2 - s1 * s1;
            if det.is_nan() || det <= BLOCK_DET_RTOL * n0 * s2 {
                return None;
            }
            blocks.push([s2 / det, -s1 / det, n0 / det]);
        }
        // The reduced matrix diag(sum_k l_k^2) - sum_k U_k B_k^-1 U_k^T
        // (banded in arc order; U_k's rows l_k (1, s_kj)) and its
        // right-hand side r_alpha - sum_k U_k B_k^-1 r_k.
        let bandwidth = pairs
            .iter()
            .filter_map(|&k| {
                let red = self.pattern[k].iter().filter_map(|&j| unknown(j));
                let (lo, hi) = red.fold((usize::MAX, 0), |(lo, hi), i| (lo.min(i), hi.max(i)));
                (lo != usize::MAX).then(|| hi - lo)
            })
            .max()
            .unwrap_or(0);
        let mut band = Band::zeros(m, bandwidth);
        let mut b = vec![0.0; m];
        for (i, &red) in reduced.iter().enumerate() {
            if red != usize::MAX {
                b[red] = r.alpha[i];
            }
        }
        for (p, &k) in pairs.iter().enumerate() {
            let lk = self.weight[k];
            let inv = blocks[p];
            let u: Vec<(Option<usize>, [f64; 2], f64)> = self.pattern[k]
                .iter()
                .zip(&self.offsets[k])
                .zip(&self.capacity[k])
                .map(|((&j, &s), &c)| (unknown(j), [c * lk, c * lk * s], c))
                .collect();
            let y = apply(inv, [r.beta[p], r.gamma[p]]);
            for &(a, ua, ca) in &u {
                let Some(a) = a else { continue };
                band.add(a, a, ca * lk * lk);
                b[a] -= ua[0] * y[0] + ua[1] * y[1];
                let wa = apply(inv, ua);
                for &(c, uc, _) in &u {
                    match c {
                        Some(c) if c <= a => band.add(a, c, -(uc[0] * wa[0] + uc[1] * wa[1])),
                        _ => {}
                    }
                }
            }
        }
        let mut x = b;
        band.cholesky(PIVOT_RTOL)?.solve(&mut x);
        let mut out = StretchVector {
            alpha: reduced
                .iter()
                .map(|&red| if red == usize::MAX { 0.0 } else { x[red] })
                .collect(),
            beta: vec![0.0; np],
            gamma: vec![0.0; np],
        };
        // (beta_k, gamma_k) = B_k^-1 (r_k - U_k^T alpha).
        for (p, &k) in pairs.iter().enumerate() {
            let lk = self.weight[k];
            let (mut rb, mut rg) = (r.beta[p], r.gamma[p]);
            for ((&j, &s), &c) in self.pattern[k]
                .iter()
                .zip(&self.offsets[k])
                .zip(&self.capacity[k])
            {
                let a = out.alpha[st.position(j)];
                rb -= c * lk * a;
                rg -= c * lk * s * a;
            }
            [out.beta[p], out.gamma[p]] = apply(blocks[p], [rb, rg]);
        }
        Some(out)
    }

    /// `A x` on one stretch.
    fn apply_on_stretch(&self, st: &Stretch, x: &StretchVector) -> StretchVector {
        let np = st.pairs.len();
        let mut out = StretchVector {
            alpha: vec![0.0; st.nodes.len()],
            beta: vec![0.0; np],
            gamma: vec![0.0; np],
        };
        for (p, &k) in st.pairs.iter().enumerate() {
            let lk = self.weight[k];
            for ((&j, &s), &c) in self.pattern[k]
                .iter()
                .zip(&self.offsets[k])
                .zip(&self.capacity[k])
            {
                let i = st.position(j);
                let e = c * (lk * x.alpha[i] + x.beta[p] + x.gamma[p] * s);
                out.alpha[i] += lk * e;
                out.beta[p] += e;
                out.gamma[p] += s * e;
            }
        }
        out
    }

    /// `||A lambda - P r||_inf`: `A lambda - r` less its components along
    /// every stretch's null vectors (`A lambda` has none).
    fn projected_residual(
        &self,
        stretches: &[Stretch],
        alpha: &[f64],
        beta: &[f64],
        gamma: &[f64],
    ) -> f64 {
        let (nj, nk) = (self.node_ids.len(), self.pattern.len());
        let e = self.correction(alpha, beta, gamma);
        let mut ra = vec![0.0; nj];
        let (mut rb, mut rg) = (vec![0.0; nk], vec![0.0; nk]);
        for k in 0..nk {
            for ((&j, &s), &t) in self.pattern[k].iter().zip(&self.offsets[k]).zip(&e[k]) {
                ra[j] += self.weight[k] * t;
                rb[k] += t;
                rg[k] += s * t;
            }
        }
        let mut worst = 0.0f64;
        for st in stretches {
            let mut v = StretchVector {
                alpha: st.nodes.iter().map(|&j| ra[j] - self.rhs[j]).collect(),
                beta: st.pairs.iter().map(|&k| rb[k]).collect(),
                gamma: st.pairs.iter().map(|&k| rg[k]).collect(),
            };
            st.project_off_null(&mut v);
            worst = v
                .alpha
                .iter()
                .chain(&v.beta)
                .chain(&v.gamma)
                .fold(worst, |m, x| m.max(x.abs()));
        }
        worst
    }
}

mod stretch;
#[cfg(test)]
mod tests;

use stretch::{apply, Stretch, StretchVector};
