//! The resolved problem: what a run needs of a validated scene, in the
//! physics' own types, made once by [`Problem::from_scene`]. The
//! simulation driver and the writer read this and never the schema: the
//! optional fields carry their defaults, amplitudes are their factors, the
//! contact tables are laws, schemes and domains, `[contact]` is the
//! method and its switches.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::build::{discretise, resolve_body, BodySettings, BuiltBody, Recipe};
use super::schema::contact::{self as spec, DEFAULT_ALPHA_SD};
use super::schema::{self, LinearSolverSpec, Scene};
use super::shapes::rigid_domain;
use super::{amplitude, free_direction, kinds};
use crate::contact::law::InterfaceLaw;
use crate::contact::pairs::PairScheme;
use crate::error::Error;
use crate::geometry::Domain;

/// A validated scene, resolved for one run.
#[derive(Debug, Clone)]
pub struct Problem {
    /// The deformable bodies, in file order.
    pub bodies: Vec<Body>,
    /// The rigid bodies, in file order.
    pub rigids: Vec<Rigid>,
    /// The contact interfaces, in file order.
    pub interfaces: Vec<Interface>,
    /// The `[[step]]` tables as given (none: one implicit step).
    pub steps: Vec<Step>,
    /// How the contact LCPs are solved.
    pub contact: ContactOptions,
    /// What to write.
    pub output: Outputs,
    /// The labels of the scene's units.
    pub units: Units,
    /// `analysis.linear_solver`.
    pub linear_solver: LinearSolverChoice,
    /// The directory the node files are relative to.
    base: PathBuf,
}

/// How the bodies' `K u = f` are solved (`analysis.linear_solver`;
/// `simulation::linear_solver` decides `Auto`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinearSolverChoice {
    /// Conjugate gradients where a body qualifies and is large, or only
    /// they fit; the Cholesky otherwise.
    Auto,
    /// The sparse Cholesky.
    Direct,
    /// Conjugate gradients.
    Iterative,
}

/// A deformable body before its discretisation ([`Problem::build_body`],
/// after the resource guard): its name, material and integration
/// settings, and what the resource estimate needs.
#[derive(Debug, Clone)]
pub struct Body {
    /// Unique name.
    pub name: String,
    /// Material, plane mode, RPIM parameters and sub-cell weight.
    pub settings: BodySettings,
    /// The nodes its geometry will have (exact for the generators, the node
    /// lines of a node file).
    pub nodes: u64,
    /// Nodes on each edge whose count the geometry knows.
    pub edge_nodes: Vec<(String, f64)>,
    /// Whether its nodes lie on rings about a centre without grading (a
    /// sector or quarter plate without `refine`), which the resource
    /// estimate counts with more memory per node.
    pub polar: bool,
    /// The field that sets its `alpha_s` (`body[i].rpim.alpha_s` or
    /// `rpim.alpha_s`).
    pub alpha_s_field: String,
    /// Its geometry, supports and loads.
    recipe: Recipe,
}

impl Body {
    /// The nodes on `edge`: the geometry's count, `4 sqrt(nodes)` when it
    /// has none.
    pub fn nodes_on(&self, edge: &str) -> f64 {
        self.edge_nodes
            .iter()
            .find(|(e, _)| e == edge)
            .map_or_else(|| 4.0 * (self.nodes as f64).sqrt(), |(_, n)| *n)
    }
}

/// A rigid body.
#[derive(Debug, Clone)]
pub struct Rigid {
    /// Unique name.
    pub name: String,
    /// Its outline.
    pub domain: Domain,
    /// The point its rotation turns about and its moment is taken at.
    pub reference: [f64; 2],
    /// Its free motions as the scene names them (`x`, `y`, `rotation`).
    pub free: Vec<String>,
    /// Its `[[rigid.load]]`s.
    pub loads: Vec<RigidLoad>,
}

impl Rigid {
    /// Whether motion `d` (0, 1, 2: x, y, rotation) is free.
    pub fn is_free(&self, d: usize) -> bool {
        self.free.iter().any(|n| free_direction(n) == Some(d))
    }
}

/// A force and moment on a rigid body's free motions.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidLoad {
    /// `[fx, fy]`.
    pub force: [f64; 2],
    /// Moment about the reference point.
    pub moment: f64,
    /// The total factor at the end of each step (none: the steps' factor).
    pub curve: Option<Vec<f64>>,
}

