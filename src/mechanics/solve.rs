//! Sparse Cholesky solve of `K U = F` with essential conditions on nodal
//! values (faer's supernodal/simplicial `Llt`).
//!
//! Fixed degrees of freedom are eliminated symmetrically inside the same
//! sparsity pattern: their rows and columns are zeroed and their diagonal set
//! to 1, the coupling `K_fp u_p` moves to the right-hand side. The symbolic
//! factorisation is computed once and reused by [`FactorizedStiffness::refactor`]
//! (new values, same pattern: load steps, new materials).

use super::assembly::Stiffness;
use super::condensed_factor::{ql_pays, CondensedFactor};
use crate::error::Error;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, supernodal::SupernodalLltRef, LltRef, SymbolicCholesky,
    SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::{SparseColMat, SparseColMatRef, SymbolicSparseColMat, SymbolicSparseColMatRef};
use faer::{Accum, Conj, Mat, MatMut, MatRef, Side};
use std::sync::Arc;

/// The numeric factorisation's memory, known from the symbolic one before
/// it is allocated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FactorSize {
    /// Stored entries of the Cholesky factor (8 bytes each).
    pub entries: usize,
    /// Bytes of the numeric factorisation's workspace.
    pub scratch_bytes: usize,
    /// Bytes of the copy of `K` it factorises (the fixed unknowns
    /// eliminated), freed with the workspace once it is done.
    pub reduced_bytes: usize,
}

/// A stiffness with its fixed degrees of freedom whose symbolic Cholesky
/// factorisation is done: the factor's size is known
/// ([`SymbolicStiffness::size`]), its values not yet allocated
/// ([`SymbolicStiffness::factorize`]).
#[derive(Debug)]
pub struct SymbolicStiffness {
    k: Stiffness,
    fixed: Vec<bool>,
    symbolic: SymbolicCholesky<usize>,
    ordering: &'static str,
}

impl SymbolicStiffness {
    /// The symbolic factorisation of `k` with the dofs flagged in `fixed`
    /// held, in the ordering `order` (`order[new] = old`, named `name`;
    /// `None`: faer's AMD), as for [`FactorizedStiffness::with_named_ordering`].
    pub fn new(
        k: Stiffness,
        fixed: Vec<bool>,
        order: Option<Vec<usize>>,
        name: &'static str,
    ) -> Result<Self, Error> {
        let ordering = if order.is_some() { name } else { "amd" };
        if fixed.len() != k.ndof {
            return Err(Error::numerical(
                "fixed mask length differs from the number of dofs",
            ));
        }
        check_translations(&k, &fixed)?;
        let symbolic = symbolic_cholesky(&k, order.as_deref())?;
        Ok(Self {
            k,
            fixed,
            symbolic,
            ordering,
        })
    }

    /// What the numeric factorisation will allocate.
    pub fn size(&self) -> FactorSize {
        let scratch = self.symbolic.factorize_numeric_llt_scratch::<f64>(
            faer::get_global_parallelism(),
            Default::default(),
        );
        FactorSize {
            entries: self.symbolic.len_val(),
            scratch_bytes: scratch.size_bytes(),
            reduced_bytes: 16 * self.k.values.len() + 8 * (self.k.ndof + 1),
        }
    }

    /// The numeric factorisation.
    pub fn factorize(self) -> Result<FactorizedStiffness, Error> {
        let a = reduced(&self.k, &self.fixed);
        let l_values = numeric(&self.symbolic, &a)?;
        Ok(FactorizedStiffness {
            k: self.k,
            fixed: self.fixed,
            symbolic: Arc::new(self.symbolic),
            l_values,
            ordering: self.ordering,
        })
    }
}

/// A factorised stiffness with its fixed degrees of freedom.
#[derive(Debug, Clone)]
pub struct FactorizedStiffness {
    k: Stiffness,
    fixed: Vec<bool>,
    symbolic: Arc<SymbolicCholesky<usize>>,
    l_values: Vec<f64>,
    ordering: &'static str,
}

