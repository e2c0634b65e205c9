//! The scene schema (TOML, serde, `deny_unknown_fields` everywhere).
//!
//! Top level: `[analysis]`, optional `[rpim]` defaults, `[[body]]` tables
//! (deformable LC-RPIM bodies; `kind = "deformable"` is the only kind) and
//! optional `[output]`. Contact adds the optional top-level tables
//! `[[rigid]]` (rigid bodies), `[[interface]]`, `[[step]]` (load steps) and
//! `[contact]` (solver settings), defined in [`contact`]; every
//! elasticity scene stays valid. See `docs/scenes.md` and `docs/contact.md`.

pub mod contact;
pub mod physics;

pub use physics::{MaterialSpec, PairSchemeSpec, PlaneSpec, RpimSpec, SlidingSpec};

use serde::{Deserialize, Serialize};

/// A whole scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Analysis settings.
    pub analysis: Analysis,
    /// Default RPIM parameters for every body (case C0 if absent).
    #[serde(default)]
    pub rpim: RpimSpec,
    /// The bodies.
    #[serde(rename = "body")]
    pub bodies: Vec<BodySpec>,
    /// What to write.
    #[serde(default)]
    pub output: OutputSpec,
    /// Rigid bodies (contact).
    #[serde(default, rename = "rigid")]
    pub rigids: Vec<contact::RigidSpec>,
    /// Contact interfaces.
    #[serde(default, rename = "interface")]
    pub interfaces: Vec<contact::InterfaceSpec>,
    /// Load steps (default: one step with factor 1).
    #[serde(default, rename = "step")]
    pub steps: Vec<contact::StepSpec>,
    /// Contact solver settings.
    #[serde(default)]
    pub contact: contact::ContactSettings,
    /// Unit labels (no conversion: the scene's numbers are used as given).
    #[serde(default)]
    pub units: Units,
    /// Named load curves over the steps (`[[amplitude]]`), for loads and
    /// boundary conditions that do not follow the steps' `factor`.
    #[serde(default, rename = "amplitude")]
    pub amplitudes: Vec<AmplitudeSpec>,
}

/// `[[amplitude]]`: a named curve of total factors, one per step (as
/// ABAQUS' and CalculiX' `*AMPLITUDE`, tabulated at the steps' ends).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AmplitudeSpec {
    /// Unique name, used by `amplitude = "name"` of a load or a condition.
    pub name: String,
    /// The total factor at the end of each step (as many as steps).
    pub factors: Vec<f64>,
}

/// The `amplitude` of a load or a boundary condition: the name of an
/// `[[amplitude]]`, or its factors inline, one per step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum AmplitudeRef {
    /// A named `[[amplitude]]`.
    Named(String),
    /// The total factor at the end of each step.
    Factors(Vec<f64>),
}

/// `[units]`: labels of the scene's consistent units, used in
/// `summary.json` and on plot axes. Nothing is converted.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Units {
    /// Length, e.g. `m` or `mm`.
    pub length: Option<String>,
    /// Stress and pressure, e.g. `MPa`.
    pub stress: Option<String>,
    /// Force per unit thickness, e.g. `MN/m`.
    pub force: Option<String>,
}

/// `[analysis]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Analysis {
    /// Only `"static"` (linear elastostatics) for now.
    #[serde(default = "default_analysis_kind")]
    pub kind: AnalysisKind,
    /// `"plane_stress"` or `"plane_strain"`.
    pub plane: PlaneSpec,
    /// How each body's `K u = f` is solved.
    #[serde(default)]
    pub linear_solver: LinearSolverSpec,
}

/// `analysis.linear_solver`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum LinearSolverSpec {
    /// Conjugate gradients where a body qualifies for them and is large
    /// (or its factor would not fit), the sparse Cholesky otherwise
    /// (`simulation::linear_solver`).
    #[default]
    Auto,
    /// The sparse Cholesky factorisation.
    Direct,
    /// Conjugate gradients preconditioned by the linear-triangle stiffness
    /// (bodies without contact in scenes without steps).
    Iterative,
}

fn default_analysis_kind() -> AnalysisKind {
    AnalysisKind::Static
}

/// Kind of analysis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AnalysisKind {
    /// Linear static analysis.
    Static,
}

