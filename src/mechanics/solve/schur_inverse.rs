//! `S^-1` for the contact flexibility `S = G K^-1 G^T` (Eq. 4.23) from the
//! Schur complement of `K` on the contact unknowns, without inverting `S`.
//!
//! With the contact unknowns last in the factor's order (`m` of them, from
//! position `t`), `K^-1` restricted to them is `Sch^-1` with
//! `Sch = L_tt L_tt^T` (the factor's dense trailing block), so
//! `S = G_c Sch^-1 G_c^T`, `G_c` (`nc x m`, `nc <= m`, full row rank) the
//! columns of `G` on those unknowns. With `R = G_c^T C^-1`,
//! `C = G_c G_c^T` (a right inverse: `G_c R = I`) and `N` an orthonormal
//! basis of the null space of `G_c` (`m - nc` columns: unknowns of the
//! contact nodes that no component reads),
//!
//! ```text
//! S^-1 = R^T (Sch - Sch N (N^T Sch N)^-1 N^T Sch) R
//! ```
//!
//! (complete `G_c` to a square `[G_c; H]`, invert `[G_c; H] Sch^-1 [G_c;
//! H]^T` as `[R, N']^T Sch [R, N']`, and take the inverse of its leading
//! block as the Schur complement of the inverse's trailing one; the bracket
//! annihilates `N`, so any right inverse gives the same). Where each row of
//! `G` reads a few unknowns of neighbouring nodes (a rigid master), `C` is
//! banded: its Cholesky factor and the solves with it cost `O(nc b^2)` and
//! `O(nc^2 b)`. The work is then the triangular product `L_tt L_tt^T`
//! (`m^3 / 3` flops), against `2 nc^3 / 3` for the inverse of `S` from its
//! Cholesky factor, and the condition number of `S` does not enter. Taken
//! where `C`'s bandwidth is at most [`MAX_BANDWIDTH`] and the null space is
//! at most [`MAX_NULL_FRACTION`] of the components.

use super::FactorizedStiffness;
use crate::mechanics::condensed_factor::{scatter_with_bound, CondensedInverse};
use faer::{Mat, MatRef};
use nalgebra::DMatrix;
use rayon::prelude::*;

/// The widest band of `C = G_c G_c^T` (in the columns' sorted order) the
/// route takes: rows of `G` that read far-apart unknowns couple far-apart
/// components.
const MAX_BANDWIDTH: usize = 64;

/// The route is taken where the null space of `G_c` is at most this
/// fraction of the components: its correction costs `2 m^2 (m - nc)`
/// flops, the inverse of `S` that it replaces `2 nc^3 / 3`.
const MAX_NULL_FRACTION: f64 = 0.05;

/// A pivot of `C`'s Cholesky factor below this fraction of its diagonal
/// entry: `G_c`'s rows nearly dependent, which the general route decides.
const C_PIVOT_RTOL: f64 = 1e-12;

/// The rows of `G_c` in the columns' sorted order (`order[k]` the column of
/// `G^T` at position `k`), each as (trailing-block position, value), and
/// the banded Cholesky factor of `C = G_c G_c^T`.
pub(super) struct ContactRows {
    rows: Vec<Vec<(usize, f64)>>,
    c: BandedCholesky,
}

impl FactorizedStiffness {
    /// The rows of `G_c` and the factor of `C` (module docs), or `None`
    /// where `C` is wider than [`MAX_BANDWIDTH`], the null space larger than
    /// [`MAX_NULL_FRACTION`], or `G_c`'s rows nearly dependent. `inv` gives
    /// each dof's position in the factor's order, `t` the trailing block's
    /// first position.
    pub(super) fn contact_rows(
        &self,
        gt: &[Vec<(usize, f64)>],
        order: &[usize],
        inv: &[usize],
        t: usize,
    ) -> Option<ContactRows> {
        let m = self.k.ndof - t;
        let nc = order.len();
        if nc > m || (m - nc) as f64 > MAX_NULL_FRACTION * nc as f64 {
            return None;
        }
        let mut rows = Vec::with_capacity(nc);
        for &c in order {
            let mut row: Vec<(usize, f64)> = Vec::new();
            for &(d, v) in &gt[c] {
                if self.fixed[d] || v == 0.0 {
                    continue;
                }
                let r = inv[d].checked_sub(t).filter(|&r| r < m)?;
                match row.iter_mut().find(|e| e.0 == r) {
                    Some(e) => e.1 += v,
                    None => row.push((r, v)),
                }
            }
            row.sort_by_key(|e| e.0);
            rows.push(row);
        }
        let c = BandedCholesky::of_gram(&rows)?;
        Some(ContactRows { rows, c })
    }

