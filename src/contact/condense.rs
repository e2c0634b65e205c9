//! Condensation of the contact problem to LCP(q, M) and recovery of the
//! tractions (paper Sec. 4.3, Eqs. 4.25-4.27, as corrected in `NOTES.md`
//! Sec. 3).
//!
//! With `S = G K^-1 G^T` (symmetric positive definite, computed by the caller
//! from multi-right-hand-side solves), the pair lengths `L_c` and
//! `Kbar = S L_c`:
//!
//! ```text
//! tau = Kbar^-1 (M_g delta - G K^-1 F - G_t)                   // Eq. 4.26 with M_g
//! M   = M_c Kbar^-1 M_g
//! q   = k + M_c tau_t - M_c Kbar^-1 (G K^-1 F + G_t)          // Eq. 4.27
//! ```
//!
//! Every row of `lambda = M delta + q` that belongs to pair `p` is multiplied
//! by `L_p > 0`, which keeps the complementarity. Because `M_c`, `M_g` and
//! `L_c` are block diagonal per pair, the lengths cancel in the matrix:
//!
//! ```text
//! M' = M_c S^-1 M_g,   q' = L (k + M_c tau_t) - M_c S^-1 (G K^-1 F + G_t)
//! ```
//!
//! For `mu = 0`, `M_c = M_g^T` and `M'` is symmetric positive semidefinite
//! (exactly: `S^-1` is symmetrised), so a QP cross-check applies. The pair
//! forces `f = L_c tau = S^-1 (M_g delta - G K^-1 F - G_t)` give the
//! displacement `U = K^-1 F + (K^-1 G^T) f` (Eq. 4.25).
#![allow(non_snake_case)]

use nalgebra::{Cholesky, DMatrix, DVector, Dyn};

use lcp::{Lcp, LcpSolution, LcpSolver};

use crate::mechanics::condensed_factor::for_lower_tiles;

use crate::contact::law::{InterfaceLaw, PairForm};
use crate::contact::ContactError;

/// One pair as the condensation sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct PairInput {
    /// The interface's law.
    pub law: InterfaceLaw,
    /// Whether the pair has lost its adhesion.
    pub debonded: bool,
    /// The tributary length `L_c > 0`.
    pub length: f64,
    /// The local gap at the start of the step `G_t = [normal, tangential]`;
    /// the tangential part is zero except for a prescribed rigid motion.
    pub gap: [f64; 2],
    /// The carried-over total traction `tau_t = [tau_n, tau_s]`.
    pub tau_t: [f64; 2],
}

/// Where each pair's components (rows of `G`, entries of `tau`) and LCP rows
/// live in the stacked vectors.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Layout {
    /// The form of each pair.
    pub forms: Vec<PairForm>,
    /// Offset of each pair's first component; the last entry is the total.
    pub comp_offset: Vec<usize>,
    /// Offset of each pair's first LCP row; the last entry is the total.
    pub row_offset: Vec<usize>,
}

impl Layout {
    /// The layout of pairs with the given laws.
    pub fn new<'a>(laws: impl IntoIterator<Item = &'a InterfaceLaw>) -> Self {
        Self::from_forms(laws.into_iter().map(|l| l.form()).collect())
    }

    /// The layout of pairs of the given forms.
    pub fn from_forms(forms: Vec<PairForm>) -> Self {
        let mut comp_offset = vec![0];
        let mut row_offset = vec![0];
        for f in &forms {
            comp_offset.push(comp_offset.last().unwrap() + f.components());
            row_offset.push(row_offset.last().unwrap() + f.rows());
        }
        Self {
            forms,
            comp_offset,
            row_offset,
        }
    }

    /// Number of pairs.
    pub fn pairs(&self) -> usize {
        self.forms.len()
    }

    /// Number of traction components (rows of `G`).
    pub fn components(&self) -> usize {
        *self.comp_offset.last().unwrap()
    }

    /// Number of LCP rows.
    pub fn rows(&self) -> usize {
        *self.row_offset.last().unwrap()
    }
}

