//! What the contacts of a force-controlled rigid body can hold: a load
//! beyond it refused before any solve where that is decided by the loads
//! alone (one contact normal, no adhesion), and the hint added to a failed
//! step's error otherwise (`docs/contact.md`, "Force-controlled rigid
//! bodies").

use crate::contact::pairs::ContactPair;
use crate::error::Error;
use crate::scene::Problem;
use crate::simulation::rigid_loads::applied_loads;

/// Refuses, before any solve, a load on a force-controlled rigid body that
/// its contacts cannot hold, where the loads alone decide it: all of its
/// pairs share one normal and its interfaces have no adhesion, and the
/// normal force `N = -F . m` (`m` the direction the pairs push it) is
/// known, its translation along `m` being free (with friction: both
/// translations free). Then `N > 0` (they press), the tangential part
/// `|T| < mu N` with both translations free (`mu` the largest of its
/// interfaces'; at `|T| = mu N` every pair slips and the slide is
/// undetermined), and without friction a free rotation's moment within
/// what pressures at the pairs' points can make, `-M` in `N [min, max]` of
/// the pairs' arms `(x_p - c) x m`. Other bodies are left to the LCP.
pub(crate) fn check_holdable_forces(
    problem: &Problem,
    interfaces: &[Vec<ContactPair>],
) -> Result<(), Error> {
    for (r, spec) in problem.rigids.iter().enumerate() {
        let free = |a: &str| spec.free.iter().any(|n| n == a);
        let Some(contact) = common_contact_normal(problem, r, interfaces) else {
            continue;
        };
        let (m, mu) = (contact.m, contact.mu);
        let both = free("x") && free("y");
        let normal_free = (m[1] == 0.0 && free("x")) || (m[0] == 0.0 && free("y"));
        if !(both || (mu == 0.0 && normal_free)) {
            continue;
        }
        let t = [-m[1], m[0]];
        for k in 0..problem.step_count() {
            let f = applied_loads(problem, k)[r];
            let normal = -(f[0] * m[0] + f[1] * m[1]);
            let tangential = -(f[0] * t[0] + f[1] * t[1]);
            // Round-off of a tangential part that is zero is no push.
            let pushed = tangential.abs() > 1e-12 * f[0].hypot(f[1]);
            let along = if t[1] == 0.0 {
                "x".to_string()
            } else if t[0] == 0.0 {
                "y".to_string()
            } else {
                format!("({:.4}, {:.4})", t[0], t[1])
            };
            let (component, why) = if f == [0.0; 3] {
                continue;
            } else if normal <= 0.0 {
                let why = format!(
                    "it pulls the body off them (the normal force they would carry, {normal:.6e}, \
                     must press: > 0); nothing holds the body"
                );
                ("force", why)
            } else if both && pushed && tangential.abs() >= mu * normal {
                let why = format!(
                    "it needs a tangential force {:.6e} along {along} where the friction holds \
                     less than mu N = {mu} x {normal:.6e} (N the normal force the contacts \
                     carry); nothing holds the body from sliding",
                    tangential.abs()
                );
                ("force", why)
            } else if free("rotation")
                && mu == 0.0
                && !(contact.arms.0 * normal..=contact.arms.1 * normal).contains(&-f[2])
            {
                let why = format!(
                    "its moment {:.6e} needs the contact's resultant {:.6e} from the reference \
                     point, beyond the pairs' arms [{:.6e}, {:.6e}]: it tips the body over",
                    f[2],
                    -f[2] / normal,
                    contact.arms.0,
                    contact.arms.1
                );
                ("moment", why)
            } else {
                continue;
            };
            return Err(Error::scene(
                applied_field(problem, r, k, component),
                format!(
                    "step {}: the force ({:.6e}, {:.6e}) and moment {:.6e} on rigid body '{}' \
                     cannot be held by its contacts: {why}",
                    k + 1,
                    f[0],
                    f[1],
                    f[2],
                    spec.name,
                ),
            ));
        }
    }
    Ok(())
}

