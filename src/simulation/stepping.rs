//! The load-step loop of a scene with contact (or with `[[step]]` tables):
//! factorise the bodies, build the point-pairs of every interface, condense
//! once, then per step solve the LCP (with the debonding loop and the
//! alpha_sd fixed point) and check equilibrium before anything is kept.
#![allow(non_snake_case)]

use std::time::Instant;

use nalgebra::{DMatrix, DVector};

use crate::contact::pairs::ContactPair;
use crate::contact::{ContactDriver, Flexibility, StepLoad, StepReport};
use crate::error::Error;
use crate::geometry::Domain;
use crate::output::dir::OutputDir;
use crate::scene::{BuiltBody, Problem, RigidMove};
use crate::simulation::detection;
use crate::simulation::dump::LcpDump;
use crate::simulation::equilibrium::EquilibriumScales;
use crate::simulation::free_rigid::{apply_motion, rigid_gaps, translation_part, turns};
use crate::simulation::overlap::SceneOutlines;
use crate::simulation::pair_results::{all_pair_results, interface_summaries, pair_records};
use crate::simulation::pairing::Pairing;
use crate::simulation::resources::Guard;
use crate::simulation::rigid_hold::with_free_rigid_hint;
use crate::simulation::rigid_loads::force_increments;
use crate::simulation::setup::{build_interfaces, condense, prepare, within_search, Prepared};
use crate::simulation::step_checks::{verified, Verified};
use crate::simulation::summary::{
    Effects, HertzEllipse, InterfaceProfile, LinearSolverReport, StageTimes, StepSummary, Summary,
};
use crate::simulation::suspension::{
    spring_fixed_point, with_free_body_hint, FactorisedBodies, SD_RTOL,
};
use crate::simulation::verify::CheckScales;
use crate::simulation::{length_scale, Results, SimulationOptions};

/// Runs the load steps of `scene` on its built bodies; with `dump`, writes
/// each step's LCP there (`--dump-lcp`: `step<k>.dat`), and the failing step's too
/// when the run fails.
pub fn solve_steps(
    problem: &Problem,
    built: Vec<BuiltBody>,
    options: &SimulationOptions,
    times: StageTimes,
    dump: Option<OutputDir>,
    guard: &mut Guard,
) -> Result<Results, Error> {
    let mut dump = dump.map(LcpDump::new);
    let result = solve_steps_dumping(problem, built, options, times, &mut dump, guard);
    match (dump, &result) {
        (Some(d), Ok(_)) => {
            d.finish()?;
        }
        // The run's own error is the one to report.
        (Some(d), Err(_)) => drop(d.finish_failed()),
        (None, _) => {}
    }
    result
}