/// From this many traction components `S^-1` comes from faer's blocked,
/// multithreaded Cholesky and inverse instead of nalgebra's unblocked ones
/// (half of a 2,001-pair frictional run's time went to nalgebra's at 4,000
/// components; the bundled scenes stay below and keep their round-off).
pub const FAER_DENSE_MIN: usize = 1000;

/// `S^-1` by faer's blocked, multithreaded Cholesky and inverse, with
/// `||A^-1||_inf` of the unit-diagonal `A = D^-1/2 sym(S) D^-1/2`
/// (`D = diag(S)`, `sym(S) = (S + S^T) / 2`) it factorises: an upper bound
/// on `1 / lambda_min(A)` (`A^-1` is symmetric). `S^-1 = D^-1/2 A^-1
/// D^-1/2`, exactly symmetric. `None` when a diagonal entry is not positive
/// or `A` has no Cholesky factor.
pub(crate) fn faer_inverse(S: &DMatrix<f64>) -> Option<(DMatrix<f64>, f64)> {
    let n = S.nrows();
    if (0..n).any(|i| !(S[(i, i)].is_finite() && S[(i, i)] > 0.0)) {
        return None;
    }
    let scale: Vec<f64> = (0..n).map(|i| 1.0 / S[(i, i)].sqrt()).collect();
    let mut a = faer::Mat::<f64>::zeros(n, n);
    for_lower_tiles(n, |i, j| {
        a[(i, j)] = 0.5 * (S[(i, j)] + S[(j, i)]) * scale[i] * scale[j];
    });
    if a.col_iter().any(|col| col.iter().any(|v| !v.is_finite())) {
        return None;
    }
    let llt = a.llt(faer::Side::Lower).ok()?;
    drop(a);
    let inv = faer::linalg::solvers::DenseSolveCore::inverse(&llt);
    drop(llt);
    let mut out = DMatrix::<f64>::zeros(n, n);
    for_lower_tiles(n, |i, j| {
        let v = 0.5 * (inv[(i, j)] + inv[(j, i)]);
        out[(i, j)] = v * scale[i] * scale[j];
        out[(j, i)] = v * scale[i] * scale[j];
    });
    let norm = (0..n)
        .map(|j| inv.col_as_slice(j).iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    if !norm.is_finite() || out.iter().any(|v| !v.is_finite()) {
        return None;
    }
    Some((out, norm))
}

/// The factorised condensed flexibility of a contact system: built once per
/// set of pairs and reused across load steps and debonding iterations.
#[derive(Debug, Clone)]
pub struct CondensedFlexibility {
    layout: Layout,
    /// `S^-1`, symmetrised.
    S_inv: DMatrix<f64>,
}

impl CondensedFlexibility {
    /// Factorises `S = G K^-1 G^T` (components x components) for pairs with
    /// these laws.
    pub fn new(laws: &[InterfaceLaw], S: &DMatrix<f64>) -> Result<Self, ContactError> {
        Self::with_forms(laws.iter().map(|l| l.form()).collect(), S)
    }

    /// As [`CondensedFlexibility::new`] with the pairs' forms given.
    pub fn with_forms(forms: Vec<PairForm>, S: &DMatrix<f64>) -> Result<Self, ContactError> {
        let layout = Layout::from_forms(forms);
        let n = layout.components();
        if S.shape() != (n, n) {
            return Err(ContactError::InvalidInput(format!(
                "S is {} x {} but the pairs have {n} traction components",
                S.nrows(),
                S.ncols()
            )));
        }
        if S.iter().any(|v| !v.is_finite()) {
            return Err(ContactError::InvalidInput(
                "S has non-finite entries".into(),
            ));
        }
        let singular = || {
            ContactError::Singular(
                "S = G K^-1 G^T is not positive definite: a pair touches no deformable \
                 body, or two pairs constrain the same motion"
                    .into(),
            )
        };
        if n >= FAER_DENSE_MIN {
            let (S_inv, _) = faer_inverse(S).ok_or_else(singular)?;
            return Ok(Self { layout, S_inv });
        }
        let sym = (S + S.transpose()) * 0.5;
        let inv = Cholesky::<f64, Dyn>::new(sym)
            .ok_or_else(singular)?
            .inverse();
        let S_inv = (&inv + inv.transpose()) * 0.5;
        Ok(Self { layout, S_inv })
    }

    /// Wraps `S^-1` from [`faer_inverse`] (symmetric, checked there).
    pub(crate) fn from_faer_inverse(forms: Vec<PairForm>, S_inv: DMatrix<f64>) -> Self {
        Self {
            layout: Layout::from_forms(forms),
            S_inv,
        }
    }

    /// Wraps a given symmetric `S^-1` (e.g. with rigid-body modes removed,
    /// see `system::ContactModel::with_rigid_modes`).
    pub fn from_inverse(forms: Vec<PairForm>, S_inv: &DMatrix<f64>) -> Result<Self, ContactError> {
        let layout = Layout::from_forms(forms);
        let n = layout.components();
        if S_inv.shape() != (n, n) || S_inv.iter().any(|v| !v.is_finite()) {
            return Err(ContactError::InvalidInput(
                "S^-1 has the wrong size or non-finite entries".into(),
            ));
        }
        Ok(Self {
            layout,
            S_inv: (S_inv + S_inv.transpose()) * 0.5,
        })
    }

    /// The layout of components and rows.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// `S^-1` (symmetric).
    pub fn S_inv(&self) -> &DMatrix<f64> {
        &self.S_inv
    }
}

/// The LCP of one solve, row-scaled by the pair lengths, with what is needed
/// to recover the tractions.
#[derive(Debug, Clone)]
pub struct CondensedLcp {
    /// The scaled problem `LCP(q', M')`.
    pub lcp: Lcp,
    /// `G K^-1 F + G_t` per component.
    pub free_gap: DVector<f64>,
    /// Whether `M'` is symmetric (every LCP row of a pair frictionless or
    /// normal-only).
    pub symmetric: bool,
    /// A force offset `f0` added to the pair forces, `f = S^-1 (M_g delta -
    /// free_gap) + f0` (non-zero when free rigid-body modes are removed).
    pub force_offset: DVector<f64>,
}

/// The per-pair blocks of the block-diagonal `M_c` (rows x components) and
/// `M_g` (components x rows), and the per-row vector `L (k + M_c tau_t)`.
struct LawBlocks {
    M_c: Vec<DMatrix<f64>>,
    M_g: Vec<DMatrix<f64>>,
    base: DVector<f64>,
}

impl LawBlocks {
    fn new(layout: &Layout, pairs: &[PairInput]) -> Self {
        let mut base = DVector::zeros(layout.rows());
        let (mut M_c, mut M_g) = (Vec::new(), Vec::new());
        for (p, pair) in pairs.iter().enumerate() {
            let r0 = layout.row_offset[p];
            let form = layout.forms[p];
            let mc = pair.law.M_c_in(form);
            let tau_t = DVector::from_column_slice(&pair.tau_t[..form.components()]);
            let b = (pair.law.k_in(form, pair.debonded) + &mc * tau_t) * pair.length;
            base.rows_mut(r0, form.rows()).copy_from(&b);
            M_c.push(mc);
            M_g.push(form.M_g());
        }
        Self { M_c, M_g, base }
    }

    /// `M_c x` for `x` over the components, into `out` over the rows.
    fn rows_times(&self, layout: &Layout, x: &[f64], out: &mut [f64]) {
        for (p, mc) in self.M_c.iter().enumerate() {
            let (c0, r0) = (layout.comp_offset[p], layout.row_offset[p]);
            for r in 0..mc.nrows() {
                let mut acc = 0.0;
                for k in 0..mc.ncols() {
                    acc += mc[(r, k)] * x[c0 + k];
                }
                out[r0 + r] = acc;
            }
        }
    }

    /// `M_g x` for `x` over the rows, over the components.
    fn gaps_of(&self, layout: &Layout, x: &DVector<f64>) -> DVector<f64> {
        let mut out = DVector::zeros(layout.components());
        for (p, mg) in self.M_g.iter().enumerate() {
            let (c0, r0) = (layout.comp_offset[p], layout.row_offset[p]);
            for k in 0..mg.nrows() {
                let mut acc = 0.0;
                for r in 0..mg.ncols() {
                    acc += mg[(k, r)] * x[r0 + r];
                }
                out[c0 + k] = acc;
            }
        }
        out
    }

    /// `M' = M_c S^-1 M_g` (rows x rows, Eq. 4.27 with the rows scaled by
    /// `L`): each column `S^-1 M_g e_r`, then `M_c` of it, one thread per
    /// share of the columns.
    fn matrix(&self, layout: &Layout, S_inv: &DMatrix<f64>) -> DMatrix<f64> {
        use rayon::prelude::*;
        let (nr, nc) = (layout.rows(), layout.components());
        // The row's pair and its column of `M_g`.
        let mut column_of = Vec::with_capacity(nr);
        for (p, mg) in self.M_g.iter().enumerate() {
            for r in 0..mg.ncols() {
                column_of.push((p, r));
            }
        }
        let mut M = DMatrix::<f64>::zeros(nr, nr);
        M.as_mut_slice()
            .par_chunks_mut(nr.max(1))
            .zip(column_of.par_iter())
            .for_each_init(
                || vec![0.0; nc],
                |v, (col, &(p, r))| {
                    let (c0, mg) = (layout.comp_offset[p], &self.M_g[p]);
                    v.iter_mut().for_each(|x| *x = 0.0);
                    for k in 0..mg.nrows() {
                        let g = mg[(k, r)];
                        if g != 0.0 {
                            let s = S_inv.column(c0 + k);
                            for (vi, si) in v.iter_mut().zip(s.iter()) {
                                *vi += g * si;
                            }
                        }
                    }
                    self.rows_times(layout, v, col);
                },
            );
        M
    }
}

/// `(A + A^T) / 2` in place, tile by tile.
fn symmetrise(A: &mut DMatrix<f64>) {
    for_lower_tiles(A.nrows(), |i, j| {
        let v = 0.5 * (A[(i, j)] + A[(j, i)]);
        A[(i, j)] = v;
        A[(j, i)] = v;
    });
}

fn check_pairs(flex: &CondensedFlexibility, pairs: &[PairInput]) -> Result<(), ContactError> {
    let layout = flex.layout();
    if pairs.len() != layout.pairs() {
        return Err(ContactError::InvalidInput(format!(
            "{} pairs given, the flexibility was built for {}",
            pairs.len(),
            layout.pairs()
        )));
    }
    for (p, pair) in pairs.iter().enumerate() {
        if layout.forms[p] == PairForm::Full && !pair.law.has_tangential() {
            return Err(ContactError::InvalidInput(format!(
                "pair {p}: a frictionless law has no tangential rows"
            )));
        }
        if !(pair.length.is_finite() && pair.length > 0.0) {
            return Err(ContactError::InvalidInput(format!(
                "pair {p}: length {} must be positive",
                pair.length
            )));
        }
        if pair
            .gap
            .iter()
            .chain(pair.tau_t.iter())
            .any(|v| !v.is_finite())
        {
            return Err(ContactError::InvalidInput(format!(
                "pair {p}: non-finite gap or traction"
            )));
        }
    }
    Ok(())
}

/// Builds the row-scaled LCP (module docs) from `G K^-1 F` (per component)
/// with a force offset `f0` (see [`CondensedLcp::force_offset`]): `q' += M_c f0`.
pub fn condense_with_offset(
    flex: &CondensedFlexibility,
    pairs: &[PairInput],
    GKinvF: &DVector<f64>,
    force_offset: &DVector<f64>,
) -> Result<CondensedLcp, ContactError> {
    check_pairs(flex, pairs)?;
    let layout = flex.layout();
    if GKinvF.len() != layout.components() {
        return Err(ContactError::InvalidInput(format!(
            "G K^-1 F has {} entries, expected {}",
            GKinvF.len(),
            layout.components()
        )));
    }
    let blocks = LawBlocks::new(layout, pairs);
    let mut free_gap = GKinvF.clone();
    for (p, pair) in pairs.iter().enumerate() {
        let c0 = layout.comp_offset[p];
        for c in 0..layout.forms[p].components() {
            free_gap[c0 + c] += pair.gap[c];
        }
    }
    if force_offset.len() != layout.components() {
        return Err(ContactError::InvalidInput(
            "force offset has the wrong size".into(),
        ));
    }
    // Eq. 4.27, rows scaled by L: M' = M_c S^-1 M_g and
    // q' = L (k + M_c tau_t) + M_c (f0 - S^-1 free_gap).
    let mut M = blocks.matrix(layout, flex.S_inv());
    let offset = force_offset - flex.S_inv() * &free_gap;
    let mut q = DVector::zeros(layout.rows());
    blocks.rows_times(layout, offset.as_slice(), q.as_mut_slice());
    q += &blocks.base;
    // `M_c = M_g^T` for a normal-only pair and for a full pair with
    // `mu = 0` (Eq. 4.27): then `M'` is symmetric, whatever the law says of
    // the rows the layout dropped.
    let symmetric = pairs
        .iter()
        .zip(&layout.forms)
        .all(|(p, f)| *f == PairForm::NormalOnly || p.law.mu == 0.0);
    if symmetric {
        symmetrise(&mut M);
    }
    Ok(CondensedLcp {
        lcp: Lcp::new(M, q)?,
        free_gap,
        symmetric,
        force_offset: force_offset.clone(),
    })
}

/// The answer of one condensed solve.
#[derive(Debug, Clone)]
pub struct ContactSolve {
    /// The solver's report on the scaled LCP (`z = delta`, `w = L lambda`).
    pub solution: LcpSolution,
    /// Incremental pair forces `f = L_c tau` per component.
    pub force: DVector<f64>,
    /// Incremental tractions `tau` per component.
    pub tau: DVector<f64>,
    /// `M_g delta`: the local gaps at the end of the step per component.
    pub gap: DVector<f64>,
    /// `delta`, the LCP unknown.
    pub delta: DVector<f64>,
    /// The solver's answer was not `Solved` on this LCP's own data but its
    /// natural residual meets the bar relative to the run's scale
    /// (`solve_on_run_scale`).
    pub on_run_scale: bool,
}

/// Solves the condensed LCP with `solver` and recovers the tractions.
/// A solve whose status is not `Solved` is an error carrying the status:
/// the `lcp` crate's status is the one meaning of "solved".
pub fn solve(
    flex: &CondensedFlexibility,
    pairs: &[PairInput],
    condensed: &CondensedLcp,
    solver: &dyn LcpSolver,
) -> Result<ContactSolve, ContactError> {
    solve_accepting(flex, pairs, condensed, solver, None)
}

/// As [`solve`], but with `accept_residual = Some(r)` (the scene's
/// `[contact] accept_residual`, an explicit opt-in) an answer that is not
/// `Solved` is also accepted when its natural residual is at most `r` and
/// `min z >= -r max(1, |q|)`. The caller reports such an acceptance.
pub fn solve_accepting(
    flex: &CondensedFlexibility,
    pairs: &[PairInput],
    condensed: &CondensedLcp,
    solver: &dyn LcpSolver,
    accept_residual: Option<f64>,
) -> Result<ContactSolve, ContactError> {
    solve_on_run_scale(flex, pairs, condensed, solver, (accept_residual, 0.0), None)
}

/// As [`solve_accepting`], starting the solver from `warm_start` (the LCP
/// rows expected to have `z_i > 0`; used by block pivoting, ignored by the
/// methods that cannot use it, see [`LcpSolver::solve_warm`]), and with `run_scale > 0` (the largest `|q|_inf` of
/// the run's LCPs so far) an answer that is not `Solved` on this LCP's own
/// data is still a solution when its natural residual
/// `|min(z, M z + q)|_inf` is at most `SOLVED_TOLERANCE` of the run's
/// scale; `z = 0` is tried too. So a step whose `q` vanishes (unloading to
/// zero: every pair at zero gap and zero traction, a degenerate LCP) is
/// judged against the data of the run, not against its own round-off.
pub fn solve_on_run_scale(
    flex: &CondensedFlexibility,
    pairs: &[PairInput],
    condensed: &CondensedLcp,
    solver: &dyn LcpSolver,
    (accept_residual, run_scale): (Option<f64>, f64),
    warm_start: Option<&[bool]>,
) -> Result<ContactSolve, ContactError> {
    let mut solution = solver.solve_warm(&condensed.lcp, warm_start)?;
    let by_residual = accept_residual.is_some_and(|r| {
        solution.residual.natural.is_finite()
            && solution.residual.natural <= r
            && solution.residual.min_z >= -r * condensed.lcp.q_nalgebra().amax().max(1.0)
    });
    let mut on_run_scale = false;
    if !solution.status.is_solved() && !by_residual && run_scale > 0.0 {
        let lcp = &condensed.lcp;
        let natural = |z: &[f64]| {
            lcp.w_accurate(z)
                .iter()
                .zip(z)
                .map(|(w, z)| w.min(*z).abs())
                .fold(0.0, f64::max)
        };
        let zero = vec![0.0; lcp.dim()];
        let (r_solver, r_zero) = (natural(&solution.z), natural(&zero));
        let bar = lcp::SOLVED_TOLERANCE * run_scale;
        if r_zero <= bar && (r_zero <= r_solver || !r_solver.is_finite()) {
            solution.z = zero;
            on_run_scale = true;
        } else if r_solver <= bar {
            on_run_scale = true;
        }
    }
    if !solution.status.is_solved() && !by_residual && !on_run_scale {
        return Err(ContactError::LcpFailed {
            solver: solution.solver.clone(),
            status: solution.status,
            residual: solution.residual.natural,
        });
    }
    let mut solve = recover(flex, pairs, condensed, solution);
    solve.on_run_scale = on_run_scale;
    Ok(solve)
}

/// Recovers `f`, `tau` and the gaps from an LCP answer (Eq. 4.26).
pub fn recover(
    flex: &CondensedFlexibility,
    pairs: &[PairInput],
    condensed: &CondensedLcp,
    solution: LcpSolution,
) -> ContactSolve {
    let layout = flex.layout();
    let blocks = LawBlocks::new(layout, pairs);
    // Clip round-off negatives: delta >= 0 is part of the law.
    let delta = DVector::from_iterator(solution.z.len(), solution.z.iter().map(|v| v.max(0.0)));
    let gap = blocks.gaps_of(layout, &delta);
    let force = flex.S_inv() * (&gap - &condensed.free_gap) + &condensed.force_offset;
    let mut tau = force.clone();
    for (p, pair) in pairs.iter().enumerate() {
        let c0 = layout.comp_offset[p];
        for c in 0..layout.forms[p].components() {
            tau[c0 + c] /= pair.length;
        }
    }
    ContactSolve {
        solution,
        force,
        tau,
        gap,
        delta,
        on_run_scale: false,
    }
}
