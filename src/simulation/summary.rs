//! What a run reports: per body, per interface, per step, and the stage
//! times. [`Summary`] is written as `summary.json`.

use std::collections::BTreeMap;
use std::path::PathBuf;

use serde::Serialize;

use crate::contact::law::{InterfaceLaw, PairState};
use crate::contact::profile::{fit_hertz, is_hertz_like};
use crate::contact::record::PairRecord;
use crate::contact::LcpReport;
use crate::scene::Units;
use crate::simulation::verify::StepChecks;

/// Per-body summary of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BodySummary {
    /// Body name.
    pub name: String,
    /// Number of nodes.
    pub nodes: usize,
    /// Largest displacement magnitude.
    pub max_displacement: f64,
    /// Relative equilibrium residual of the body's free unknowns after the
    /// last step: `||K u - f||` over `||(f, K u)||` for an elastic scene,
    /// `||K u - F - C tau||` over `||(F, C tau, E u)||` with contact.
    pub residual: f64,
}

/// What a run did.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// One entry per body.
    pub bodies: Vec<BodySummary>,
    /// Files written.
    pub files: Vec<PathBuf>,
    /// Wall time in seconds.
    pub seconds: f64,
    /// Stage times.
    pub stages: StageTimes,
    /// LCP rows of one solve (0 without contact).
    pub lcp_rows: usize,
    /// Load steps.
    pub steps: usize,
    /// Pivots of every LCP solve.
    pub pivots: usize,
    /// The resource guard's estimate and the measured peak.
    pub memory: MemoryReport,
}

/// Which effects a run had to model.
#[derive(Debug, Clone, Default, Serialize)]
pub struct Effects {
    /// Any contact pair.
    pub contact: bool,
    /// Some interface has `mu > 0`.
    pub friction: bool,
    /// Some interface has tangential adhesion.
    pub tangential_adhesion: bool,
    /// Some interface has normal adhesion.
    pub normal_adhesion: bool,
    /// Adhesion present: the debonding loop runs.
    pub debonding_loop: bool,
    /// Some body needed the Eq. 4.20 regularisation.
    pub suspended_regularisation: bool,
    /// Some rigid body moves.
    pub rigid_motion: bool,
    /// Number of load steps.
    pub steps: usize,
}

/// Per interface in the summary.
#[derive(Debug, Clone, Serialize)]
pub struct InterfaceSummary {
    /// Name.
    pub name: String,
    /// Point-pairs.
    pub pairs: usize,
    /// LCP rows (1 per pair frictionless, 3 otherwise).
    pub lcp_rows: usize,
    /// Pairs whose tangential row was dropped because the supports already
    /// fix their slip (e.g. on a symmetry line); they carry no shear.
    pub tangential_dropped: usize,
    /// Pairs whose slave node's normal motion the supports prescribe
    /// (against a master that cannot move): no LCP row, no traction; state
    /// `open` or `supported` (docs/contact.md, "Supports on contact nodes").
    pub supported: usize,
    /// One line per supported pair naming its node.
    pub notes: Vec<String>,
    /// The law.
    pub law: InterfaceLaw,
}

/// Per step in the summary.
#[derive(Debug, Clone, Serialize)]
pub struct StepSummary {
    /// Step number (1-based).
    pub step: usize,
    /// Load factor at its end.
    pub factor: f64,
    /// The LCP of the last pass.
    pub lcp: Option<LcpReport>,
    /// Passes of the alpha_sd fixed point (1 without suspended bodies).
    pub sd_passes: usize,
    /// Solves of the step with the pairs found again on the configuration
    /// it reached (`simulation::detection`): 1 when the first
    /// pairing stood.
    pub detection_passes: usize,
    /// Pairs in use at the step's end, per interface.
    pub pairs: Vec<usize>,
    /// Whether the alpha_sd fixed point met [`SD_RTOL`](crate::simulation::suspension::SD_RTOL) within
    /// [`MAX_SD_PASSES`](crate::simulation::suspension::MAX_SD_PASSES) (true without suspended bodies). A run whose fixed
    /// point does not converge fails, so a written summary always says true.
    pub sd_converged: bool,
    /// Total normal contact force `sum L_c tau_n` per interface.
    pub normal_force: Vec<f64>,
    /// Total tangential force `sum L_c tau_s` per interface.
    pub tangential_force: Vec<f64>,
    /// Pairs per state name.
    pub states: BTreeMap<String, usize>,
    /// Per interface, its pressure profile.
    pub profiles: Vec<InterfaceProfile>,
    /// The worst value of every independent check of the results
    /// (`crate::simulation::verify`).
    pub checks: StepChecks,
    /// Relative equilibrium residual `||K u - F - C tau||` over the free
    /// unknowns of the deformable bodies, with the unregularised `K`,
    /// relative to the largest `||(F, C tau, E u)||` of the steps so far. A run fails when it exceeds [`EQUILIBRIUM_RTOL`](crate::simulation::EQUILIBRIUM_RTOL).
    pub equilibrium_residual: f64,
    /// Each force-controlled rigid body (`[[rigid]] free`): its motion, the
    /// applied force and the contact force on it (absent without one).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub rigid_bodies: Vec<RigidBodyStep>,
}