/// A contact interface.
#[derive(Debug, Clone)]
pub struct Interface {
    /// Unique name.
    pub name: String,
    /// Master body.
    pub body1: String,
    /// Master edge.
    pub edge1: String,
    /// Slave body.
    pub body2: String,
    /// Slave edge.
    pub edge2: String,
    /// Friction and adhesion.
    pub law: InterfaceLaw,
    /// Initial gap added to the geometric one.
    pub gap: f64,
    /// Pairs farther apart than this are left out (none: all pairs).
    pub max_gap: Option<f64>,
    /// The Hertz problem it is compared with.
    pub hertz: Option<Hertz>,
    /// How the pairs are built.
    pub scheme: PairScheme,
    /// Between two deformable bodies: pairs found again where both move
    /// (`sliding = "finite"`), not those of the reference geometry.
    pub finite_sliding: bool,
}

/// A Hertz cylinder-on-flat reference.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hertz {
    /// Cylinder radius.
    pub radius: f64,
    /// Total load per unit thickness at factor 1.
    pub load: f64,
    /// The first contact point.
    pub centre: [f64; 2],
}

/// A load step.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// Total load factor at its end.
    pub factor: f64,
    /// Prescribed rigid motions (totals).
    pub moves: Vec<RigidMove>,
    /// Applied rigid forces (totals, held until the next).
    pub forces: Vec<RigidForce>,
}

/// A prescribed total rigid motion.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidMove {
    /// The rigid body.
    pub body: String,
    /// Translation.
    pub displacement: [f64; 2],
    /// Rotation about the reference point (radians).
    pub rotation: f64,
}

/// An applied total force on a rigid body.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidForce {
    /// The rigid body.
    pub body: String,
    /// `[fx, fy]`.
    pub force: [f64; 2],
    /// Moment about the reference point.
    pub moment: f64,
}

/// How the contact LCPs are solved.
#[derive(Debug, Clone)]
pub struct ContactOptions {
    /// The method as the scene names it (`auto`, `lemke`, ...).
    pub solver: String,
    /// The LCP solver's options: the scene's method, the rest the
    /// solver's defaults.
    pub lcp: lcp::SolveOptions,
    /// Cross-check each solve with the QP solver.
    pub qp_cross_check: bool,
    /// Suspended-body regularisation alpha_sd (Eq. 4.20; the default
    /// when the scene gives none).
    pub alpha_sd: f64,
    /// Accept solves whose residual is below this.
    pub accept_residual: Option<f64>,
    /// Start each solve from the previous solution.
    pub warm_start: bool,
}

/// What to write.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Outputs {
    /// `nodes.csv`.
    pub csv: bool,
    /// The ParaView files.
    pub vtk: bool,
}

/// The labels of the scene's consistent units (nothing is converted).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Units {
    /// Length, e.g. `m` or `mm`.
    pub length: Option<String>,
    /// Stress and pressure, e.g. `MPa`.
    pub stress: Option<String>,
    /// Force per unit thickness, e.g. `MN/m`.
    pub force: Option<String>,
}

impl Problem {
    /// Resolves a validated `scene` whose node files are relative to
    /// `base`. Reads each node file once to count its nodes (the
    /// discretisation, [`Problem::build_body`], comes later).
    pub fn from_scene(scene: &Scene, base: &Path) -> Result<Problem, Error> {
        let bodies = scene
            .bodies
            .iter()
            .enumerate()
            .map(|(i, b)| body(scene, i, b, base))
            .collect::<Result<_, _>>()?;
        let rigids = scene
            .rigids
            .iter()
            .map(|r| rigid(scene, r))
            .collect::<Result<_, _>>()?;
        let c = &scene.contact;
        Ok(Problem {
            bodies,
            rigids,
            interfaces: scene.interfaces.iter().map(interface).collect(),
            steps: scene.steps.iter().map(step).collect(),
            contact: ContactOptions {
                solver: c.solver.clone(),
                lcp: lcp::SolveOptions {
                    solver: c.method()?,
                    ..lcp::SolveOptions::default()
                },
                qp_cross_check: c.qp_cross_check,
                alpha_sd: c.alpha_sd.unwrap_or(DEFAULT_ALPHA_SD),
                accept_residual: c.accept_residual,
                warm_start: c.warm_start,
            },
            output: Outputs {
                csv: scene.output.csv,
                vtk: scene.output.vtk,
            },
            units: Units {
                length: scene.units.length.clone(),
                stress: scene.units.stress.clone(),
                force: scene.units.force.clone(),
            },
            linear_solver: match scene.analysis.linear_solver {
                LinearSolverSpec::Auto => LinearSolverChoice::Auto,
                LinearSolverSpec::Direct => LinearSolverChoice::Direct,
                LinearSolverSpec::Iterative => LinearSolverChoice::Iterative,
            },
            base: base.to_path_buf(),
        })
    }

