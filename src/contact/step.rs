//! The load-step driver: one factorised `K`, the rows of `G`, and per step
//! the condensed LCP solved until the set of debonded pairs stops changing.
//!
//! Between steps the total tractions `tau_t` and the normal gaps carry over;
//! the tangential gap starts every step at zero, so the tangential slip of a
//! step is its increment (`NOTES.md` Sec. 4). Displacements, loads and
//! tractions handed to [`ContactDriver::step`] are increments; the driver
//! keeps the totals.
#![allow(non_snake_case)]

use std::time::Instant;

use nalgebra::{Cholesky, DMatrix, DVector, Dyn};
use serde::Serialize;

use lcp::{LcpSolver, LcpStatus};

use crate::contact::condense::{self, CondensedFlexibility, Layout, PairInput};
use crate::contact::law::{classify, InterfaceLaw, PairForm, PairState, STATE_REL_TOL};
use crate::contact::ContactError;

/// A factorised stiffness `K` (symmetric positive definite): applies `K^-1`
/// to many right-hand sides at once. Never forms `K^-1`.
pub trait Flexibility {
    /// Number of unknowns.
    fn ndof(&self) -> usize;
    /// Overwrites every column `b` of `rhs` with `K^-1 b`.
    fn solve_in_place(&self, rhs: &mut DMatrix<f64>);
}

/// A dense Cholesky factorisation, for small systems and tests.
pub struct DenseFlexibility {
    chol: Cholesky<f64, Dyn>,
}

impl DenseFlexibility {
    /// Factorises a dense SPD `K`.
    pub fn new(K: DMatrix<f64>) -> Result<Self, ContactError> {
        if !K.is_square() {
            return Err(ContactError::InvalidInput("K must be square".into()));
        }
        let chol = Cholesky::new(K)
            .ok_or_else(|| ContactError::Singular("K is not positive definite".into()))?;
        Ok(Self { chol })
    }
}

impl Flexibility for DenseFlexibility {
    fn ndof(&self) -> usize {
        self.chol.l_dirty().nrows()
    }
    fn solve_in_place(&self, rhs: &mut DMatrix<f64>) {
        self.chol.solve_mut(rhs);
    }
}

/// Several bodies' factorisations side by side: `K = diag(K_i)`.
pub struct BlockFlexibility {
    blocks: Vec<(usize, Box<dyn Flexibility>)>,
    ndof: usize,
}

impl BlockFlexibility {
    /// Stacks the bodies' unknowns in the given order.
    pub fn new(parts: Vec<Box<dyn Flexibility>>) -> Self {
        let mut blocks = Vec::new();
        let mut off = 0;
        for p in parts {
            let n = p.ndof();
            blocks.push((off, p));
            off += n;
        }
        Self { blocks, ndof: off }
    }
}

impl Flexibility for BlockFlexibility {
    fn ndof(&self) -> usize {
        self.ndof
    }
    fn solve_in_place(&self, rhs: &mut DMatrix<f64>) {
        for (off, f) in &self.blocks {
            let n = f.ndof();
            let mut part = rhs.rows(*off, n).clone_owned();
            f.solve_in_place(&mut part);
            rhs.rows_mut(*off, n).copy_from(&part);
        }
    }
}

/// One point-pair: its law, tributary length, initial normal gap and the two
/// rows of `G_k = Theta [-N^(b1), N^(b2)]` as sparse `(dof, value)` lists
/// over the global unknowns (a rigid side contributes nothing).
#[derive(Debug, Clone, PartialEq)]
pub struct PairRows {
    /// The interface's law.
    pub law: InterfaceLaw,
    /// Tributary length `L_c`.
    pub length: f64,
    /// Initial normal gap (reference configuration).
    pub gap0: f64,
    /// `n . (u2 - u1)` as a sparse row.
    pub normal: Vec<(usize, f64)>,
    /// `s . (u2 - u1)` as a sparse row.
    pub tangential: Vec<(usize, f64)>,
    /// The supports fix the slave node's tangential motion (e.g. on a
    /// symmetry line): the support carries the shear, the pair keeps only
    /// its normal row.
    pub tangential_fixed: bool,
}

fn dot_sparse(row: &[(usize, f64)], u: &DVector<f64>) -> f64 {
    row.iter().map(|&(i, v)| v * u[i]).sum()
}