/// [`solve_steps`] with the dump in progress.
fn solve_steps_dumping(
    problem: &Problem,
    built: Vec<BuiltBody>,
    options: &SimulationOptions,
    mut times: StageTimes,
    dump: &mut Option<LcpDump>,
    guard: &mut Guard,
) -> Result<Results, Error> {
    let Prepared {
        bodies,
        interfaces,
        pair_map,
        mut driver,
        lcp_rows,
        alpha,
        rigid,
    } = prepare(problem, &built, options, &mut times, guard)?;
    driver.accept_residual = problem.contact.accept_residual;
    driver.keep_problem = dump.is_some();
    driver.warm_start = problem.contact.warm_start && !options.no_warm_start;
    let mut pairing = Pairing {
        interfaces,
        pair_map,
        driver,
        lcp_rows,
    };
    let lcp_options = &problem.contact.lcp;
    let solver = lcp_options.solver.solver_with(lcp_options);
    let qp = lcp::QpSolver::default();
    let cross: Option<&dyn lcp::LcpSolver> = problem.contact.qp_cross_check.then_some(&qp as _);

    let steps = problem.load_steps();
    options.progress.stage(
        "steps",
        &format!("{} load steps, {} LCP rows", steps.len(), pairing.lcp_rows),
    );
    let t = Instant::now();
    let mut prev_factor = 0.0;
    let mut step_summaries = Vec::new();
    let mut records = Vec::new();
    let mut u_steps = Vec::new();
    let mut residual_steps = Vec::new();
    let mut lcp_seconds = 0.0;
    let length = length_scale(&built);
    let mut rigid_total = vec![[0.0; 2]; pairing.pair_map.model_of.len()];
    let mut outlines = SceneOutlines::new(problem, &built)?;
    let detect = detection::needed(problem, &steps);
    // The largest equilibrium scales of the steps so far (all bodies, per
    // body): a step whose loads vanish (unloading to zero) is judged
    // against them, not against round-off.
    let mut scales = EquilibriumScales::new(built.len());
    let mut check_scales = CheckScales::new(built.len());
    for (k, (factor, moves)) in steps.iter().enumerate() {
        let df = factor - prev_factor;
        prev_factor = *factor;
        // Each body's total loads at the end of the step.
        let loads: Vec<Vec<f64>> = built.iter().map(|b| b.load_at(k, *factor)).collect();
        let mut rigid_gap = rigid_gaps(problem, &pairing.interfaces, moves);
        outlines.move_rigid(moves);
        for (total, g) in rigid_total.iter_mut().zip(&rigid_gap) {
            total[0] += g[0];
            total[1] += g[1];
        }
        let (report, passes, (accepted_any, judged_any), detection_passes) = solve_with_detection(
            &mut pairing,
            (problem, &built, &bodies, &rigid),
            (solver.as_ref(), cross),
            (k, df, moves, &loads),
            (options.max_sd_passes, alpha, detect, length),
            (&mut rigid_gap, &mut rigid_total, &mut outlines),
            dump,
        )?;
        if let Some(l) = &report.lcp {
            lcp_seconds += l.seconds;
        }
        if let Some(d) = dump.as_mut() {
            d.pending(k + 1, report.problem.clone());
        }
        let results = all_pair_results(
            &pairing.interfaces,
            &pairing.pair_map,
            &report,
            &pairing.driver.u,
            &rigid_total,
        );
        let (step_records, totals) = pair_records(&pairing.interfaces, &results, bodies.ndof);
        let Verified {
            u_bodies,
            per_body,
            equilibrium_residual,
            checks,
            rigid_bodies,
        } = verified(
            (problem, &built, &bodies, &pairing),
            (&results, &totals.contact_force, &rigid_total),
            (k, &loads, length, &outlines),
            (&mut scales, &mut check_scales),
        )?;
        step_summaries.push(StepSummary {
            checks,
            step: k + 1,
            factor: *factor,
            lcp: report.lcp.clone().map(|mut l| {
                l.accepted_by_residual |= accepted_any;
                l.judged_on_run_scale |= judged_any;
                l
            }),
            sd_passes: passes,
            detection_passes,
            pairs: pairing.interfaces.iter().map(Vec::len).collect(),
            sd_converged: true,
            normal_force: totals.normal,
            tangential_force: totals.tangential,
            states: totals.states,
            profiles: step_profiles(problem, &built, &step_records, *factor),
            equilibrium_residual,
            rigid_bodies,
        });
        options.progress.step_done(&step_summaries[k], steps.len());
        if let Some(d) = dump.as_mut() {
            d.step_done()?;
        }
        records.push(step_records);
        u_steps.push(u_bodies);
        residual_steps.push(per_body);
    }
    times.steps = t.elapsed().as_secs_f64();
    times.lcp = lcp_seconds;

    let summary = run_summary(
        (problem, &built, &bodies, &pairing),
        &steps,
        step_summaries,
        times,
        alpha,
    );
    Ok(Results {
        summary,
        pairs: records,
        u: u_steps.last().cloned().unwrap_or_default(),
        u_steps,
        residuals: residual_steps.last().cloned().unwrap_or_default(),
        stepped: true,
        bodies: built,
    })
}