/// The symbolic Cholesky factorisation of `k`'s pattern (the reduced
/// matrix keeps it) in the ordering `order` (`order[new] = old`; `None`:
/// faer's AMD).
pub(super) fn symbolic_cholesky(
    k: &Stiffness,
    order: Option<&[usize]>,
) -> Result<SymbolicCholesky<usize>, Error> {
    let inv: Option<Vec<usize>> = order.map(|o| {
        let mut inv = vec![0; o.len()];
        for (new, &old) in o.iter().enumerate() {
            inv[old] = new;
        }
        inv
    });
    let ord = match (order, &inv) {
        (Some(o), Some(i)) => {
            if o.len() != k.ndof {
                return Err(Error::numerical(
                    "ordering length differs from the number of dofs",
                ));
            }
            SymmetricOrdering::Custom(faer::perm::PermRef::new_checked(o, i, k.ndof))
        }
        _ => SymmetricOrdering::Amd,
    };
    let pattern =
        SymbolicSparseColMatRef::new_checked(k.ndof, k.ndof, &k.col_ptr, None, &k.row_idx);
    factorize_symbolic_cholesky(pattern, Side::Upper, ord, Default::default())
        .map_err(|e| Error::numerical(format!("symbolic Cholesky failed: {e:?}")))
}

/// `f64` to a factor's precision.
pub(super) trait ToPrecision<T> {
    /// The value in `T`.
    fn to_precision(self) -> T;
}

impl ToPrecision<f32> for f64 {
    fn to_precision(self) -> f32 {
        self as f32
    }
}

impl ToPrecision<f64> for f64 {
    fn to_precision(self) -> f64 {
        self
    }
}

pub(super) fn numeric<T: faer::traits::RealField + Copy + From<f32>>(
    symbolic: &SymbolicCholesky<usize>,
    a: &SparseColMat<usize, T>,
) -> Result<Vec<T>, Error> {
    let par = faer::get_global_parallelism();
    let mut l = vec![T::from(0.0); symbolic.len_val()];
    let mut mem =
        MemBuffer::new(symbolic.factorize_numeric_llt_scratch::<T>(par, Default::default()));
    symbolic
        .factorize_numeric_llt(
            &mut l,
            a.as_ref(),
            Side::Upper,
            Default::default(),
            par,
            MemStack::new(&mut mem),
            Default::default(),
        )
        .map_err(|e| {
            Error::numerical(format!(
                "Cholesky failed ({e:?}): the stiffness is not positive definite"
            ))
        })?;
    Ok(l)
}

/// `k` with the `fixed` unknowns eliminated (rows and columns zeroed, unit
/// diagonal), in precision `T`.
pub(super) fn reduced<T>(k: &Stiffness, fixed: &[bool]) -> SparseColMat<usize, T>
where
    f64: ToPrecision<T>,
{
    let mut vals = Vec::with_capacity(k.values.len());
    for c in 0..k.ndof {
        for p in k.col_ptr[c]..k.col_ptr[c + 1] {
            let r = k.row_idx[p];
            let v = if fixed[r] || fixed[c] {
                if r == c {
                    1.0
                } else {
                    0.0
                }
            } else {
                k.values[p]
            };
            vals.push(v.to_precision());
        }
    }
    let sym = SymbolicSparseColMat::new_checked(
        k.ndof,
        k.ndof,
        k.col_ptr.clone(),
        None,
        k.row_idx.clone(),
    );
    SparseColMat::new(sym, vals)
}

/// `||K t||` at or below this many ulps of `|| |K| t ||` means `K t = 0`
/// up to round-off.
const RIGID_MODE_ULPS: f64 = 64.0;

