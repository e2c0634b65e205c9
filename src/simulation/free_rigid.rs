//! Force-controlled rigid bodies in the step loop: their free
//! translations as columns of `W` (the pairs' gap derivatives), the forces
//! of the steps, the motion solved with the contact, and the report and
//! balance of each such body (`docs/contact.md`, "Force-controlled rigid
//! bodies").

use crate::contact::pairs::ContactPair;
use crate::contact::{ContactModel, PairResult};
use crate::error::Error;
use crate::scene::contact::RigidMove;
use crate::scene::{free_direction, Scene};
use crate::simulation::overlap::SceneOutlines;
use crate::simulation::setup::PairMap;
use crate::simulation::summary::RigidBodyStep;
use crate::simulation::verify::StepChecks;

/// The free translations of the scene: `(rigid body, direction)`, rigid
/// bodies in file order, x before y.
pub(crate) fn free_dofs(scene: &Scene) -> Vec<(usize, usize)> {
    let mut dofs = Vec::new();
    for (r, spec) in scene.rigids.iter().enumerate() {
        for d in 0..2 {
            if spec.free.iter().any(|n| free_direction(n) == Some(d)) {
                dofs.push((r, d));
            }
        }
    }
    dofs
}

/// The rigid motions `rho` (one per free translation) as moves.
pub(crate) fn moves_of(scene: &Scene, rho: &[f64]) -> Vec<RigidMove> {
    free_dofs(scene)
        .iter()
        .zip(rho)
        .map(|(&(r, d), &v)| {
            let mut displacement = [0.0; 2];
            displacement[d] = v;
            RigidMove {
                body: scene.rigids[r].name.clone(),
                displacement,
            }
        })
        .collect()
}

/// The total applied force on each free translation at the end of step
/// `k` (0-based): the last `[[step.force]]` up to it, zero before any.
pub(crate) fn total_forces(scene: &Scene, k: usize) -> Vec<f64> {
    free_dofs(scene)
        .iter()
        .map(|&(r, d)| {
            let name = &scene.rigids[r].name;
            scene.steps[..=k.min(scene.steps.len().saturating_sub(1))]
                .iter()
                .rev()
                .find_map(|s| s.forces.iter().find(|f| &f.body == name))
                .map_or(0.0, |f| f.force[d])
        })
        .collect()
}

/// The increments of the applied forces in step `k` (0-based).
pub(crate) fn force_increments(scene: &Scene, k: usize) -> Vec<f64> {
    if scene.steps.is_empty() {
        return vec![0.0; free_dofs(scene).len()];
    }
    let now = total_forces(scene, k);
    if k == 0 {
        return now;
    }
    let before = total_forces(scene, k - 1);
    now.iter().zip(&before).map(|(a, b)| a - b).collect()
}

/// Moves the force-controlled rigid bodies by `rho`, the motion solved
/// with the contact, as a prescribed motion moves them: their outlines and
/// the pairs' totals `rigid_total`. Whether there is any.
pub(crate) fn apply_motion(
    scene: &Scene,
    (interfaces, rho): (&[Vec<ContactPair>], &[f64]),
    outlines: &mut SceneOutlines,
    rigid_total: &mut [[f64; 2]],
) -> bool {
    let moves = moves_of(scene, rho);
    if moves.is_empty() {
        return false;
    }
    outlines.move_rigid(&moves);
    for (total, g) in rigid_total
        .iter_mut()
        .zip(rigid_gaps(scene, interfaces, &moves))
    {
        total[0] += g[0];
        total[1] += g[1];
    }
    true
}

/// The error of a step whose pairs change as force-controlled rigid
/// bodies move (not supported yet).
pub(crate) fn repairing_error(step: usize) -> Error {
    Error::numerical(format!(
        "step {step}: the contact pairs change as the force-controlled rigid bodies move; \
         detection with them is not supported yet (smaller steps keep the pairs)"
    ))
}

/// Rigid motions of a step as local gap increments per pair.
pub(crate) fn rigid_gaps(
    scene: &Scene,
    interfaces: &[Vec<ContactPair>],
    moves: &[RigidMove],
) -> Vec<[f64; 2]> {
    let mut rigid_gap = Vec::new();
    let d = |name: &str| {
        moves
            .iter()
            .filter(|m| m.body == name)
            .fold([0.0; 2], |a, m| {
                [a[0] + m.displacement[0], a[1] + m.displacement[1]]
            })
    };
    for (it, pairs) in scene.interfaces.iter().zip(interfaces) {
        let (d1, d2) = (d(&it.body1), d(&it.body2));
        let rel = [d2[0] - d1[0], d2[1] - d1[1]];
        for p in pairs {
            let n = p.normal;
            rigid_gap.push([
                n[0] * rel[0] + n[1] * rel[1],
                -n[1] * rel[0] + n[0] * rel[1],
            ]);
        }
    }
    rigid_gap
}

