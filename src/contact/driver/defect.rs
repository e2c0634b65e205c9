//! The defect correction of a step ([`ContactDriver::step`]): the LCP's
//! gaps made to agree with the gaps of the displacements recovered from it.
#![allow(non_snake_case)]

use nalgebra::{DMatrix, DVector};

use lcp::LcpSolver;

use super::{ContactDriver, SettledSolve, StepLoad};
use crate::contact::system::ContactModel;
use crate::contact::ContactError;

/// Defect corrections of a step at most.
const MAX_DEFECT_CORRECTIONS: usize = 4;
/// A step's gaps from the displacements and from the LCP agree when they
/// differ by at most this, relative to the largest displacement increment
/// (well-conditioned bodies: below 1e-13). It includes rigid travel, so it
/// must be near round-off: the checks' bar is 1e-6 of the deformation.
const DEFECT_RTOL: f64 = 1e-12;
/// A correction that shrinks the defect by less than this factor has
/// reached round-off: the corrections stop.
const DEFECT_STALL: f64 = 0.1;

/// A settled solve with what it recovered: the displacement increment, the
/// free rigid translations and the free gap.
pub(super) type Recovered = (SettledSolve, DVector<f64>, DVector<f64>, DVector<f64>);

/// The step's force offsets: `f0` (handed to the LCP), `f1` (the
/// suspended bodies' part), the forces on free rigid translations and
/// `R^T F`.
#[derive(Clone, Copy)]
pub(super) struct Offsets<'a> {
    pub(super) f0: &'a DVector<f64>,
    pub(super) f1: &'a DVector<f64>,
    pub(super) rigid_force: &'a DVector<f64>,
    pub(super) RtF: Option<&'a DVector<f64>>,
}

impl ContactDriver {
    /// The step's settled solve with its defect corrected.
    ///
    /// The LCP's gaps come from the condensed `S`, the displacements from
    /// solves. On an ill-conditioned body (a slender suspended one: its
    /// bending flexibility is `(L/t)^3` times its contact compliance) the
    /// two disagree by more than round-off, so the gaps of closed pairs
    /// computed from the displacements are not zero. That disagreement
    /// (the defect) is added to the LCP's free gap and the step solved
    /// again, until it is below `DEFECT_RTOL` of the displacement increment
    /// or stops shrinking; the best pass is kept. A suspended body's rigid
    /// travel `G R a` is then also taken out of the free gap (the condensed
    /// stiffness annihilates it in exact arithmetic, and in floating point
    /// turns it into force noise of eps times the travel) and put back as
    /// motion. Well-conditioned problems stop after the first pass.
    pub(super) fn corrected_solve(
        &self,
        load: &StepLoad,
        (KinvF, GKinvF): (&DVector<f64>, &DVector<f64>),
        offsets: &Offsets<'_>,
        solver: &dyn LcpSolver,
        mut warm: Option<Vec<bool>>,
    ) -> Result<Recovered, ContactError> {
        let Offsets {
            f0,
            f1,
            rigid_force,
            RtF,
        } = *offsets;
        let layout = self
            .model
            .condensed
            .as_ref()
            .expect("contact present")
            .layout()
            .clone();
        let carried = match self.last_correction.take() {
            Some((l, c)) if l == layout => Some(c),
            _ => None,
        };
        let mut travel = match carried {
            Some(_) => self.rigid_travel(load, GKinvF),
            None => None,
        };
        let mut correction = carried.unwrap_or_else(|| DVector::zeros(layout.components()));
        let mut best: Option<(f64, Recovered, DVector<f64>)> = None;
        let mut fresh = false;
        for pass in 0..=MAX_DEFECT_CORRECTIONS {
            let mut used = GKinvF + &correction;
            if let Some((Ga, _)) = &travel {
                used -= Ga;
            }
            let settled = self.debonding_loop(load, &used, f0, solver, warm.clone())?;
            let (mut u_inc, rigid_motion, mut free_gap) =
                self.recovered(&settled, KinvF, f1, rigid_force, RtF);
            let believed = &settled.solve.gap - (&free_gap - &used);
            if let (Some((Ga, a)), Some(rr)) = (&travel, &self.model.rigid) {
                u_inc -= &rr.R * a;
                free_gap += Ga;
            }
            let mut defect = self.model.g_times(&u_inc) - &believed;
            let bar = DEFECT_RTOL * u_inc.amax();
            if let (true, Some(rr)) = (defect.amax() > bar, &self.model.rigid) {
                // The modes' amplitude through `H = S_perp^-1 G R` carries
                // that solve's round-off times the travel: take the best
                // fit of `G R` to the defect off it.
                if let Some(dc) = rigid_fit(&self.model, &rr.R, &defect) {
                    u_inc -= &rr.R * dc;
                    defect = self.model.g_times(&u_inc) - &believed;
                }
            }
            let size = defect.amax();
            let last = best.as_ref().map_or(f64::INFINITY, |b| b.0);
            if size < last {
                warm = Some(settled.active.clone());
                best = Some((
                    size,
                    (settled, u_inc, rigid_motion, free_gap),
                    correction.clone(),
                ));
            }
            let stalled = size > DEFECT_STALL * last && !fresh;
            if size <= bar || stalled || pass == MAX_DEFECT_CORRECTIONS {
                break;
            }
            fresh = travel.is_none() && self.model.rigid.is_some();
            if fresh {
                travel = self.rigid_travel(load, GKinvF);
                fresh = travel.is_some();
            }
            if !fresh {
                correction += defect;
            }
        }
        let (_, recovered, kept) = best.expect("one pass at least");
        if kept.iter().any(|&v| v != 0.0) {
            self.last_correction.replace(Some((layout, kept)));
        }
        Ok(recovered)
    }

