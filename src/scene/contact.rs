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
    /// `auto` (default), `lemke`, `dantzig` or `qp`.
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

/// Validates the contact tables against the bodies' names.
pub fn validate(
    deformable: &[String],
    rigids: &[RigidSpec],
    interfaces: &[InterfaceSpec],
    steps: &[StepSpec],
    settings: &ContactSettings,
) -> Result<(), Error> {
    let mut names: Vec<&str> = deformable.iter().map(|s| s.as_str()).collect();
    for (i, r) in rigids.iter().enumerate() {
        let f = format!("rigid[{i}]");
        if r.name.is_empty() || names.contains(&r.name.as_str()) {
            return Err(Error::scene(
                format!("{f}.name"),
                "must be non-empty and unique",
            ));
        }
        names.push(&r.name);
        let rect = r.origin.is_some() && r.width.is_some() && r.height.is_some();
        let poly = r.outer.is_some() && r.outer_edges.is_some();
        if rect == poly {
            return Err(Error::scene(
                &f,
                "give either origin, width, height (rectangle) or outer, outer_edges (polygon)",
            ));
        }
        if let (Some(o), Some(e)) = (&r.outer, &r.outer_edges) {
            if o.len() < 3 || o.len() != e.len() {
                return Err(Error::scene(
                    &f,
                    "outer needs >= 3 vertices and one edge name each",
                ));
            }
        }
        for v in [r.width, r.height].into_iter().flatten() {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::scene(&f, "width and height must be > 0"));
            }
        }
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
        if it.body1 == it.body2 {
            return Err(Error::scene(&f, "self-contact is not supported"));
        }
        for (k, v) in [("mu", it.mu), ("a_n", it.a_n), ("a_s", it.a_s)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::scene(format!("{f}.{k}"), "must be finite and >= 0"));
            }
        }
        if !it.gap.is_finite() || it.max_gap.is_some_and(|g| !g.is_finite()) {
            return Err(Error::scene(&f, "gap and max_gap must be finite"));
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
