//! The contact condensation from the factor's trailing block: `G K^-1 G^T`
//! (Eq. 4.23) with the unknowns the contact rows touch ordered last, either
//! as a dense matrix ([`FactorizedStiffness::condensed_flexibility`]) or as
//! its Cholesky factor by a QL factorisation
//! ([`FactorizedStiffness::condensed_factor`], [`crate::mechanics::condensed_factor`]).

use super::FactorizedStiffness;
use crate::mechanics::condensed_factor::{ql_pays, CondensedFactor, CondensedInverse};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{supernodal::SupernodalLltRef, SymbolicCholeskyRaw};
use faer::sparse::SparseColMatRef;
use faer::{Accum, Conj, Mat, MatRef};

impl FactorizedStiffness {
    /// The position of each dof in the factor's order (`inv[old] = new`).
    pub(super) fn position(&self) -> Vec<usize> {
        match self.symbolic.perm() {
            Some(p) => p.arrays().1.to_vec(),
            None => (0..self.k.ndof).collect(),
        }
    }

    /// The trailing diagonal block `L[t.., t..]` of the factor, dense.
    pub(super) fn trailing_block(&self, t: usize) -> Mat<f64> {
        let n = self.k.ndof;
        let m = n - t;
        let mut l = Mat::<f64>::zeros(m, m);
        match self.symbolic.raw() {
            SymbolicCholeskyRaw::Simplicial(sym) => {
                let (cp, ri) = (sym.col_ptr(), sym.row_idx());
                for j in t..n {
                    for p in cp[j]..cp[j + 1] {
                        l[(ri[p] - t, j - t)] = self.l_values[p];
                    }
                }
            }
            SymbolicCholeskyRaw::Supernodal(sym) => {
                let lref = SupernodalLltRef::new(sym, &self.l_values);
                let ends = sym.supernode_end();
                let first = ends.partition_point(|&e| e <= t);
                for s in first..sym.n_supernodes() {
                    let node = lref.supernode(s);
                    let (start, val, pattern) = (node.start(), node.val(), node.pattern());
                    let size = val.ncols();
                    for jj in t.saturating_sub(start)..size {
                        let col = l.col_as_slice_mut(start + jj - t);
                        let v = val.col(jj);
                        for ii in jj..size {
                            col[start + ii - t] = v[ii];
                        }
                        for (idx, &r) in pattern.iter().enumerate() {
                            col[r - t] = v[size + idx];
                        }
                    }
                }
            }
        }
        l
    }

    /// `L^-1 P x` over all rows for dense columns `x` (rows in the dofs'
    /// order; the result in the factor's order).
    fn forward_solve(&self, x: MatRef<'_, f64>) -> Mat<f64> {
        let n = self.k.ndof;
        let fwd: Vec<usize> = match self.symbolic.perm() {
            Some(p) => p.arrays().0.to_vec(),
            None => (0..n).collect(),
        };
        let mut y = Mat::<f64>::from_fn(n, x.ncols(), |i, j| x[(fwd[i], j)]);
        let par = faer::get_global_parallelism();
        match self.symbolic.raw() {
            SymbolicCholeskyRaw::Simplicial(sym) => {
                let l = SparseColMatRef::<usize, f64>::new(sym.factor(), &self.l_values);
                faer::sparse::linalg::triangular_solve::solve_lower_triangular_in_place(
                    l,
                    Conj::No,
                    y.as_mut(),
                    par,
                );
            }
            SymbolicCholeskyRaw::Supernodal(sym) => {
                let mut mem = MemBuffer::new(sym.solve_in_place_scratch::<f64>(x.ncols(), par));
                SupernodalLltRef::new(sym, &self.l_values).l_solve_with_conj(
                    Conj::No,
                    y.as_mut(),
                    par,
                    MemStack::new(&mut mem),
                );
            }
        }
        y
    }