    /// The rigid part `G R a` of the step's free gap (`G K^-1 F` plus the
    /// pairs' gaps) and its amplitudes `a`, for suspended bodies.
    fn rigid_travel(
        &self,
        load: &StepLoad,
        GKinvF: &DVector<f64>,
    ) -> Option<(DVector<f64>, DVector<f64>)> {
        let rr = self.model.rigid.as_ref()?;
        let layout = self.model.condensed.as_ref()?.layout();
        let mut free_gap = GKinvF.clone();
        for (p, r) in self.results.iter().enumerate() {
            let c0 = layout.comp_offset[p];
            let s = load.rigid_shift(p);
            let gap = [r.gap + s[0], s[1]];
            for (c, g) in gap.iter().enumerate().take(layout.forms[p].components()) {
                free_gap[c0 + c] += g;
            }
        }
        let a = rigid_fit(&self.model, &rr.R, &free_gap)?;
        let Ga = self.model.g_times(&(&rr.R * &a));
        Some((Ga, a))
    }

    /// The displacement increment `u = K^-1 (F + G^T f) + R c` of a settled
    /// solve, the free rigid translations `rho` and the free gap with their
    /// part `W rho`.
    fn recovered(
        &self,
        settled: &SettledSolve,
        KinvF: &DVector<f64>,
        f1: &DVector<f64>,
        rigid_force: &DVector<f64>,
        RtF: Option<&DVector<f64>>,
    ) -> (DVector<f64>, DVector<f64>, DVector<f64>) {
        let (cond, solve) = (&settled.condensed, &settled.solve);
        // u = K^-1 (F + G^T f): the pair forces' response by one solve.
        let mut contact = DMatrix::from_column_slice(
            self.model.ndof(),
            1,
            self.model.gt_times(&solve.force).as_slice(),
        );
        self.model.flex.solve_in_place(&mut contact);
        let mut u_inc = KinvF + contact.column(0);
        // The free gap with the free rigid translations' part `W rho`.
        let (rigid_motion, free_gap) = match &self.model.free {
            Some(fr) => {
                let rho = fr.motion(&(&solve.gap - &cond.free_gap), f1, rigid_force);
                let full = &cond.free_gap + &fr.W * &rho;
                (rho, full)
            }
            None => (DVector::zeros(0), cond.free_gap.clone()),
        };
        if let (Some(rr), Some(rtf)) = (&self.model.rigid, RtF) {
            let c = &rr.Yinv * (rr.H.transpose() * (&solve.gap - &free_gap) + rtf) - rtf * rr.z;
            u_inc += &rr.R * c;
        }
        (u_inc, rigid_motion, free_gap)
    }
}

/// The amplitudes `c` of the modes `R` whose gaps `G R c` best fit
/// `defect` (least squares, by a rank-revealing SVD of the small
/// `G R`), or `None` when `G R` has no rank.
fn rigid_fit(
    model: &ContactModel,
    R: &DMatrix<f64>,
    defect: &DVector<f64>,
) -> Option<DVector<f64>> {
    let mut GR = DMatrix::zeros(defect.len(), R.ncols());
    for k in 0..R.ncols() {
        GR.set_column(k, &model.g_times(&R.column(k).into_owned()));
    }
    let svd = GR.svd(true, true);
    let top = svd.singular_values.max();
    if top <= 0.0 {
        return None;
    }
    svd.solve(defect, 1e-12 * top).ok()
}