/// What removes free rigid-body modes exactly (see
/// [`ContactModel::with_rigid_modes`]).
struct RigidRemoval {
    /// The modes, columns over the unknowns.
    R: DMatrix<f64>,
    /// `H = S_perp^-1 G R`.
    H: DMatrix<f64>,
    /// `Y^-1`, `Y = (G R)^T H`.
    Yinv: DMatrix<f64>,
    /// The `z` of the `z (G R)(G R)^T` added to `S_perp`.
    z: f64,
}

/// The contact problem with `K` factorised and `K^-1 G^T` computed: fixed
/// across load steps and debonding iterations.
pub struct ContactModel {
    flex: Box<dyn Flexibility>,
    pairs: Vec<PairRows>,
    tangential_dropped: Vec<usize>,
    /// `G^T`, one column per emitted component.
    Gt: DMatrix<f64>,
    /// `K^-1 G^T`, one column per emitted component.
    KinvGt: DMatrix<f64>,
    condensed: Option<CondensedFlexibility>,
    /// Free rigid-body modes removed exactly: `(R, H = S_perp^-1 G R, Y^-1)`
    /// with `Y = R^T G^T S_perp^-1 G R` (see [`ContactModel::with_rigid_modes`]).
    rigid: Option<RigidRemoval>,
    /// Seconds spent computing `K^-1 G^T` and `S`.
    pub setup_seconds: f64,
}

impl ContactModel {
    /// Builds `G` with only the rows the laws call for, `K^-1 G^T` by one
    /// multi-right-hand-side solve and `S = G K^-1 G^T`.
    pub fn new(flex: Box<dyn Flexibility>, pairs: Vec<PairRows>) -> Result<Self, ContactError> {
        Self::with_rigid_modes(flex, pairs, None)
    }

