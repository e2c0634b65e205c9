//! The independent checks of one load step on what it reached
//! ([`crate::simulation::verify`] for the contact law and the balance,
//! [`SceneOutlines`] for the geometry), and the equilibrium of every body:
//! a failing check is the step's error, and nothing is written.

use nalgebra::DVector;

use crate::contact::pairs::ContactPair;
use crate::contact::PairResult;
use crate::error::Error;
use crate::scene::{BuiltBody, Problem};
use crate::simulation::equilibrium::{
    equilibrium_residuals, resolvable, without_translation, EquilibriumScales, EQUILIBRIUM_RTOL,
};
use crate::simulation::free_rigid::rigid_body_steps;
use crate::simulation::master_end::past_master_end;
use crate::simulation::overlap::{LoadedPoint, SceneOutlines, LOADED_FRACTION};
use crate::simulation::pairing::PairMap;
use crate::simulation::pairing::{split_by_body, Pairing};
use crate::simulation::suspension::FactorisedBodies;
use crate::simulation::verify::{
    check_balance, check_pairs, CheckScales, InterfacePairs, StepChecks,
};

/// What the independent checks of a step found, with the displacements
/// per body and the equilibrium residual (overall and per body).
pub(super) struct Verified {
    pub(super) u_bodies: Vec<Vec<f64>>,
    pub(super) per_body: Vec<f64>,
    pub(super) equilibrium_residual: f64,
    pub(super) checks: StepChecks,
    pub(super) rigid_bodies: Vec<crate::simulation::summary::RigidBodyStep>,
}

/// The independent checks of step `k` (0-based) on what it reached:
/// equilibrium of every body against its loads, the contact law on every
/// pair, the geometry of the deformed bodies ([`crate::simulation::verify`],
/// [`SceneOutlines`]). A failing check is the step's error.
pub(super) fn verified(
    (problem, built, bodies, pairing): (&Problem, &[BuiltBody], &FactorisedBodies, &Pairing),
    (results, contact_force, rigid_total): (&[PairResult], &DVector<f64>, &[[f64; 2]]),
    (k, loads, length, outlines): (usize, &[Vec<f64>], f64, &SceneOutlines),
    (scales, check_scales): (&mut EquilibriumScales, &mut CheckScales),
) -> Result<Verified, Error> {
    let u_bodies = split_by_body(built, &bodies.offsets, &pairing.driver.u);
    // K u from the deformation alone (u less the body's mean
    // translation, which K does not see): a body that travels far is
    // judged on its deformation, not on the round-off of its travel.
    let deformed: Vec<Vec<f64>> = u_bodies.iter().map(|u| without_translation(u)).collect();
    let ku_bodies: Vec<Vec<f64>> = (0..built.len())
        .map(|i| bodies.stiffness_times(i, &deformed[i]))
        .collect();
    for u in &deformed {
        check_scales.include_deformation(u);
    }
    resolvable(built, &u_bodies, loads, k + 1)?;
    let (equilibrium_residual, per_body) = equilibrium_residuals(
        built,
        (&u_bodies, &deformed, &ku_bodies),
        loads,
        contact_force,
        scales,
    );
    if equilibrium_residual.is_nan() || equilibrium_residual > EQUILIBRIUM_RTOL {
        return Err(Error::numerical(format!(
            "step {}: relative equilibrium residual {equilibrium_residual:.3e} exceeds \
             {EQUILIBRIUM_RTOL:e}; no results are written",
            k + 1,
        )));
    }
    let mut checks = step_checks(
        problem,
        (&pairing.interfaces, &pairing.pair_map, results),
        rigid_total,
        &pairing.driver.u,
        length,
        (built, &bodies.offsets),
        (&u_bodies, &deformed, &ku_bodies),
        (loads, contact_force),
        check_scales,
    );
    let models: Vec<&crate::model::BodyModel> = built.iter().map(|b| &b.model).collect();
    let loaded = loaded_points(
        problem,
        (&pairing.interfaces, results),
        outlines,
        crate::simulation::verify::LAW_RTOL * check_scales.traction,
    );
    (checks.overlap, checks.loaded_gap) =
        outlines.check_with_pairs((&models, &u_bodies), length, check_scales, &loaded);
    let rigid_bodies = rigid_body_steps(
        problem,
        k,
        (&pairing.interfaces, results),
        (outlines.rigid_shift(), &outlines.rigid_rotation()),
        &mut checks,
    );
    let failures = checks.failures();
    if !failures.is_empty() {
        return Err(Error::Check {
            step: k + 1,
            failures,
        });
    }
    Ok(Verified {
        u_bodies,
        per_body,
        equilibrium_residual,
        checks,
        rigid_bodies,
    })
}

