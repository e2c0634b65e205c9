//! Every check on a parsed scene, table by table. Each error names the
//! field's path (`body[0].material.nu`, `interface[1].edge2`,
//! `contact.solver`); the checks run in file order and the first failure is
//! returned.

use super::contact::{ContactSettings, InterfaceSpec, RigidSpec, StepSpec};
use super::kinds;
use super::numbers::{finite, positive, prefix};
use super::schema::*;
use crate::error::Error;

/// Validates every field of `scene`; the error names the field path.
pub fn validate(scene: &Scene) -> Result<(), Error> {
    scene.rpim.validate().map_err(|e| prefix("rpim", e))?;
    if scene.bodies.is_empty() {
        return Err(Error::scene("body", "at least one [[body]] is required"));
    }
    for (i, b) in scene.bodies.iter().enumerate() {
        validate_body(i, b, &scene.bodies[..i])?;
    }
    // Every body's name and edges, the deformable ones first.
    let mut bodies: Vec<(&str, Vec<String>)> = scene
        .bodies
        .iter()
        .map(|b| (b.name.as_str(), kinds::of(&b.geometry).edge_names()))
        .collect();
    for (i, r) in scene.rigids.iter().enumerate() {
        let f = format!("rigid[{i}]");
        check_name(&format!("{f}.name"), &r.name)?;
        if bodies.iter().any(|b| b.0 == r.name) {
            return Err(Error::scene(
                format!("{f}.name"),
                "must be non-empty and unique",
            ));
        }
        bodies.push((&r.name, r.edge_names()));
        validate_rigid(&f, r)?;
    }
    for (i, it) in scene.interfaces.iter().enumerate() {
        validate_interface(i, it, &scene.interfaces[..i], &bodies)?;
    }
    validate_steps(&scene.steps, &scene.rigids)?;
    super::validate_free::validate_free_rigids(scene)?;
    super::amplitude::validate_amplitudes(scene)?;
    validate_contact_settings(&scene.contact)?;
    validate_units(&scene.units)
}

/// `[units]`: each label 1 to 16 printable characters, no quote or
/// control character.
fn validate_units(units: &Units) -> Result<(), Error> {
    for (name, label) in [
        ("length", &units.length),
        ("stress", &units.stress),
        ("force", &units.force),
    ] {
        if let Some(l) = label {
            let ok = (1..=16).contains(&l.chars().count())
                && l.chars().all(|c| !c.is_control() && c != '"' && c != '\\');
            if !ok {
                return Err(Error::scene(
                    format!("units.{name}"),
                    format!("must be 1 to 16 printable characters without quotes, got {l:?}"),
                ));
            }
        }
    }
    Ok(())
}

/// Longest name of a body, rigid body or interface.
pub const MAX_NAME_LEN: usize = 64;

/// Names of bodies, rigid bodies and interfaces become file names
/// (`<body>_step<k>.vtu`, `contact_<interface>_step<k>.csv`)
/// and CSV fields: 1 to [`MAX_NAME_LEN`] characters from `A-Z a-z 0-9 _ -`,
/// and not ending in `_step<digits>` (body `a_step1` would collide with
/// step 1 of body `a`).
fn check_name(field: &str, name: &str) -> Result<(), Error> {
    let allowed = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '-';
    if name.is_empty() || name.len() > MAX_NAME_LEN || !name.chars().all(allowed) {
        return Err(Error::scene(
            field,
            format!(
                "{name:?}: a name has 1 to {MAX_NAME_LEN} characters from A-Z, a-z, 0-9, '_' \
                 and '-' (it becomes a file name and a CSV field)"
            ),
        ));
    }
    let step_suffix = name
        .rsplit_once("_step")
        .is_some_and(|(_, k)| !k.is_empty() && k.bytes().all(|b| b.is_ascii_digit()));
    if step_suffix {
        return Err(Error::scene(
            field,
            format!("{name:?}: a name must not end in _step<digits> (the per-step files of another body would have its file names)"),
        ));
    }
    Ok(())
}

