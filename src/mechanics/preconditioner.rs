//! The conjugate gradients' preconditioner: the sparse Cholesky factor of
//! the linear-triangle stiffness ([`super::linear_triangles`]) with the
//! same unknowns fixed, in single precision.
//!
//! A preconditioner only has to be symmetric positive definite and close
//! to `K`: single precision halves the memory of the factor and the bytes
//! each iteration reads from it (the iterations are memory-bound), and its
//! round-off (`cond(K_P1) eps_32`, 6e-2 at 10^6 nodes) perturbs the
//! preconditioned spectrum far less than the two discretisations differ.
//! Where the single-precision factorisation breaks down (a body so fine
//! that `cond(K_P1) eps_32 > 1`), the factor is computed in double.

use super::assembly::Stiffness;
use super::solve::{numeric, reduced, symbolic_cholesky, FactorSize, ToPrecision};
use crate::error::Error;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{LltRef, SymbolicCholesky, SymbolicCholeskyRaw};
use faer::Conj;
use std::sync::Arc;

/// The factor's values, in the precision it was computed in.
#[derive(Debug, Clone)]
enum Values {
    Single(Vec<f32>),
    Double(Vec<f64>),
}

/// The factorised preconditioner.
#[derive(Debug, Clone)]
pub struct Preconditioner {
    fixed: Vec<bool>,
    symbolic: Arc<SymbolicCholesky<usize>>,
    values: Values,
    ordering: &'static str,
}

impl Preconditioner {
    /// Factorises `k` (the linear-triangle stiffness) with `fixed` held, in
    /// the ordering `order` (`order[new] = old`, named `name`; `None`:
    /// faer's AMD); `before_numeric` sees the factor's size (in entries of 8
    /// bytes) before it is allocated.
    pub fn new(
        k: &Stiffness,
        fixed: Vec<bool>,
        order: Option<Vec<usize>>,
        name: &'static str,
        before_numeric: &mut dyn FnMut(FactorSize) -> Result<(), Error>,
    ) -> Result<Self, Error> {
        let n = k.ndof;
        if fixed.len() != n || order.as_ref().is_some_and(|o| o.len() != n) {
            return Err(Error::numerical(
                "preconditioner: the fixed mask or the ordering has the wrong length",
            ));
        }
        let symbolic = symbolic_cholesky(k, order.as_deref())?;
        let par = faer::get_global_parallelism();
        let scratch = symbolic.factorize_numeric_llt_scratch::<f32>(par, Default::default());
        before_numeric(FactorSize {
            // 4-byte entries, counted as 8-byte ones.
            entries: symbolic.len_val().div_ceil(2),
            scratch_bytes: scratch.size_bytes(),
            reduced_bytes: 12 * k.values.len() + 8 * (n + 1),
        })?;
        let values = match factorize::<f32>(&symbolic, k, &fixed) {
            Some(l) => Values::Single(l),
            None => Values::Double(factorize::<f64>(&symbolic, k, &fixed).ok_or_else(|| {
                Error::numerical(
                    "the linear-triangle preconditioner of conjugate gradients is not \
                     positive definite (the nodes' triangles leave a group of nodes free \
                     that K holds): set analysis.linear_solver = \"direct\"",
                )
            })?),
        };
        Ok(Self {
            fixed,
            symbolic: Arc::new(symbolic),
            values,
            ordering: if order.is_some() { name } else { "amd" },
        })
    }

    /// Stored entries of the factor.
    pub fn factor_nnz(&self) -> usize {
        self.symbolic.len_val()
    }

    /// The fill-reducing ordering.
    pub fn ordering(&self) -> &'static str {
        self.ordering
    }

    /// Whether the factor is supernodal (else simplicial).
    pub fn is_supernodal(&self) -> bool {
        matches!(self.symbolic.raw(), SymbolicCholeskyRaw::Supernodal(_))
    }

    /// Whether the factor is in single precision.
    pub fn is_single(&self) -> bool {
        matches!(self.values, Values::Single(_))
    }

    /// `K_P1^-1 r` on the free unknowns (zero on the fixed ones).
    pub fn apply(&self, r: &[f64]) -> Vec<f64> {
        match &self.values {
            Values::Single(l) => {
                let mut z = faer::Mat::<f32>::from_fn(r.len(), 1, |i, _| {
                    if self.fixed[i] {
                        0.0
                    } else {
                        r[i] as f32
                    }
                });
                solve(&self.symbolic, l, z.as_mut());
                (0..r.len()).map(|i| z[(i, 0)] as f64).collect()
            }
            Values::Double(l) => {
                let mut z =
                    faer::Mat::<f64>::from_fn(
                        r.len(),
                        1,
                        |i, _| {
                            if self.fixed[i] {
                                0.0
                            } else {
                                r[i]
                            }
                        },
                    );
                solve(&self.symbolic, l, z.as_mut());
                (0..r.len()).map(|i| z[(i, 0)]).collect()
            }
        }
    }
}

/// The numeric factor of `k` with `fixed` eliminated in precision `T`;
/// `None` if it breaks down.
fn factorize<T: faer::traits::RealField + Copy + From<f32> + Into<f64>>(
    symbolic: &SymbolicCholesky<usize>,
    k: &Stiffness,
    fixed: &[bool],
) -> Option<Vec<T>>
where
    f64: ToPrecision<T>,
{
    let l = numeric(symbolic, &reduced::<T>(k, fixed)).ok()?;
    l.iter().all(|&v| v.into().is_finite()).then_some(l)
}

fn solve<T: faer::traits::RealField + Copy>(
    symbolic: &SymbolicCholesky<usize>,
    l: &[T],
    rhs: faer::MatMut<'_, T>,
) {
    let par = faer::get_global_parallelism();
    let mut mem = MemBuffer::new(symbolic.solve_in_place_scratch::<T>(rhs.ncols(), par));
    LltRef::new(symbolic, l).solve_in_place_with_conj(Conj::No, rhs, par, MemStack::new(&mut mem));
}