/// One vector per deformable body.
type PerBody<'a> = &'a [Vec<f64>];

/// The independent checks of a step ([`crate::simulation::verify`]).
#[allow(clippy::too_many_arguments)]
fn step_checks(
    problem: &Problem,
    (interfaces, pair_map, results): (&[Vec<ContactPair>], &PairMap, &[PairResult]),
    rigid_total: &[[f64; 2]],
    u: &DVector<f64>,
    length: f64,
    (built, offsets): (&[BuiltBody], &[usize]),
    (displaced, u_bodies, ku_bodies): (PerBody<'_>, PerBody<'_>, PerBody<'_>),
    (loads, contact_force): (&[Vec<f64>], &DVector<f64>),
    scales: &mut CheckScales,
) -> StepChecks {
    // `displaced`: per body, the displacements themselves (a slide is
    // relative to the other body); `u_bodies`: less their mean
    // translations (the balance).
    let mut checks = StepChecks::default();
    let mut first = 0;
    let mut views = Vec::new();
    for (it, pairs) in problem.interfaces.iter().zip(interfaces) {
        let range = first..first + pairs.len();
        let small_sliding = !it.finite_sliding
            && problem.body_index(&it.body1).is_some()
            && problem.body_index(&it.body2).is_some();
        views.push(InterfacePairs {
            name: &it.name,
            pairs,
            results: &results[range.clone()],
            supported: (range.clone()).map(|g| pair_map.is_supported(g)).collect(),
            rigid_shift: &rigid_total[range],
            small_sliding,
            past_master_end: if small_sliding {
                past_master_end(problem, built, (it, pairs), displaced)
            } else {
                Vec::new()
            },
        });
        first += pairs.len();
    }
    let modulus = built.iter().map(|b| b.model.material.E).fold(0.0, f64::max);
    check_pairs(&mut checks, &views, u, (length, modulus), scales);
    for (i, ((b, &o), ub)) in built.iter().zip(offsets).zip(u_bodies).enumerate() {
        let fc = &contact_force.as_slice()[o..o + ub.len()];
        let travel = u.rows(o, ub.len()).amax();
        check_balance(
            &mut checks,
            (b, i),
            (ub, &ku_bodies[i], travel),
            &loads[i],
            fc,
            scales,
        );
    }
    checks
}

/// The pairs that carry compression above `LOADED_FRACTION` of the step's
/// largest and above `floor` (the law checks' round-off of tractions), as
/// points of their slave bodies facing the other body.
fn loaded_points(
    problem: &Problem,
    (interfaces, results): (&[Vec<ContactPair>], &[PairResult]),
    outlines: &SceneOutlines,
    floor: f64,
) -> Vec<LoadedPoint> {
    let largest = results.iter().map(|r| r.pressure).fold(0.0, f64::max);
    let threshold = (LOADED_FRACTION * largest).max(floor);
    let mut loaded = Vec::new();
    let mut g = 0;
    for (it, pairs) in problem.interfaces.iter().zip(interfaces) {
        for (k, p) in pairs.iter().enumerate() {
            let pressure = results.get(g).map_or(0.0, |r| r.pressure);
            g += 1;
            if pressure.is_nan() || pressure <= threshold {
                continue;
            }
            let (slave, master) = if p.slave_is_body2 {
                (&it.body2, &it.body1)
            } else {
                (&it.body1, &it.body2)
            };
            if let (Some(s), Some(m)) = (outlines.index_of(slave), outlines.index_of(master)) {
                loaded.push(LoadedPoint {
                    slave: s,
                    master: m,
                    x: p.x,
                    label: format!("interface '{}' pair {k}", it.name),
                });
            }
        }
    }
    loaded
}