/// Kind of body.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum BodyKind {
    /// An elastic body discretised by LC-RPIM.
    #[default]
    Deformable,
}

/// `[[body]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// Unique name (used in output file names and by interfaces).
    pub name: String,
    /// `"deformable"` (default).
    #[serde(default)]
    pub kind: BodyKind,
    /// Material.
    pub material: MaterialSpec,
    /// Domain and nodes.
    pub geometry: GeometrySpec,
    /// Eq. 5.1 node irregularity.
    #[serde(default)]
    pub irregularity: Option<IrregularitySpec>,
    /// Per-body RPIM parameters (override `[rpim]`).
    #[serde(default)]
    pub rpim: Option<RpimSpec>,
    /// Uniform body force per unit area `[bx, by]`.
    #[serde(default)]
    pub body_force: Option<[f64; 2]>,
    /// The body force's own curve over the steps (default: the steps'
    /// `factor`), like a load's `amplitude`.
    #[serde(default)]
    pub body_force_amplitude: Option<AmplitudeRef>,
    /// Essential boundary conditions.
    #[serde(default, rename = "bc")]
    pub bcs: Vec<BcSpec>,
    /// Loads.
    #[serde(default, rename = "load")]
    pub loads: Vec<LoadSpec>,
}

/// `[body.geometry]`, tagged by `shape`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "snake_case", deny_unknown_fields)]
pub enum GeometrySpec {
    /// Rectangle with a regular `nx x ny` grid; edges bottom, right, top, left.
    Rectangle {
        /// Lower-left corner.
        origin: [f64; 2],
        /// Width.
        width: f64,
        /// Height.
        height: f64,
        /// Nodes along x (>= 2).
        nx: usize,
        /// Nodes along y (>= 2).
        ny: usize,
        /// A tensor grid graded towards a point (the base spacings
        /// `width / (nx - 1)`, `height / (ny - 1)` away from it); `nx` and
        /// `ny` then set only those.
        #[serde(default)]
        refine: Option<RefineSpec>,
    },
    /// Disk or sector by rings; edges arc (+ start, end for a sector).
    Sector {
        /// Centre.
        centre: [f64; 2],
        /// Radius.
        radius: f64,
        /// Start angle in degrees (default 0).
        #[serde(default)]
        theta0: f64,
        /// End angle in degrees (default 360: full disk).
        #[serde(default = "full_turn")]
        theta1: f64,
        /// Number of rings (>= 1).
        rings: usize,
        /// Nodes on the outer arc (>= 3).
        arc_nodes: usize,
        /// Nodes graded towards a point (the base spacing `radius / rings`
        /// away from it); `arc_nodes` is then unused.
        #[serde(default)]
        refine: Option<RefineSpec>,
    },
    /// Rectangle with a circular hole inside; edges bottom, right, top, left, hole.
    PlateWithHole {
        /// Lower-left corner.
        origin: [f64; 2],
        /// Width.
        width: f64,
        /// Height.
        height: f64,
        /// Grid nodes along x.
        nx: usize,
        /// Grid nodes along y.
        ny: usize,
        /// Hole centre.
        hole_centre: [f64; 2],
        /// Hole radius.
        hole_radius: f64,
        /// Nodes (= polygon vertices) on the hole (>= 8).
        hole_nodes: usize,
    },
    /// Quarter plate `[0, side]^2` minus a quarter hole at the origin (the
    /// Kirsch model), mapped grid; edges bottom, right, top, left, hole.
    QuarterPlateWithHole {
        /// Side of the square.
        side: f64,
        /// Hole radius (< side).
        hole_radius: f64,
        /// Nodes on the hole arc (odd, >= 3).
        arc_nodes: usize,
        /// Nodes along each ray (>= 2).
        radial_nodes: usize,
        /// Radial grading exponent (default 1: uniform; > 1 clusters at the hole).
        #[serde(default = "one")]
        grading: f64,
    },
    /// A general polygon with nodes from a file.
    Polygon {
        /// Outer loop vertices, counter-clockwise.
        outer: Vec<[f64; 2]>,
        /// Edge name of each outer segment (vertex i to i+1).
        outer_edges: Vec<String>,
        /// Holes (clockwise).
        #[serde(default)]
        holes: Vec<HoleSpec>,
        /// Node file (`x y` per line), relative to the scene file.
        nodes_file: String,
    },
}