/// The run's `summary.json` from its steps.
fn run_summary(
    (problem, built, bodies, pairing): (&Problem, &[BuiltBody], &FactorisedBodies, &Pairing),
    steps: &[(f64, Vec<RigidMove>)],
    step_summaries: Vec<StepSummary>,
    times: StageTimes,
    alpha: f64,
) -> Summary {
    let effects = effects(problem, &pairing.interfaces, bodies, steps);
    let interface_summaries = interface_summaries(
        problem,
        &pairing.interfaces,
        &pairing.pair_map,
        pairing.driver.model(),
    );
    Summary {
        effects,
        solver: problem.contact.solver.clone(),
        lcp_rows: pairing.lcp_rows,
        interfaces: interface_summaries,
        steps: step_summaries,
        stage_seconds: times,
        alpha_sd: bodies.any_suspended().then_some(alpha),
        accept_residual: problem.contact.accept_residual,
        linear_solver: built
            .iter()
            .enumerate()
            .map(|(i, b)| LinearSolverReport::of(&b.model.name, bodies.stiffness(i)))
            .collect(),
        condensation_path: Some(pairing.driver.model().condensation_path.name().to_string()),
        ..Summary::default()
    }
}

/// Each interface's pressure profile after a step (`factor` its load
/// factor), with Hertz's where the interface asks for it.
fn step_profiles(
    problem: &Problem,
    built: &[BuiltBody],
    step_records: &[Vec<crate::contact::record::PairRecord>],
    factor: f64,
) -> Vec<InterfaceProfile> {
    problem
        .interfaces
        .iter()
        .zip(step_records)
        .enumerate()
        .map(|(i, (it, pairs))| {
            let centre = it.hertz.as_ref().map(|h| h.centre);
            let mut profile = InterfaceProfile::from_records(&it.name, pairs, centre);
            profile.hertz_formula =
                super::hertz::hertz_formula(problem, built, i, factor).map(|(a, p0)| {
                    HertzEllipse {
                        half_width: a,
                        peak: p0,
                    }
                });
            profile
        })
        .collect()
}

