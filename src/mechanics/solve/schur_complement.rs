//! The Schur complement of `K` on the factor's trailing positions (the
//! contact unknowns ordered last), from the factor's earlier columns instead
//! of the product of its trailing block.
//!
//! With `P K P^T = L L^T` and `t` the trailing block's first position,
//! `(P K P^T)_tt = L_{t,<t} L_{t,<t}^T + L_tt L_tt^T`, so
//!
//! ```text
//! Sch = L_tt L_tt^T = (P K P^T)_tt - L_{t,<t} L_{t,<t}^T.
//! ```
//!
//! Only the earlier columns with rows at or after `t` contribute: with the
//! contact nodes last, the separators whose fill reaches the contact edge
//! and the columns next to it. Each supernode's rows at or after `t` form a
//! dense panel `V` (`rc x w`), whose `V V^T` is subtracted tile by tile, at
//! `rc^2 w` flops per panel, against `m^3 / 3` for `L_tt L_tt^T` (the
//! 5,001-pair block: about 30 times fewer, issue 22 goal 3).

use super::schur_inverse::lower_gram;
use super::{reduced_entry, FactorizedStiffness};
use crate::mechanics::condensed_factor::for_lower_tiles;
use faer::sparse::linalg::cholesky::{supernodal::SupernodalLltRef, SymbolicCholeskyRaw};
use faer::{Accum, Mat, MatRef};
use rayon::prelude::*;

/// Rows of a panel per tile of its product (each tile one general product
/// on one thread; the tiles of one column of tiles write their own columns
/// of the complement).
const TILE: usize = 128;

/// Panels with fewer rows than this are subtracted by plain loops.
const SMALL_PANEL_ROWS: usize = 32;

impl FactorizedStiffness {
    /// `Sch = L_tt L_tt^T`, dense and symmetric, column-major `m x m` with
    /// `m = ndof - t`: from the earlier columns where their panels cost
    /// fewer flops than the product (module docs; with AMD on a long strip
    /// they cost ten times more), else as the product.
    pub(super) fn trailing_schur_complement(&self, t: usize) -> Vec<f64> {
        let m = self.k.ndof - t;
        if self.panel_flops(t) <= (m as f64).powi(3) / 3.0 {
            return self.schur_complement_from_panels(t);
        }
        let lower = lower_gram(self.trailing_block(t), faer::get_global_parallelism());
        let mut sch = vec![0.0; m * m];
        for (j, col) in sch.chunks_mut(m.max(1)).enumerate().take(m) {
            col[j..].copy_from_slice(&lower.col_as_slice(j)[j..]);
        }
        drop(lower);
        for_lower_tiles(m, |i, j| sch[i * m + j] = sch[j * m + i]);
        sch
    }

    /// `Sch` from the earlier columns' panels (module docs).
    fn schur_complement_from_panels(&self, t: usize) -> Vec<f64> {
        let n = self.k.ndof;
        let m = n - t;
        let mut sch = vec![0.0; m * m];
        self.add_trailing_stiffness(t, &mut sch);
        match self.symbolic.raw() {
            SymbolicCholeskyRaw::Simplicial(sym) => {
                let (cp, ri) = (sym.col_ptr(), sym.row_idx());
                for j in 0..t.min(n) {
                    let range = cp[j]..cp[j + 1];
                    let from = range.start + ri[range.clone()].partition_point(|&r| r < t);
                    let pos: Vec<usize> = ri[from..range.end].iter().map(|&r| r - t).collect();
                    let panel = Mat::<f64>::from_fn(pos.len(), 1, |i, _| self.l_values[from + i]);
                    subtract_panel_gram(&mut sch, m, &pos, panel.as_ref());
                }
            }
            SymbolicCholeskyRaw::Supernodal(sym) => {
                let lref = SupernodalLltRef::new(sym, &self.l_values);
                let begins = sym.supernode_begin();
                for s in 0..sym.n_supernodes() {
                    let start = begins[s];
                    if start >= t {
                        break;
                    }
                    let node = lref.supernode(s);
                    let (val, pattern) = (node.val(), node.pattern());
                    let size = val.ncols();
                    // Rows at or after t: in the diagonal block (a supernode
                    // that straddles t) and in the pattern below it.
                    let mut rows: Vec<(usize, usize)> = (t.max(start)..start + size)
                        .map(|r| (r - t, r - start))
                        .collect();
                    rows.extend(
                        pattern
                            .iter()
                            .enumerate()
                            .filter(|(_, &r)| r >= t)
                            .map(|(idx, &r)| (r - t, size + idx)),
                    );
                    if rows.is_empty() {
                        continue;
                    }
                    rows.sort_unstable();
                    let width = size.min(t - start);
                    let pos: Vec<usize> = rows.iter().map(|r| r.0).collect();
                    let panel = Mat::<f64>::from_fn(rows.len(), width, |i, j| val[(rows[i].1, j)]);
                    subtract_panel_gram(&mut sch, m, &pos, panel.as_ref());
                }
            }
        }
        // The lower triangle mirrored.
        for_lower_tiles(m, |i, j| sch[i * m + j] = sch[j * m + i]);
        sch
    }

