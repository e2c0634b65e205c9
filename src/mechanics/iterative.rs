//! Preconditioned conjugate gradients for `K U = F` with essential
//! conditions on nodal values, for bodies whose Cholesky factor would not
//! fit or would take too long (the wide LC-RPIM stencil fills it about 15
//! times more than the same nodes' linear triangles do).
//!
//! The fixed unknowns are eliminated as in the direct solve
//! (`mechanics::solve`): `u_p` on them, `F - K_fp u_p` on the others. The
//! preconditioner is the single-precision Cholesky factor of the
//! linear-triangle stiffness of the same nodes with the same unknowns fixed
//! ([`super::linear_triangles`], [`super::preconditioner`]). `K x` reads
//! `K` by 2 x 2 node blocks ([`super::node_blocks`]) on every thread (each
//! thread's columns into its own accumulator).

use super::assembly::Stiffness;
use super::node_blocks::{in_column_parts, NodeBlocks};
use super::preconditioner::Preconditioner;
use crate::error::Error;
use rayon::prelude::*;

/// The iteration stops when `||F - K U||` on the free unknowns is at most
/// this fraction of `||F - K_fp u_p||` (its value at `U = 0`): two decades
/// below the direct solve's acceptance bar ([`super::MAX_RELATIVE_RESIDUAL`],
/// relative to `||(F, K U)||`).
pub const PCG_RTOL: f64 = 1e-10;
/// Iterations at most, beyond which the solve is an error.
pub const PCG_MAX_ITERATIONS: usize = 5000;

/// How an iterative solve went.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IterativeReport {
    /// Conjugate-gradient iterations.
    pub iterations: usize,
    /// `||F - K U|| / ||F - K_fp u_p||` on the free unknowns at the end.
    pub relative_residual: f64,
    /// The condition number of the preconditioned stiffness as the
    /// iterations saw it (extreme eigenvalues of their Lanczos matrix):
    /// independent of the node count when the preconditioner is equivalent.
    pub condition_estimate: f64,
}

/// How `K x` is formed.
#[derive(Debug, Clone)]
enum Operator {
    /// By node blocks (the stiffness as assembled).
    Blocks(NodeBlocks),
    /// From the upper triangle's columns (any other pattern).
    Columns(Stiffness),
}

/// `K` with its fixed unknowns and the factorised linear-triangle
/// preconditioner.
#[derive(Debug, Clone)]
pub struct IterativeStiffness {
    k: Operator,
    fixed: Vec<bool>,
    preconditioner: Preconditioner,
}

impl IterativeStiffness {
    /// `k` with `fixed` held, preconditioned by the factorised
    /// `preconditioner` (the same unknowns fixed).
    pub fn new(
        k: Stiffness,
        fixed: Vec<bool>,
        preconditioner: Preconditioner,
    ) -> Result<Self, Error> {
        if fixed.len() != k.ndof {
            return Err(Error::numerical(
                "the fixed mask's length differs from the number of unknowns",
            ));
        }
        // The node blocks replace the columns (freed here).
        let k = match NodeBlocks::new(&k) {
            Some(b) => Operator::Blocks(b),
            None => Operator::Columns(k),
        };
        Ok(Self {
            k,
            fixed,
            preconditioner,
        })
    }

    /// Nonzeros of the preconditioner's Cholesky factor.
    pub fn preconditioner_nnz(&self) -> usize {
        self.preconditioner.factor_nnz()
    }

    /// Whether the preconditioner's factor is supernodal.
    pub fn is_supernodal(&self) -> bool {
        self.preconditioner.is_supernodal()
    }