    /// As [`ContactModel::new`] for bodies whose supports leave rigid-body
    /// modes `R` (columns over the unknowns, zero on supported ones) free,
    /// held only by the contact. `flex` must then apply
    /// `F_perp = K_sd^-1 (I - D R (R^T D R)^-1 R^T)`, a flexibility that sees
    /// only loads balanced against `R` (`K_sd` the regularised stiffness of
    /// Eq. 4.20, `D` its regularising diagonal); the loads handed to
    /// [`ContactDriver::step`] must be the unbalanced ones, and
    /// `free_response` their `F_perp` response.
    ///
    /// The modes are then removed exactly: with `S_perp = G F_perp G^T`,
    /// `H = S_perp^-1 G R` and `Y = (G R)^T H`, the condensed stiffness is
    /// `S^-1 = S_perp^-1 - H Y^-1 H^T`, the pair forces get the offset
    /// `f0 = -H Y^-1 R^T F` (the contact balances the load: `R^T (F + C tau)
    /// = 0`), and the modes' amplitude is
    /// `c = Y^-1 (H^T (gap - free gap) + R^T F)`. None of this divides by
    /// `alpha_sd`, so the round-off does not grow as it shrinks.
    pub fn with_rigid_modes(
        flex: Box<dyn Flexibility>,
        pairs: Vec<PairRows>,
        rigid_modes: Option<DMatrix<f64>>,
    ) -> Result<Self, ContactError> {
        let started = Instant::now();
        let n = flex.ndof();
        for (p, pr) in pairs.iter().enumerate() {
            pr.law.validate()?;
            if let Some(&(i, _)) = pr
                .normal
                .iter()
                .chain(&pr.tangential)
                .find(|(i, _)| *i >= n)
            {
                return Err(ContactError::InvalidInput(format!(
                    "pair {p}: dof {i} out of range (n = {n})"
                )));
            }
            if !pr.gap0.is_finite() {
                return Err(ContactError::InvalidInput(format!(
                    "pair {p}: non-finite gap"
                )));
            }
        }
        let laws: Vec<InterfaceLaw> = pairs.iter().map(|p| p.law).collect();
        let (Gt0, KinvGt0, mut S0) =
            Self::condensed_parts(flex.as_ref(), &pairs, &Layout::new(&laws));
        // With free rigid-body modes, S_perp = G F_perp G^T may be singular
        // (F_perp is blind to D R). Adding z (G R)(G R)^T changes neither the
        // pair forces, which satisfy (G R)^T f = -R^T F, nor anything but the
        // modes' amplitude, corrected by -z R^T F (see `step`).
        let mut z = 0.0;
        if let Some(R) = rigid_modes
            .as_ref()
            .filter(|R| R.ncols() > 0 && S0.nrows() > 0)
        {
            if R.nrows() != n {
                return Err(ContactError::InvalidInput(
                    "R has the wrong number of rows".into(),
                ));
            }
            let GR = Gt0.transpose() * R;
            let GRGRt = &GR * GR.transpose();
            let g = GRGRt.diagonal().max();
            if g > 0.0 {
                z = S0.diagonal().max().max(f64::MIN_POSITIVE) / g;
                S0 += GRGRt * z;
            }
        }
        // Drop tangential components that the supports (or the other pairs)
        // already determine, e.g. a pair on a symmetry line with u_x fixed:
        // they make S singular. Such a pair keeps its normal row only.
        let mut forms: Vec<PairForm> = laws.iter().map(|l| l.form()).collect();
        let mut tangential_dropped = Vec::new();
        for (p, pr) in pairs.iter().enumerate() {
            if pr.tangential_fixed && forms[p] == PairForm::Full {
                forms[p] = PairForm::NormalOnly;
                tangential_dropped.push(p);
            }
        }
        let layout = Layout::from_forms(forms.clone());
        let layout0 = Layout::new(&laws);
        let (Gt, KinvGt, S) = if layout.components() > 0 {
            // Columns of the full layout that remain.
            let mut cols0 = Vec::new();
            for p in 0..pairs.len() {
                cols0.push(layout0.comp_offset[p]);
                if forms[p] == PairForm::Full {
                    cols0.push(layout0.comp_offset[p] + 1);
                }
            }
            let S = S0.select_rows(&cols0).select_columns(&cols0);
            let keep = independent_components(&S, &layout)?;
            let Gt = Gt0.select_columns(&cols0);
            let KinvGt = KinvGt0.select_columns(&cols0);
            let mut cols = Vec::new();
            for p in 0..pairs.len() {
                let c0 = layout.comp_offset[p];
                cols.push(c0);
                if forms[p] == PairForm::Full {
                    if keep[c0 + 1] {
                        cols.push(c0 + 1);
                    } else {
                        forms[p] = PairForm::NormalOnly;
                        tangential_dropped.push(p);
                    }
                }
            }
            let Gt = Gt.select_columns(&cols);
            let KinvGt = KinvGt.select_columns(&cols);
            let S = S.select_rows(&cols).select_columns(&cols);
            (Gt, KinvGt, S)
        } else {
            (Gt0, KinvGt0, S0)
        };
        tangential_dropped.sort_unstable();
        let mut rigid = None;
        let condensed = match (&rigid_modes, pairs.is_empty()) {
            (Some(R), true) if R.ncols() > 0 => {
                return Err(ContactError::Singular(
                    "free rigid-body modes and no contact pair to hold them".into(),
                ))
            }
            (_, true) => None,
            (None, false) => Some(CondensedFlexibility::with_forms(forms, &S)?),
            (Some(R), false) if R.ncols() == 0 => {
                Some(CondensedFlexibility::with_forms(forms, &S)?)
            }
            (Some(R), false) => {
                if R.nrows() != n {
                    return Err(ContactError::InvalidInput(
                        "R has the wrong number of rows".into(),
                    ));
                }
                let perp = CondensedFlexibility::with_forms(forms.clone(), &S)?;
                let GR = Gt.transpose() * R;
                let H = perp.S_inv() * &GR;
                let Y = GR.transpose() * &H;
                let Yinv = Cholesky::new((&Y + Y.transpose()) * 0.5)
                    .ok_or_else(|| {
                        ContactError::Singular(
                            "the contact pairs do not hold the free rigid-body modes of a \
                             suspended body"
                                .into(),
                        )
                    })?
                    .inverse();
                let S_inv = perp.S_inv() - &H * &Yinv * H.transpose();
                rigid = Some(RigidRemoval {
                    R: R.clone(),
                    H,
                    Yinv,
                    z,
                });
                Some(CondensedFlexibility::from_inverse(forms, &S_inv)?)
            }
        };
        Ok(Self {
            flex,
            pairs,
            tangential_dropped,
            Gt,
            KinvGt,
            condensed,
            rigid,
            setup_seconds: started.elapsed().as_secs_f64(),
        })
    }

