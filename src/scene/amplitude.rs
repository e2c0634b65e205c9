//! Amplitudes: a load or a boundary condition may follow its own curve of
//! total factors over the steps instead of the steps' `factor` (ABAQUS' and
//! CalculiX' `*AMPLITUDE`, tabulated at the steps' ends), so that a normal
//! load can be held while a tangential one grows (Cattaneo-Mindlin).
//! Rigid bodies' moves are given per step already; a force-controlled
//! rigid body's `[[rigid.load]]` follows one too.

use super::numbers::finite;
use super::schema::{AmplitudeRef, Scene};
use crate::error::Error;

/// The number of steps a curve must cover: the `[[step]]` tables, or the
/// one implicit step of a scene without them.
pub fn step_count(scene: &Scene) -> usize {
    scene.steps.len().max(1)
}

/// Checks the `[[amplitude]]` tables and every load's and condition's
/// `amplitude`: unique names, finite factors, one per step, references
/// to tables that exist.
pub fn validate_amplitudes(scene: &Scene) -> Result<(), Error> {
    let steps = step_count(scene);
    for (i, a) in scene.amplitudes.iter().enumerate() {
        let f = format!("amplitude[{i}]");
        if a.name.trim().is_empty() || scene.amplitudes[..i].iter().any(|o| o.name == a.name) {
            return Err(Error::scene(
                format!("{f}.name"),
                format!("must be non-empty and unique, got '{}'", a.name),
            ));
        }
        factors(&format!("{f}.factors"), &a.factors, steps)?;
    }
    for (i, b) in scene.bodies.iter().enumerate() {
        let refs = b
            .bcs
            .iter()
            .enumerate()
            .map(|(k, bc)| (format!("body[{i}].bc[{k}].amplitude"), &bc.amplitude))
            .chain(
                b.loads
                    .iter()
                    .enumerate()
                    .map(|(k, l)| (format!("body[{i}].load[{k}].amplitude"), &l.amplitude)),
            )
            .chain(std::iter::once((
                format!("body[{i}].body_force_amplitude"),
                &b.body_force_amplitude,
            )));
        check_refs(scene, refs, steps)?;
        if b.body_force_amplitude.is_some() && b.body_force.is_none() {
            return Err(Error::scene(
                format!("body[{i}].body_force_amplitude"),
                "is given without a body_force",
            ));
        }
    }
    for (i, r) in scene.rigids.iter().enumerate() {
        let refs = r
            .loads
            .iter()
            .enumerate()
            .map(|(k, l)| (format!("rigid[{i}].load[{k}].amplitude"), &l.amplitude));
        check_refs(scene, refs, steps)?;
    }
    Ok(())
}

/// Each `(field, amplitude)`: inline factors one per step, or the name of
/// an `[[amplitude]]` that exists.
fn check_refs<'a>(
    scene: &Scene,
    refs: impl Iterator<Item = (String, &'a Option<AmplitudeRef>)>,
    steps: usize,
) -> Result<(), Error> {
    for (f, r) in refs {
        match r {
            None => {}
            Some(AmplitudeRef::Factors(v)) => factors(&f, v, steps)?,
            Some(AmplitudeRef::Named(name))
                if !scene.amplitudes.iter().any(|a| &a.name == name) =>
            {
                let known: Vec<&str> = scene.amplitudes.iter().map(|a| a.name.as_str()).collect();
                return Err(Error::scene(
                    f,
                    format!("no [[amplitude]] named '{name}' (defined: {known:?})"),
                ));
            }
            Some(AmplitudeRef::Named(_)) => {}
        }
    }
    Ok(())
}

fn factors(f: &str, v: &[f64], steps: usize) -> Result<(), Error> {
    if v.len() != steps {
        return Err(Error::scene(
            f,
            format!(
                "needs one factor per step: {steps} step(s), got {} factor(s)",
                v.len()
            ),
        ));
    }
    for (k, x) in v.iter().enumerate() {
        finite(&format!("{f}[{k}]"), *x)?;
    }
    Ok(())
}

/// The total factor of each step of a validated `amplitude`.
pub fn curve(scene: &Scene, r: &AmplitudeRef) -> Vec<f64> {
    match r {
        AmplitudeRef::Factors(v) => v.clone(),
        AmplitudeRef::Named(name) => scene
            .amplitudes
            .iter()
            .find(|a| &a.name == name)
            .map(|a| a.factors.clone())
            .expect("validated: the amplitude exists"),
    }
}