    /// `S^-1` by the Schur complement (module docs) in the components'
    /// order, with `||A^-1||_inf` of the unit-diagonal `A`
    /// (`D = diag(S)`, the squared column norms of `y = L_tt^-1 G_c^T`,
    /// whose column `k` is component `order[k]`). `None` where a value is
    /// not finite or the null space is not found.
    pub(super) fn schur_inverse(
        &self,
        contact: &ContactRows,
        y: Mat<f64>,
        order: &[usize],
        t: usize,
    ) -> Option<CondensedInverse> {
        let ContactRows { rows, c } = contact;
        let nc = order.len();
        let m = self.k.ndof - t;
        let d: Vec<f64> = (0..nc)
            .map(|k| y.col_as_slice(k).iter().map(|v| v * v).sum())
            .collect();
        drop(y);
        let par = faer::get_global_parallelism();
        let sch_values = self.trailing_schur_complement(t);
        let sch = MatRef::from_column_major_slice(&sch_values, m, m);
        let g_times = |x: &[f64], out: &mut [f64]| {
            for (o, row) in out.iter_mut().zip(rows) {
                *o = row.iter().map(|&(r, v)| v * x[r]).sum();
            }
        };
        let gt_times = |x: &[f64], out: &mut [f64]| {
            out.fill(0.0);
            for (row, &xi) in rows.iter().zip(x) {
                for &(r, v) in row {
                    out[r] += v * xi;
                }
            }
        };
        // N: projected pseudo-random vectors (twice), orthonormalised.
        let k = m - nc;
        let mut n_basis = DMatrix::<f64>::zeros(m, k);
        let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
        let (mut gx, mut back) = (vec![0.0; nc], vec![0.0; m]);
        for j in 0..k {
            let mut v: Vec<f64> = (0..m)
                .map(|_| {
                    seed ^= seed << 13;
                    seed ^= seed >> 7;
                    seed ^= seed << 17;
                    (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
                })
                .collect();
            for _ in 0..2 {
                g_times(&v, &mut gx);
                c.solve(&mut gx);
                gt_times(&gx, &mut back);
                v.iter_mut().zip(&back).for_each(|(a, b)| *a -= b);
            }
            n_basis.column_mut(j).copy_from_slice(&v);
        }
        let n_basis = if k > 0 {
            let q = n_basis.qr().q();
            let mut gq = vec![0.0; nc];
            let g_norm: f64 = rows.iter().flatten().map(|e| e.1 * e.1).sum::<f64>().sqrt();
            for j in 0..k {
                g_times(q.column(j).as_slice(), &mut gq);
                if gq.iter().map(|v| v * v).sum::<f64>().sqrt() > 1e-10 * g_norm {
                    return None;
                }
            }
            q
        } else {
            n_basis
        };
        // Z = Sch N (m x k), T22 = N^T Z, X = Sch G_c^T (m x nc).
        let sch_n = {
            let nf = Mat::<f64>::from_fn(m, k, |i, j| n_basis[(i, j)]);
            let mut z = Mat::<f64>::zeros(m, k);
            faer::linalg::matmul::matmul(
                z.as_mut(),
                faer::Accum::Replace,
                sch.as_ref(),
                nf.as_ref(),
                1.0,
                par,
            );
            DMatrix::from_fn(m, k, |i, j| z[(i, j)])
        };
        // P = C^-1 (G_c Sch G_c^T) C^-1 (symmetric: its column-major
        // storage is its row-major one), then the correction. Column `b` of
        // `G_c Sch G_c^T` is `G_c` times `Sch`'s combination `x` of the
        // columns row `b` reads.
        let mut p = DMatrix::<f64>::zeros(nc, nc);
        p.as_mut_slice()
            .par_chunks_mut(nc)
            .zip(rows.par_iter())
            .for_each_init(
                || vec![0.0; m],
                |x, (out, row)| {
                    x.fill(0.0);
                    for &(r, v) in row {
                        x.iter_mut()
                            .zip(&sch_values[r * m..(r + 1) * m])
                            .for_each(|(a, &s)| *a += v * s);
                    }
                    g_times(x, out);
                },
            );
        drop(sch_values);
        c.solve_columns(p.as_mut_slice());
        c.solve_rows(p.as_mut_slice(), nc);
        if k > 0 {
            let t22 = n_basis.transpose() * &sch_n;
            let t22 = (&t22 + t22.transpose()) * 0.5;
            let l22 = nalgebra::Cholesky::new(t22)?;
            let mut v = DMatrix::<f64>::zeros(nc, k);
            for j in 0..k {
                let mut col = vec![0.0; nc];
                g_times(sch_n.column(j).as_slice(), &mut col);
                c.solve(&mut col);
                v.column_mut(j).copy_from_slice(&col);
            }
            let wt = l22.l().solve_lower_triangular(&v.transpose())?;
            let w = Mat::<f64>::from_fn(nc, k, |i, a| wt[(a, i)]);
            let mut view = faer::MatMut::from_column_major_slice_mut(p.as_mut_slice(), nc, nc);
            faer::linalg::matmul::matmul(
                view.as_mut(),
                faer::Accum::Add,
                w.as_ref(),
                w.transpose(),
                -1.0,
                par,
            );
        }
        // Back to the components' order, exactly symmetric, and the bound.
        let (out, norm) = scatter_with_bound(order, &d, |a, b| 0.5 * (p[(a, b)] + p[(b, a)]))?;
        out.iter()
            .all(|v| v.is_finite())
            .then_some(CondensedInverse {
                s_inv: out,
                norm,
                schur: true,
            })
    }
}

/// The lower triangle of `L L^T` for a lower triangular `L` (zeros above
/// its diagonal), block by block: block `(i, j)`, `i >= j`, is
/// `L[i, ..=j] L[j, ..=j]^T`, one general product each (faer's triangular
/// product runs at about half the speed of its general one here). Where
/// the factor's earlier columns cost fewer flops, the complement is formed
/// from them instead (`schur_complement`).
pub(super) fn lower_gram(l: Mat<f64>, par: faer::Par) -> Mat<f64> {
    const BLOCK: usize = 512;
    let m = l.nrows();
    let mut out = Mat::<f64>::zeros(m, m);
    for j0 in (0..m).step_by(BLOCK) {
        let wj = BLOCK.min(m - j0);
        let inner = j0 + wj;
        for i0 in (j0..m).step_by(BLOCK) {
            let wi = BLOCK.min(m - i0);
            faer::linalg::matmul::matmul(
                out.as_mut().submatrix_mut(i0, j0, wi, wj),
                faer::Accum::Replace,
                l.as_ref().submatrix(i0, 0, wi, inner),
                l.as_ref().submatrix(j0, 0, wj, inner).transpose(),
                1.0,
                par,
            );
        }
    }
    out
}

/// The Cholesky factor of a symmetric positive definite band matrix:
/// `band[i][j]` is `L[i, i - j]`, `j <= b`.
pub(super) struct BandedCholesky {
    band: Vec<Vec<f64>>,
    b: usize,
}

impl BandedCholesky {
    /// The factor of `C = G G^T` for the sparse rows of `G` (each sorted
    /// by column), or `None` where it is wider than [`MAX_BANDWIDTH`] or a
    /// pivot falls below [`C_PIVOT_RTOL`] of its diagonal entry.
    fn of_gram(rows: &[Vec<(usize, f64)>]) -> Option<Self> {
        let n = rows.len();
        // Rows sharing a column couple; the band is the widest such gap.
        let mut b = 0;
        let mut first_row_of = std::collections::HashMap::new();
        for (i, row) in rows.iter().enumerate() {
            if row.is_empty() {
                return None;
            }
            for &(r, _) in row {
                let f = *first_row_of.entry(r).or_insert(i);
                b = b.max(i - f);
            }
        }
        if b > MAX_BANDWIDTH {
            return None;
        }
        let dot = |a: &[(usize, f64)], c: &[(usize, f64)]| {
            let (mut i, mut j, mut s) = (0, 0, 0.0);
            while i < a.len() && j < c.len() {
                match a[i].0.cmp(&c[j].0) {
                    std::cmp::Ordering::Less => i += 1,
                    std::cmp::Ordering::Greater => j += 1,
                    std::cmp::Ordering::Equal => {
                        s += a[i].1 * c[j].1;
                        i += 1;
                        j += 1;
                    }
                }
            }
            s
        };
        let mut band = vec![vec![0.0; b + 1]; n];
        for i in 0..n {
            for j in 0..=b.min(i) {
                band[i][j] = dot(&rows[i], &rows[i - j]);
            }
        }
        // In-place banded Cholesky, row by row.
        for i in 0..n {
            let diag = band[i][0];
            for j in (1..=b.min(i)).rev() {
                let col = i - j;
                let mut s = band[i][j];
                for k in 1..=(b - j).min(col) {
                    s -= band[i][j + k] * band[col][k];
                }
                band[i][j] = s / band[col][0];
            }
            let mut s = diag;
            for j in 1..=b.min(i) {
                s -= band[i][j] * band[i][j];
            }
            if s.is_nan() || s <= C_PIVOT_RTOL * diag {
                return None;
            }
            band[i][0] = s.sqrt();
        }
        Some(Self { band, b })
    }