/// The contact of a rigid body whose pairs share one normal.
struct CommonContact {
    /// The direction the pairs push the body.
    m: [f64; 2],
    /// The largest friction coefficient of its interfaces.
    mu: f64,
    /// The smallest and largest arm `(x_p - c) x m` of its pairs about its
    /// reference point `c`.
    arms: (f64, f64),
}

/// Rigid body `r`'s contact, when all of its pairs share one normal and
/// its interfaces have no adhesion.
fn common_contact_normal(
    problem: &Problem,
    r: usize,
    interfaces: &[Vec<ContactPair>],
) -> Option<CommonContact> {
    let name = &problem.rigids[r].name;
    let c = problem.rigids[r].reference;
    let mut out: Option<CommonContact> = None;
    let mut mu: f64 = 0.0;
    for (it, pairs) in problem.interfaces.iter().zip(interfaces) {
        let sign = match (&it.body1 == name, &it.body2 == name) {
            (_, true) => 1.0,
            (true, false) => -1.0,
            _ => continue,
        };
        if it.law.a_n != 0.0 || it.law.a_s != 0.0 {
            return None;
        }
        mu = mu.max(it.law.mu);
        for p in pairs {
            let n = [sign * p.normal[0], sign * p.normal[1]];
            let arm = (p.x[0] - c[0]) * n[1] - (p.x[1] - c[1]) * n[0];
            match &mut out {
                None => {
                    out = Some(CommonContact {
                        m: n,
                        mu: 0.0,
                        arms: (arm, arm),
                    })
                }
                Some(o) if (o.m[0] - n[0]).hypot(o.m[1] - n[1]) > 1e-12 => return None,
                Some(o) => o.arms = (o.arms.0.min(arm), o.arms.1.max(arm)),
            }
        }
    }
    out.map(|o| CommonContact { mu, ..o })
}

/// The field that sets rigid body `r`'s applied `component` (`force` or
/// `moment`) at step `k`: the last `[[step.force]]` up to it, else its
/// `[[rigid.load]]`.
fn applied_field(problem: &Problem, r: usize, k: usize, component: &str) -> String {
    let name = &problem.rigids[r].name;
    for s in (0..=k.min(problem.steps.len().saturating_sub(1))).rev() {
        if let Some(j) = problem
            .steps
            .get(s)
            .and_then(|st| st.forces.iter().position(|f| &f.body == name))
        {
            return format!("step[{s}].force[{j}].{component}");
        }
    }
    format!("rigid[{r}].load")
}

/// A step whose LCP failed with force-controlled rigid bodies in the scene:
/// the error with, per such body, its applied force and moment at step `k`
/// (0-based), which its contacts may be unable to balance. Other errors
/// and scenes without such bodies pass through.
pub(crate) fn with_free_rigid_hint(e: Error, problem: &Problem, k: usize) -> Error {
    let Error::Step {
        step,
        source: source @ crate::error::ContactError::LcpFailed { .. },
    } = e
    else {
        return e;
    };
    let loads = applied_loads(problem, k);
    let mut hints = Vec::new();
    for (r, spec) in problem.rigids.iter().enumerate() {
        if spec.free.is_empty() {
            continue;
        }
        let applied = loads[r];
        let c = spec.reference;
        hints.push(format!(
            "rigid body '{}' is force-controlled (free {}) with the force ({:.4e}, {:.4e}) \
             and the moment {:.4e} about its reference point ({}, {}): if its contacts \
             cannot balance them (it is pulled off them, tipped beyond their extent or \
             pushed beyond their friction), nothing holds it",
            spec.name,
            spec.free.join(", "),
            applied[0],
            applied[1],
            applied[2],
            c[0],
            c[1]
        ));
    }
    if hints.is_empty() {
        return Error::Step { step, source };
    }
    Error::numerical(format!("step {step}: {source}; {}", hints.join("; ")))
}