    /// `G^T`, `K^-1 G^T` and `S` for the given layout.
    fn condensed_parts(
        flex: &dyn Flexibility,
        pairs: &[PairRows],
        layout: &Layout,
    ) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let n = flex.ndof();
        let nc = layout.components();
        let mut Gt = DMatrix::zeros(n, nc);
        for (p, pr) in pairs.iter().enumerate() {
            let c0 = layout.comp_offset[p];
            for &(i, v) in &pr.normal {
                Gt[(i, c0)] += v;
            }
            if layout.forms[p] == PairForm::Full {
                for &(i, v) in &pr.tangential {
                    Gt[(i, c0 + 1)] += v;
                }
            }
        }
        let mut KinvGt = Gt.clone();
        if nc > 0 {
            flex.solve_in_place(&mut KinvGt);
        }
        let S = Gt.transpose() * &KinvGt;
        (Gt, KinvGt, S)
    }

    /// Pairs whose tangential component was dropped because the supports
    /// (or other pairs) already determine their slip; they keep only their
    /// normal row and carry no shear.
    pub fn tangential_dropped(&self) -> &[usize] {
        &self.tangential_dropped
    }

    /// Number of unknowns.
    pub fn ndof(&self) -> usize {
        self.flex.ndof()
    }

    /// The pairs.
    pub fn pairs(&self) -> &[PairRows] {
        &self.pairs
    }

    /// LCP rows per solve (0 without contact).
    pub fn lcp_rows(&self) -> usize {
        self.condensed.as_ref().map_or(0, |c| c.layout().rows())
    }

    /// The layout of components and rows, if there is contact.
    pub fn layout(&self) -> Option<&Layout> {
        self.condensed.as_ref().map(|c| c.layout())
    }
}

/// The incremental load of one step.
#[derive(Debug, Clone, PartialEq)]
pub struct StepLoad {
    /// Incremental external force `F` over the unknowns.
    pub force: DVector<f64>,
    /// The contact-free response of this step, when it is not `K^-1 F`
    /// (e.g. it includes prescribed displacement increments). `None`: the
    /// driver computes `K^-1 F`.
    pub free_response: Option<DVector<f64>>,
    /// Per pair, the local gap increment `[normal, tangential]` caused by
    /// prescribed rigid-body motions (empty: none).
    pub rigid_gap: Vec<[f64; 2]>,
}

/// A pair after a step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PairResult {
    /// Total pressure `tau_n` (positive in compression).
    pub pressure: f64,
    /// Total shear `tau_s` on body 2 along `s`.
    pub shear: f64,
    /// Current normal gap.
    pub gap: f64,
    /// Tangential slip of body 2 relative to body 1 along `s` in this step.
    pub slip_increment: f64,
    /// Accumulated tangential slip over all steps.
    pub slip: f64,
    /// The state.
    pub state: PairState,
    /// Whether the pair has lost its adhesion.
    pub debonded: bool,
}

/// What the LCP of a step did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LcpReport {
    /// LCP rows.
    pub rows: usize,
    /// The solver's name.
    pub solver: String,
    /// Status of the last solve.
    pub status: LcpStatus,
    /// Pivots (or iterations) summed over the debonding loop.
    pub pivots: usize,
    /// Natural residual of the last solve.
    pub residual: f64,
    /// Solves in the debonding loop (1 when nothing debonded).
    pub solves: usize,
    /// Whether the scaled `M` is symmetric (every pair frictionless).
    pub symmetric: bool,
    /// Seconds in the LCP solver(s).
    pub seconds: f64,
    /// The QP (or other) cross-check of the final LCP, when asked for and
    /// `M` is symmetric.
    pub cross_check: Option<CrossCheck>,
}

/// A second solver's answer to the final LCP of a step. Its failure is
/// recorded here and does not fail the step: the step's own solver already
/// gave an accepted answer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CrossCheck {
    /// The other solver's name.
    pub solver: String,
    /// The largest traction difference relative to the largest traction;
    /// `None` when the other solver failed.
    pub difference: Option<f64>,
    /// Why the other solver failed, if it did.
    pub error: Option<String>,
}

