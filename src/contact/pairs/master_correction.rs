//! The dual pairs' master correction ([`corrected_master`]): the smallest
//! change `E` of the pairs' exact master rows that gives a uniform traction
//! the master loads of the transfer rows and keeps each row's sum and its
//! measure of a field linear along the edge.
//!
//! With `E_kj = l_k alpha_j + beta_k + gamma_k s_kj` on each pair's pattern
//! (`l_k = L_k / mean L_c`, `s_kj` the arc from pair `k`'s node to master
//! node `j` over the mean `L_c`), the conditions are the symmetric positive
//! semi-definite system `A (alpha, beta, gamma) = r`,
//! `A = sum_kj c_kj c_kj^T` with `c_kj = l_k e_alpha_j + e_beta_k +
//! s_kj e_gamma_k`. `A` is singular: on every connected stretch of pairs
//! (pairs joined through shared master nodes) the vectors
//!
//! - `alpha_j = 1, beta_k = -l_k, gamma_k = 0` and
//! - `alpha_j = t_j, beta_k = -l_k t_k, gamma_k = -l_k` (`t` the arc
//!   coordinate along the stretch, `s_kj = t_j - t_k`)
//!
//! give `c_kj^T v = 0` on every entry. `r` need not be orthogonal to the
//! second (the transfer and exact rows measure a linear field differently),
//! so the answer is the least-squares one, `A lambda = P r` with `P` the
//! projection onto the range of `A`; `E` does not depend on which such
//! `lambda` is taken (the null space of `A` is that of the `c^T`).
//!
//! [`CorrectionSystem::by_elimination`] solves it in `O(n b^2)`: `r` is
//! projected off the null vectors above, each pair's `(beta_k, gamma_k)`
//! (a 2 x 2 block) is eliminated, leaving a system in `alpha` that is banded
//! in arc order; the null directions are fixed by setting `alpha` to zero
//! at the stretch's two ends, and a banded Cholesky solves the rest. Where
//! any step of that is not sure (a pair whose pattern does not span two arc
//! positions, a pivot that is not clearly positive, a residual that is not
//! at round-off: a null space other than the one above),
//! [`CorrectionSystem::by_svd`] solves the dense system (`O((nj + 2 nk)^3)`,
//! as before: 15 s at 481 pairs).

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

/// The arc coordinates `t` of a stretch are consistent (`s_kj = t_j - t_k`)
/// to this fraction of the stretch's extent (round-off of the walk).
const ARC_RTOL: f64 = 1e-9;

/// The dual pairs' master side: each pair's exact row
/// `ex_kj = sum_p w_p psi_k(x_p) N_j(x_p') / L_c` (the master's shape
/// functions at the projections `x_p'` of the slave points) plus the
/// smallest correction `E` (least squares over the rows' joint pattern)
/// such that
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
    Ok(mrows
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
        .collect())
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
    /// The `alpha` part of `r`, `-sum_k l_k (ex - tr)_kj` (its `beta` and
    /// `gamma` parts are zero).
    rhs: Vec<f64>,
}

