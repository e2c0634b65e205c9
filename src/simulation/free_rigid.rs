//! Force-controlled rigid bodies in the step loop: their free motions
//! (translations and the small rotation about the reference point) as
//! columns of `W` (the pairs' gap derivatives), the forces and moments of
//! the steps, the motion solved with the contact, and the report and
//! balance (force and moment) of each such body (`docs/contact.md`, "Force-controlled rigid
//! bodies").

use crate::contact::pairs::ContactPair;
use crate::contact::{ContactModel, PairResult};
use crate::error::Error;
use crate::scene::{Problem, RigidMove, MOTION_NAMES};
use crate::simulation::overlap::{rigid_displacement, SceneOutlines};
use crate::simulation::pairing::PairMap;
use crate::simulation::rigid_hold::check_holdable_forces;
use crate::simulation::rigid_loads::{applied_loads, free_dofs, moves_of};
use crate::simulation::summary::RigidBodyStep;
use crate::simulation::verify::StepChecks;

/// Moves the force-controlled rigid bodies by `rho`, the motion solved
/// with the contact, as a prescribed motion moves them: their outlines and
/// the pairs' totals `rigid_total`. Whether there is any.
pub(crate) fn apply_motion(
    problem: &Problem,
    (interfaces, rho): (&[Vec<ContactPair>], &[f64]),
    outlines: &mut SceneOutlines,
    rigid_total: &mut [[f64; 2]],
) -> bool {
    let moves = moves_of(problem, rho);
    if moves.is_empty() {
        return false;
    }
    outlines.move_rigid(&moves);
    for (total, g) in rigid_total
        .iter_mut()
        .zip(rigid_gaps(problem, interfaces, &moves))
    {
        total[0] += g[0];
        total[1] += g[1];
    }
    true
}

/// Rigid motions of a step as local gap increments per pair: the
/// relative displacement of body 2 against body 1 at the pair's point
/// `x`, each rigid body's `d + theta e_z x (x - c)` (small rotation about
/// its reference point `c`), along the pair's `[n, s]`.
pub(crate) fn rigid_gaps(
    problem: &Problem,
    interfaces: &[Vec<ContactPair>],
    moves: &[RigidMove],
) -> Vec<[f64; 2]> {
    let mut rigid_gap = Vec::new();
    let motion = |name: &str| {
        let (d, theta) =
            moves
                .iter()
                .filter(|m| m.body == name)
                .fold(([0.0; 2], 0.0), |(a, t), m| {
                    (
                        [a[0] + m.displacement[0], a[1] + m.displacement[1]],
                        t + m.rotation,
                    )
                });
        let c = problem
            .rigids
            .iter()
            .find(|r| r.name == name)
            .map_or([0.0; 2], |r| r.reference);
        (d, theta, c)
    };
    for (it, pairs) in problem.interfaces.iter().zip(interfaces) {
        let (m1, m2) = (motion(&it.body1), motion(&it.body2));
        for p in pairs {
            let d1 = rigid_displacement(m1.0, m1.1, m1.2, p.x);
            let d2 = rigid_displacement(m2.0, m2.1, m2.2, p.x);
            let rel = [d2[0] - d1[0], d2[1] - d1[1]];
            let n = p.normal;
            rigid_gap.push([
                n[0] * rel[0] + n[1] * rel[1],
                -n[1] * rel[0] + n[0] * rel[1],
            ]);
        }
    }
    rigid_gap
}