/// A body with no fixed dof in x (or y) whose stiffness does not resist a
/// translation in x (or y), up to round-off, is free to move: report it
/// instead of relying on the Cholesky to break down on round-off.
fn check_translations(k: &Stiffness, fixed: &[bool]) -> Result<(), Error> {
    if k.suspension > 0.0 {
        // Eq. 4.20 holds the rigid modes, however weakly (alpha_sd down to
        // 1e-10 is below this test's round-off floor on fine meshes).
        return Ok(());
    }
    let abs = Stiffness {
        values: k.values.iter().map(|v| v.abs()).collect(),
        ..k.clone()
    };
    for dir in 0..2 {
        if (dir..k.ndof).step_by(2).any(|i| fixed[i]) {
            continue;
        }
        let t: Vec<f64> = (0..k.ndof)
            .map(|i| if i % 2 == dir { 1.0 } else { 0.0 })
            .collect();
        let norm = |v: Vec<f64>| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let (kt, akt) = (norm(k.mul_vec(&t)), norm(abs.mul_vec(&t)));
        if kt <= RIGID_MODE_ULPS * f64::EPSILON * akt {
            return Err(Error::numerical(format!(
                "the body is free to translate in {} (||K t|| = {kt:.1e}): nothing holds it; \
                 add a [[body.bc]] that fixes u{} somewhere (e.g. a `point`), or an \
                 [[interface]] that presses it against another body",
                ["x", "y"][dir],
                ["x", "y"][dir]
            )));
        }
    }
    Ok(())
}

/// Largest relative equilibrium residual ([`FactorizedStiffness::residual`])
/// accepted by [`FactorizedStiffness::solve_checked`].
pub const MAX_RELATIVE_RESIDUAL: f64 = 1e-8;

impl FactorizedStiffness {
    /// Factorises `k` with the degrees of freedom flagged in `fixed` held.
    pub fn new(k: Stiffness, fixed: Vec<bool>) -> Result<Self, Error> {
        Self::with_ordering(k, fixed, None)
    }

    /// Like [`FactorizedStiffness::new`] with a fill-reducing ordering of the
    /// dofs (`order[new] = old`, e.g. [`super::ordering::nested_dissection`]);
    /// `None` uses faer's AMD.
    pub fn with_ordering(
        k: Stiffness,
        fixed: Vec<bool>,
        order: Option<Vec<usize>>,
    ) -> Result<Self, Error> {
        let name = if order.is_some() { "custom" } else { "amd" };
        Self::with_named_ordering(k, fixed, order, name)
    }

    /// Like [`FactorizedStiffness::with_ordering`], naming the ordering for
    /// [`FactorizedStiffness::ordering`] (`None` is faer's AMD whatever the
    /// name).
    pub fn with_named_ordering(
        k: Stiffness,
        fixed: Vec<bool>,
        order: Option<Vec<usize>>,
        name: &'static str,
    ) -> Result<Self, Error> {
        Self::with_named_ordering_checked(k, fixed, order, name, &mut |_| Ok(()))
    }

    /// Like [`FactorizedStiffness::with_named_ordering`], calling
    /// `before_numeric` with the factor's exact size once the symbolic
    /// factorisation has given it and before the numeric factorisation
    /// allocates it: an error there (the resource guard's second check,
    /// `simulation::resources::Guard`) is returned without factorising.
    pub fn with_named_ordering_checked(
        k: Stiffness,
        fixed: Vec<bool>,
        order: Option<Vec<usize>>,
        name: &'static str,
        before_numeric: &mut dyn FnMut(FactorSize) -> Result<(), Error>,
    ) -> Result<Self, Error> {
        let s = SymbolicStiffness::new(k, fixed, order, name)?;
        before_numeric(s.size())?;
        s.factorize()
    }

    /// Number of nonzeros of the Cholesky factor.
    pub fn factor_nnz(&self) -> usize {
        self.l_values.len()
    }