/// A force-controlled rigid body at the end of a step.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RigidBodyStep {
    /// The rigid body.
    pub name: String,
    /// Its free motions, `"x"`, `"y"` and/or `"rotation"`.
    pub free: Vec<String>,
    /// Its total displacement `[ux, uy]` (solved in the free directions,
    /// prescribed in the others).
    pub displacement: [f64; 2],
    /// Its total small rotation (radians, counter-clockwise) about
    /// `reference`.
    pub rotation: f64,
    /// The reference point (reference configuration).
    pub reference: [f64; 2],
    /// The total applied force `[fx, fy]` on its free directions.
    pub applied_force: [f64; 2],
    /// The total applied moment about `reference` (0 unless the rotation
    /// is free).
    pub applied_moment: f64,
    /// The total force of the contact pairs on it, `[fx, fy]` (balances
    /// the applied one in the free directions; in the prescribed ones it
    /// is the reaction of the motion).
    pub contact_force: [f64; 2],
    /// The moment of the pairs' forces about `reference`, from the pairs'
    /// positions (balances the applied one when the rotation is free).
    pub contact_moment: f64,
}

/// Stage wall times in seconds.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct StageTimes {
    /// Cells, shape functions, stiffness assembly.
    pub bodies: f64,
    /// Sparse Cholesky factorisations.
    pub factorisation: f64,
    /// Point-pairs.
    pub pairs: f64,
    /// `S = G K^-1 G^T` (from the factor's trailing block, or by solves)
    /// and its factorisation.
    pub condensation: f64,
    /// Load steps (LCP solves, recovery).
    pub steps: f64,
    /// Of which in the LCP solver.
    pub lcp: f64,
    /// Writing files.
    pub output: f64,
}

/// How one body's `K u = f` was solved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinearSolverReport {
    /// Body name.
    pub body: String,
    /// `sparse_cholesky` (faer) or `conjugate_gradients`.
    pub method: String,
    /// `supernodal` or `simplicial` (of the preconditioner's factor with
    /// conjugate gradients).
    pub factor: String,
    /// The fill-reducing ordering (`FactorizedStiffness::ordering`).
    pub ordering: String,
    /// Nonzeros of the Cholesky factor (of `K`, or of the preconditioner).
    pub factor_nnz: usize,
    /// Conjugate gradients: the preconditioner (`linear_triangles`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub preconditioner: Option<String>,
    /// Conjugate gradients: the iterations.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub iterations: Option<usize>,
    /// Conjugate gradients: `||F - K U|| / ||F - K_fp u_p||` on the free
    /// unknowns at the end (`mechanics::iterative::PCG_RTOL`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub relative_residual: Option<f64>,
    /// Conjugate gradients: the preconditioned stiffness' condition number
    /// as the iterations estimated it (`IterativeReport::condition_estimate`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub condition_estimate: Option<f64>,
    /// Why conjugate gradients, which `auto` chose, gave way to the
    /// Cholesky (none: they did not).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fallback: Option<String>,
}

/// `supernodal` or `simplicial`.
fn factor_kind(supernodal: bool) -> String {
    if supernodal {
        "supernodal"
    } else {
        "simplicial"
    }
    .into()
}

impl LinearSolverReport {
    /// The report of body `name`'s factorisation.
    pub fn of(name: &str, k: &crate::mechanics::FactorizedStiffness) -> Self {
        Self {
            body: name.to_string(),
            method: "sparse_cholesky".into(),
            factor: factor_kind(k.is_supernodal()),
            ordering: k.ordering().into(),
            factor_nnz: k.factor_nnz(),
            preconditioner: None,
            iterations: None,
            relative_residual: None,
            condition_estimate: None,
            fallback: None,
        }
    }

    /// The report of body `name`'s conjugate-gradient solve.
    pub fn of_iterative(
        name: &str,
        k: &crate::mechanics::IterativeStiffness,
        report: crate::mechanics::IterativeReport,
    ) -> Self {
        Self {
            body: name.to_string(),
            method: "conjugate_gradients".into(),
            factor: factor_kind(k.is_supernodal()),
            ordering: k.ordering().into(),
            factor_nnz: k.preconditioner_nnz(),
            preconditioner: Some("linear_triangles".into()),
            iterations: Some(report.iterations),
            relative_residual: Some(report.relative_residual),
            condition_estimate: Some(report.condition_estimate),
            fallback: None,
        }
    }
}

