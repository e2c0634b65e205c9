//! The checks of force-controlled rigid bodies: `[[rigid]] free` and the
//! steps' `[[step.force]]` tables.

use super::numbers::finite;
use super::schema::Scene;
use crate::error::Error;

/// The direction index of a `free` entry.
pub fn free_direction(name: &str) -> Option<usize> {
    match name {
        "x" => Some(0),
        "y" => Some(1),
        _ => None,
    }
}

/// `rigid[i].free`: `"x"` and/or `"y"`, each once; no prescribed motion
/// and no friction where a translation is free; `step[k].force`: finite
/// forces on force-controlled rigid bodies, zero in the prescribed
/// directions.
pub fn validate_free_rigids(scene: &Scene) -> Result<(), Error> {
    for (i, r) in scene.rigids.iter().enumerate() {
        let f = format!("rigid[{i}].free");
        let mut seen = [false; 2];
        for d in &r.free {
            let Some(k) = free_direction(d) else {
                return Err(Error::scene(
                    &f,
                    format!("unknown direction '{d}' (expected \"x\" or \"y\"; the rotation cannot be free yet)"),
                ));
            };
            if std::mem::replace(&mut seen[k], true) {
                return Err(Error::scene(&f, format!("'{d}' is given twice")));
            }
        }
        if r.free.is_empty() {
            continue;
        }
        for (k, s) in scene.steps.iter().enumerate() {
            for (j, m) in s.moves.iter().enumerate() {
                if m.body == r.name && (0..2).any(|d| seen[d] && m.displacement[d] != 0.0) {
                    return Err(Error::scene(
                        format!("step[{k}].move[{j}].displacement"),
                        format!(
                            "rigid body '{}' has a free translation there (rigid[{i}].free): \
                             it is driven by [[step.force]], not moved",
                            r.name
                        ),
                    ));
                }
            }
        }
        for (k, it) in scene.interfaces.iter().enumerate() {
            if (it.body1 == r.name || it.body2 == r.name) && it.mu != 0.0 {
                return Err(Error::scene(
                    format!("interface[{k}].mu"),
                    format!(
                        "friction on an interface of the force-controlled rigid body '{}' \
                         is not supported yet (mu must be 0)",
                        r.name
                    ),
                ));
            }
        }
    }
    for (k, s) in scene.steps.iter().enumerate() {
        for (j, rf) in s.forces.iter().enumerate() {
            let f = format!("step[{k}].force[{j}]");
            for v in rf.force {
                finite(&format!("{f}.force"), v)?;
            }
            let Some(r) = scene.rigids.iter().find(|r| r.name == rf.body) else {
                return Err(Error::scene(
                    format!("{f}.body"),
                    format!("no rigid body '{}'", rf.body),
                ));
            };
            if r.free.is_empty() {
                return Err(Error::scene(
                    format!("{f}.body"),
                    format!(
                        "rigid body '{}' has no free translation (give it `free = [\"x\", \"y\"]` \
                         or a part of it)",
                        rf.body
                    ),
                ));
            }
            for (d, axis) in ["x", "y"].iter().enumerate() {
                if rf.force[d] != 0.0 && !r.free.iter().any(|n| n == axis) {
                    return Err(Error::scene(
                        format!("{f}.force"),
                        format!(
                            "its {axis} component must be 0: rigid body '{}' does not have \
                             '{axis}' free",
                            rf.body
                        ),
                    ));
                }
            }
            if s.forces[..j].iter().any(|o| o.body == rf.body) {
                return Err(Error::scene(
                    format!("{f}.body"),
                    format!("a second force on '{}' in the same step", rf.body),
                ));
            }
        }
    }
    Ok(())
}