    /// The preconditioner's fill-reducing ordering.
    pub fn ordering(&self) -> &'static str {
        self.preconditioner.ordering()
    }

    /// `y = K x`, in parallel over column blocks.
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        match &self.k {
            Operator::Blocks(b) => b.mul(x),
            Operator::Columns(k) => parallel_mul(k, x),
        }
    }

    /// [`IterativeStiffness::solve`], then the direct solve's acceptance
    /// test ([`super::MAX_RELATIVE_RESIDUAL`] on `||K U - F||` over the free
    /// unknowns relative to `||(F, K U)||`): returns `(U, K U, that
    /// residual, the report)`.
    pub fn solve_checked(
        &self,
        f: &[f64],
        u_prescribed: &[f64],
    ) -> Result<(Vec<f64>, Vec<f64>, f64, IterativeReport), Error> {
        let (u, report) = self.solve(f, u_prescribed)?;
        let ku = self.apply(&u);
        let (mut r2, mut s2) = (0.0, 0.0);
        for d in 0..u.len() {
            if !self.fixed[d] {
                r2 += (ku[d] - f[d]).powi(2);
            }
            s2 += f[d].powi(2) + ku[d].powi(2);
        }
        let r = if s2 > 0.0 {
            (r2 / s2).sqrt()
        } else {
            r2.sqrt()
        };
        if r.is_finite() && r <= super::MAX_RELATIVE_RESIDUAL {
            Ok((u, ku, r, report))
        } else {
            Err(Error::numerical(format!(
                "relative equilibrium residual {r:.2e} after conjugate gradients exceeds {:e}",
                super::MAX_RELATIVE_RESIDUAL
            )))
        }
    }

    /// Solves `K U = F` with `U = u_prescribed` on the fixed unknowns to
    /// [`PCG_RTOL`]; an error if it does not get there in
    /// [`PCG_MAX_ITERATIONS`].
    pub fn solve(
        &self,
        f: &[f64],
        u_prescribed: &[f64],
    ) -> Result<(Vec<f64>, IterativeReport), Error> {
        let n = self.fixed.len();
        let mut u: Vec<f64> = (0..n)
            .map(|i| if self.fixed[i] { u_prescribed[i] } else { 0.0 })
            .collect();
        let ku = self.apply(&u);
        let mut r: Vec<f64> = (0..n)
            .map(|i| if self.fixed[i] { 0.0 } else { f[i] - ku[i] })
            .collect();
        let norm0 = norm(&r);
        if norm0 == 0.0 {
            return Ok((
                u,
                IterativeReport {
                    iterations: 0,
                    relative_residual: 0.0,
                    condition_estimate: 1.0,
                },
            ));
        }
        let mut z = self.precondition(&r);
        let mut p = z.clone();
        let mut rz = dot(&r, &z);
        let mut rel = 1.0;
        let mut coeffs: Vec<(f64, f64)> = Vec::new();
        for it in 1..=PCG_MAX_ITERATIONS {
            let mut q = self.apply(&p);
            for (i, qi) in q.iter_mut().enumerate() {
                if self.fixed[i] {
                    *qi = 0.0;
                }
            }
            let pq = dot(&p, &q);
            if pq.is_nan() || pq <= 0.0 {
                return Err(Error::numerical(format!(
                    "conjugate gradients broke down at iteration {it} (p^T K p = {pq:.3e}): \
                     the stiffness is not positive definite on the free unknowns"
                )));
            }
            let alpha = rz / pq;
            axpy(alpha, &p, &mut u);
            axpy(-alpha, &q, &mut r);
            rel = norm(&r) / norm0;
            if rel <= PCG_RTOL {
                coeffs.push((alpha, 0.0));
                return Ok((
                    u,
                    IterativeReport {
                        iterations: it,
                        relative_residual: rel,
                        condition_estimate: lanczos_condition(&coeffs),
                    },
                ));
            }
            z = self.precondition(&r);
            let rz_new = dot(&r, &z);
            let beta = rz_new / rz;
            coeffs.push((alpha, beta));
            rz = rz_new;
            p.par_iter_mut()
                .zip(&z)
                .for_each(|(pi, zi)| *pi = zi + beta * *pi);
        }
        Err(Error::numerical(format!(
            "conjugate gradients did not converge in {PCG_MAX_ITERATIONS} iterations \
             (relative residual {rel:.2e}, wanted {PCG_RTOL:e}): set \
             analysis.linear_solver = \"direct\""
        )))
    }

    fn precondition(&self, r: &[f64]) -> Vec<f64> {
        self.preconditioner.apply(r)
    }

    /// Whether the preconditioner's factor is in single precision.
    pub fn is_single_precision(&self) -> bool {
        self.preconditioner.is_single()
    }
}

/// `lambda_max / lambda_min` of the Lanczos tridiagonal of the iterations'
/// `(alpha_j, beta_j)`: `T_jj = 1 / alpha_j + beta_{j-1} / alpha_{j-1}`,
/// `T_j,j+1 = sqrt(beta_j) / alpha_j`.
fn lanczos_condition(coeffs: &[(f64, f64)]) -> f64 {
    let m = coeffs.len();
    let mut t = nalgebra::DMatrix::<f64>::zeros(m, m);
    for (j, &(a, b)) in coeffs.iter().enumerate() {
        t[(j, j)] = 1.0 / a;
        if j > 0 {
            let (pa, pb) = coeffs[j - 1];
            t[(j, j)] += pb / pa;
        }
        if j + 1 < m {
            t[(j, j + 1)] = b.sqrt() / a;
            t[(j + 1, j)] = b.sqrt() / a;
        }
    }
    let e = t.symmetric_eigenvalues();
    e.max() / e.min()
}

/// Entries per part of [`dot`]: fixed, so that the sum's order, and the
/// answer, do not depend on how the threads split the work.
const DOT_CHUNK: usize = 1 << 14;

/// `a . b`, the parts on every thread, summed in order (reproducible bit
/// for bit: a parallel sum would depend on the threads' scheduling).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let parts: Vec<f64> = a
        .par_chunks(DOT_CHUNK)
        .zip(b.par_chunks(DOT_CHUNK))
        .map(|(x, y)| x.iter().zip(y).map(|(p, q)| p * q).sum::<f64>())
        .collect();
    parts.iter().sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

fn axpy(alpha: f64, x: &[f64], y: &mut [f64]) {
    y.par_iter_mut()
        .zip(x)
        .for_each(|(yi, xi)| *yi += alpha * xi);
}

/// `K x` from the upper triangle: the columns in one block per thread, each
/// into its own accumulator, then summed.
pub fn parallel_mul(k: &Stiffness, x: &[f64]) -> Vec<f64> {
    let n = k.ndof;
    if rayon::current_num_threads() <= 1 || n < 4096 {
        return k.mul_vec(x);
    }
    in_column_parts(n, &k.col_ptr, |range, y: &mut [f64]| {
        for c in range {
            let mut yc = 0.0;
            let xc = x[c];
            for p in k.col_ptr[c]..k.col_ptr[c + 1] {
                let r = k.row_idx[p];
                let v = k.values[p];
                yc += v * x[r];
                if r != c {
                    y[r] += v * xc;
                }
            }
            y[c] += yc;
        }
    })
}
