//! The load-step driver: per step the condensed LCP solved until the set of
//! debonded pairs stops changing.
//!
//! Between steps the total tractions `tau_t` and the normal gaps carry over;
//! the tangential gap starts every step at zero, so the tangential slip of a
//! step is its increment (`NOTES.md` Sec. 4). Displacements, loads and
//! tractions handed to [`ContactDriver::step`] are increments; the driver
//! keeps the totals.
#![allow(non_snake_case)]

use nalgebra::{DMatrix, DVector};

use lcp::LcpSolver;

use crate::contact::condense::{
    self, CondensedFlexibility, CondensedLcp, ContactSolve, Layout, PairInput,
};
use crate::contact::law::{classify, PairForm, PairState, DROPPED_SLIP_RTOL, STATE_REL_TOL};
use crate::contact::pairs::dot_sparse;
use crate::contact::results::{CrossCheck, LcpReport, PairResult, StepReport};
use crate::contact::system::ContactModel;
use crate::contact::ContactError;

mod defect;
mod repair;
mod scales;

use scales::{displacement_scale, stiffness_traction};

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
    /// The increments of the forces applied to the free rigid translations
    /// of the model ([`ContactModel::with_free_translations`]; empty: none).
    pub rigid_force: Vec<f64>,
}

impl StepLoad {
    /// Pair `p`'s gap increment from prescribed rigid motions.
    fn rigid_shift(&self, p: usize) -> [f64; 2] {
        self.rigid_gap.get(p).copied().unwrap_or([0.0; 2])
    }
}

/// Carries the state of a contact problem through load steps.
pub struct ContactDriver {
    /// `[contact] accept_residual`: also accept a non-`Solved` LCP answer
    /// within this natural residual (default `None`: `Solved` only).
    pub accept_residual: Option<f64>,
    /// Keep each step's condensed LCP in its report
    /// ([`StepReport::problem`]; default false: it is not copied).
    pub keep_problem: bool,
    /// Start each LCP solve from the active set (`z_i > 0`) of the previous
    /// solve when the row layout is the same (`[contact] warm_start`,
    /// `--no-warm-start`; default true). Block pivoting uses it (`auto`,
    /// `bpp`); the other methods ignore it.
    pub warm_start: bool,
    /// The last solve's row layout and active set.
    last_active: Option<(Layout, Vec<bool>)>,
    /// The last step's defect correction of the free gap, with its layout:
    /// the next solve starts from it (a repeated alpha_sd pass has nearly
    /// the same defect).
    last_correction: std::cell::RefCell<Option<(Layout, DVector<f64>)>>,
    /// The largest `|q|_inf` of the run's LCPs so far (a cell: the
    /// debonding loop borrows the driver shared).
    run_scale: std::cell::Cell<f64>,
    /// With `keep_problem`: the last condensed LCP handed to the solver,
    /// kept for a dump when the step fails ([`ContactDriver::take_last_problem`]).
    last_problem: std::cell::RefCell<Option<lcp::Lcp>>,
    model: ContactModel,
    results: Vec<PairResult>,
    /// Total displacement.
    pub u: DVector<f64>,
    /// `G^T f` applied so far: the contact forces `u` balances.
    contact_force: DVector<f64>,
    /// The out-of-balance force of pairs found again, applied with the
    /// next step's load ([`repair`]).
    repair: Option<DVector<f64>>,
    /// `W^T f` so far: the pairs' force on the free rigid motions, which
    /// the applied forces on them balance.
    rigid_held: DVector<f64>,
    /// The out-of-balance force on the free rigid motions of pairs found
    /// again, applied with the next step's forces on them ([`repair`]).
    rigid_repair: Option<DVector<f64>>,
    /// The gap each pair had as the step began, where its result's gap is
    /// not it: pairs carried over to a new pairing measure from the masters
    /// already moved by the step (`None`: the results' gaps).
    start_gaps: Option<Vec<f64>>,
}