/// One load step (`k`, 0-based) solved, and with detection solved again
/// from its start on the pairs of the configuration it reaches until they
/// stand ([`detection`]). Returns the report, the alpha_sd passes, whether
/// an answer was accepted by `accept_residual` or judged on the run's
/// scale, and the detection passes.
#[allow(clippy::type_complexity)]
fn solve_with_detection(
    p: &mut Pairing,
    (problem, built, bodies, rigid): (&Problem, &[BuiltBody], &FactorisedBodies, &[Domain]),
    (solver, cross): (&dyn lcp::LcpSolver, Option<&dyn lcp::LcpSolver>),
    (k, df, moves, loads): (usize, f64, &[RigidMove], &[Vec<f64>]),
    (max_sd_passes, alpha, detect, length): (usize, f64, bool, f64),
    (rigid_gap, rigid_total, outlines): (
        &mut Vec<[f64; 2]>,
        &mut Vec<[f64; 2]>,
        &mut SceneOutlines,
    ),
    dump: &mut Option<LcpDump>,
) -> Result<(StepReport, usize, (bool, bool), usize), Error> {
    let step_start = p.driver.snapshot();
    let start_index = detection::model_index(&p.interfaces, &p.pair_map);
    // The outlines with the step's prescribed moves: each pass moves the
    // force-controlled rigid bodies from here by the motion it solves.
    let placement_start = outlines.rigid_placement();
    let mut detection_passes = 0;
    // The previous pass's change of the pairing ([`detection::stalled`]).
    let mut last_change = None;
    let mut extrapolation = problem
        .rigids
        .iter()
        .all(|r| r.free.is_empty())
        .then(detection::PassExtrapolation::default);
    loop {
        detection_passes += 1;
        // The driver sees only the LCP pairs.
        let model_gap: Vec<[f64; 2]> = rigid_gap
            .iter()
            .enumerate()
            .filter(|(g, _)| !p.pair_map.is_supported(*g))
            .map(|(_, r)| *r)
            .collect();
        let solved = solve_step(
            &mut p.driver,
            (built, bodies),
            (solver, cross),
            (k + 1, df, model_gap, force_increments(problem, k)),
            max_sd_passes,
            alpha,
        )
        .map_err(|e| {
            if let Some(d) = dump.as_mut() {
                d.pending(k + 1, p.driver.take_last_problem());
            }
            match with_free_rigid_hint(e, problem, k) {
                e @ Error::Step { .. } => with_free_body_hint(e, built, bodies, loads),
                hinted => hinted,
            }
        })?;
        apply_motion(
            problem,
            (&p.interfaces, &solved.0.rigid_motion),
            outlines,
            rigid_total,
        );
        if !detect {
            return Ok((solved.0, solved.1, solved.2, detection_passes));
        }
        // The pairs of the configuration reached.
        let masters = detection::moved(rigid, &outlines.detection_shift());
        let candidates = build_interfaces(
            problem,
            built,
            (&masters, &bodies.offsets),
            Some(p.driver.u.as_slice()),
        )?;
        let (rotation, about) = (outlines.rigid_rotation(), outlines.turn_about_contact());
        // The masters are moved by their translations and their rotations'
        // motion at their contact centres: the rotations so far about those
        // enter the candidates' gaps linearly, as the pairs' in use.
        let turned = rigid_gaps(problem, &candidates, &turns(problem, &rotation, &about));
        let taken = detection::in_contact(&p.interfaces, (&candidates, &turned), &p.driver.u);
        let next = within_search(problem, candidates, &taken);
        let seen = translation_part(problem, &p.interfaces, rigid_total, (&rotation, &about));
        if detection::same_pairing(&p.interfaces, &seen, &next, length) {
            return Ok((solved.0, solved.1, solved.2, detection_passes));
        }
        let names: Vec<&str> = problem.interfaces.iter().map(|i| i.name.as_str()).collect();
        let change = detection::pairing_change(&names, (&p.interfaces, &seen), &next, length);
        let settled = change.as_ref().ok().map(|c| c.0);
        if detection::stalled(settled, last_change) {
            return Ok((solved.0, solved.1, solved.2, detection_passes));
        }
        last_change = settled;
        if detection_passes >= detection::MAX_DETECTION_PASSES {
            if let Ok((c, _)) = &change {
                if *c <= detection::SETTLED_RTOL {
                    return Ok((solved.0, solved.1, solved.2, detection_passes));
                }
            }
            let what = match change {
                Ok((c, at)) => format!("{at} ({c:.1e}, over {:e})", detection::SETTLED_RTOL),
                Err(nodes) => nodes,
            };
            return Err(Error::numerical(format!(
                "step {}: the contact pairs still change after {} detection passes \
                 (the pairs found on the deformed configuration differ from those \
                 solved with): {what}; smaller steps, or `max_gap` on the interface, \
                 keep them",
                k + 1,
                detection::MAX_DETECTION_PASSES
            )));
        }
        // The next pairing from the passes' extrapolated displacements
        // (not with force-controlled rigid bodies, whose motions are not
        // in `u`).
        let guess = extrapolation
            .as_mut()
            .and_then(|e| e.next(p.driver.u.as_slice()));
        let next = match guess {
            Some(g) => {
                let candidates =
                    build_interfaces(problem, built, (&masters, &bodies.offsets), Some(&g))?;
                let turned = rigid_gaps(problem, &candidates, &turns(problem, &rotation, &about));
                let g = DVector::from_vec(g);
                let taken = detection::in_contact(&p.interfaces, (&candidates, &turned), &g);
                within_search(problem, candidates, &taken)
            }
            None => next,
        };
        let found = condense(problem, built, bodies, next)?;
        let results = detection::carried_over(
            (&start_index, &step_start.results),
            (&found.interfaces, &found.pair_map),
            &step_start.u,
        );
        p.driver = ContactDriver::with_state(found.model, &step_start, results, &p.driver);
        p.lcp_rows = p.lcp_rows.max(p.driver.model().lcp_rows());
        // The new pairs measure their gaps from the masters translated to
        // where this pass left them. The step's increment on them: in the
        // normal, the rotations so far (with the step's prescribed one)
        // and, for a force-controlled body, back by this pass's
        // translation (the next pass solves its own); in the tangent, the
        // step's prescribed motion (the slip it drives).
        // As moves about the reference points `c`, evaluated where the
        // pairs are: the start placement `d_0 + theta_0 e_z x (x - D - c)`
        // at the material point `x - D` of the master placed by `D`, less
        // `D`: the translation `d_0 - D - theta_0 e_z x D`.
        let start_rotation = placement_start.rotation();
        let at_contact = outlines.taken_at_contact();
        let back: Vec<[f64; 2]> = placement_start
            .shift
            .iter()
            .zip(outlines.detection_shift())
            .zip(&start_rotation)
            .zip(&at_contact)
            .map(|(((to, from), theta), at)| {
                if !at {
                    return [to[0] - from[0], to[1] - from[1]];
                }
                let lever = crate::simulation::overlap::rigid_displacement(
                    [0.0; 2],
                    *theta,
                    [0.0; 2],
                    [-from[0], -from[1]],
                );
                [to[0] - from[0] + lever[0], to[1] - from[1] + lever[1]]
            })
            .collect();
        let back = turns(problem, &start_rotation, &back);
        *rigid_gap = rigid_gaps(problem, &found.interfaces, &back)
            .into_iter()
            .zip(rigid_gaps(problem, &found.interfaces, moves))
            .map(|(n, t)| [n[0], t[1]])
            .collect();
        *rigid_total = rigid_gap.clone();
        outlines.place_rigid(placement_start.clone());
        p.interfaces = found.interfaces;
        p.pair_map = found.pair_map;
    }
}

