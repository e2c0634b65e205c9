//! The free motions of a scene's force-controlled rigid bodies and the
//! forces and moments its steps apply to them (`[[step.force]]`,
//! `[[rigid.load]]` with their amplitudes).

use crate::scene::{Problem, RigidMove};

/// The free motions of the scene: `(rigid body, motion)` with motion 0, 1,
/// 2 the x and y translations and the rotation, rigid bodies in file order.
pub(crate) fn free_dofs(problem: &Problem) -> Vec<(usize, usize)> {
    let mut dofs = Vec::new();
    for (r, spec) in problem.rigids.iter().enumerate() {
        for d in 0..3 {
            if spec.is_free(d) {
                dofs.push((r, d));
            }
        }
    }
    dofs
}

/// The rigid motions `rho` (one per free motion) as moves.
pub(crate) fn moves_of(problem: &Problem, rho: &[f64]) -> Vec<RigidMove> {
    free_dofs(problem)
        .iter()
        .zip(rho)
        .map(|(&(r, d), &v)| {
            let mut displacement = [0.0; 2];
            let mut rotation = 0.0;
            if d == 2 {
                rotation = v;
            } else {
                displacement[d] = v;
            }
            RigidMove {
                body: problem.rigids[r].name.clone(),
                displacement,
                rotation,
            }
        })
        .collect()
}

/// The total applied force or moment on each free motion at the end of
/// step `k` (0-based): the last `[[step.force]]` up to it (zero before
/// any) plus each `[[rigid.load]]` times its amplitude's factor of step
/// `k` (default the step's `factor`).
pub(crate) fn total_forces(problem: &Problem, k: usize) -> Vec<f64> {
    let k = k.min(problem.step_count() - 1);
    let step_factor = problem.steps.get(k).map_or(1.0, |s| s.factor);
    free_dofs(problem)
        .iter()
        .map(|&(r, d)| {
            let spec = &problem.rigids[r];
            let component = |force: [f64; 2], moment: f64| [force[0], force[1], moment][d];
            let stepped = problem.steps[..(k + 1).min(problem.steps.len())]
                .iter()
                .rev()
                .find_map(|s| s.forces.iter().find(|f| f.body == spec.name))
                .map_or(0.0, |f| component(f.force, f.moment));
            let curved: f64 = spec
                .loads
                .iter()
                .map(|l| {
                    let factor = l.curve.as_ref().map_or(step_factor, |c| c[k]);
                    factor * component(l.force, l.moment)
                })
                .sum();
            stepped + curved
        })
        .collect()
}

/// The increments of the applied forces in step `k` (0-based).
pub(crate) fn force_increments(problem: &Problem, k: usize) -> Vec<f64> {
    let now = total_forces(problem, k);
    if k == 0 {
        return now;
    }
    let before = total_forces(problem, k - 1);
    now.iter().zip(&before).map(|(a, b)| a - b).collect()
}

/// Per rigid body, the total applied `[fx, fy, moment]` at the end of step
/// `k` (0-based) on its free motions ([`total_forces`]); zero on the
/// prescribed ones and for bodies with nothing free.
pub(crate) fn applied_loads(problem: &Problem, k: usize) -> Vec<[f64; 3]> {
    let mut out = vec![[0.0; 3]; problem.rigids.len()];
    for (&(r, d), v) in free_dofs(problem).iter().zip(total_forces(problem, k)) {
        out[r][d] = v;
    }
    out
}