/// The driver's state between steps ([`ContactDriver::snapshot`]).
#[derive(Debug, Clone)]
pub struct DriverState {
    /// Each pair's results.
    pub results: Vec<PairResult>,
    /// Total displacement.
    pub u: DVector<f64>,
    contact_force: DVector<f64>,
    repair: Option<DVector<f64>>,
    rigid_held: DVector<f64>,
    rigid_repair: Option<DVector<f64>>,
    start_gaps: Option<Vec<f64>>,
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
                } else if p.law.has_tangential() {
                    PairState::Slip
                } else {
                    PairState::Closed
                },
                debonded: false,
            })
            .collect();
        let u = DVector::zeros(model.ndof());
        let contact_force = DVector::zeros(model.ndof());
        let rigid_held = DVector::zeros(model.free_translations());
        Self {
            accept_residual: None,
            keep_problem: false,
            warm_start: true,
            last_active: None,
            last_correction: std::cell::RefCell::new(None),
            run_scale: std::cell::Cell::new(0.0),
            last_problem: std::cell::RefCell::new(None),
            model,
            results,
            u,
            contact_force,
            repair: None,
            rigid_held,
            rigid_repair: None,
            start_gaps: None,
        }
    }

    /// With [`ContactDriver::keep_problem`]: the last condensed LCP handed
    /// to the solver (the one that failed, after a failed step), taken.
    pub fn take_last_problem(&self) -> Option<lcp::Lcp> {
        self.last_problem.take()
    }

    /// The model.
    pub fn model(&self) -> &ContactModel {
        &self.model
    }

    /// The pairs' current results.
    pub fn results(&self) -> &[PairResult] {
        &self.results
    }

    /// Pair `p`'s gap as the step began (adhesion holds only where it was
    /// closed then).
    fn gap_at_start(&self, p: usize) -> f64 {
        self.start_gaps
            .as_ref()
            .map_or(self.results[p].gap, |g| g[p])
    }

    /// The state between steps, to repeat a step from it.
    pub fn snapshot(&self) -> DriverState {
        DriverState {
            results: self.results.clone(),
            u: self.u.clone(),
            contact_force: self.contact_force.clone(),
            repair: self.repair.clone(),
            rigid_held: self.rigid_held.clone(),
            rigid_repair: self.rigid_repair.clone(),
            start_gaps: self.start_gaps.clone(),
        }
    }

    /// Goes back to a [`ContactDriver::snapshot`].
    pub fn restore(&mut self, state: DriverState) {
        self.results = state.results;
        self.u = state.u;
        self.contact_force = state.contact_force;
        self.repair = state.repair;
        self.rigid_held = state.rigid_held;
        self.rigid_repair = state.rigid_repair;
        self.start_gaps = state.start_gaps;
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
        let repaired;
        let load = match (&self.repair, &self.rigid_repair) {
            (None, None) => load,
            (extra, rigid) => {
                repaired = repair::with_forces(&self.model, load, (extra.as_ref(), rigid.as_ref()));
                &repaired
            }
        };
        let KinvF = self.free_response(load)?;
        let Some(cflex) = self.model.condensed.as_ref() else {
            self.u += &KinvF;
            return Ok(StepReport {
                u_increment: KinvF,
                pairs: self.results.clone(),
                lcp: None,
                newly_debonded: 0,
                problem: None,
                rigid_motion: Vec::new(),
            });
        };
        let layout = cflex.layout().clone();
        let GKinvF = self.model.g_times(&KinvF); // G K^-1 F
                                                 // Rigid-body modes held only by the contact: f0 = -H Y^-1 R^T F.
        let RtF = self
            .model
            .rigid
            .as_ref()
            .map(|rr| rr.R.transpose() * &load.force);
        let f1 = match (&self.model.rigid, &RtF) {
            (Some(rr), Some(rtf)) => -(&rr.H * (&rr.Yinv * rtf)),
            _ => DVector::zeros(layout.components()),
        };
        // Free rigid translations driven by forces: their offset on top.
        let rigid_force = self.rigid_force(load)?;
        let f0 = match &self.model.free {
            Some(fr) => fr.offset(&f1, &rigid_force),
            None => f1.clone(),
        };
        let warm = match &self.last_active {
            Some((l, active)) if self.warm_start && *l == layout => Some(active.clone()),
            _ => None,
        };
        let (settled, u_inc, rigid_motion, free_gap) = self.corrected_solve(
            load,
            (&KinvF, &GKinvF),
            &defect::Offsets {
                f0: &f0,
                f1: &f1,
                rigid_force: &rigid_force,
                RtF: RtF.as_ref(),
            },
            solver,
            warm,
        )?;
        if self.warm_start {
            self.last_active = Some((layout.clone(), settled.active.clone()));
        }
        let (inputs, cond, solve) = (&settled.inputs, &settled.condensed, &settled.solve);
        let cross = match cross_check {
            Some(other) if cond.symmetric => {
                Some(cross_check_with(cflex, inputs, cond, &solve.tau, other))
            }
            _ => None,
        };
        let d_scale = displacement_scale(&free_gap, &solve.gap);
        let moved;
        let load = match &self.model.free {
            Some(fr) => {
                let mut l = load.clone();
                l.rigid_gap = (0..self.model.pairs.len())
                    .map(|p| {
                        let (s, w) = (load.rigid_shift(p), fr.pair_shift(p, &rigid_motion));
                        [s[0] + w[0], s[1] + w[1]]
                    })
                    .collect();
                moved = l;
                &moved
            }
            None => load,
        };
        let new_results = self.updated_results(load, &layout, &settled, &u_inc, d_scale);
        let newly = new_results
            .iter()
            .zip(&self.results)
            .filter(|(a, b)| a.debonded && !b.debonded)
            .count();
        let lcp = LcpReport {
            rows: layout.rows(),
            solver: solve.solution.solver.clone(),
            status: solve.solution.status,
            accepted_by_residual: !solve.solution.status.is_solved() && !solve.on_run_scale,
            judged_on_run_scale: solve.on_run_scale,
            pivots: settled.pivots,
            residual: solve.solution.residual.natural,
            solves: settled.solves,
            symmetric: cond.symmetric,
            seconds: settled.seconds,
            cross_check: cross,
        };
        self.results = new_results;
        self.start_gaps = None;
        self.u += &u_inc;
        self.contact_force += self.model.gt_times(&solve.force);
        if let Some(extra) = self.repair.take() {
            self.contact_force += extra;
        }
        if let Some(fr) = &self.model.free {
            self.rigid_held += fr.W.transpose() * &solve.force;
        }
        if let Some(extra) = self.rigid_repair.take() {
            self.rigid_held += extra;
        }
        Ok(StepReport {
            u_increment: u_inc,
            pairs: self.results.clone(),
            lcp: Some(lcp),
            newly_debonded: newly,
            problem: self.keep_problem.then(|| cond.lcp.clone()),
            rigid_motion: rigid_motion.iter().copied().collect(),
        })
    }

    /// The load's forces on the free rigid translations, checked against
    /// the model's count.
    fn rigid_force(&self, load: &StepLoad) -> Result<DVector<f64>, ContactError> {
        let m = self.model.free_translations();
        match load.rigid_force.len() {
            0 => Ok(DVector::zeros(m)),
            k if k == m && load.rigid_force.iter().all(|v| v.is_finite()) => {
                Ok(DVector::from_column_slice(&load.rigid_force))
            }
            k => Err(ContactError::InvalidInput(format!(
                "rigid_force has {k} entries (finite), the model {m} free translations"
            ))),
        }
    }

    /// The step's contact-free response `K^-1 F` (or the one the load
    /// gives), after checking the load's sizes.
    fn free_response(&self, load: &StepLoad) -> Result<DVector<f64>, ContactError> {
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
        match &load.free_response {
            Some(u) if u.len() == n => Ok(u.clone()),
            Some(_) => Err(ContactError::InvalidInput(
                "free_response has the wrong size".into(),
            )),
            None => {
                let mut x = DMatrix::from_column_slice(n, 1, load.force.as_slice());
                self.model.flex.solve_in_place(&mut x);
                Ok(x.column(0).into_owned())
            }
        }
    }

    /// Solves the condensed LCP until the set of debonded pairs stops
    /// changing.
    ///
    /// Adhesion is off in the LCP for the pairs debonded for good and for
    /// those that open in this step. An open pair must lose its adhesion in
    /// the solve whether or not it was ever bonded (otherwise it would carry
    /// a tension a_n or a shear a_s across its gap); only a pair that was
    /// closed when the step began is then reported as debonded.
    fn debonding_loop(
        &self,
        load: &StepLoad,
        GKinvF: &DVector<f64>,
        f0: &DVector<f64>,
        solver: &dyn LcpSolver,
        mut warm: Option<Vec<bool>>,
    ) -> Result<SettledSolve, ContactError> {
        let cflex = self.model.condensed.as_ref().expect("contact present");
        let layout = cflex.layout();
        let np = self.model.pairs.len();
        // Adhesion is a bond between surfaces in contact: a pair carries it
        // only when it was closed as the step began (from the start, or at
        // the end of an earlier step). An open pair has none in this
        // solve, so it cannot pull the bodies across its gap; if it closes
        // it bonds from the next step on.
        let start_scale = self
            .results
            .iter()
            .map(|r| r.gap.abs())
            .fold(GKinvF.amax(), f64::max)
            .max(f64::MIN_POSITIVE);
        let mut debonded: Vec<bool> = self
            .results
            .iter()
            .enumerate()
            .map(|(p, r)| r.debonded || self.gap_at_start(p) > STATE_REL_TOL * start_scale)
            .collect();
        let mut inputs: Vec<PairInput> = Vec::with_capacity(np);
        let mut pivots = 0;
        let mut seconds = 0.0;
        let max_solves = np + 2;
        let mut solves = 0;
        loop {
            inputs.clear();
            for (p, pr) in self.model.pairs.iter().enumerate() {
                let r = &self.results[p];
                let s = load.rigid_shift(p);
                inputs.push(PairInput {
                    law: pr.law,
                    debonded: debonded[p],
                    length: pr.length,
                    gap: [r.gap + s[0], s[1]],
                    tau_t: [r.pressure, r.shear],
                });
            }
            let cond = condense::condense_with_offset(cflex, &inputs, GKinvF, f0)?;
            self.run_scale
                .set(self.run_scale.get().max(cond.lcp.q_nalgebra().amax()));
            if self.keep_problem {
                self.last_problem.replace(Some(cond.lcp.clone()));
            }
            let sol = condense::solve_on_run_scale(
                cflex,
                &inputs,
                &cond,
                solver,
                (self.accept_residual, self.run_scale.get()),
                warm.as_deref(),
            )?;
            // The next solve (a debonding re-solve, or the next step) on
            // the same rows starts from this answer's active set.
            let active: Vec<bool> = sol.solution.z.iter().map(|&v| v > 0.0).collect();
            if self.warm_start {
                warm = Some(active.clone());
            }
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
                return Ok(SettledSolve {
                    inputs,
                    condensed: cond,
                    solve: sol,
                    debonded,
                    pivots,
                    seconds,
                    solves,
                    active,
                });
            }
            if solves >= max_solves {
                return Err(ContactError::DebondingLoop(solves));
            }
        }
    }

    /// The pairs' totals and states after the step's settled solve.
    fn updated_results(
        &self,
        load: &StepLoad,
        layout: &Layout,
        settled: &SettledSolve,
        u_inc: &DVector<f64>,
        d_scale: f64,
    ) -> Vec<PairResult> {
        let solve = &settled.solve;
        let np = self.model.pairs.len();
        // Debonded for good: already so, or closed (bonded) at the step's
        // start and open now. A pair open throughout was never bonded.
        let debonded: Vec<bool> = (0..np)
            .map(|p| {
                let old = &self.results[p];
                let closed_before = self.gap_at_start(p) <= STATE_REL_TOL * d_scale;
                old.debonded || (settled.debonded[p] && closed_before)
            })
            .collect();
        let cflex = self.model.condensed.as_ref().expect("contact present");
        let mut t_scale = stiffness_traction(&self.model, cflex, layout, d_scale);
        let mut new_results = Vec::with_capacity(np);
        for (p, pr) in self.model.pairs.iter().enumerate() {
            let c0 = layout.comp_offset[p];
            let old = &self.results[p];
            let pressure = old.pressure + solve.tau[c0];
            let (shear, slip_inc) = match layout.forms[p] {
                PairForm::Full => (old.shear + solve.tau[c0 + 1], solve.gap[c0 + 1]),
                PairForm::NormalOnly => {
                    // A frictional pair the supports hold slips as its node
                    // does (`held_slip`); any other slides with the body at
                    // its point (the interpolation there).
                    let row = pr.held_slip.as_ref().unwrap_or(&pr.tangential);
                    (old.shear, dot_sparse(row, u_inc) + load.rigid_shift(p)[1])
                }
            };
            t_scale = t_scale.max(pressure.abs()).max(shear.abs());
            t_scale = t_scale.max(pr.law.a_n).max(pr.law.a_s);
            // And the tractions the step began with: unloaded to zero, the
            // round-off left (-1e-15) must not read as tension ("bonded").
            t_scale = t_scale.max(old.pressure.abs()).max(old.shear.abs());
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
                r.state = if r.slip_increment.abs() > DROPPED_SLIP_RTOL * d_scale {
                    PairState::Slip
                } else {
                    PairState::Stick
                };
            }
        }
        new_results
    }
}

/// The last solve of a step's debonding loop, with what the loop counted.
struct SettledSolve {
    inputs: Vec<PairInput>,
    condensed: CondensedLcp,
    solve: ContactSolve,
    /// Adhesion off in the last solve.
    debonded: Vec<bool>,
    pivots: usize,
    seconds: f64,
    solves: usize,
    /// The last solve's active set (`z_i > 0`).
    active: Vec<bool>,
}

/// Solves the final LCP of a step again with `other` and reports the
/// largest traction difference. Its failure is recorded, not raised.
fn cross_check_with(
    cflex: &CondensedFlexibility,
    inputs: &[PairInput],
    cond: &CondensedLcp,
    tau: &DVector<f64>,
    other: &dyn LcpSolver,
) -> CrossCheck {
    let scale = tau.amax().max(f64::MIN_POSITIVE);
    match condense::solve(cflex, inputs, cond, other) {
        Ok(o) => CrossCheck {
            solver: o.solution.solver.clone(),
            difference: Some((&o.tau - tau).amax() / scale),
            error: None,
        },
        Err(e) => CrossCheck {
            solver: other.name().to_string(),
            difference: None,
            error: Some(e.to_string()),
        },
    }
}
