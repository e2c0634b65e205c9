//! Hertz's formula for an interface that declares a `hertz` table: the
//! summary's `hertz_formula` per step, which the plots draw.

use crate::contact::profile::hertz_line_contact;
use crate::mechanics::PlaneMode;
use crate::scene::{BuiltBody, Problem};

/// Hertz's formula `(a, p0)` for interface `i` of `scene` at load factor
/// `factor`, when it declares a `hertz` table (`{ radius, load, centre }`),
/// `E*` by [`hertz_e_star`], the load scaled by the factor. None without a
/// table, between two rigid bodies or at no load (unloading to zero).
pub(crate) fn hertz_formula(
    problem: &Problem,
    bodies: &[BuiltBody],
    i: usize,
    factor: f64,
) -> Option<(f64, f64)> {
    let h = problem.interfaces.get(i)?.hertz.as_ref()?;
    let e_star = hertz_e_star(problem, bodies, i)?;
    let load = h.load * factor;
    (load > 0.0).then(|| hertz_line_contact(load, h.radius, e_star))
}

/// `E*` of interface `i` from the materials of its deformable bodies (a
/// rigid body adds nothing) and the plane mode; none between two rigid
/// bodies.
fn hertz_e_star(problem: &Problem, bodies: &[BuiltBody], i: usize) -> Option<f64> {
    let it = problem.interfaces.get(i)?;
    let mut compliance = 0.0;
    for name in [&it.body1, &it.body2] {
        if let Some(b) = bodies.iter().find(|b| &b.model.name == name) {
            let (e, nu) = (b.model.material.E, b.model.material.nu);
            compliance += match b.model.mode {
                PlaneMode::PlaneStrain => (1.0 - nu * nu) / e,
                PlaneMode::PlaneStress => 1.0 / e,
            };
        }
    }
    (compliance.partial_cmp(&0.0) == Some(std::cmp::Ordering::Greater)).then(|| 1.0 / compliance)
}
