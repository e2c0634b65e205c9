//! The contact part of the scene schema: `[[rigid]]` bodies,
//! `[[interface]]`s, `[[step]]` load steps and `[contact]` settings. Every
//! table is optional, so an elasticity-only scene stays valid.

use serde::{Deserialize, Serialize};

use crate::error::Error;

/// `[[rigid]]`: a rigid body (no unknowns), a rectangle with edges bottom,
/// right, top, left, or a polygon with named edges.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigidSpec {
    /// Unique name among all bodies.
    pub name: String,
    /// Rectangle: lower-left corner.
    #[serde(default)]
    pub origin: Option<[f64; 2]>,
    /// Rectangle: width.
    #[serde(default)]
    pub width: Option<f64>,
    /// Rectangle: height.
    #[serde(default)]
    pub height: Option<f64>,
    /// Polygon: outer vertices, counter-clockwise.
    #[serde(default)]
    pub outer: Option<Vec<[f64; 2]>>,
    /// Polygon: edge name of each segment.
    #[serde(default)]
    pub outer_edges: Option<Vec<String>>,
}

/// `[[interface]]`: potential contact between an edge of `body1` and an edge
/// of `body2`; `n` points from body 1 into body 2.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InterfaceSpec {
    /// Name used in output files.
    pub name: String,
    /// First body (deformable or rigid).
    pub body1: String,
    /// Its edge.
    pub edge1: String,
    /// Second body.
    pub body2: String,
    /// Its edge.
    pub edge2: String,
    /// Friction coefficient (default 0).
    #[serde(default)]
    pub mu: f64,
    /// Normal adhesion (default 0).
    #[serde(default)]
    pub a_n: f64,
    /// Tangential adhesion (default 0).
    #[serde(default)]
    pub a_s: f64,
    /// Initial gap added to the geometric one (default 0).
    #[serde(default)]
    pub gap: f64,
    /// Pairs whose initial gap exceeds this are left out (default: none is).
    #[serde(default)]
    pub max_gap: Option<f64>,
}

/// A prescribed incremental translation of a rigid body in one step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigidMove {
    /// The rigid body.
    pub body: String,
    /// Incremental displacement `[dx, dy]`.
    pub displacement: [f64; 2],
}

/// `[[step]]`: one load step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepSpec {
    /// Total load factor at the end of the step (the bodies' loads and
    /// prescribed displacements are scaled by it; the step applies the
    /// increment). Default 1.
    #[serde(default = "one")]
    pub factor: f64,
    /// Rigid-body motions in this step.
    #[serde(default, rename = "move")]
    pub moves: Vec<RigidMove>,
}

fn one() -> f64 {
    1.0
}

/// `[contact]`: solver settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactSettings {
    /// `auto` (default), `lemke`, `dantzig`, `qp` or `enumerate` (brute
    /// force, small LCPs only).
    #[serde(default = "auto")]
    pub solver: String,
    /// Also solve each symmetric (frictionless) LCP by the QP and report the
    /// difference. Default false.
    #[serde(default)]
    pub qp_cross_check: bool,
    /// Eq. 4.20 regularisation of bodies without enough supports; default
    /// [`DEFAULT_ALPHA_SD`]. Its effect is removed by iteration (see
    /// `contact::run`).
    #[serde(default)]
    pub alpha_sd: Option<f64>,
}

/// Default `alpha_sd` of Eq. 4.20: the top of the paper's range 1e-5 .. 1e-10.
/// Its effect on the answer is iterated away (`contact::run`), while the
/// round-off it causes grows like `eps / alpha_sd`, so the largest value wins.
pub const DEFAULT_ALPHA_SD: f64 = 1e-5;

fn auto() -> String {
    "auto".into()
}

impl Default for ContactSettings {
    fn default() -> Self {
        Self {
            solver: auto(),
            qp_cross_check: false,
            alpha_sd: None,
        }
    }
}