    /// Overwrites `x` with `C^-1 x`.
    fn solve(&self, x: &mut [f64]) {
        let (n, b) = (x.len(), self.b);
        for i in 0..n {
            let mut s = x[i];
            for j in 1..=b.min(i) {
                s -= self.band[i][j] * x[i - j];
            }
            x[i] = s / self.band[i][0];
        }
        for i in (0..n).rev() {
            let xi = x[i] / self.band[i][0];
            x[i] = xi;
            for j in 1..=b.min(i) {
                x[i - j] -= self.band[i][j] * xi;
            }
        }
    }

    /// Overwrites each row of the column-major `r x n` matrix `x` (`n` the
    /// order of `C`) with `C^-1` of it (`x C^-1`): blocks of rows on all
    /// threads, each block's columns copied into a row-major buffer as they
    /// are stored (no transpose), as in [`BandedCholesky::solve_columns`].
    fn solve_rows(&self, x: &mut [f64], r: usize) {
        const BLOCK: usize = 256;
        let n = self.band.len();
        if n == 0 || r == 0 {
            return;
        }
        let mut tasks: Vec<Vec<&mut [f64]>> = (0..r.div_ceil(BLOCK)).map(|_| Vec::new()).collect();
        for col in x.chunks_mut(r) {
            for (task, piece) in tasks.iter_mut().zip(col.chunks_mut(BLOCK)) {
                task.push(piece);
            }
        }
        tasks.into_par_iter().for_each(|mut pieces| {
            let w = pieces[0].len();
            let mut buf = vec![0.0; n * w];
            for (i, piece) in pieces.iter().enumerate() {
                buf[i * w..(i + 1) * w].copy_from_slice(piece);
            }
            self.sweep(&mut buf, w);
            for (i, piece) in pieces.iter_mut().enumerate() {
                piece.copy_from_slice(&buf[i * w..(i + 1) * w]);
            }
        });
    }

