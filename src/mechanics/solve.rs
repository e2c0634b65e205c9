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
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMat, SymbolicSparseColMat};
use faer::{MatMut, Side};

/// A factorised stiffness with its fixed degrees of freedom.
#[derive(Debug, Clone)]
pub struct FactorizedStiffness {
    k: Stiffness,
    fixed: Vec<bool>,
    symbolic: SymbolicLlt<usize>,
    llt: Llt<usize, f64>,
}

fn reduced(k: &Stiffness, fixed: &[bool]) -> SparseColMat<usize, f64> {
    let mut vals = k.values.clone();
    for c in 0..k.ndof {
        for p in k.col_ptr[c]..k.col_ptr[c + 1] {
            let r = k.row_idx[p];
            if fixed[r] || fixed[c] {
                vals[p] = if r == c { 1.0 } else { 0.0 };
            }
        }
    }
    let sym = SymbolicSparseColMat::new_checked(k.ndof, k.ndof, k.col_ptr.clone(), None, k.row_idx.clone());
    SparseColMat::new(sym, vals)
}

impl FactorizedStiffness {
    /// Factorises `k` with the degrees of freedom flagged in `fixed` held.
    pub fn new(k: Stiffness, fixed: Vec<bool>) -> Result<Self, Error> {
        if fixed.len() != k.ndof {
            return Err(Error::numerical("fixed mask length differs from the number of dofs"));
        }
        let a = reduced(&k, &fixed);
        let symbolic = SymbolicLlt::try_new(a.symbolic(), Side::Upper)
            .map_err(|e| Error::numerical(format!("symbolic Cholesky failed: {e:?}")))?;
        let llt = Llt::try_new_with_symbolic(symbolic.clone(), a.as_ref(), Side::Upper).map_err(|e| {
            Error::numerical(format!(
                "Cholesky failed ({e:?}): the stiffness is not positive definite; \
                 is the body free to move (add supports)?"
            ))
        })?;
        Ok(Self { k, fixed, symbolic, llt })
    }

    /// Refactorises with new values of the same sparsity pattern, reusing the
    /// symbolic factorisation.
    pub fn refactor(&mut self, k: Stiffness) -> Result<(), Error> {
        if k.col_ptr != self.k.col_ptr || k.row_idx != self.k.row_idx {
            return Err(Error::numerical("refactor: sparsity pattern changed"));
        }
        let a = reduced(&k, &self.fixed);
        self.llt = Llt::try_new_with_symbolic(self.symbolic.clone(), a.as_ref(), Side::Upper)
            .map_err(|e| Error::numerical(format!("Cholesky failed: {e:?}")))?;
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
        self.llt.solve_in_place(rhs.as_mut());
    }

    /// Solves `K U = F` with `U = u_prescribed` on the fixed dofs (other
    /// entries of `u_prescribed` are ignored).
    pub fn solve(&self, f: &[f64], u_prescribed: &[f64]) -> Vec<f64> {
        let up: Vec<f64> = (0..self.k.ndof).map(|i| if self.fixed[i] { u_prescribed[i] } else { 0.0 }).collect();
        let y = self.k.mul_vec(&up);
        let mut b = faer::Mat::<f64>::zeros(self.k.ndof, 1);
        for i in 0..self.k.ndof {
            b[(i, 0)] = if self.fixed[i] { up[i] } else { f[i] - y[i] };
        }
        self.llt.solve_in_place(b.as_mut());
        (0..self.k.ndof).map(|i| if self.fixed[i] { up[i] } else { b[(i, 0)] }).collect()
    }
}