/// Version of the `summary.json` layout; raised when a field changes
/// meaning or is removed.
pub const SUMMARY_SCHEMA_VERSION: u32 = 4;

/// Memory of a run: the guard's estimate, the measured peak, the limit.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct MemoryReport {
    /// The resource guard's estimate of the peak (bytes): its second check's,
    /// made once the factors' exact sizes were known and before they were
    /// allocated (`resources::Guard`); the early one where no body was
    /// factorised.
    pub estimate_bytes: f64,
    /// The guard's early estimate, from the scene alone before anything was
    /// built (bytes).
    pub initial_estimate_bytes: f64,
    /// Peak resident memory of the process (`VmHWM`, bytes; none where
    /// the system does not report it).
    pub peak_bytes: Option<f64>,
    /// The limit the estimate was checked against (bytes).
    pub limit_bytes: f64,
}

/// The pressure profile of one interface after a step.
#[derive(Debug, Clone, Default, Serialize)]
pub struct InterfaceProfile {
    /// Interface name.
    pub name: String,
    /// Largest pair pressure (0 without a pair in compression).
    pub peak_pressure: f64,
    /// Where it is (the pair's point; none without a pair in compression).
    pub peak_at: Option<[f64; 2]>,
    /// Pairs carrying compression: pressure > 0 in a state other than
    /// `open` or `debonded`.
    pub pairs_in_compression: usize,
    /// Length in contact: the tributary lengths of those pairs summed.
    pub contact_length: f64,
    /// The Hertz ellipse fitted to those pairs, distances taken along each
    /// pair's tangent (on the master surface, where a closed pair lies)
    /// from the interface's declared point of first contact
    /// (`hertz.centre`), or from the peak pair when it declares none
    /// (`contact::profile::fit_hertz`). Reported when the interface
    /// declares a `hertz` table, or otherwise when the profile passes
    /// `contact::profile::is_hertz_like` (a flat block's does not); none
    /// with fewer than three pairs in compression.
    pub hertz_fit: Option<HertzEllipse>,
    /// Hertz's formula (`a = 2 sqrt(F R / (pi E*))`, `p0 = 2 F / (pi a)`)
    /// for the interface's declared `hertz` table at the step's load, what
    /// the plot draws; none without one.
    pub hertz_formula: Option<HertzEllipse>,
}

/// A Hertz pressure profile `p0 sqrt(1 - (x / a)^2)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HertzEllipse {
    /// `a`.
    pub half_width: f64,
    /// `p0`.
    pub peak: f64,
}

impl InterfaceProfile {
    /// The profile of interface `name` from its pairs after a step;
    /// `centre` is the point of first contact the Hertz fit measures from
    /// (`None`: the peak pair, up to half a pair spacing off the centre).
    pub fn from_records(name: &str, pairs: &[PairRecord], centre: Option<[f64; 2]>) -> Self {
        let pressed: Vec<&PairRecord> = pairs
            .iter()
            .filter(|p| {
                p.pressure > 0.0 && !matches!(p.state, PairState::Open | PairState::Debonded)
            })
            .collect();
        let peak = pressed
            .iter()
            .max_by(|a, b| a.pressure.total_cmp(&b.pressure))
            .copied();
        let mut profile = InterfaceProfile {
            name: name.to_string(),
            peak_pressure: peak.map_or(0.0, |p| p.pressure),
            peak_at: peak.map(|p| p.x),
            pairs_in_compression: pressed.len(),
            contact_length: pressed.iter().map(|p| p.length).sum(),
            ..Default::default()
        };
        if let Some(peak) = peak {
            let c = centre.unwrap_or(peak.x);
            let mut from_centre: Vec<(f64, f64)> = pressed
                .iter()
                .map(|p| {
                    let s = [-p.normal[1], p.normal[0]];
                    let along = (p.x[0] - c[0]) * s[0] + (p.x[1] - c[1]) * s[1];
                    (along.abs(), p.pressure)
                })
                .collect();
            from_centre.sort_by(|a, b| a.0.total_cmp(&b.0));
            let fit = fit_hertz(&from_centre);
            let declared = centre.is_some();
            if fit.a.is_finite()
                && fit.p0.is_finite()
                && (declared || is_hertz_like(&from_centre, &fit))
            {
                profile.hertz_fit = Some(HertzEllipse {
                    half_width: fit.a,
                    peak: fit.p0,
                });
            }
        }
        profile
    }
}