/// `[[body]]` number `i`; `earlier` are the bodies before it.
fn validate_body(i: usize, b: &BodySpec, earlier: &[BodySpec]) -> Result<(), Error> {
    let p = format!("body[{i}]");
    check_name(&format!("{p}.name"), &b.name)?;
    if earlier.iter().any(|o| o.name == b.name) {
        return Err(Error::scene(
            format!("{p}.name"),
            format!("duplicate body name '{}'", b.name),
        ));
    }
    b.material
        .material()
        .validate()
        .map_err(|e| prefix(&format!("{p}.material"), e))?;
    positive(&format!("{p}.material.E"), b.material.E)?;
    if let Some(r) = &b.rpim {
        r.validate().map_err(|e| prefix(&format!("{p}.rpim"), e))?;
    }
    if let Some(ir) = &b.irregularity {
        if !(ir.alpha_ir.is_finite() && (0.0..0.5).contains(&ir.alpha_ir)) {
            return Err(Error::scene(
                format!("{p}.irregularity.alpha_ir"),
                format!("must be in [0, 0.5), got {}", ir.alpha_ir),
            ));
        }
        let graded = kinds::of(&b.geometry).graded();
        if graded && ir.alpha_ir > 0.0 {
            // Eq. 5.1 shifts by alpha_ir times the base spacing, which
            // would throw the fine nodes near the focus across each other.
            return Err(Error::scene(
                format!("{p}.irregularity"),
                "not supported with a graded geometry (`refine`): the shift of Eq. 5.1 is \
                 sized by the base spacing, larger than the graded spacing near the focus",
            ));
        }
    }
    if let Some(bf) = b.body_force {
        finite(&format!("{p}.body_force[0]"), bf[0])?;
        finite(&format!("{p}.body_force[1]"), bf[1])?;
    }
    let geometry = kinds::of(&b.geometry);
    geometry.validate(&format!("{p}.geometry"))?;
    let names = geometry.edge_names();
    for (k, bc) in b.bcs.iter().enumerate() {
        validate_bc(&format!("{p}.bc[{k}]"), bc, &b.name, &names)?;
    }
    for (k, l) in b.loads.iter().enumerate() {
        validate_load(&format!("{p}.load[{k}]"), l, &b.name, &names)?;
    }
    Ok(())
}

/// `[[body.bc]]` at path `f` of body `body` with edges `names`.
fn validate_bc(f: &str, bc: &BcSpec, body: &str, names: &[String]) -> Result<(), Error> {
    match (&bc.edge, &bc.point) {
        (Some(e), None) => {
            if !names.contains(e) {
                return Err(Error::scene(
                    format!("{f}.edge"),
                    format!("no edge '{e}' in body '{body}' (edges: {names:?})"),
                ));
            }
        }
        (None, Some(pt)) => {
            finite(&format!("{f}.point[0]"), pt[0])?;
            finite(&format!("{f}.point[1]"), pt[1])?;
        }
        _ => return Err(Error::scene(f, "give exactly one of `edge` or `point`")),
    }
    if bc.ux.is_none() && bc.uy.is_none() {
        return Err(Error::scene(f, "give `ux`, `uy` or both"));
    }
    for (c, v) in [("ux", bc.ux), ("uy", bc.uy)] {
        match v {
            Some(Prescribed::Constant(x)) => finite(&format!("{f}.{c}"), x)?,
            Some(Prescribed::Linear(a)) => {
                for x in a {
                    finite(&format!("{f}.{c}"), x)?
                }
            }
            None => {}
        }
    }
    Ok(())
}

/// `[[body.load]]` at path `f` of body `body` with edges `names`.
fn validate_load(f: &str, l: &LoadSpec, body: &str, names: &[String]) -> Result<(), Error> {
    if !names.contains(&l.edge) {
        return Err(Error::scene(
            format!("{f}.edge"),
            format!("no edge '{}' in body '{body}' (edges: {names:?})", l.edge),
        ));
    }
    let given =
        l.pressure.is_some() as u8 + l.traction.is_some() as u8 + l.traction_poly.is_some() as u8;
    if given != 1 {
        return Err(Error::scene(
            f,
            "give exactly one of `pressure`, `traction`, `traction_poly`",
        ));
    }
    if let Some(pr) = l.pressure {
        finite(&format!("{f}.pressure"), pr)?;
    }
    if let Some(t) = l.traction {
        finite(&format!("{f}.traction"), t[0])?;
        finite(&format!("{f}.traction"), t[1])?;
    }
    if let Some(t) = &l.traction_poly {
        for x in t.tx.iter().chain(&t.ty) {
            finite(&format!("{f}.traction_poly"), *x)?;
        }
    }
    Ok(())
}