    /// The fill-reducing ordering: `amd`, `nested_dissection`,
    /// `contact_last_amd`, `contact_last_nested_dissection` or `custom`.
    pub fn ordering(&self) -> &'static str {
        self.ordering
    }

    /// Whether the factor is supernodal (else simplicial).
    pub fn is_supernodal(&self) -> bool {
        matches!(self.symbolic.raw(), SymbolicCholeskyRaw::Supernodal(_))
    }

    /// The position of each dof in the factor's order (`inv[old] = new`).
    fn position(&self) -> Vec<usize> {
        match self.symbolic.perm() {
            Some(p) => p.arrays().1.to_vec(),
            None => (0..self.k.ndof).collect(),
        }
    }

    /// The trailing diagonal block `L[t.., t..]` of the factor, dense.
    fn trailing_block(&self, t: usize) -> Mat<f64> {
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
    /// ordered last ([`super::ordering::contact_last`]), `L_tt` is only as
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
        } = self.sorted_trailing_solve(gt, max_block)?;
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

    /// The Cholesky factor of `G K^-1 G^T` straight from `Y = L_tt^-1 G_c^T`
    /// by a QL factorisation ([`super::condensed_factor`]), where `Y`'s
    /// staircase makes it cheap (a contact node's unknowns per pair, as
    /// against a rigid master); `None` otherwise, or as
    /// [`FactorizedStiffness::condensed_flexibility`] says.
    pub fn condensed_factor(
        &self,
        gt: &[Vec<(usize, f64)>],
        max_block: usize,
    ) -> Option<CondensedFactor> {
        let (n, inv) = (self.k.ndof, self.position());
        let first = self.first_rows(gt, &inv);
        let t = first.iter().copied().min().unwrap_or(n);
        let mut lead: Vec<usize> = first.iter().map(|&f| f.min(n) - t).collect();
        lead.sort_unstable();
        if !ql_pays(&lead, n - t) {
            return None;
        }
        let SortedSolve { y, order, lead, .. } = self.sorted_trailing_solve(gt, max_block)?;
        Some(CondensedFactor::from_staircase(y, order, &lead))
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

    /// `Y = L_tt^-1 (P G^T)_t` with the columns sorted by their first row
    /// (`y`'s column `k` is `G^T`'s column `order[k]`, zero above `lead[k]`,
    /// rows counted from `t`, and so is `L_tt^-1` of it): each block of
    /// columns solved from its first nonzero row on. `None` when the
    /// trailing block would exceed `max_block` rows.
    fn sorted_trailing_solve(
        &self,
        gt: &[Vec<(usize, f64)>],
        max_block: usize,
    ) -> Option<SortedSolve> {
        let n = self.k.ndof;
        let nc = gt.len();
        let inv = self.position();
        let first = self.first_rows(gt, &inv);
        let t = first.iter().copied().min().unwrap_or(n);
        let m = n - t;
        if m > max_block {
            return None;
        }
        let par = faer::get_global_parallelism();
        let mut order: Vec<usize> = (0..nc).collect();
        order.sort_by_key(|&c| (first[c], c));
        let lead: Vec<usize> = order.iter().map(|&c| first[c].min(n) - t).collect();
        let mut y = Mat::<f64>::zeros(m, nc);
        for (k, &c) in order.iter().enumerate() {
            for &(d, v) in &gt[c] {
                if !self.fixed[d] {
                    y[(inv[d] - t, k)] += v;
                }
            }
        }
        if m > 0 {
            let l = self.trailing_block(t);
            for &(k0, k1, r) in &leading_zero_blocks(&lead, m) {
                faer::linalg::triangular_solve::solve_lower_triangular_in_place(
                    l.as_ref().submatrix(r, r, m - r, m - r),
                    y.as_mut().submatrix_mut(r, k0, m - r, k1 - k0),
                    par,
                );
            }
        }
        Some(SortedSolve {
            y,
            order,
            lead,
            t,
            m,
        })
    }

    /// Refactorises with new values of the same sparsity pattern, reusing the
    /// symbolic factorisation.
    pub fn refactor(&mut self, k: Stiffness) -> Result<(), Error> {
        if k.col_ptr != self.k.col_ptr || k.row_idx != self.k.row_idx {
            return Err(Error::numerical("refactor: sparsity pattern changed"));
        }
        let a = reduced(&k, &self.fixed);
        self.l_values = numeric(&self.symbolic, &a)?;
        self.k = k;
        Ok(())
    }

    /// Number of degrees of freedom.
    pub fn ndof(&self) -> usize {
        self.k.ndof
    }

    /// The fixed-dof mask.
    pub fn fixed(&self) -> &[bool] {
        &self.fixed
    }

    /// The (unmodified) stiffness.
    pub fn stiffness(&self) -> &Stiffness {
        &self.k
    }

    /// Solves `K X = B` in place for many right-hand sides (the columns of
    /// `rhs`, `ndof` rows) with homogeneous essential conditions: fixed rows
    /// of `B` are ignored and come back zero. This is the `K^-1 G^T` of the
    /// contact condensation.
    pub fn solve_in_place(&self, mut rhs: MatMut<'_, f64>) {
        for j in 0..rhs.ncols() {
            for i in 0..rhs.nrows() {
                if self.fixed[i] {
                    rhs[(i, j)] = 0.0;
                }
            }
        }
        self.solve_raw(rhs);
    }

    fn solve_raw(&self, rhs: MatMut<'_, f64>) {
        let par = faer::get_global_parallelism();
        let mut mem = MemBuffer::new(
            self.symbolic
                .solve_in_place_scratch::<f64>(rhs.ncols(), par),
        );
        LltRef::new(&self.symbolic, &self.l_values).solve_in_place_with_conj(
            Conj::No,
            rhs,
            par,
            MemStack::new(&mut mem),
        );
    }

    /// Relative equilibrium residual of `u`: `||K u - f||` on the free dofs
    /// over `||(f, K u)||` on all dofs (absolute if both vanish).
    pub fn residual(&self, f: &[f64], u: &[f64]) -> f64 {
        let ku = self.k.mul_vec(u);
        let (mut r2, mut s2) = (0.0, 0.0);
        for d in 0..u.len() {
            if !self.fixed[d] {
                r2 += (ku[d] - f[d]).powi(2);
            }
            s2 += f[d].powi(2) + ku[d].powi(2);
        }
        if s2 > 0.0 {
            (r2 / s2).sqrt()
        } else {
            r2.sqrt()
        }
    }

    /// [`FactorizedStiffness::solve`], then an error if the relative
    /// residual exceeds [`MAX_RELATIVE_RESIDUAL`] (a near-singular `K`, e.g.
    /// an unheld rigid mode): returns `(u, residual)`.
    pub fn solve_checked(&self, f: &[f64], u_prescribed: &[f64]) -> Result<(Vec<f64>, f64), Error> {
        let u = self.solve(f, u_prescribed);
        let r = self.residual(f, &u);
        if r.is_finite() && r <= MAX_RELATIVE_RESIDUAL {
            Ok((u, r))
        } else {
            Err(Error::numerical(format!(
                "relative equilibrium residual {r:.2e} exceeds {MAX_RELATIVE_RESIDUAL:e}: the stiffness is near singular (is a rigid mode free?)"
            )))
        }
    }

    /// Solves `K U = F` with `U = u_prescribed` on the fixed dofs (other
    /// entries of `u_prescribed` are ignored).
    pub fn solve(&self, f: &[f64], u_prescribed: &[f64]) -> Vec<f64> {
        let up: Vec<f64> = (0..self.k.ndof)
            .map(|i| if self.fixed[i] { u_prescribed[i] } else { 0.0 })
            .collect();
        let y = self.k.mul_vec(&up);
        let mut b = faer::Mat::<f64>::zeros(self.k.ndof, 1);
        for i in 0..self.k.ndof {
            b[(i, 0)] = if self.fixed[i] { up[i] } else { f[i] - y[i] };
        }
        self.solve_raw(b.as_mut());
        (0..self.k.ndof)
            .map(|i| if self.fixed[i] { up[i] } else { b[(i, 0)] })
            .collect()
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

/// [`FactorizedStiffness::sorted_trailing_solve`]'s answer.
struct SortedSolve {
    y: Mat<f64>,
    order: Vec<usize>,
    lead: Vec<usize>,
    t: usize,
    m: usize,
}
