//! Pairs found again within an incremental run. The pairs that detection
//! builds on the deformed configuration (`simulation::detection`) carry
//! the tractions of the step's start, but their rows `G` differ from the
//! rows whose forces `G^T f` the start's displacements balance. The
//! difference `G_new^T f_start - (contact force applied so far)` is the
//! start's out-of-balance force on the new pairs; the next step applies it
//! with its load, so that at the step's end `K u = F + G^T f` holds on the
//! pairs that report `f` (what the equilibrium check verifies), as a
//! Newton step carries the out-of-balance force of the last iterate.

use nalgebra::{DMatrix, DVector};

use crate::contact::driver::{ContactDriver, DriverState, StepLoad};
use crate::contact::law::PairForm;
use crate::contact::results::PairResult;
use crate::contact::system::ContactModel;

/// The total pair forces `f = L tau` of `results` over the components of
/// `model`'s layout (`None` without a contact LCP).
fn pair_forces(model: &ContactModel, results: &[PairResult]) -> Option<DVector<f64>> {
    let cflex = model.condensed.as_ref()?;
    let layout = cflex.layout();
    let mut f = DVector::zeros(layout.components());
    for (p, (pair, r)) in model.pairs.iter().zip(results).enumerate() {
        let c0 = layout.comp_offset[p];
        f[c0] = pair.length * r.pressure;
        if layout.forms[p] == PairForm::Full {
            f[c0 + 1] = pair.length * r.shear;
        }
    }
    Some(f)
}

/// The out-of-balance force of the pair forces `f` (`pair_forces`, over
/// `model`'s rows) from a state that applied `applied`: `G^T f - applied`;
/// `None` when it is exactly zero (the same rows, or no traction yet).
fn out_of_balance(
    model: &ContactModel,
    f: Option<&DVector<f64>>,
    applied: &DVector<f64>,
) -> Option<DVector<f64>> {
    let r = f.map_or_else(|| DVector::zeros(model.ndof()), |f| model.gt_times(f)) - applied;
    r.iter().any(|v| *v != 0.0).then_some(r)
}

/// The same on the free rigid motions: `W_new^T f` less `held`, the force
/// on them the start balanced.
fn rigid_out_of_balance(
    model: &ContactModel,
    f: Option<&DVector<f64>>,
    held: &DVector<f64>,
) -> Option<DVector<f64>> {
    let fr = model.free.as_ref()?;
    let r = fr.W.transpose() * f? - held;
    r.iter().any(|v| *v != 0.0).then_some(r)
}

/// `load` with the force `extra` added on the unknowns (and its response
/// to the free response, when the load gives one) and `rigid` on the free
/// rigid motions.
pub(super) fn with_forces(
    model: &ContactModel,
    load: &StepLoad,
    (extra, rigid): (Option<&DVector<f64>>, Option<&DVector<f64>>),
) -> StepLoad {
    let mut out = load.clone();
    if let Some(extra) = extra {
        out.force += extra;
        if let Some(u) = out.free_response.as_mut() {
            let mut x = DMatrix::from_column_slice(extra.len(), 1, extra.as_slice());
            model.flex.solve_in_place(&mut x);
            *u += x.column(0);
        }
    }
    if let Some(rigid) = rigid {
        if out.rigid_force.is_empty() {
            out.rigid_force = vec![0.0; rigid.len()];
        }
        for (a, b) in out.rigid_force.iter_mut().zip(rigid.iter()) {
            *a += b;
        }
    }
    out
}

impl ContactDriver {
    /// Starts from the state `start` (its displacements and the contact
    /// forces they balance) with each pair's results carried over
    /// (`results`, one per model pair, with the gap each had as the step
    /// began, before the step moved its master: `start_gaps`, infinite for
    /// a pair without history): the pairs were found again on the
    /// current configuration, and the next step applies their
    /// out-of-balance force (module docs). The settings are `settings`'s.
    pub fn with_state(
        model: ContactModel,
        start: &DriverState,
        (results, start_gaps): (Vec<PairResult>, Vec<f64>),
        settings: &ContactDriver,
    ) -> Self {
        assert_eq!(results.len(), model.pairs.len(), "one result per pair");
        assert_eq!(start.u.len(), model.ndof(), "one displacement per unknown");
        let f = pair_forces(&model, &results);
        let repair = out_of_balance(&model, f.as_ref(), &start.contact_force);
        let rigid_repair = rigid_out_of_balance(&model, f.as_ref(), &start.rigid_held);
        Self {
            accept_residual: settings.accept_residual,
            keep_problem: settings.keep_problem,
            warm_start: settings.warm_start,
            last_active: None,
            last_correction: std::cell::RefCell::new(None),
            run_scale: settings.run_scale.clone(),
            last_problem: std::cell::RefCell::new(None),
            model,
            results,
            u: start.u.clone(),
            contact_force: start.contact_force.clone(),
            repair,
            rigid_held: start.rigid_held.clone(),
            rigid_repair,
            start_gaps: Some(start_gaps),
        }
    }
}