/// One `[[rigid]]` table's geometry at path `f`: a complete rectangle or a
/// complete polygon, never parts of both, every number finite.
fn validate_rigid(f: &str, r: &RigidSpec) -> Result<(), Error> {
    let rect = [
        ("origin", r.origin.is_some()),
        ("width", r.width.is_some()),
        ("height", r.height.is_some()),
    ];
    let poly = [
        ("outer", r.outer.is_some()),
        ("outer_edges", r.outer_edges.is_some()),
    ];
    let given = |v: &[(&str, bool)]| -> Vec<String> {
        v.iter().filter(|x| x.1).map(|x| x.0.to_string()).collect()
    };
    let (gr, gp) = (given(&rect), given(&poly));
    if !gr.is_empty() && !gp.is_empty() {
        return Err(Error::scene(
            f,
            format!(
                "give a rectangle (origin, width, height) or a polygon (outer, outer_edges), \
                 not both: found {} and {}",
                gr.join(", "),
                gp.join(", ")
            ),
        ));
    }
    if gr.is_empty() && gp.is_empty() {
        return Err(Error::scene(
            f,
            "give either origin, width, height (rectangle) or outer, outer_edges (polygon)",
        ));
    }
    let table: &[(&str, bool)] = if gp.is_empty() { &rect } else { &poly };
    if let Some((missing, _)) = table.iter().find(|x| !x.1) {
        return Err(Error::scene(format!("{f}.{missing}"), "missing"));
    }
    if let Some(o) = r.origin {
        if !o.iter().all(|v| v.is_finite()) {
            return Err(Error::scene(
                format!("{f}.origin"),
                format!("must be finite, got {o:?}"),
            ));
        }
    }
    for (k, v) in [("width", r.width), ("height", r.height)] {
        if let Some(v) = v {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::scene(
                    format!("{f}.{k}"),
                    format!("must be finite and > 0, got {v}"),
                ));
            }
        }
    }
    if let (Some(o), Some(e)) = (&r.outer, &r.outer_edges) {
        if o.len() < 3 {
            return Err(Error::scene(
                format!("{f}.outer"),
                format!("needs >= 3 vertices, got {}", o.len()),
            ));
        }
        if o.len() != e.len() {
            return Err(Error::scene(
                format!("{f}.outer_edges"),
                format!(
                    "needs one edge name per vertex ({}), got {}",
                    o.len(),
                    e.len()
                ),
            ));
        }
        if let Some(j) = o.iter().position(|v| !v.iter().all(|x| x.is_finite())) {
            return Err(Error::scene(
                format!("{f}.outer[{j}]"),
                format!("must be finite, got {:?}", o[j]),
            ));
        }
    }
    // The domain itself (orientation, self-intersection), named by field.
    let field = if r.outer.is_some() { "outer" } else { "origin" };
    super::shapes::rigid_domain(r).map_err(|e| {
        let message = match e {
            Error::Geometry(m) => {
                m + " (list a polygon's vertices counter-clockwise, the body on their left)"
            }
            e => e.to_string(),
        };
        Error::scene(format!("{f}.{field}"), message)
    })?;
    Ok(())
}