/// Frees the scene's free rigid motions in `model`: each pair's gap
/// derivatives in them, then the exact elimination
/// ([`ContactModel::with_free_translations`], which sees them as columns
/// of `W` only). A load the contacts cannot hold is refused first
/// ([`check_holdable_forces`]); an error names the rigid body whose motion
/// no pair holds.
pub(crate) fn free_translations(
    problem: &Problem,
    interfaces: &[Vec<ContactPair>],
    pair_map: &PairMap,
    model: ContactModel,
) -> Result<ContactModel, Error> {
    let dofs = free_dofs(problem);
    if dofs.is_empty() {
        return Ok(model);
    }
    check_holdable_forces(problem, interfaces)?;
    let np = pair_map.model_of.len();
    let tangential: Vec<bool> = interfaces
        .iter()
        .flatten()
        .map(|p| p.rows.law.has_tangential())
        .collect();
    let mut rows = vec![[vec![0.0; dofs.len()], vec![0.0; dofs.len()]]; model.pairs().len()];
    for (j, &(r, d)) in dofs.iter().enumerate() {
        let mut unit = vec![0.0; dofs.len()];
        unit[j] = 1.0;
        let w = rigid_gaps(problem, interfaces, &moves_of(problem, &unit));
        let (name, axis) = (&problem.rigids[r].name, MOTION_NAMES[d]);
        let mut held = false;
        for g in 0..np {
            match pair_map.model_of[g] {
                Some(p) => {
                    rows[p][0][j] = w[g][0];
                    rows[p][1][j] = w[g][1];
                    held |= w[g][0] != 0.0 || (tangential[g] && w[g][1] != 0.0);
                }
                None if w[g] != [0.0, 0.0] => {
                    return Err(Error::scene(
                        format!("rigid[{r}].free"),
                        format!(
                            "{}: a supported contact node touches the force-controlled rigid \
                             body '{name}'; this is not supported yet",
                            pair_map.where_is[g]
                        ),
                    ))
                }
                None => {}
            }
        }
        if !held {
            return Err(Error::scene(
                format!("rigid[{r}].free"),
                if d == 2 {
                    format!(
                        "nothing holds the free rotation of rigid body '{name}': no contact \
                         pair in reach has a normal with a moment arm about its reference point \
                         (the body's interfaces have no pair in reach, or their normals pass \
                         through it)"
                    )
                } else {
                    format!(
                        "nothing holds the free '{axis}' translation of rigid body '{name}': no \
                         contact pair in reach has a normal with an '{axis}' component (the \
                         body's interfaces have no pair in reach, or they are normal to '{axis}')"
                    )
                },
            ));
        }
    }
    model.with_free_translations(rows).map_err(|e| {
        let names: Vec<&str> = problem
            .rigids
            .iter()
            .filter(|r| !r.free.is_empty())
            .map(|r| r.name.as_str())
            .collect();
        Error::scene(
            format!("rigid[{}].free", dofs[0].0),
            format!(
                "the contact pairs do not hold the free motions of {} ({e})",
                names.join(", ")
            ),
        )
    })
}

/// Every force-controlled rigid body's state after step `k` (0-based),
/// with its balance (the contact force and moment on it from the pairs'
/// tractions and positions against the applied ones, relative to the
/// larger of the two sums of magnitudes) recorded in
/// `checks.force_balance`. `shift` and `rotation` are the rigid bodies'
/// motions so far.
pub(crate) fn rigid_body_steps(
    problem: &Problem,
    k: usize,
    (interfaces, results): (&[Vec<ContactPair>], &[PairResult]),
    (shift, rotation): (&[[f64; 2]], &[f64]),
    checks: &mut StepChecks,
) -> Vec<RigidBodyStep> {
    let loads = applied_loads(problem, k);
    let dofs = free_dofs(problem);
    let mut out = Vec::new();
    for (r, spec) in problem.rigids.iter().enumerate() {
        if spec.free.is_empty() {
            continue;
        }
        let applied = loads[r];
        let reference = spec.reference;
        let on = contact_load_on(problem, (&spec.name, reference), interfaces, results);
        let scale = [
            on.force_scale.max(applied[0].abs() + applied[1].abs()),
            on.force_scale.max(applied[0].abs() + applied[1].abs()),
            on.moment_scale.max(applied[2].abs()),
        ];
        let contact = [on.force[0], on.force[1], on.moment];
        for &(rr, d) in &dofs {
            if rr == r && scale[d] > 0.0 {
                let rel = (contact[d] + applied[d]).abs() / scale[d];
                checks.force_balance.record(rel, || {
                    format!("rigid body '{}' ({})", spec.name, MOTION_NAMES[d])
                });
            }
        }
        out.push(RigidBodyStep {
            name: spec.name.clone(),
            free: spec.free.clone(),
            displacement: shift[r],
            rotation: rotation[r],
            reference,
            applied_force: [applied[0], applied[1]],
            applied_moment: applied[2],
            contact_force: on.force,
            contact_moment: on.moment,
        });
    }
    out
}