    /// The flops of [`FactorizedStiffness::trailing_schur_complement`]'s
    /// panels, `sum rc^2 w` (`rc` rows at or after `t`, `w` columns before
    /// it), from the symbolic factorisation alone.
    pub(super) fn panel_flops(&self, t: usize) -> f64 {
        let n = self.k.ndof;
        match self.symbolic.raw() {
            SymbolicCholeskyRaw::Simplicial(sym) => {
                let (cp, ri) = (sym.col_ptr(), sym.row_idx());
                (0..t.min(n))
                    .map(|j| {
                        let rows = &ri[cp[j]..cp[j + 1]];
                        let rc = (rows.len() - rows.partition_point(|&r| r < t)) as f64;
                        rc * rc
                    })
                    .sum()
            }
            SymbolicCholeskyRaw::Supernodal(sym) => {
                let begins = sym.supernode_begin();
                let ends = sym.supernode_end();
                (0..sym.n_supernodes())
                    .take_while(|&s| begins[s] < t)
                    .map(|s| {
                        let (start, end) = (begins[s], ends[s]);
                        let pattern = sym.supernode(s).pattern();
                        let rc = (end.saturating_sub(t.max(start))
                            + pattern.iter().filter(|&&r| r >= t).count())
                            as f64;
                        rc * rc * (end.min(t) - start) as f64
                    })
                    .sum()
            }
        }
    }

    /// Adds the lower triangle of `(P K P^T)_tt` (the factorised matrix: the
    /// fixed unknowns eliminated with a unit diagonal) into `sch`.
    fn add_trailing_stiffness(&self, t: usize, sch: &mut [f64]) {
        let m = self.k.ndof - t;
        let inv = self.position();
        let k = &self.k;
        for c in 0..k.ndof {
            let pc = inv[c];
            if pc < t {
                continue;
            }
            for p in k.col_ptr[c]..k.col_ptr[c + 1] {
                let r = k.row_idx[p];
                let pr = inv[r];
                if pr < t {
                    continue;
                }
                let v = reduced_entry(k, &self.fixed, p, c);
                let (row, col) = (pr.max(pc) - t, pr.min(pc) - t);
                sch[col * m + row] += v;
            }
        }
    }
}