    /// `B^T K^-1 B` from the factor, without solving for every column of
    /// `B`: with `B = G^T - A Q` (`gt` the sparse columns of `G^T`, entries
    /// on fixed dofs ignored; `A Q` an optional dense low-rank part, `A`
    /// `ndof x k` and `Q` `k x columns`) and `K = P^T L L^T P`, the columns
    /// of `P G^T` vanish above the first position `t` any of their dofs
    /// takes in the factor's order, so `L^-1 P G^T` is `L_tt^-1 (P G^T)_t`
    /// with `L_tt` the dense trailing block `L[t.., t..]`, and
    /// `B^T K^-1 B = W^T W` with `W = L^-1 P B`. `W`'s rows from `t` on are
    /// formed densely (one triangular solve, multithreaded BLAS-3), its
    /// rows before `t` are those of `-(L^-1 P A) Q`. With the contact dofs
    /// ordered last ([`crate::mechanics::ordering::contact_last`]), `L_tt` is only as
    /// large as they are. `None` when the trailing block would exceed
    /// `max_block` rows (the dofs are not last in the order): the caller
    /// falls back to solves.
    pub fn condensed_flexibility(
        &self,
        gt: &[Vec<(usize, f64)>],
        low_rank: Option<(&nalgebra::DMatrix<f64>, &nalgebra::DMatrix<f64>)>,
        max_block: usize,
    ) -> Option<nalgebra::DMatrix<f64>> {
        let n = self.k.ndof;
        let nc = gt.len();
        let par = faer::get_global_parallelism();
        let SortedSolve {
            mut y,
            order,
            lead,
            t,
            m,
        } = self.sorted_trailing_solve(gt, self.sorted_columns(gt), max_block)?;
        let blocks = leading_zero_blocks(&lead, m);
        // `s` in the sorted order: `Y^T Y` plus the low-rank part's terms.
        let mut s = Mat::<f64>::zeros(nc, nc);
        let blocks = if let Some((a, q)) = low_rank {
            let k = a.ncols();
            let a0 = Mat::<f64>::from_fn(n, k, |i, j| if self.fixed[i] { 0.0 } else { a[(i, j)] });
            let ya = self.forward_solve(a0.as_ref());
            let qf = Mat::<f64>::from_fn(k, nc, |i, j| q[(i, order[j])]);
            // Rows from t: W_t = Y_t - (L^-1 P A)_t Q (dense: no leading
            // zeros left).
            faer::linalg::matmul::matmul(
                y.as_mut(),
                Accum::Add,
                ya.as_ref().subrows(t, m),
                qf.as_ref(),
                -1.0,
                par,
            );
            // Rows before t: Q^T (Ya_0^T Ya_0) Q.
            let head = ya.as_ref().subrows(0, t);
            let mut g = Mat::<f64>::zeros(k, k);
            faer::linalg::matmul::matmul(
                g.as_mut(),
                Accum::Replace,
                head.transpose(),
                head,
                1.0,
                par,
            );
            let mut gq = Mat::<f64>::zeros(k, nc);
            faer::linalg::matmul::matmul(
                gq.as_mut(),
                Accum::Replace,
                g.as_ref(),
                qf.as_ref(),
                1.0,
                par,
            );
            faer::linalg::matmul::matmul(
                s.as_mut(),
                Accum::Replace,
                qf.transpose(),
                gq.as_ref(),
                1.0,
                par,
            );
            leading_zero_blocks(&vec![0; nc], m)
        } else {
            blocks
        };
        // Block column `[k0, k1)` against every column before `k1`: their
        // products vanish above the later column's first row, `r`.
        for &(k0, k1, r) in &blocks {
            faer::linalg::matmul::matmul(
                s.as_mut().submatrix_mut(0, k0, k1, k1 - k0),
                Accum::Add,
                y.as_ref().submatrix(r, 0, m - r, k1).transpose(),
                y.as_ref().submatrix(r, k0, m - r, k1 - k0),
                1.0,
                par,
            );
        }
        // The part below the blocks mirrored (tile by tile), then back to
        // the columns' order.
        const TILE: usize = 64;
        for &(k0, k1, _) in &blocks {
            for j0 in (k0..k1).step_by(TILE) {
                for i0 in (k1..nc).step_by(TILE) {
                    for j in j0..(j0 + TILE).min(k1) {
                        for i in i0..(i0 + TILE).min(nc) {
                            s[(i, j)] = s[(j, i)];
                        }
                    }
                }
            }
        }
        let mut out = nalgebra::DMatrix::<f64>::zeros(nc, nc);
        for (kb, &cb) in order.iter().enumerate() {
            let (from, mut to) = (s.col_as_slice(kb), out.column_mut(cb));
            for (v, &ca) in from.iter().zip(&order) {
                to[ca] = *v;
            }
        }
        Some(out)
    }

    /// `(G K^-1 G^T)^-1` where `Y = L_tt^-1 G_c^T`'s staircase is steep (a
    /// contact node's unknowns per pair, as against a rigid master): by the
    /// Schur complement of `K` on the contact unknowns
    /// (`mechanics::solve::schur_inverse`) where `schur` allows it and
    /// `G_c G_c^T` is banded, else from the Cholesky factor of `S` by a QL
    /// factorisation of `Y` ([`crate::mechanics::condensed_factor`]).
    /// `None` otherwise, or as
    /// [`FactorizedStiffness::condensed_flexibility`] says.
    pub fn condensed_inverse(
        &self,
        gt: &[Vec<(usize, f64)>],
        max_block: usize,
        schur: bool,
    ) -> Option<CondensedInverse> {
        let n = self.k.ndof;
        let columns = self.sorted_columns(gt);
        if !ql_pays(&columns.lead, n - columns.t) {
            return None;
        }
        let t = columns.t;
        let contact = if schur {
            self.contact_rows(gt, &columns.order, &columns.inv, t)
        } else {
            None
        };
        let SortedSolve { y, order, lead, .. } =
            self.sorted_trailing_solve(gt, columns, max_block)?;
        if let Some(contact) = contact {
            return self.schur_inverse(&contact, y, &order, t);
        }
        let (s_inv, norm) = CondensedFactor::from_staircase(y, order, &lead).inverse()?;
        Some(CondensedInverse {
            s_inv,
            norm,
            schur: false,
        })
    }