/// The pairs' total load on a rigid body, with the sums of magnitudes its
/// balance is judged against.
struct ContactLoad {
    force: [f64; 2],
    moment: f64,
    force_scale: f64,
    moment_scale: f64,
}

/// The force of the pairs' total tractions on rigid body `name` and their
/// moment about `c`, each pair's force acting at its point `x`.
fn contact_load_on(
    problem: &Problem,
    (name, c): (&str, [f64; 2]),
    interfaces: &[Vec<ContactPair>],
    results: &[PairResult],
) -> ContactLoad {
    let mut load = ContactLoad {
        force: [0.0; 2],
        moment: 0.0,
        force_scale: 0.0,
        moment_scale: 0.0,
    };
    let mut g = 0;
    for (it, pairs) in problem.interfaces.iter().zip(interfaces) {
        // The gap grows with the motion of body 2 along n (`rigid_gaps`).
        let sign = if it.body2 == name {
            1.0
        } else if it.body1 == name {
            -1.0
        } else {
            0.0
        };
        for p in pairs {
            let r = &results[g];
            g += 1;
            if sign == 0.0 {
                continue;
            }
            let (n, t) = (p.normal, [-p.normal[1], p.normal[0]]);
            let (fn_, ft) = (p.rows.length * r.pressure, p.rows.length * r.shear);
            let f = [
                sign * (fn_ * n[0] + ft * t[0]),
                sign * (fn_ * n[1] + ft * t[1]),
            ];
            let arm = [p.x[0] - c[0], p.x[1] - c[1]];
            load.force[0] += f[0];
            load.force[1] += f[1];
            load.moment += arm[0] * f[1] - arm[1] * f[0];
            load.force_scale += fn_.abs() + ft.abs();
            load.moment_scale += (fn_.abs() + ft.abs()) * arm[0].hypot(arm[1]);
        }
    }
    load
}

/// `rigid_total` less the part of the rigid bodies' rotations so far
/// (`rotation` about the contact centres, whose translation is `about`,
/// scene order: [`SceneOutlines::turn_about_contact`]): the shifts
/// detection sees, which moves the masters by
/// [`SceneOutlines::detection_shift`] (the small rotation about the contact
/// centre enters the gaps of the pairs in use linearly).
pub(crate) fn translation_part(
    problem: &Problem,
    interfaces: &[Vec<ContactPair>],
    rigid_total: &[[f64; 2]],
    (rotation, about): (&[f64], &[[f64; 2]]),
) -> Vec<[f64; 2]> {
    let turns = turns(problem, rotation, about);
    if turns.is_empty() {
        return rigid_total.to_vec();
    }
    let turned = rigid_gaps(problem, interfaces, &turns);
    rigid_total
        .iter()
        .zip(&turned)
        .map(|(a, b)| [a[0] - b[0], a[1] - b[1]])
        .collect()
}

/// The moves that turn each rigid body by `rotation` and translate it by
/// `shift` (scene order; an empty `shift`: none); bodies with neither are
/// left out.
pub(crate) fn turns(problem: &Problem, rotation: &[f64], shift: &[[f64; 2]]) -> Vec<RigidMove> {
    problem
        .rigids
        .iter()
        .enumerate()
        .map(|(r, spec)| RigidMove {
            body: spec.name.clone(),
            displacement: shift.get(r).copied().unwrap_or([0.0; 2]),
            rotation: rotation[r],
        })
        .filter(|m| m.rotation != 0.0 || m.displacement != [0.0; 2])
        .collect()
}