/// `sch -= V V^T` on the lower triangle, `V`'s row `i` at position `pos[i]`
/// (ascending) of the column-major `m x m` `sch`.
fn subtract_panel_gram(sch: &mut [f64], m: usize, pos: &[usize], v: MatRef<'_, f64>) {
    let rc = pos.len();
    if rc < SMALL_PANEL_ROWS {
        for b in 0..rc {
            let col = &mut sch[pos[b] * m..(pos[b] + 1) * m];
            for a in b..rc {
                let dot: f64 = (0..v.ncols()).map(|k| v[(a, k)] * v[(b, k)]).sum();
                col[pos[a]] -= dot;
            }
        }
        return;
    }
    // One column of tiles per task: tile `J` writes the columns `pos[J]`,
    // disjoint from the other tiles' since `pos` ascends.
    let mut columns: Vec<&mut [f64]> = sch.chunks_mut(m).collect();
    let mut tasks: Vec<(usize, Vec<&mut [f64]>)> = Vec::new();
    let mut rest: &mut [&mut [f64]] = &mut columns;
    let mut taken = 0;
    for j0 in (0..rc).step_by(TILE) {
        let j1 = (j0 + TILE).min(rc);
        let end = pos[j1 - 1] + 1;
        let (head, tail) = std::mem::take(&mut rest).split_at_mut(end - taken);
        let base = pos[j0];
        let mine: Vec<&mut [f64]> = head
            .iter_mut()
            .skip(base - taken)
            .map(|c| &mut **c)
            .collect();
        tasks.push((j0, mine));
        rest = tail;
        taken = end;
    }
    tasks.into_par_iter().for_each(|(j0, mut mine)| {
        let j1 = (j0 + TILE).min(rc);
        let base = pos[j0];
        let mut tile = Mat::<f64>::zeros(TILE, TILE);
        for i0 in (j0..rc).step_by(TILE) {
            let i1 = (i0 + TILE).min(rc);
            let mut out = tile.as_mut().submatrix_mut(0, 0, i1 - i0, j1 - j0);
            faer::linalg::matmul::matmul(
                out.as_mut(),
                Accum::Replace,
                v.subrows(i0, i1 - i0),
                v.subrows(j0, j1 - j0).transpose(),
                1.0,
                faer::Par::Seq,
            );
            for b in j0..j1 {
                let col = &mut mine[pos[b] - base];
                for a in i0.max(b)..i1 {
                    col[pos[a]] -= out[(a - i0, b - j0)];
                }
            }
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::assembly::Stiffness;

    /// A diagonally dominant SPD matrix with 2 unknowns per node of an
    /// `nx x ny` grid, nodes coupled within `reach` grid steps (a wide
    /// stencil, as the RPIM supports give).
    fn grid_stiffness(nx: usize, ny: usize, reach: i64) -> Stiffness {
        let ndof = 2 * nx * ny;
        let mut cols: Vec<Vec<(usize, f64)>> = vec![Vec::new(); ndof];
        let mut diag = vec![1.0; ndof];
        for a in 0..nx * ny {
            let (ax, ay) = ((a % nx) as i64, (a / nx) as i64);
            for b in a + 1..nx * ny {
                let (bx, by) = ((b % nx) as i64, (b / nx) as i64);
                if (ax - bx).abs() > reach || (ay - by).abs() > reach {
                    continue;
                }
                for (da, db) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
                    let (i, j) = (2 * a + da, 2 * b + db);
                    let v = -(((i * 31 + j * 17) % 13) as f64 + 1.0) / 13.0;
                    cols[j].push((i, v));
                    diag[i] += v.abs();
                    diag[j] += v.abs();
                }
            }
            cols[2 * a + 1].push((2 * a, 0.1));
            diag[2 * a] += 0.1;
            diag[2 * a + 1] += 0.1;
        }
        let (mut col_ptr, mut row_idx, mut values) = (vec![0], Vec::new(), Vec::new());
        for (j, mut col) in cols.into_iter().enumerate() {
            col.push((j, diag[j]));
            col.sort_by_key(|e| e.0);
            for (i, v) in col {
                row_idx.push(i);
                values.push(v);
            }
            col_ptr.push(row_idx.len());
        }
        Stiffness {
            ndof,
            col_ptr,
            row_idx,
            values,
            suspension: 0.0,
        }
    }

    /// The complement from the earlier columns against `L_tt L_tt^T`, for
    /// the top row's unknowns last (one fixed among them) and for a first
    /// position `t` a few unknowns further up (straddling a supernode).
    fn compare(nx: usize, ny: usize, reach: i64) -> bool {
        let k = grid_stiffness(nx, ny, reach);
        let ndof = k.ndof;
        let top: Vec<usize> = (2 * nx * (ny - 1)..ndof).collect();
        let mut order: Vec<usize> = (0..2 * nx * (ny - 1)).collect();
        order.extend(&top);
        let mut fixed = vec![false; ndof];
        fixed[3] = true;
        fixed[top[5]] = true;
        let f = FactorizedStiffness::with_named_ordering(k, fixed, Some(order), "test").unwrap();
        for t in [ndof - top.len(), ndof - top.len() - 7, ndof - 1] {
            let m = ndof - t;
            let want = lower_gram(f.trailing_block(t), faer::Par::Seq);
            let scale = (0..m).map(|i| want[(i, i)]).fold(0.0, f64::max);
            assert!(f.panel_flops(t) > 0.0);
            // The panels, and whichever way the flops choose.
            for got in [
                f.schur_complement_from_panels(t),
                f.trailing_schur_complement(t),
            ] {
                for j in 0..m {
                    for i in j..m {
                        let (a, b) = (got[j * m + i], got[i * m + j]);
                        assert_eq!(a, b, "not symmetric at ({i}, {j})");
                        assert!(
                            (a - want[(i, j)]).abs() <= 1e-13 * scale,
                            "t = {t}, ({i}, {j}): {a} against {}",
                            want[(i, j)]
                        );
                    }
                }
            }
        }
        f.is_supernodal()
    }

    #[test]
    fn the_complement_from_the_earlier_columns_is_the_trailing_blocks_gram() {
        // A narrow stencil on a small grid factorises simplicially, a wide
        // one on a larger grid by supernodes (panels past the small-panel
        // loops and two tiles of them included: the top row has 2 x 70
        // unknowns).
        assert!(!compare(6, 5, 1));
        assert!(compare(70, 12, 3));
    }
}
