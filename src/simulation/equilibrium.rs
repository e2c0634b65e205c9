//! Whether a step's displacements are in equilibrium: the residual
//! `||K u - F - C tau||` over the free unknowns on scales that rigid travel
//! does not change (each body's deformation, its loads and pair forces, and
//! the round-off of its travel), and whether double precision can resolve
//! a loaded body's forces beside its travel at all.
#![allow(non_snake_case)]

use nalgebra::DVector;

use crate::error::Error;
use crate::scene::BuiltBody;

/// A run fails when a step's relative equilibrium residual
/// `||K u - F - C tau|| / ||(F, C tau, E u)||` over the free unknowns exceeds
/// this: its results would be wrong, so none are written.
pub const EQUILIBRIUM_RTOL: f64 = 1e-8;

/// Displacements are known to this fraction of their largest value (a
/// hundred units of round-off).
pub const DISPLACEMENT_ROUNDOFF: f64 = 1e-14;

/// The equilibrium and balance scales include `E` times this fraction of a
/// body's travel: round-off of the travel at the 1e-8 bars, not the
/// travel itself.
pub const TRAVEL_FLOOR: f64 = 1e-6;

/// The forces of a body are known to about `E` times the round-off of
/// its displacements, `DISPLACEMENT_ROUNDOFF` of its travel: a run whose
/// applied loads that does not resolve to `EQUILIBRIUM_RTOL` fails (a very
/// stiff body that travels far), instead of passing on a balance it cannot
/// have. (Prescribed motions without loads are judged by the balance
/// checks, whose scales admit this round-off.)
pub(crate) fn resolvable(
    built: &[BuiltBody],
    u_bodies: &[Vec<f64>],
    step_loads: &[Vec<f64>],
    step: usize,
) -> Result<(), Error> {
    for ((b, u), f) in built.iter().zip(u_bodies).zip(step_loads) {
        let travel = u.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let loads: f64 = f.iter().map(|f| f.abs()).sum();
        let precision = b.model.material.E * DISPLACEMENT_ROUNDOFF * travel;
        if loads > 0.0 && precision > EQUILIBRIUM_RTOL * loads {
            return Err(Error::numerical(format!(
                "step {step}: body '{}' travels {travel:.3e}, so with E = {:e} its forces are \
                 known only to about {precision:.1e} against loads of {loads:.3e}: double \
                 precision cannot resolve its deformation beside its travel; start it nearer \
                 to where it comes to rest, or make it less stiff",
                b.model.name, b.model.material.E
            )));
        }
    }
    Ok(())
}

/// One vector per deformable body.
pub(crate) type PerBody<'a> = &'a [Vec<f64>];

/// A body's displacements less their mean (its rigid translation).
pub(crate) fn without_translation(u: &[f64]) -> Vec<f64> {
    let n = (u.len() / 2).max(1) as f64;
    let mean = u
        .chunks(2)
        .fold([0.0, 0.0], |m, c| [m[0] + c[0] / n, m[1] + c[1] / n]);
    u.chunks(2)
        .flat_map(|c| [c[0] - mean[0], c[1] - mean[1]])
        .collect()
}

/// The largest squared equilibrium scales `||(F, C tau, E u)||^2` of the
/// steps so far: of all bodies, and per body.
pub(crate) struct EquilibriumScales {
    all: f64,
    per_body: Vec<f64>,
}

impl EquilibriumScales {
    pub(crate) fn new(bodies: usize) -> Self {
        Self {
            all: 0.0,
            per_body: vec![0.0; bodies],
        }
    }
}

/// Relative equilibrium residual `||K u - F - C tau||` over the free
/// unknowns, with the unregularised `K`, for all bodies together and per
/// body, relative to the largest `||(F, C tau, E u)||` of the steps so far
/// (`scales`, updated): unloading to zero leaves only round-off in this
/// step's own scale, and the residual relative to it would be O(1).
pub(crate) fn equilibrium_residuals(
    built: &[BuiltBody],
    (u_bodies, deformed, ku_bodies): (PerBody<'_>, PerBody<'_>, PerBody<'_>),
    step_loads: &[Vec<f64>],
    contact_force: &DVector<f64>,
    scales: &mut EquilibriumScales,
) -> (f64, Vec<f64>) {
    let ratio = |r2: f64, s2: f64| {
        if s2 > 0.0 {
            (r2 / s2).sqrt()
        } else {
            r2.sqrt()
        }
    };
    let (mut r2, mut s2) = (0.0, 0.0);
    let mut per_body = Vec::new();
    let mut o = 0;
    for (i, (b, u)) in built.iter().zip(deformed).enumerate() {
        let ku = &ku_bodies[i];
        let E = b.model.material.E;
        let travel = u_bodies[i].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let floor = (E * TRAVEL_FLOOR * travel).powi(2);
        let (mut rb, mut sb) = (0.0, 0.0);
        for d in 0..u.len() {
            if !b.fixed[d] {
                let f = step_loads[i][d];
                let fc = contact_force[o + d];
                let r = (ku[d] - f - fc).powi(2);
                // E u_d of the deformation: the size of K u (2-D stiffness
                // entries scale with E whatever the mesh), so that a step
                // whose loads all vanish is judged against its deformation,
                // and the round-off of the travel (`floor`), not against
                // the travel itself.
                let s = f * f + fc.powi(2) + (E * u[d]).powi(2) + floor;
                (r2, s2, rb, sb) = (r2 + r, s2 + s, rb + r, sb + s);
            }
        }
        scales.per_body[i] = scales.per_body[i].max(sb);
        per_body.push(ratio(rb, scales.per_body[i]));
        o += u.len();
    }
    scales.all = scales.all.max(s2);
    (ratio(r2, scales.all), per_body)
}