/// The `summary.json` of a run.
#[derive(Debug, Clone, Default, Serialize)]
pub struct Summary {
    /// `SUMMARY_SCHEMA_VERSION`.
    pub schema_version: u32,
    /// The deformable bodies.
    pub bodies: Vec<BodySummary>,
    /// The scene's `[units]` labels.
    pub units: Units,
    /// Active effects.
    pub effects: Effects,
    /// The solver named by the scene.
    pub solver: String,
    /// LCP size of one solve (rows).
    pub lcp_rows: usize,
    /// Interfaces.
    pub interfaces: Vec<InterfaceSummary>,
    /// Steps.
    pub steps: Vec<StepSummary>,
    /// Stage times.
    pub stage_seconds: StageTimes,
    /// alpha_sd used (when a body needed it).
    pub alpha_sd: Option<f64>,
    /// `[contact] accept_residual` (none: only `solved` LCP answers count).
    pub accept_residual: Option<f64>,
    /// The resource guard's estimate and the measured peak.
    pub memory: MemoryReport,
    /// Per body, how its stiffness was solved.
    pub linear_solver: Vec<LinearSolverReport>,
    /// How the contact flexibility `S = G K^-1 G^T` was formed:
    /// `trailing_block` (from the Cholesky factor's trailing block on the
    /// contact unknowns, ordered last), `trailing_block_ql` (from the same
    /// block, `S`'s Cholesky factor by a QL factorisation, `S` never
    /// formed: one body, at least 1,000 components, each row touching a
    /// few unknowns), `trailing_block_schur` (from the same block, `S^-1`
    /// straight from the Schur complement `L_tt L_tt^T`, `S` neither formed
    /// nor inverted: as `trailing_block_ql`, and `G_c G_c^T` banded with a
    /// null space of at most 5 % of the components), `multi_rhs` (a solve per row of
    /// `G`), `mixed` (bodies differ) or `none` (no contact row); `null`
    /// for a run without contact.
    pub condensation_path: Option<String>,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pairs sampling the Hertz ellipse `p0 sqrt(1 - x^2 / a^2)` at points
    /// of a unit circle over the plane `y = 0` (as a cylinder's reference
    /// arc), every pair with the plane's normal.
    fn ellipse_on_an_arc(p0: f64, a: f64, h: f64) -> Vec<PairRecord> {
        (0..)
            .map(|k| (k as f64 + 0.25) * h)
            .take_while(|&x| x < 1.5 * a)
            .enumerate()
            .map(|(pair, x)| {
                let inside = x < a;
                PairRecord {
                    pair,
                    x: [x, 1.0 - (1.0 - x * x).sqrt()],
                    normal: [0.0, 1.0],
                    pressure: if inside {
                        p0 * (1.0 - (x / a).powi(2)).sqrt()
                    } else {
                        0.0
                    },
                    shear: 0.0,
                    gap: if inside { 0.0 } else { 1e-3 },
                    slip: 0.0,
                    state: if inside {
                        PairState::Closed
                    } else {
                        PairState::Open
                    },
                    length: h,
                }
            })
            .collect()
    }

    #[test]
    fn the_hertz_fit_measures_along_the_master_from_the_declared_centre() {
        // The arc is 0.046 above the plane at x = a = 0.3: chords from the
        // centre would read a too wide, distances from the peak pair (at
        // h / 4) too narrow.
        let (p0, a, h) = (2.0, 0.3, 0.01);
        let recs = ellipse_on_an_arc(p0, a, h);
        let declared = InterfaceProfile::from_records("c", &recs, Some([0.0, 0.0]));
        let fit = declared.hertz_fit.unwrap();
        let (fa, fp) = (fit.half_width, fit.peak);
        assert!((fa / a - 1.0).abs() < 1e-12, "a {fa}");
        assert!((fp / p0 - 1.0).abs() < 1e-12, "p0 {fp}");
        let from_peak = InterfaceProfile::from_records("c", &recs, None);
        assert!(from_peak.hertz_fit.unwrap().half_width < a - 0.2 * h);
    }

    #[test]
    fn a_flat_profile_reports_no_hertz_fit() {
        // A block's pressure, nearly level: the fitted "ellipse" closes far
        // beyond the pairs (13382611 in the block scene); only a declared
        // `hertz` interface reports it.
        let mut recs = ellipse_on_an_arc(1.0, 0.5, 0.02);
        for (k, r) in recs.iter_mut().enumerate() {
            r.pressure = 1.0 - 1e-4 * k as f64;
        }
        assert_eq!(
            InterfaceProfile::from_records("c", &recs, None).hertz_fit,
            None
        );
        assert!(InterfaceProfile::from_records("c", &recs, Some([0.0, 0.0]))
            .hertz_fit
            .is_some());
    }
}