    /// Discretises body `index` with its supports and loads.
    pub fn build_body(&self, index: usize) -> Result<BuiltBody, Error> {
        let b = &self.bodies[index];
        discretise(&b.name, &b.settings, &b.recipe, &self.base)
    }

    /// Whether the run goes through load steps (and so the contact
    /// machinery): any interface, rigid body or `[[step]]` table.
    pub fn has_load_steps(&self) -> bool {
        !self.interfaces.is_empty() || !self.rigids.is_empty() || !self.steps.is_empty()
    }

    /// The number of steps: the `[[step]]` tables, or the one implicit
    /// step.
    pub fn step_count(&self) -> usize {
        self.steps.len().max(1)
    }

    /// The load steps as `(total load factor, rigid moves)`: the `[[step]]`
    /// tables, or one step of factor 1 without moves when there are none.
    pub fn load_steps(&self) -> Vec<(f64, Vec<RigidMove>)> {
        if self.steps.is_empty() {
            vec![(1.0, vec![])]
        } else {
            self.steps
                .iter()
                .map(|s| (s.factor, s.moves.clone()))
                .collect()
        }
    }

    /// The index of the deformable body `name`.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }
}

fn body(scene: &Scene, i: usize, b: &schema::BodySpec, base: &Path) -> Result<Body, Error> {
    let field = format!("body[{i}].geometry");
    let kind = kinds::of(&b.geometry);
    let nodes = kind.node_estimate(&field, base)?;
    let (name, settings, recipe) = resolve_body(scene, i);
    Ok(Body {
        name,
        settings,
        nodes,
        edge_nodes: kind.edge_nodes(),
        polar: kind.polar() && !kind.graded(),
        recipe,
        alpha_s_field: if b.rpim.is_some() {
            format!("body[{i}].rpim.alpha_s")
        } else {
            "rpim.alpha_s".to_string()
        },
    })
}

fn rigid(scene: &Scene, r: &spec::RigidSpec) -> Result<Rigid, Error> {
    Ok(Rigid {
        name: r.name.clone(),
        domain: rigid_domain(r)?,
        reference: r.reference_point(),
        free: r.free.clone(),
        loads: r
            .loads
            .iter()
            .map(|l| RigidLoad {
                force: l.force,
                moment: l.moment,
                curve: l.amplitude.as_ref().map(|a| amplitude::curve(scene, a)),
            })
            .collect(),
    })
}

/// The contact law of an `[[interface]]`: its friction and adhesion.
pub fn interface_law(spec: &spec::InterfaceSpec) -> InterfaceLaw {
    InterfaceLaw {
        mu: spec.mu,
        a_n: spec.a_n,
        a_s: spec.a_s,
    }
}

fn interface(it: &spec::InterfaceSpec) -> Interface {
    Interface {
        name: it.name.clone(),
        body1: it.body1.clone(),
        edge1: it.edge1.clone(),
        body2: it.body2.clone(),
        edge2: it.edge2.clone(),
        law: interface_law(it),
        gap: it.gap,
        max_gap: it.max_gap,
        hertz: it.hertz.as_ref().map(|h| Hertz {
            radius: h.radius,
            load: h.load,
            centre: h.centre,
        }),
        scheme: it.pairs.scheme(),
        finite_sliding: it.sliding == schema::SlidingSpec::Finite,
    }
}

