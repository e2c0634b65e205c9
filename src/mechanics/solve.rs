//! Sparse Cholesky solve of `K U = F` with essential conditions on nodal
//! values (faer's supernodal/simplicial `Llt`).
//!
//! Fixed degrees of freedom are eliminated symmetrically inside the same
//! sparsity pattern: their rows and columns are zeroed and their diagonal set
//! to 1, the coupling `K_fp u_p` moves to the right-hand side. The symbolic
//! factorisation is computed once and reused by [`FactorizedStiffness::refactor`]
//! (new values, same pattern: load steps, new materials).

use super::assembly::Stiffness;
use crate::error::Error;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, LltRef, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::{SparseColMat, SymbolicSparseColMat, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Side};
use std::sync::Arc;

mod condensation;
mod schur_complement;
mod schur_inverse;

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

/// The entries of `k`'s Cholesky factor in the ordering `order`
/// (`order[new] = old`), from its symbolic factorisation.
pub fn factor_entries(k: &Stiffness, order: &[usize]) -> Result<usize, Error> {
    Ok(symbolic_cholesky(k, Some(order))?.len_val())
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
            vals.push(reduced_entry(k, fixed, p, c).to_precision());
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

/// Entry `p` (in column `c`) of `k` with the `fixed` unknowns eliminated:
/// zero in their rows and columns, one on their diagonal.
pub(super) fn reduced_entry(k: &Stiffness, fixed: &[bool], p: usize, c: usize) -> f64 {
    let r = k.row_idx[p];
    if fixed[r] || fixed[c] {
        if r == c {
            1.0
        } else {
            0.0
        }
    } else {
        k.values[p]
    }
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
    /// over `||(f, K u, |K| |u_p|)||` on all dofs (absolute if all vanish),
    /// `u_p` the prescribed displacements. The last term is the size of the
    /// forces the prescribed displacements put on the free dofs: a body
    /// that its supports move without straining it (a rigid translation)
    /// has `f` and `K u` at round-off, and over them alone its round-off
    /// read as a relative residual near 1 ("near singular"). A free rigid
    /// mode under a load still has `f` as its scale.
    pub fn residual(&self, f: &[f64], u: &[f64]) -> f64 {
        let ku = self.k.mul_vec(u);
        let up: Vec<f64> = (0..u.len())
            .map(|d| if self.fixed[d] { u[d] } else { 0.0 })
            .collect();
        let kup = self.k.mul_abs_vec(&up);
        let (mut r2, mut s2) = (0.0, 0.0);
        for d in 0..u.len() {
            if !self.fixed[d] {
                r2 += (ku[d] - f[d]).powi(2);
            }
            s2 += f[d].powi(2) + ku[d].powi(2) + kup[d].powi(2);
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
                "relative equilibrium residual {r:.2e} exceeds {MAX_RELATIVE_RESIDUAL:e}: the stiffness is near singular"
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
