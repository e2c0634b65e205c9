//! The checks of force-controlled rigid bodies: `[[rigid]] free`,
//! `reference` and `[[rigid.load]]`, and the steps' `[[step.force]]`
//! tables.

use super::numbers::finite;
use super::schema::contact::RigidSpec;
use super::schema::Scene;
use crate::error::Error;

/// The names of a rigid body's three motions, in the order of their
/// index: the x and y translations and the rotation about the reference.
pub const MOTION_NAMES: [&str; 3] = ["x", "y", "rotation"];

/// The motion index of a `free` entry.
pub fn free_direction(name: &str) -> Option<usize> {
    MOTION_NAMES.iter().position(|n| *n == name)
}

/// Which of the body's three motions are free.
fn free_set(r: &RigidSpec) -> [bool; 3] {
    let mut seen = [false; 3];
    for d in r.free.iter().filter_map(|n| free_direction(n)) {
        seen[d] = true;
    }
    seen
}

/// `rigid[i].free`: `"x"`, `"y"` and/or `"rotation"`, each once, none of
/// them also moved by `[[step.move]]`; `rigid[i].reference` finite;
/// `rigid[i].load` and `step[k].force`: finite forces and moments on
/// force-controlled rigid bodies, zero in the prescribed motions.
pub fn validate_free_rigids(scene: &Scene) -> Result<(), Error> {
    for (i, r) in scene.rigids.iter().enumerate() {
        validate_free_list(i, r)?;
        if let Some(c) = r.reference {
            for v in c {
                finite(&format!("rigid[{i}].reference"), v)?;
            }
        }
        let seen = free_set(r);
        for (j, l) in r.loads.iter().enumerate() {
            let f = format!("rigid[{i}].load[{j}]");
            if r.free.is_empty() {
                return Err(Error::scene(f, no_free_motion(&r.name)));
            }
            loaded_only_where_free(&f, r, seen, (l.force, l.moment))?;
        }
        if r.free.is_empty() {
            continue;
        }
        for (k, s) in scene.steps.iter().enumerate() {
            for (j, m) in s.moves.iter().enumerate() {
                let moved = [m.displacement[0], m.displacement[1], m.rotation];
                if m.body != r.name {
                    continue;
                }
                if let Some(d) = (0..3).find(|&d| seen[d] && moved[d] != 0.0) {
                    let field = if d == 2 { "rotation" } else { "displacement" };
                    return Err(Error::scene(
                        format!("step[{k}].move[{j}].{field}"),
                        format!(
                            "rigid body '{}' has its '{}' motion free there \
                             (rigid[{i}].free): it is driven by [[step.force]], not moved",
                            r.name, MOTION_NAMES[d]
                        ),
                    ));
                }
            }
        }
    }
    for (k, s) in scene.steps.iter().enumerate() {
        for (j, rf) in s.forces.iter().enumerate() {
            let f = format!("step[{k}].force[{j}]");
            let Some(r) = scene.rigids.iter().find(|r| r.name == rf.body) else {
                return Err(Error::scene(
                    format!("{f}.body"),
                    format!("no rigid body '{}'", rf.body),
                ));
            };
            if r.free.is_empty() {
                return Err(Error::scene(format!("{f}.body"), no_free_motion(&rf.body)));
            }
            loaded_only_where_free(&f, r, free_set(r), (rf.force, rf.moment))?;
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

/// `rigid[i].free`: known names, each once.
fn validate_free_list(i: usize, r: &RigidSpec) -> Result<(), Error> {
    let f = format!("rigid[{i}].free");
    let mut seen = [false; 3];
    for d in &r.free {
        let Some(k) = free_direction(d) else {
            return Err(Error::scene(
                &f,
                format!("unknown direction '{d}' (expected \"x\", \"y\" or \"rotation\")"),
            ));
        };
        if std::mem::replace(&mut seen[k], true) {
            return Err(Error::scene(&f, format!("'{d}' is given twice")));
        }
    }
    Ok(())
}

fn no_free_motion(body: &str) -> String {
    format!(
        "rigid body '{body}' has no free motion (give it `free = [\"x\", \"y\", \"rotation\"]` \
         or a part of it)"
    )
}

/// `f.force` and `f.moment` finite, and zero where the motion is not free.
fn loaded_only_where_free(
    f: &str,
    r: &RigidSpec,
    seen: [bool; 3],
    (force, moment): ([f64; 2], f64),
) -> Result<(), Error> {
    for v in force {
        finite(&format!("{f}.force"), v)?;
    }
    finite(&format!("{f}.moment"), moment)?;
    let load = [force[0], force[1], moment];
    if let Some(d) = (0..3).find(|&d| load[d] != 0.0 && !seen[d]) {
        let (field, what) = if d == 2 {
            ("moment", "must be 0".to_string())
        } else {
            (
                "force",
                format!("its {} component must be 0", MOTION_NAMES[d]),
            )
        };
        return Err(Error::scene(
            format!("{f}.{field}"),
            format!(
                "{what}: rigid body '{}' does not have '{}' free",
                r.name, MOTION_NAMES[d]
            ),
        ));
    }
    Ok(())
}