/// One load step: the driver's step inside the alpha_sd fixed point.
/// Returns the report, the passes, and whether any pass's LCP answer was
/// accepted by `accept_residual`, and whether any was judged on the run's
/// scale.
fn solve_step(
    driver: &mut ContactDriver,
    (built, bodies): (&[BuiltBody], &FactorisedBodies),
    (solver, cross): (&dyn lcp::LcpSolver, Option<&dyn lcp::LcpSolver>),
    (step, df, model_gap, rigid_force): (usize, f64, Vec<[f64; 2]>, Vec<f64>),
    max_sd_passes: usize,
    alpha: f64,
) -> Result<(StepReport, usize, (bool, bool)), Error> {
    let start = driver.snapshot();
    let (mut accepted_any, mut judged_any) = (false, false);
    let fixed_point = spring_fixed_point(
        bodies.any_suspended(),
        max_sd_passes,
        SD_RTOL,
        bodies.ndof,
        |extra| {
            driver.restore(start.clone());
            let mut load = step_load(built, bodies, (step - 1, df), extra, model_gap.clone());
            load.rigid_force = rigid_force.clone();
            let r = driver
                .step(&load, solver, cross)
                .map_err(|source| step_error(step, source))?;
            accepted_any |= r.lcp.as_ref().is_some_and(|l| l.accepted_by_residual);
            judged_any |= r.lcp.as_ref().is_some_and(|l| l.judged_on_run_scale);
            let u = r.u_increment.clone();
            Ok((r, u))
        },
        |u| bodies.spring_forces(u),
    )?;
    if !fixed_point.converged {
        return Err(Error::numerical(format!(
            "step {step}: the alpha_sd fixed point did not converge to {SD_RTOL:e} in \
             {max_sd_passes} passes: {}",
            fixed_point.diagnosis(alpha)
        )));
    }
    Ok((
        fixed_point.value,
        fixed_point.passes,
        (accepted_any, judged_any),
    ))
}