/// `[[interface]]` number `i`; `earlier` are the interfaces before it and
/// `bodies` every body's `(name, edges)`.
fn validate_interface(
    i: usize,
    it: &InterfaceSpec,
    earlier: &[InterfaceSpec],
    bodies: &[(&str, Vec<String>)],
) -> Result<(), Error> {
    let f = format!("interface[{i}]");
    check_name(&format!("{f}.name"), &it.name)?;
    if earlier.iter().any(|o| o.name == it.name) {
        return Err(Error::scene(
            format!("{f}.name"),
            "duplicate interface name",
        ));
    }
    for (k, b) in [("body1", &it.body1), ("body2", &it.body2)] {
        if !bodies.iter().any(|x| x.0 == b) {
            return Err(Error::scene(format!("{f}.{k}"), format!("no body '{b}'")));
        }
    }
    for (k, b, e) in [
        ("edge1", &it.body1, &it.edge1),
        ("edge2", &it.body2, &it.edge2),
    ] {
        let edges = &bodies.iter().find(|x| x.0 == b).expect("checked above").1;
        if !edges.contains(e) {
            return Err(Error::scene(
                format!("{f}.{k}"),
                format!(
                    "body '{b}' has no edge '{e}' (its edges: {})",
                    edges.join(", ")
                ),
            ));
        }
    }
    if it.body1 == it.body2 {
        return Err(Error::scene(&f, "self-contact is not supported"));
    }
    for (k, v) in [("mu", it.mu), ("a_n", it.a_n), ("a_s", it.a_s)] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(Error::scene(format!("{f}.{k}"), "must be finite and >= 0"));
        }
        finite(&format!("{f}.{k}"), v)?;
    }
    // The law's cone |tau_s| <= a_s + mu tau_n closes at the tension
    // a_s / mu: a bonded pair can never reach a larger a_n, and the LCP of
    // a pair that opens (tau_n = -a_n, Eq. 3.9) has no solution.
    if it.mu > 0.0 && it.a_n > 0.0 && it.mu * it.a_n > it.a_s * (1.0 + 1e-12) {
        return Err(Error::scene(
            format!("{f}.a_n"),
            format!(
                "a_n = {} exceeds a_s / mu = {} / {} = {:e}: the friction limit \
                 |tau_s| <= a_s + mu tau_n closes at the tension a_s / mu, so no state of \
                 the law carries more, and a bonded pair that opens (at the tension a_n) \
                 has none; set a_n <= a_s / mu (the same law), or a_s >= mu a_n = {:e}",
                it.a_n,
                it.a_s,
                it.mu,
                it.a_s / it.mu,
                it.mu * it.a_n
            ),
        ));
    }
    finite(&format!("{f}.gap"), it.gap)?;
    if let Some(g) = it.max_gap {
        // A search radius: a negative one read as no pair at all, and the
        // error then blamed the body's supports.
        if !(g.is_finite() && g >= 0.0) {
            return Err(Error::scene(
                format!("{f}.max_gap"),
                "must be finite and >= 0",
            ));
        }
    }
    if let Some(h) = &it.hertz {
        positive(&format!("{f}.hertz.radius"), h.radius)?;
        positive(&format!("{f}.hertz.load"), h.load)?;
        for v in h.centre {
            finite(&format!("{f}.hertz.centre"), v)?;
        }
    }
    Ok(())
}

/// `[[step]]`: finite factors, moves of existing rigid bodies.
fn validate_steps(steps: &[StepSpec], rigids: &[RigidSpec]) -> Result<(), Error> {
    for (i, s) in steps.iter().enumerate() {
        finite(&format!("step[{i}].factor"), s.factor)?;
        for (k, m) in s.moves.iter().enumerate() {
            for v in m.displacement {
                finite(&format!("step[{i}].move[{k}].displacement"), v)?;
            }
            finite(&format!("step[{i}].move[{k}].rotation"), m.rotation)?;
            if !rigids.iter().any(|r| r.name == m.body) {
                return Err(Error::scene(
                    format!("step[{i}].move[{k}].body"),
                    format!("no rigid body '{}'", m.body),
                ));
            }
        }
    }
    Ok(())
}

/// `[contact]`: a known solver, a positive `alpha_sd`.
fn validate_contact_settings(settings: &ContactSettings) -> Result<(), Error> {
    settings.method()?;
    if let Some(a) = settings.accept_residual {
        if !(a.is_finite() && a > 0.0 && a < 1.0) {
            return Err(Error::scene(
                "contact.accept_residual",
                "must be finite, > 0 and < 1",
            ));
        }
    }
    if let Some(a) = settings.alpha_sd {
        if !(a.is_finite() && a > 0.0) {
            return Err(Error::scene("contact.alpha_sd", "must be finite and > 0"));
        }
    }
    Ok(())
}