/// The results of a step.
#[derive(Debug, Clone)]
pub struct StepReport {
    /// Incremental displacement of the unknowns.
    pub u_increment: DVector<f64>,
    /// Per pair.
    pub pairs: Vec<PairResult>,
    /// The LCP, when there is contact.
    pub lcp: Option<LcpReport>,
    /// Pairs that debonded in this step.
    pub newly_debonded: usize,
}

/// Carries the state of a contact problem through load steps.
pub struct ContactDriver {
    model: ContactModel,
    results: Vec<PairResult>,
    /// Total displacement.
    pub u: DVector<f64>,
}

impl ContactDriver {
    /// Starts from the unloaded state with the pairs' initial gaps.
    pub fn new(model: ContactModel) -> Self {
        let results = model
            .pairs
            .iter()
            .map(|p| PairResult {
                pressure: 0.0,
                shear: 0.0,
                gap: p.gap0,
                slip_increment: 0.0,
                slip: 0.0,
                state: if p.gap0 > 0.0 {
                    PairState::Open
                } else {
                    PairState::Slip
                },
                debonded: false,
            })
            .collect();
        let u = DVector::zeros(model.ndof());
        Self { model, results, u }
    }

    /// The model.
    pub fn model(&self) -> &ContactModel {
        &self.model
    }

    /// The pairs' current results.
    pub fn results(&self) -> &[PairResult] {
        &self.results
    }

    /// The state between steps, to repeat a step from it.
    pub fn snapshot(&self) -> (Vec<PairResult>, DVector<f64>) {
        (self.results.clone(), self.u.clone())
    }

    /// Goes back to a [`ContactDriver::snapshot`].
    pub fn restore(&mut self, state: (Vec<PairResult>, DVector<f64>)) {
        self.results = state.0;
        self.u = state.1;
    }