/// Which effects the run had to model.
fn effects(
    problem: &Problem,
    interfaces: &[Vec<ContactPair>],
    bodies: &FactorisedBodies,
    steps: &[(f64, Vec<RigidMove>)],
) -> Effects {
    Effects {
        contact: !interfaces.is_empty(),
        friction: problem.interfaces.iter().any(|i| i.law.mu > 0.0),
        tangential_adhesion: problem.interfaces.iter().any(|i| i.law.a_s > 0.0),
        normal_adhesion: problem.interfaces.iter().any(|i| i.law.a_n > 0.0),
        debonding_loop: problem
            .interfaces
            .iter()
            .any(|i| i.law.a_n > 0.0 || i.law.a_s > 0.0),
        suspended_regularisation: bodies.any_suspended(),
        rigid_motion: steps.iter().any(|s| !s.1.is_empty()),
        steps: steps.len(),
    }
}

/// The load of one pass: the increment in step `step` (0-based) of the
/// scene's loads and prescribed displacements (`df` of the steps' factor,
/// each amplitude's own change) plus `extra` (the spring forces of the
/// alpha_sd fixed point), with its contact-free response.
fn step_load(
    built: &[BuiltBody],
    bodies: &FactorisedBodies,
    (step, df): (usize, f64),
    extra: &DVector<f64>,
    rigid_gap: Vec<[f64; 2]>,
) -> StepLoad {
    let mut force = DVector::zeros(bodies.ndof);
    let mut free = DVector::zeros(bodies.ndof);
    for (i, b) in built.iter().enumerate() {
        let o = bodies.offsets[i];
        let fb: Vec<f64> = b
            .load_increment(step, df)
            .iter()
            .enumerate()
            .map(|(d, f)| f + extra[o + d])
            .collect();
        let up: Vec<f64> = b.prescribed_increment(step, df);
        if bodies.is_suspended(i) {
            // Unbalanced load of a suspended body: b = f - K u_p on the free
            // unknowns, response F_perp b + u_p.
            let kup = bodies.stiffness(i).stiffness().mul_vec(&up);
            let mut bcol =
                DMatrix::from_fn(
                    fb.len(),
                    1,
                    |d, _| {
                        if b.fixed[d] {
                            0.0
                        } else {
                            fb[d] - kup[d]
                        }
                    },
                );
            for d in 0..fb.len() {
                force[o + d] = bcol[(d, 0)];
            }
            bodies.flexibilities[i].solve_in_place(&mut bcol);
            for d in 0..fb.len() {
                free[o + d] = if b.fixed[d] { up[d] } else { bcol[(d, 0)] };
            }
        } else {
            let ub = bodies.stiffness(i).solve(&fb, &up);
            for d in 0..fb.len() {
                force[o + d] = fb[d];
                free[o + d] = ub[d];
            }
        }
    }
    StepLoad {
        force,
        rigid_gap,
        free_response: Some(free),
        rigid_force: Vec::new(),
    }
}

/// A step's contact failure as the run reports it: a setting the LCP crate
/// refuses for this step's problem (`enumerate` on more rows than it
/// takes) is the scene's `contact.solver`, input the user must change.
fn step_error(step: usize, source: crate::error::ContactError) -> Error {
    match source {
        crate::error::ContactError::Lcp(lcp::LcpError::InvalidSetting { field, reason }) => {
            Error::scene(
                "contact.solver",
                format!("step {step}: the LCP method refuses its problem ({field}: {reason})"),
            )
        }
        source => Error::Step { step, source },
    }
}
