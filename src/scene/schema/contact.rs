//! The contact part of the scene schema: `[[rigid]]` bodies,
//! `[[interface]]`s, `[[step]]` load steps and `[contact]` settings. Every
//! table is optional, so an elasticity-only scene stays valid. The checks
//! are in `scene::validate`, the conversion to physics in `scene::problem`.

use serde::{Deserialize, Serialize};

use super::one;
use crate::geometry::RECTANGLE_EDGES;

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
    /// Motions left free (`"x"`, `"y"`, `"rotation"` about `reference`),
    /// driven by the forces and moments of the steps' `[[step.force]]`
    /// tables and of `[[rigid.load]]`, solved with the contact; the others
    /// are prescribed by `[[step.move]]`. Default none: the body is moved
    /// only.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub free: Vec<String>,
    /// The point the body rotates about and moments are taken about
    /// (default: the centre of its rectangle, the area centroid of its
    /// polygon; [`RigidSpec::reference_point`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference: Option<[f64; 2]>,
    /// Forces and moments on a force-controlled body scaled by their own
    /// curve over the steps (default: the steps' `factor`), like
    /// `[[body.load]]`; they add to the `[[step.force]]` totals.
    #[serde(default, rename = "load", skip_serializing_if = "Vec::is_empty")]
    pub loads: Vec<RigidLoad>,
}

/// `[[rigid.load]]`: a force and moment on a force-controlled rigid body
/// at load factor 1; step `k` applies them times its amplitude's factor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigidLoad {
    /// Force `[fx, fy]` (default zero); non-zero only in free directions.
    #[serde(default)]
    pub force: [f64; 2],
    /// Moment about the reference point, counter-clockwise (default 0);
    /// non-zero only when the rotation is free.
    #[serde(default)]
    pub moment: f64,
    /// Its own curve over the steps (default: the steps' `factor`).
    #[serde(default)]
    pub amplitude: Option<super::AmplitudeRef>,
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
    /// Declares the interface a Hertz line contact, for the plots only: they
    /// then draw Hertz's pressure (default: none).
    #[serde(default)]
    pub hertz: Option<HertzSpec>,
    /// How the pairs measure the gap: `"auto"` (default: dual between two
    /// deformable bodies, tributary against a rigid one), `"tributary"` or
    /// `"dual"` (dual mortar; `src/contact/pairs.rs`).
    #[serde(default)]
    pub pairs: super::PairSchemeSpec,
    /// Between two deformable bodies: `"small"` (default: the pairs of the
    /// reference geometry, a slide of a pair's length or 2 % of the contact
    /// zone at most) or
    /// `"finite"` (the pairs found again where both bodies move). Against
    /// a rigid body the slave is always paired where it moves.
    #[serde(default)]
    pub sliding: super::SlidingSpec,
}

/// `hertz = { radius, load, centre }` of an `[[interface]]`: a cylinder of
/// radius `radius` pressed by the line load `load` (of the whole cylinder,
/// at load factor 1; step `k` uses `load` times its factor), first touching
/// at `centre`. The plots draw Hertz's curve from it, and the summary's
/// Hertz fit measures its distances from `centre`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HertzSpec {
    /// Cylinder radius `R`.
    pub radius: f64,
    /// Line load `F` at load factor 1.
    pub load: f64,
    /// The point of first contact.
    pub centre: [f64; 2],
}

/// A prescribed incremental motion of a rigid body in one step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigidMove {
    /// The rigid body.
    pub body: String,
    /// Incremental displacement `[dx, dy]` (default zero).
    #[serde(default)]
    pub displacement: [f64; 2],
    /// Incremental small rotation (radians, counter-clockwise) about the
    /// body's reference point (default 0): a point `x` moves by
    /// `rotation * (-(y - c_y), x - c_x)` (small-rotation kinematics).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub rotation: f64,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// The force on a force-controlled rigid body at the end of a step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigidForce {
    /// The rigid body (with `free` motions).
    pub body: String,
    /// Total applied force `[fx, fy]` at the end of the step (a step
    /// without one keeps the previous step's; zero before the first); only
    /// its free directions may be non-zero. Default zero.
    #[serde(default)]
    pub force: [f64; 2],
    /// Total applied moment about the reference point (counter-clockwise)
    /// at the end of the step, like `force`; non-zero only when the
    /// rotation is free. Default 0.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub moment: f64,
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
    /// Forces on force-controlled rigid bodies at the end of this step.
    #[serde(default, rename = "force", skip_serializing_if = "Vec::is_empty")]
    pub forces: Vec<RigidForce>,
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
    /// Also accept an LCP answer whose status is not `solved` when its
    /// natural residual is at most this (and `min z` is not below minus
    /// it, relative to `q`). Default none: only the `lcp` crate's `solved`
    /// is accepted. `summary.json` reports the value and, per step, whether
    /// an answer was accepted by it.
    #[serde(default)]
    pub accept_residual: Option<f64>,
    /// Start each load step's LCP solve from the previous step's active
    /// set (`z_i > 0`) when its rows are the same (block pivoting, that is
    /// `auto` and `bpp`, uses it; other methods ignore it). Changes the
    /// pivots, not the answer. Default true; `--no-warm-start` turns it off
    /// too.
    #[serde(default = "yes")]
    pub warm_start: bool,
}

fn yes() -> bool {
    true
}

/// Default `alpha_sd` of Eq. 4.20: the top of the paper's range 1e-5 .. 1e-10.
/// Its effect on the answer is iterated away (`contact::run`), while the
/// round-off it causes grows like `eps / alpha_sd`, so the largest value wins.
pub const DEFAULT_ALPHA_SD: f64 = 1e-5;

fn auto() -> String {
    "auto".into()
}

impl ContactSettings {
    /// The LCP method `solver` names; the error names `contact.solver`.
    pub fn method(&self) -> Result<lcp::Method, crate::error::Error> {
        self.solver
            .parse::<lcp::Method>()
            .map_err(|e| crate::error::Error::scene("contact.solver", e.to_string()))
    }
}

impl Default for ContactSettings {
    fn default() -> Self {
        Self {
            solver: auto(),
            qp_cross_check: false,
            alpha_sd: None,
            accept_residual: None,
            warm_start: true,
        }
    }
}

impl RigidSpec {
    /// The reference point: `reference`, else the centre of the
    /// rectangle or the area centroid of the polygon (of its vertices'
    /// mean when its area vanishes).
    pub fn reference_point(&self) -> [f64; 2] {
        if let Some(c) = self.reference {
            return c;
        }
        if let (Some(o), Some(w), Some(h)) = (self.origin, self.width, self.height) {
            return [o[0] + 0.5 * w, o[1] + 0.5 * h];
        }
        let v = self.outer.as_deref().unwrap_or(&[]);
        let (mut a, mut cx, mut cy) = (0.0, 0.0, 0.0);
        for (i, p) in v.iter().enumerate() {
            let q = v[(i + 1) % v.len()];
            let cross = p[0] * q[1] - q[0] * p[1];
            a += cross;
            cx += (p[0] + q[0]) * cross;
            cy += (p[1] + q[1]) * cross;
        }
        if a.abs() > 0.0 {
            [cx / (3.0 * a), cy / (3.0 * a)]
        } else {
            let n = v.len().max(1) as f64;
            v.iter()
                .fold([0.0, 0.0], |m, p| [m[0] + p[0] / n, m[1] + p[1] / n])
        }
    }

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
            None => RECTANGLE_EDGES.map(String::from).to_vec(),
        }
    }
}