    /// Applies one load increment: solves, re-solves until the debonded set
    /// stops changing, updates the totals. `cross_check` (used only when `M`
    /// is symmetric) solves the final LCP again and reports the difference.
    pub fn step(
        &mut self,
        load: &StepLoad,
        solver: &dyn LcpSolver,
        cross_check: Option<&dyn LcpSolver>,
    ) -> Result<StepReport, ContactError> {
        let n = self.model.ndof();
        let np = self.model.pairs.len();
        if load.force.len() != n {
            return Err(ContactError::InvalidInput(format!(
                "load has {} entries, the model {n} unknowns",
                load.force.len()
            )));
        }
        if !load.rigid_gap.is_empty() && load.rigid_gap.len() != np {
            return Err(ContactError::InvalidInput(
                "rigid_gap needs one entry per pair".into(),
            ));
        }
        let shift = |p: usize| {
            if load.rigid_gap.is_empty() {
                [0.0; 2]
            } else {
                load.rigid_gap[p]
            }
        };
        let KinvF = match &load.free_response {
            Some(u) if u.len() == n => u.clone(),
            Some(_) => {
                return Err(ContactError::InvalidInput(
                    "free_response has the wrong size".into(),
                ))
            }
            None => {
                let mut x = DMatrix::from_column_slice(n, 1, load.force.as_slice());
                self.model.flex.solve_in_place(&mut x);
                x.column(0).into_owned()
            }
        };

        let Some(cflex) = self.model.condensed.as_ref() else {
            self.u += &KinvF;
            return Ok(StepReport {
                u_increment: KinvF,
                pairs: self.results.clone(),
                lcp: None,
                newly_debonded: 0,
            });
        };
        let layout = cflex.layout().clone();
        let GKinvF = self.model.Gt.transpose() * &KinvF; // G K^-1 F
                                                         // Rigid-body modes held only by the contact: f0 = -H Y^-1 R^T F.
        let RtF = self
            .model
            .rigid
            .as_ref()
            .map(|rr| rr.R.transpose() * &load.force);
        let f0 = match (&self.model.rigid, &RtF) {
            (Some(rr), Some(rtf)) => -(&rr.H * (&rr.Yinv * rtf)),
            _ => DVector::zeros(layout.components()),
        };
        // Adhesion off in the LCP: the pairs debonded for good, and those
        // that open in this step. An open pair must lose its adhesion in the
        // solve whether or not it was ever bonded (otherwise it would carry
        // a tension a_n or a shear a_s across its gap); only a pair that was
        // closed when the step began is then reported as debonded.
        let mut debonded: Vec<bool> = self.results.iter().map(|r| r.debonded).collect();
        let mut inputs: Vec<PairInput> = Vec::with_capacity(np);
        let mut pivots = 0;
        let mut seconds = 0.0;
        let max_solves = np + 2;
        let mut solves = 0;
        let (cond, solve) = loop {
            inputs.clear();
            for (p, pr) in self.model.pairs.iter().enumerate() {
                let r = &self.results[p];
                let s = shift(p);
                inputs.push(PairInput {
                    law: pr.law,
                    debonded: debonded[p],
                    length: pr.length,
                    gap: [r.gap + s[0], s[1]],
                    tau_t: [r.pressure, r.shear],
                });
            }
            let cond = condense::condense_with_offset(cflex, &inputs, &GKinvF, &f0)?;
            let sol = condense::solve(cflex, &inputs, &cond, solver)?;
            solves += 1;
            pivots += sol.solution.pivots;
            seconds += sol.solution.seconds;
            let d_scale = displacement_scale(&cond.free_gap, &sol.gap);
            let mut changed = false;
            for (p, deb) in debonded.iter_mut().enumerate() {
                let g = sol.gap[layout.comp_offset[p]];
                if !*deb && self.model.pairs[p].law.has_adhesion() && g > STATE_REL_TOL * d_scale {
                    *deb = true;
                    changed = true;
                }
            }
            if !changed {
                break (cond, sol);
            }
            if solves >= max_solves {
                return Err(ContactError::DebondingLoop(solves));
            }
        };

        let cross = match cross_check {
            Some(other) if cond.symmetric => {
                let scale = solve.tau.amax().max(f64::MIN_POSITIVE);
                Some(match condense::solve(cflex, &inputs, &cond, other) {
                    Ok(o) => CrossCheck {
                        solver: o.solution.solver.clone(),
                        difference: Some((&o.tau - &solve.tau).amax() / scale),
                        error: None,
                    },
                    Err(e) => CrossCheck {
                        solver: other.name().to_string(),
                        difference: None,
                        error: Some(e.to_string()),
                    },
                })
            }
            _ => None,
        };

        let mut u_inc = &KinvF + &self.model.KinvGt * &solve.force;
        if let (Some(rr), Some(rtf)) = (&self.model.rigid, &RtF) {
            let c =
                &rr.Yinv * (rr.H.transpose() * (&solve.gap - &cond.free_gap) + rtf) - rtf * rr.z;
            u_inc += &rr.R * c;
        }
        let d_scale = displacement_scale(&cond.free_gap, &solve.gap);
        // Debonded for good: already so, or closed (bonded) at the step's
        // start and open now. A pair open throughout was never bonded.
        for (p, deb) in debonded.iter_mut().enumerate() {
            let old = &self.results[p];
            let closed_before = old.gap <= STATE_REL_TOL * d_scale;
            *deb = old.debonded || (*deb && closed_before);
        }
        let mut t_scale = f64::MIN_POSITIVE;
        let mut new_results = Vec::with_capacity(np);
        for (p, pr) in self.model.pairs.iter().enumerate() {
            let c0 = layout.comp_offset[p];
            let old = &self.results[p];
            let pressure = old.pressure + solve.tau[c0];
            let (shear, slip_inc) = match layout.forms[p] {
                PairForm::Full => (old.shear + solve.tau[c0 + 1], solve.gap[c0 + 1]),
                PairForm::NormalOnly => {
                    (old.shear, dot_sparse(&pr.tangential, &u_inc) + shift(p)[1])
                }
            };
            t_scale = t_scale.max(pressure.abs()).max(shear.abs());
            t_scale = t_scale.max(pr.law.a_n).max(pr.law.a_s);
            new_results.push(PairResult {
                pressure,
                shear,
                gap: solve.gap[c0],
                slip_increment: slip_inc,
                slip: old.slip + slip_inc,
                state: PairState::Open,
                debonded: debonded[p],
            });
        }
        for (p, r) in new_results.iter_mut().enumerate() {
            let law = &self.model.pairs[p].law;
            r.state = classify(
                law, r.debonded, r.pressure, r.shear, r.gap, d_scale, t_scale,
            );
            // A pair whose tangential row was dropped carries no shear: call it
            // stuck or slipping by its slip, not by a bound it never meets.
            let dropped = layout.forms[p] == PairForm::NormalOnly && law.has_tangential();
            if dropped && matches!(r.state, PairState::Stick | PairState::Slip) {
                r.state = if r.slip_increment.abs() > STATE_REL_TOL * d_scale {
                    PairState::Slip
                } else {
                    PairState::Stick
                };
            }
        }
        let newly = new_results
            .iter()
            .zip(&self.results)
            .filter(|(a, b)| a.debonded && !b.debonded)
            .count();
        self.results = new_results;
        self.u += &u_inc;
        Ok(StepReport {
            u_increment: u_inc,
            pairs: self.results.clone(),
            lcp: Some(LcpReport {
                rows: layout.rows(),
                solver: solve.solution.solver.clone(),
                status: solve.solution.status,
                pivots,
                residual: solve.solution.residual.natural,
                solves,
                symmetric: cond.symmetric,
                seconds,
                cross_check: cross,
            }),
            newly_debonded: newly,
        })
    }
}