    /// Overwrites the column-major `n x r` matrix `x` (`n` the order of
    /// `C`) with `C^-1 x`: blocks of columns on all threads, each block
    /// gathered into a row-major buffer so that the substitution's row
    /// operations run over all of the block's right-hand sides at once.
    fn solve_columns(&self, x: &mut [f64]) {
        const BLOCK: usize = 256;
        let n = self.band.len();
        if n == 0 {
            return;
        }
        x.par_chunks_mut(n * BLOCK).for_each(|chunk| {
            let w = chunk.len() / n;
            // Gathered and scattered by tiles of rows, so that the strided
            // side stays in cache.
            const TILE: usize = 64;
            let mut buf = vec![0.0; n * w];
            for i0 in (0..n).step_by(TILE) {
                let i1 = (i0 + TILE).min(n);
                for (c, col) in chunk.chunks(n).enumerate() {
                    for (i, &v) in (i0..i1).zip(&col[i0..i1]) {
                        buf[i * w + c] = v;
                    }
                }
            }
            self.sweep(&mut buf, w);
            for i0 in (0..n).step_by(TILE) {
                let i1 = (i0 + TILE).min(n);
                for (c, col) in chunk.chunks_mut(n).enumerate() {
                    for (i, v) in (i0..i1).zip(&mut col[i0..i1]) {
                        *v = buf[i * w + c];
                    }
                }
            }
        });
    }