fn one() -> f64 {
    1.0
}

fn full_turn() -> f64 {
    360.0
}

/// `refine = { point, spacing, growth }`: a refinement zone
/// ([`crate::geometry::grading::Refinement`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RefineSpec {
    /// The focus, e.g. the first contact point.
    pub point: [f64; 2],
    /// Spacing at the focus.
    pub spacing: f64,
    /// Growth of the spacing per unit distance (default 0.25).
    #[serde(default = "quarter")]
    pub growth: f64,
}

fn quarter() -> f64 {
    0.25
}

/// A polygonal hole of a [`GeometrySpec::Polygon`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HoleSpec {
    /// Vertices, clockwise.
    pub points: Vec<[f64; 2]>,
    /// Edge name of all its segments.
    pub edge: String,
}

/// `[body.irregularity]`: Eq. 5.1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IrregularitySpec {
    /// Irregularity factor in [0, 0.5).
    pub alpha_ir: f64,
    /// RNG seed (default 0).
    #[serde(default)]
    pub seed: u64,
}

/// A prescribed displacement component: a constant or `[c0, cx, cy]`
/// meaning `c0 + cx x + cy y`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Prescribed {
    /// Constant value.
    Constant(f64),
    /// Linear field `c0 + cx x + cy y`.
    Linear([f64; 3]),
}

impl Prescribed {
    /// Value at `x`.
    pub fn at(&self, x: [f64; 2]) -> f64 {
        match *self {
            Prescribed::Constant(c) => c,
            Prescribed::Linear([a, b, c]) => a + b * x[0] + c * x[1],
        }
    }
}

/// `[[body.bc]]`: fix `ux` and/or `uy` on the nodes of a named edge, or on
/// the node nearest to `point`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BcSpec {
    /// Edge name (give `edge` or `point`).
    #[serde(default)]
    pub edge: Option<String>,
    /// A point: the nearest node is constrained.
    #[serde(default)]
    pub point: Option<[f64; 2]>,
    /// Prescribed `u_x`.
    #[serde(default)]
    pub ux: Option<Prescribed>,
    /// Prescribed `u_y`.
    #[serde(default)]
    pub uy: Option<Prescribed>,
    /// Its own curve over the steps (default: the steps' `factor`).
    #[serde(default)]
    pub amplitude: Option<AmplitudeRef>,
}

/// `[[body.load]]` on a named edge: exactly one of `pressure`, `traction`,
/// `traction_poly`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadSpec {
    /// Edge name.
    pub edge: String,
    /// Uniform pressure (positive pushes into the body: `t = -p n`).
    #[serde(default)]
    pub pressure: Option<f64>,
    /// Uniform traction `[tx, ty]`.
    #[serde(default)]
    pub traction: Option<[f64; 2]>,
    /// Quadratic traction: each component `[c0, cx, cy, cxx, cxy, cyy]`.
    #[serde(default)]
    pub traction_poly: Option<TractionPoly>,
    /// Its own curve over the steps (default: the steps' `factor`).
    #[serde(default)]
    pub amplitude: Option<AmplitudeRef>,
}

/// Quadratic traction components.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TractionPoly {
    /// `t_x` coefficients `[c0, cx, cy, cxx, cxy, cyy]`.
    pub tx: [f64; 6],
    /// `t_y` coefficients.
    pub ty: [f64; 6],
}

impl TractionPoly {
    /// Value at `x`.
    pub fn at(&self, x: [f64; 2]) -> [f64; 2] {
        let m = [1.0, x[0], x[1], x[0] * x[0], x[0] * x[1], x[1] * x[1]];
        let d = |c: &[f64; 6]| c.iter().zip(&m).map(|(a, b)| a * b).sum::<f64>();
        [d(&self.tx), d(&self.ty)]
    }
}

/// `[output]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Write `nodes.csv` (default true).
    #[serde(default = "yes")]
    pub csv: bool,
    /// Write the ParaView files: `<body>_step<k>.vtu` per body and step and
    /// `results.pvd` (default true).
    #[serde(default = "yes")]
    pub vtk: bool,
}

fn yes() -> bool {
    true
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self {
            csv: true,
            vtk: true,
        }
    }
}