fn step(s: &spec::StepSpec) -> Step {
    Step {
        factor: s.factor,
        moves: s
            .moves
            .iter()
            .map(|m| RigidMove {
                body: m.body.clone(),
                displacement: m.displacement,
                rotation: m.rotation,
            })
            .collect(),
        forces: s
            .forces
            .iter()
            .map(|f| RigidForce {
                body: f.body.clone(),
                force: f.force,
                moment: f.moment,
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::RECTANGLE_EDGES;
    use crate::scene::contact::RigidSpec;
    use crate::scene::parse_scene;

    /// A block on a rigid foundation; `extra` is appended to the TOML.
    fn scene(extra: &str) -> Scene {
        let text = format!(
            r#"
[analysis]
plane = "plane_stress"

[[body]]
name = "block"
material = {{ E = 100.0, nu = 0.3 }}
geometry = {{ shape = "rectangle", origin = [0.0, 1.0], width = 1.0, height = 1.0, nx = 3, ny = 3 }}

[[rigid]]
name = "foundation"
origin = [0.0, 0.0]
width = 2.0
height = 1.0

[[interface]]
name = "base"
body1 = "foundation"
edge1 = "top"
body2 = "block"
edge2 = "bottom"
mu = 0.3
a_n = 0.5
a_s = 0.25
{extra}
"#
        );
        parse_scene(&text, Path::new("test.toml")).unwrap()
    }

    fn rigid(toml: &str) -> RigidSpec {
        toml::from_str(toml).unwrap()
    }

    #[test]
    fn interface_law_takes_friction_and_adhesion() {
        let s = scene("");
        let law = interface_law(&s.interfaces[0]);
        assert_eq!(
            law,
            InterfaceLaw {
                mu: 0.3,
                a_n: 0.5,
                a_s: 0.25
            }
        );
        // Omitted coefficients default to a frictionless law.
        let mut it = s.interfaces[0].clone();
        (it.mu, it.a_n, it.a_s) = (0.0, 0.0, 0.0);
        assert_eq!(interface_law(&it), InterfaceLaw::frictionless());
    }

    #[test]
    fn rigid_domain_of_a_rectangle() {
        let d = rigid_domain(&rigid(
            "name = 'r'\norigin = [1.0, 2.0]\nwidth = 3.0\nheight = 0.5",
        ))
        .unwrap();
        assert_eq!(d.edge_names, RECTANGLE_EDGES.map(String::from).to_vec());
        assert_eq!(d.loops.len(), 1);
        assert_eq!(
            d.loops[0].points,
            vec![[1.0, 2.0], [4.0, 2.0], [4.0, 2.5], [1.0, 2.5]]
        );
        assert_eq!(d.loops[0].edge_of_segment, vec![0, 1, 2, 3]);
        assert_eq!(d.area(), 1.5);
        assert_eq!(
            d.edge_names,
            rigid("name = 'r'\norigin = [0.0, 0.0]\nwidth = 1.0\nheight = 1.0").edge_names()
        );
    }

    #[test]
    fn rigid_domain_of_a_polygon_numbers_edges_by_first_use() {
        let spec = rigid(
            "name = 'wedge'\n\
             outer = [[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]]\n\
             outer_edges = ['base', 'side', 'face', 'side']",
        );
        let d = rigid_domain(&spec).unwrap();
        // A repeated name shares its edge id.
        assert_eq!(d.edge_names, vec!["base", "side", "face"]);
        assert_eq!(d.loops[0].edge_of_segment, vec![0, 1, 2, 1]);
        assert_eq!(d.loops[0].points, spec.outer.clone().unwrap());
        assert_eq!(d.edge_names, spec.edge_names());
        assert_eq!(d.area(), 2.0);
    }

    #[test]
    fn rigid_domain_rejects_a_clockwise_polygon() {
        let spec = rigid(
            "name = 'cw'\n\
             outer = [[0.0, 0.0], [0.0, 1.0], [1.0, 1.0]]\n\
             outer_edges = ['a', 'b', 'c']",
        );
        assert!(rigid_domain(&spec).is_err());
    }

    #[test]
    fn load_steps_default_to_one_step_of_factor_one() {
        let p = Problem::from_scene(&scene(""), Path::new(".")).unwrap();
        assert_eq!(p.load_steps(), vec![(1.0, vec![])]);
    }

    #[test]
    fn load_steps_follow_the_step_tables() {
        let s = scene(
            r#"
[[step]]
factor = 0.5

[[step]]
move = [{ body = "foundation", displacement = [0.0, 0.01] }]
"#,
        );
        let up = RigidMove {
            body: "foundation".into(),
            displacement: [0.0, 0.01],
            rotation: 0.0,
        };
        // The second step's factor defaults to 1.
        let p = Problem::from_scene(&s, Path::new(".")).unwrap();
        assert_eq!(p.load_steps(), vec![(0.5, vec![]), (1.0, vec![up])]);
    }
}