    /// Forward then backward substitution on the `n x w` row-major `buf`.
    fn sweep(&self, buf: &mut [f64], w: usize) {
        let (n, b) = (self.band.len(), self.b);
        for i in 0..n {
            let (before, rest) = buf.split_at_mut(i * w);
            let xi = &mut rest[..w];
            for j in 1..=b.min(i) {
                let (l, xj) = (self.band[i][j], &before[(i - j) * w..(i - j + 1) * w]);
                xi.iter_mut().zip(xj).for_each(|(a, &v)| *a -= l * v);
            }
            let inv = 1.0 / self.band[i][0];
            xi.iter_mut().for_each(|a| *a *= inv);
        }
        for i in (0..n).rev() {
            let (before, rest) = buf.split_at_mut(i * w);
            let xi = &mut rest[..w];
            let inv = 1.0 / self.band[i][0];
            xi.iter_mut().for_each(|a| *a *= inv);
            for j in 1..=b.min(i) {
                let (l, xj) = (self.band[i][j], &mut before[(i - j) * w..(i - j + 1) * w]);
                xj.iter_mut().zip(xi.iter()).for_each(|(a, &v)| *a -= l * v);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_blocked_gram_is_l_times_its_transpose() {
        let m = 1100;
        let l = Mat::<f64>::from_fn(m, m, |i, j| {
            if i >= j {
                ((i * 7 + j * 3) % 11) as f64 / 11.0 + if i == j { 1.0 } else { 0.0 }
            } else {
                0.0
            }
        });
        let want = &l * l.transpose();
        let got = lower_gram(l, faer::Par::Seq);
        for j in 0..m {
            for i in j..m {
                assert!((got[(i, j)] - want[(i, j)]).abs() <= 1e-12 * want[(i, j)].abs().max(1.0));
            }
        }
    }

    #[test]
    fn the_banded_cholesky_solves_a_gram_matrix_and_refuses_dependent_rows() {
        // Mortar-like rows over neighbouring unknowns.
        let rows: Vec<Vec<(usize, f64)>> = (0..40)
            .map(|i| vec![(i, 0.125), (i + 1, 0.75), (i + 2, 0.125 + 0.01 * i as f64)])
            .collect();
        let f = BandedCholesky::of_gram(&rows).unwrap();
        let n = rows.len();
        let c = DMatrix::from_fn(n, n, |i, j| {
            rows[i]
                .iter()
                .map(|&(r, v)| v * rows[j].iter().find(|e| e.0 == r).map_or(0.0, |e| e.1))
                .sum::<f64>()
        });
        let rhs: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut x = rhs.clone();
        f.solve(&mut x);
        let r = &c * DMatrix::from_column_slice(n, 1, &x) - DMatrix::from_column_slice(n, 1, &rhs);
        assert!(r.norm() < 1e-13, "{}", r.norm());
        // Many right-hand sides at once, column-major.
        let r = 300;
        let mut many: Vec<f64> = (0..n * r).map(|k| (k as f64 * 0.11).cos()).collect();
        let orig = many.clone();
        f.solve_columns(&mut many);
        for col in 0..r {
            let mut one: Vec<f64> = orig[col * n..(col + 1) * n].to_vec();
            f.solve(&mut one);
            for i in 0..n {
                assert!((one[i] - many[col * n + i]).abs() < 1e-13);
            }
        }
        // Rows solved in place: `x C^-1` for an `r x n` column-major `x`
        // (blocks of 256 rows and a partial one).
        let r = 300;
        let mut by_rows: Vec<f64> = (0..r * n).map(|k| (k as f64 * 0.23).sin()).collect();
        let orig = by_rows.clone();
        f.solve_rows(&mut by_rows, r);
        for row in 0..r {
            let mut one: Vec<f64> = (0..n).map(|i| orig[i * r + row]).collect();
            f.solve(&mut one);
            for i in 0..n {
                assert!((one[i] - by_rows[i * r + row]).abs() < 1e-13);
            }
        }
        // A row repeated: dependent.
        let mut dep = rows.clone();
        dep.insert(5, rows[4].clone());
        assert!(BandedCholesky::of_gram(&dep).is_none());
    }
}