/// Frees the scene's free rigid translations in `model`: each pair's gap
/// derivatives in them, then the exact elimination
/// ([`ContactModel::with_free_translations`]). An error names the rigid
/// body whose translation no pair holds.
pub(crate) fn free_translations(
    scene: &Scene,
    interfaces: &[Vec<ContactPair>],
    pair_map: &PairMap,
    model: ContactModel,
) -> Result<ContactModel, Error> {
    let dofs = free_dofs(scene);
    if dofs.is_empty() {
        return Ok(model);
    }
    let np = pair_map.model_of.len();
    let mut rows = vec![[vec![0.0; dofs.len()], vec![0.0; dofs.len()]]; model.pairs().len()];
    for (j, &(r, d)) in dofs.iter().enumerate() {
        let mut unit = vec![0.0; dofs.len()];
        unit[j] = 1.0;
        let w = rigid_gaps(scene, interfaces, &moves_of(scene, &unit));
        let (name, axis) = (&scene.rigids[r].name, ["x", "y"][d]);
        let mut held = false;
        for g in 0..np {
            match pair_map.model_of[g] {
                Some(p) => {
                    rows[p][0][j] = w[g][0];
                    rows[p][1][j] = w[g][1];
                    held |= w[g][0] != 0.0;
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
                format!(
                    "nothing holds the free '{axis}' translation of rigid body '{name}': no \
                     contact pair in reach has a normal with an '{axis}' component (the \
                     body's interfaces have no pair in reach, or they are normal to '{axis}')"
                ),
            ));
        }
    }
    model.with_free_translations(rows).map_err(|e| {
        let names: Vec<&str> = scene
            .rigids
            .iter()
            .filter(|r| !r.free.is_empty())
            .map(|r| r.name.as_str())
            .collect();
        Error::scene(
            format!("rigid[{}].free", dofs[0].0),
            format!(
                "the contact pairs do not hold the free translations of {} ({e})",
                names.join(", ")
            ),
        )
    })
}

/// Every force-controlled rigid body's state after step `k` (0-based),
/// with its force balance (the contact force on it from the pairs'
/// tractions against the applied force, relative to the larger of the two
/// sums of magnitudes) recorded in `checks.force_balance`.
pub(crate) fn rigid_body_steps(
    scene: &Scene,
    k: usize,
    (interfaces, results): (&[Vec<ContactPair>], &[PairResult]),
    shift: &[[f64; 2]],
    checks: &mut StepChecks,
) -> Vec<RigidBodyStep> {
    let totals = total_forces(scene, k);
    let dofs = free_dofs(scene);
    let mut out = Vec::new();
    for (r, spec) in scene.rigids.iter().enumerate() {
        if spec.free.is_empty() {
            continue;
        }
        let mut applied = [0.0; 2];
        for (j, &(rr, d)) in dofs.iter().enumerate() {
            if rr == r {
                applied[d] = totals[j];
            }
        }
        let (contact, scale) = contact_force_on(scene, &spec.name, interfaces, results);
        let scale = scale.max(applied[0].abs() + applied[1].abs());
        for (j, &(rr, d)) in dofs.iter().enumerate() {
            if rr == r && scale > 0.0 {
                let rel = (contact[d] + totals[j]).abs() / scale;
                checks
                    .force_balance
                    .record(rel, || format!("rigid body '{}'", spec.name));
            }
        }
        out.push(RigidBodyStep {
            name: spec.name.clone(),
            free: spec.free.clone(),
            displacement: shift[r],
            applied_force: applied,
            contact_force: contact,
        });
    }
    out
}

/// The force of the pairs' total tractions on rigid body `name` and the
/// sum of their magnitudes.
fn contact_force_on(
    scene: &Scene,
    name: &str,
    interfaces: &[Vec<ContactPair>],
    results: &[PairResult],
) -> ([f64; 2], f64) {
    let (mut force, mut scale) = ([0.0; 2], 0.0);
    let mut g = 0;
    for (it, pairs) in scene.interfaces.iter().zip(interfaces) {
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
            for d in 0..2 {
                force[d] += sign * (fn_ * n[d] + ft * t[d]);
            }
            scale += fn_.abs() + ft.abs();
        }
    }
    (force, scale)
}