impl CorrectionSystem {
    fn new(mrows: &[MasterRows], mnodes: &[Point], arc: &ArcMap, md: &Domain, me: usize) -> Self {
        let nk = mrows.len();
        let mut local: BTreeMap<u32, usize> = BTreeMap::new();
        let mut node_ids = Vec::new();
        let mut pattern_ids: Vec<Vec<u32>> = Vec::with_capacity(nk);
        for (tr, ex, _, _) in mrows {
            let mut v: Vec<u32> = tr.keys().chain(ex.keys()).copied().collect();
            v.sort_unstable();
            v.dedup();
            for &j in &v {
                local.entry(j).or_insert_with(|| {
                    node_ids.push(j);
                    node_ids.len() - 1
                });
            }
            pattern_ids.push(v);
        }
        let lbar = mrows.iter().map(|r| r.2).sum::<f64>() / nk.max(1) as f64;
        let node_arc: Vec<f64> = node_ids
            .iter()
            .map(|&j| arc.of_point(md, me, mnodes[j as usize]))
            .collect();
        let mut pattern = Vec::with_capacity(nk);
        let mut offsets = Vec::with_capacity(nk);
        for (row, ids) in mrows.iter().zip(&pattern_ids) {
            let sk = arc.of_point(md, me, row.3);
            let p: Vec<usize> = ids.iter().map(|j| local[j]).collect();
            offsets.push(
                p.iter()
                    .map(|&j| arc.centred_delta(sk, node_arc[j]) / lbar)
                    .collect(),
            );
            pattern.push(p);
        }
        let mut rhs = vec![0.0; node_ids.len()];
        for (tr, ex, l, _) in mrows {
            for (j, c) in ex {
                rhs[local[j]] -= l / lbar * c;
            }
            for (j, c) in tr {
                rhs[local[j]] += l / lbar * c;
            }
        }
        let weight = mrows.iter().map(|r| r.2 / lbar).collect();
        CorrectionSystem {
            node_ids,
            pattern,
            offsets,
            weight,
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
                    .map(|(&j, &s)| self.weight[k] * alpha[j] + beta[k] + gamma[k] * s)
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
            for (&j, &s) in self.pattern[k].iter().zip(&self.offsets[k]) {
                let c = [(j, self.weight[k]), (nj + k, 1.0), (nj + nk + k, s)];
                for &(r, rw) in &c {
                    for &(q, qw) in &c {
                        a[(r, q)] += rw * qw;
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
        for stretch in &stretches {
            self.solve_stretch(stretch, &mut alpha, &mut beta, &mut gamma)?;
        }
        let r_norm = self.rhs.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let residual = self.projected_residual(&stretches, &alpha, &beta, &gamma);
        (residual <= RESIDUAL_RTOL * r_norm.max(f64::MIN_POSITIVE))
            .then(|| self.correction(&alpha, &beta, &gamma))
    }

    /// The pairs joined through shared master nodes, each stretch as its
    /// pair indices.
    fn stretches(&self) -> Vec<Vec<usize>> {
        let nj = self.node_ids.len();
        let mut parent: Vec<usize> = (0..nj).collect();
        fn root(parent: &mut [usize], mut i: usize) -> usize {
            while parent[i] != i {
                parent[i] = parent[parent[i]];
                i = parent[i];
            }
            i
        }
        for p in &self.pattern {
            for w in p.windows(2) {
                let (a, b) = (root(&mut parent, w[0]), root(&mut parent, w[1]));
                parent[a.max(b)] = a.min(b);
            }
        }
        let mut by_root: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
        for (k, p) in self.pattern.iter().enumerate() {
            by_root.entry(root(&mut parent, p[0])).or_default().push(k);
        }
        by_root.into_values().collect()
    }

    /// A stretch's nodes, their arc order and its orthonormal null vectors;
    /// `None` where a null vector vanishes.
    fn stretch(&self, pairs: Vec<usize>) -> Option<Stretch> {
        let mut nodes: Vec<usize> = pairs
            .iter()
            .flat_map(|&k| self.pattern[k].clone())
            .collect();
        nodes.sort_unstable();
        nodes.dedup();
        let arc = self.arc_coordinates(&pairs, &nodes);
        let minus_weight: Vec<f64> = pairs.iter().map(|&k| -self.weight[k]).collect();
        let mut null = vec![StretchVector {
            alpha: vec![1.0; nodes.len()],
            beta: minus_weight.clone(),
            gamma: vec![0.0; pairs.len()],
        }];
        // Along the arc (a band); without coordinates (a closed ring of
        // pairs, which has only the constant null vector) in node order.
        let mut order: Vec<usize> = (0..nodes.len()).collect();
        if let Some((t_node, t_pair)) = arc {
            order.sort_by(|&a, &b| t_node[a].total_cmp(&t_node[b]));
            null.push(StretchVector {
                alpha: t_node,
                beta: minus_weight
                    .iter()
                    .zip(&t_pair)
                    .map(|(w, t)| w * t)
                    .collect(),
                gamma: minus_weight,
            });
        }
        let mut basis: Vec<StretchVector> = Vec::new();
        for mut v in null {
            for q in &basis {
                let c = v.dot(q);
                v.axpy(-c, q);
            }
            let norm = v.dot(&v).sqrt();
            if norm.is_nan() || norm <= 0.0 {
                return None;
            }
            v.scale(1.0 / norm);
            basis.push(v);
        }
        Some(Stretch {
            pairs,
            nodes,
            order,
            basis,
        })
    }

    /// Solves one stretch's part of `A lambda = P r` into `alpha`, `beta`
    /// and `gamma`; `None` where the elimination is not sure.
    fn solve_stretch(
        &self,
        st: &Stretch,
        alpha: &mut [f64],
        beta: &mut [f64],
        gamma: &mut [f64],
    ) -> Option<()> {
        let (nodes, pairs, order) = (&st.nodes, &st.pairs, &st.order);
        let np = pairs.len();
        // r projected off the null vectors.
        let mut r = StretchVector {
            alpha: nodes.iter().map(|&j| self.rhs[j]).collect(),
            beta: vec![0.0; np],
            gamma: vec![0.0; np],
        };
        st.project_off_null(&mut r);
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
            let n0 = s.len() as f64;
            let s1 = s.iter().sum::<f64>();
            let s2 = s.iter().map(|v| v * v).sum::<f64>();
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
            let u: Vec<(Option<usize>, [f64; 2])> = self.pattern[k]
                .iter()
                .zip(&self.offsets[k])
                .map(|(&j, &s)| (unknown(j), [lk, lk * s]))
                .collect();
            let y = apply(inv, [r.beta[p], r.gamma[p]]);
            for &(a, ua) in &u {
                let Some(a) = a else { continue };
                band.add(a, a, lk * lk);
                b[a] -= ua[0] * y[0] + ua[1] * y[1];
                let wa = apply(inv, ua);
                for &(c, uc) in &u {
                    match c {
                        Some(c) if c <= a => band.add(a, c, -(uc[0] * wa[0] + uc[1] * wa[1])),
                        _ => {}
                    }
                }
            }
        }
        let mut x = b;
        band.cholesky(PIVOT_RTOL)?.solve(&mut x);
        for (i, &j) in nodes.iter().enumerate() {
            alpha[j] = match reduced[i] {
                usize::MAX => 0.0,
                red => x[red],
            };
        }
        // (beta_k, gamma_k) = B_k^-1 (r_k - U_k^T alpha).
        for (p, &k) in pairs.iter().enumerate() {
            let lk = self.weight[k];
            let (mut rb, mut rg) = (r.beta[p], r.gamma[p]);
            for (&j, &s) in self.pattern[k].iter().zip(&self.offsets[k]) {
                rb -= lk * alpha[j];
                rg -= lk * s * alpha[j];
            }
            [beta[k], gamma[k]] = apply(blocks[p], [rb, rg]);
        }
        Some(())
    }

    /// The arc coordinates `t` of a stretch's nodes (in `nodes` order) and
    /// pairs (in `pairs` order) with `s_kj = t_j - t_k` on every entry,
    /// walked from its first pair; `None` where they are not consistent.
    fn arc_coordinates(&self, pairs: &[usize], nodes: &[usize]) -> Option<(Vec<f64>, Vec<f64>)> {
        let position = |j: usize| nodes.binary_search(&j).expect("node of the stretch");
        let mut t_node = vec![f64::NAN; nodes.len()];
        let mut t_pair = vec![f64::NAN; pairs.len()];
        let mut pairs_of: Vec<Vec<usize>> = vec![Vec::new(); nodes.len()];
        for (p, &k) in pairs.iter().enumerate() {
            for &j in &self.pattern[k] {
                pairs_of[position(j)].push(p);
            }
        }
        t_pair[0] = 0.0;
        let mut queue = std::collections::VecDeque::from([0usize]);
        while let Some(p) = queue.pop_front() {
            let k = pairs[p];
            for (&j, &s) in self.pattern[k].iter().zip(&self.offsets[k]) {
                let i = position(j);
                if !t_node[i].is_nan() {
                    continue;
                }
                t_node[i] = t_pair[p] + s;
                for &q in &pairs_of[i] {
                    if t_pair[q].is_nan() {
                        let kq = pairs[q];
                        let at = self.pattern[kq].binary_search(&j).ok()?;
                        t_pair[q] = t_node[i] - self.offsets[kq][at];
                        queue.push_back(q);
                    }
                }
            }
        }
        let extent = t_node
            .iter()
            .chain(&t_pair)
            .fold(1.0f64, |m, v| m.max(v.abs()));
        let consistent = pairs.iter().enumerate().all(|(p, &k)| {
            self.pattern[k]
                .iter()
                .zip(&self.offsets[k])
                .all(|(&j, &s)| (t_node[position(j)] - t_pair[p] - s).abs() <= ARC_RTOL * extent)
        });
        consistent.then_some((t_node, t_pair))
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

/// `B^-1 v` for the symmetric 2 x 2 inverse stored as `[i00, i01, i11]`.
fn apply(inv: [f64; 3], v: [f64; 2]) -> [f64; 2] {
    [inv[0] * v[0] + inv[1] * v[1], inv[1] * v[0] + inv[2] * v[1]]
}

/// Pairs joined through shared master nodes.
struct Stretch {
    /// Its pairs.
    pairs: Vec<usize>,
    /// Its `alpha` unknowns, sorted.
    nodes: Vec<usize>,
    /// Indices into `nodes` in arc order (node order for a closed ring).
    order: Vec<usize>,
    /// Orthonormal null vectors of `A` on the stretch.
    basis: Vec<StretchVector>,
}

impl Stretch {
    /// The index of `alpha` unknown `j` in `nodes`.
    fn position(&self, j: usize) -> usize {
        self.nodes.binary_search(&j).expect("node of the stretch")
    }

    /// `v` less its components along the null vectors.
    fn project_off_null(&self, v: &mut StretchVector) {
        for q in &self.basis {
            let c = v.dot(q);
            v.axpy(-c, q);
        }
    }
}

/// A vector of `(alpha, beta, gamma)` over one stretch.
#[derive(Clone)]
struct StretchVector {
    alpha: Vec<f64>,
    beta: Vec<f64>,
    gamma: Vec<f64>,
}

impl StretchVector {
    fn parts(&self) -> impl Iterator<Item = &f64> {
        self.alpha.iter().chain(&self.beta).chain(&self.gamma)
    }

    fn dot(&self, other: &StretchVector) -> f64 {
        self.parts().zip(other.parts()).map(|(a, b)| a * b).sum()
    }

    fn axpy(&mut self, c: f64, other: &StretchVector) {
        for (a, b) in [
            (&mut self.alpha, &other.alpha),
            (&mut self.beta, &other.beta),
            (&mut self.gamma, &other.gamma),
        ] {
            a.iter_mut().zip(b).for_each(|(x, y)| *x += c * y);
        }
    }

    fn scale(&mut self, c: f64) {
        for part in [&mut self.alpha, &mut self.beta, &mut self.gamma] {
            part.iter_mut().for_each(|x| *x *= c);
        }
    }
}

#[cfg(test)]
mod tests;