/// A pivot below this fraction of its diagonal entry marks a component of
/// `S` as dependent on the ones before it.
pub const DEPENDENT_PIVOT_RTOL: f64 = 1e-9;

/// Pivoted partial Cholesky of `S`: every normal component first (a normal
/// component dependent on the others is an error: two pairs on one motion),
/// then the tangential ones by largest relative pivot; the tangential
/// components left when the best relative pivot falls below
/// [`DEPENDENT_PIVOT_RTOL`] are dependent and marked `false`. Choosing by
/// largest pivot drops the pairs whose slip the supports fix most (on a
/// symmetry line), not an arbitrary one.
fn independent_components(S: &DMatrix<f64>, layout: &Layout) -> Result<Vec<bool>, ContactError> {
    let n = S.nrows();
    let normals: Vec<usize> = (0..layout.pairs()).map(|p| layout.comp_offset[p]).collect();
    let mut tangentials: Vec<usize> = (0..layout.pairs())
        .filter(|&p| layout.forms[p] == PairForm::Full)
        .map(|p| layout.comp_offset[p] + 1)
        .collect();
    let mut keep = vec![false; n];
    let mut d: Vec<f64> = (0..n).map(|i| S[(i, i)]).collect();
    let mut L = DMatrix::<f64>::zeros(n, n);
    let mut k = 0;
    // Right-looking step: eliminate pivot `c` from every component not yet
    // eliminated (`keep` marks the eliminated ones).
    let accept = |c: usize, keep: &[bool], d: &mut Vec<f64>, L: &mut DMatrix<f64>, k: usize| {
        let lc = d[c].sqrt();
        L[(c, k)] = lc;
        for i in 0..n {
            if i == c || keep[i] {
                continue;
            }
            let mut v = S[(i, c)];
            for j in 0..k {
                v -= L[(i, j)] * L[(c, j)];
            }
            L[(i, k)] = v / lc;
            d[i] -= L[(i, k)] * L[(i, k)];
        }
    };
    for &c in &normals {
        if S[(c, c)].is_nan() || S[(c, c)] <= 0.0 || d[c] <= DEPENDENT_PIVOT_RTOL * S[(c, c)] {
            return Err(ContactError::Singular(format!(
                "S = G K^-1 G^T is singular at the normal row of component {c}: a pair \
                 touches no deformable body, or two pairs constrain the same motion"
            )));
        }
        accept(c, &keep, &mut d, &mut L, k);
        keep[c] = true;
        k += 1;
    }
    while !tangentials.is_empty() {
        let (pos, rel) = tangentials
            .iter()
            .enumerate()
            .map(|(i, &c)| {
                (
                    i,
                    if S[(c, c)] > 0.0 {
                        d[c] / S[(c, c)]
                    } else {
                        0.0
                    },
                )
            })
            .fold((0, f64::NEG_INFINITY), |b, x| if x.1 > b.1 { x } else { b });
        if rel <= DEPENDENT_PIVOT_RTOL {
            break;
        }
        let c = tangentials.swap_remove(pos);
        accept(c, &keep, &mut d, &mut L, k);
        keep[c] = true;
        k += 1;
    }
    Ok(keep)
}

fn displacement_scale(free_gap: &DVector<f64>, gap: &DVector<f64>) -> f64 {
    free_gap.amax().max(gap.amax()).max(f64::MIN_POSITIVE)
}