    /// Each column's first row in the factor's order (`n`: no free dof).
    fn first_rows(&self, gt: &[Vec<(usize, f64)>], inv: &[usize]) -> Vec<usize> {
        gt.iter()
            .map(|col| {
                col.iter()
                    .filter(|(d, _)| !self.fixed[*d])
                    .map(|(d, _)| inv[*d])
                    .min()
                    .unwrap_or(self.k.ndof)
            })
            .collect()
    }

    /// The columns of `G^T` sorted by their first row in the factor's
    /// order: `order[k]` the column at position `k`, zero above row
    /// `lead[k]` (counted from `t`, the first row of any), with each dof's
    /// position `inv`.
    fn sorted_columns(&self, gt: &[Vec<(usize, f64)>]) -> SortedColumns {
        let n = self.k.ndof;
        let inv = self.position();
        let first = self.first_rows(gt, &inv);
        let t = first.iter().copied().min().unwrap_or(n);
        let mut order: Vec<usize> = (0..gt.len()).collect();
        order.sort_by_key(|&c| (first[c], c));
        let lead: Vec<usize> = order.iter().map(|&c| first[c].min(n) - t).collect();
        SortedColumns {
            inv,
            order,
            lead,
            t,
        }
    }

    /// `Y = L_tt^-1 (P G^T)_t` in the sorted order of `columns` (`y`'s
    /// column `k` is `G^T`'s column `order[k]`, zero above `lead[k]`, and so
    /// is `L_tt^-1` of it): each block of columns solved from its first
    /// nonzero row on. `None` when the trailing block would exceed
    /// `max_block` rows.
    fn sorted_trailing_solve(
        &self,
        gt: &[Vec<(usize, f64)>],
        columns: SortedColumns,
        max_block: usize,
    ) -> Option<SortedSolve> {
        let SortedColumns {
            inv,
            order,
            lead,
            t,
        } = columns;
        let m = self.k.ndof - t;
        if m > max_block {
            return None;
        }
        let mut y = Mat::<f64>::zeros(m, gt.len());
        for (k, &c) in order.iter().enumerate() {
            for &(d, v) in &gt[c] {
                if !self.fixed[d] {
                    y[(inv[d] - t, k)] += v;
                }
            }
        }
        if m > 0 {
            // One block of columns per task, each solved on one thread
            // (faer's own threads over one block of 256 columns left the
            // second core idle half the time).
            use rayon::prelude::*;
            let l = self.trailing_block(t);
            let blocks = leading_zero_blocks(&lead, m);
            y.as_mut()
                .par_col_chunks_mut(LEADING_ZERO_BLOCK)
                .zip(blocks.par_iter())
                .for_each(|(yb, &(k0, k1, r))| {
                    faer::linalg::triangular_solve::solve_lower_triangular_in_place(
                        l.as_ref().submatrix(r, r, m - r, m - r),
                        yb.submatrix_mut(r, 0, m - r, k1 - k0),
                        faer::Par::Seq,
                    );
                });
        }
        Some(SortedSolve {
            y,
            order,
            lead,
            t,
            m,
        })
    }
}

/// Columns `lead`-sorted (each zero above its `lead` row, ascending) cut
/// into blocks `(k0, k1, r)` of at most [`LEADING_ZERO_BLOCK`] columns, `r`
/// the block's first nonzero row (`lead[k0]`, at most `m`).
fn leading_zero_blocks(lead: &[usize], m: usize) -> Vec<(usize, usize, usize)> {
    (0..lead.len())
        .step_by(LEADING_ZERO_BLOCK)
        .map(|k0| {
            let k1 = (k0 + LEADING_ZERO_BLOCK).min(lead.len());
            (k0, k1, lead[k0].min(m))
        })
        .collect()
}

/// Columns per block of the condensation's triangular solve and product
/// (wide enough for BLAS-3 speed, narrow enough that a block's leading
/// zeros are shared by most of its columns).
const LEADING_ZERO_BLOCK: usize = 256;

/// [`FactorizedStiffness::sorted_columns`]'s answer.
struct SortedColumns {
    inv: Vec<usize>,
    order: Vec<usize>,
    lead: Vec<usize>,
    t: usize,
}

/// [`FactorizedStiffness::sorted_trailing_solve`]'s answer.
struct SortedSolve {
    y: Mat<f64>,
    order: Vec<usize>,
    lead: Vec<usize>,
    t: usize,
    m: usize,
}