impl RigidSpec {
    /// Its edge names: bottom, right, top, left for a rectangle, the
    /// distinct `outer_edges` for a polygon.
    pub fn edge_names(&self) -> Vec<String> {
        match &self.outer_edges {
            Some(e) => {
                let mut v: Vec<String> = Vec::new();
                for n in e {
                    if !v.contains(n) {
                        v.push(n.clone());
                    }
                }
                v
            }
            None => ["bottom", "right", "top", "left"]
                .map(String::from)
                .to_vec(),
        }
    }
}

/// Checks one `[[rigid]]` table's geometry: a complete rectangle or a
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
    Ok(())
}

/// Validates the contact tables against the deformable bodies' names and
/// edge names (`(name, edges)` per `[[body]]`).
pub fn validate(
    deformable: &[(String, Vec<String>)],
    rigids: &[RigidSpec],
    interfaces: &[InterfaceSpec],
    steps: &[StepSpec],
    settings: &ContactSettings,
) -> Result<(), Error> {
    let mut names: Vec<&str> = deformable.iter().map(|s| s.0.as_str()).collect();
    let mut edges: Vec<Vec<String>> = deformable.iter().map(|s| s.1.clone()).collect();
    for (i, r) in rigids.iter().enumerate() {
        let f = format!("rigid[{i}]");
        if r.name.is_empty() || names.contains(&r.name.as_str()) {
            return Err(Error::scene(
                format!("{f}.name"),
                "must be non-empty and unique",
            ));
        }
        names.push(&r.name);
        validate_rigid(&f, r)?;
        edges.push(r.edge_names());
    }
    for (i, it) in interfaces.iter().enumerate() {
        let f = format!("interface[{i}]");
        if it.name.is_empty() || it.name.contains(['/', '\\', ',']) {
            return Err(Error::scene(
                format!("{f}.name"),
                "must be non-empty without '/', '\\', ','",
            ));
        }
        if interfaces[..i].iter().any(|o| o.name == it.name) {
            return Err(Error::scene(
                format!("{f}.name"),
                "duplicate interface name",
            ));
        }
        for (k, b) in [("body1", &it.body1), ("body2", &it.body2)] {
            if !names.contains(&b.as_str()) {
                return Err(Error::scene(format!("{f}.{k}"), format!("no body '{b}'")));
            }
        }
        for (k, b, e) in [
            ("edge1", &it.body1, &it.edge1),
            ("edge2", &it.body2, &it.edge2),
        ] {
            let j = names.iter().position(|n| n == b).expect("checked above");
            if !edges[j].contains(e) {
                return Err(Error::scene(
                    format!("{f}.{k}"),
                    format!(
                        "body '{b}' has no edge '{e}' (its edges: {})",
                        edges[j].join(", ")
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
        }
        if !it.gap.is_finite() {
            return Err(Error::scene(format!("{f}.gap"), "must be finite"));
        }
        if it.max_gap.is_some_and(|g| !g.is_finite()) {
            return Err(Error::scene(format!("{f}.max_gap"), "must be finite"));
        }
    }
    for (i, s) in steps.iter().enumerate() {
        if !s.factor.is_finite() {
            return Err(Error::scene(format!("step[{i}].factor"), "must be finite"));
        }
        for (k, m) in s.moves.iter().enumerate() {
            if !rigids.iter().any(|r| r.name == m.body) {
                return Err(Error::scene(
                    format!("step[{i}].move[{k}].body"),
                    format!("no rigid body '{}'", m.body),
                ));
            }
        }
    }
    crate::contact::solver::solver_by_name(&settings.solver)
        .map_err(|e| Error::scene("contact.solver", e.to_string()))?;
    if let Some(a) = settings.alpha_sd {
        if !(a.is_finite() && a > 0.0) {
            return Err(Error::scene("contact.alpha_sd", "must be finite and > 0"));
        }
    }
    Ok(())
}
