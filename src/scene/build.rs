//! Schema to model objects: the deformable bodies with their supports and
//! loads, and the contact tables as the physics' own values (interface
//! laws, rigid domains, load steps), converted once here.

use std::path::Path;

use super::amplitude;
use super::contact::{InterfaceSpec, RigidMove};
use super::files::{read_regular_file, MAX_NODE_FILE_BYTES};
use super::schema::*;
use super::shapes::{rectangle_base, refinement};
use crate::contact::law::InterfaceLaw;
use crate::error::Error;
use crate::geometry::grading::{graded_rectangle, graded_sector};
use crate::geometry::nodes::{self, NodeSet};
use crate::geometry::Domain;
use crate::mechanics::smoothing::Integration;
use crate::model::BodyModel;

/// A traction as a function of the point and the outward normal.
type TractionFn = Box<dyn Fn([f64; 2], [f64; 2]) -> [f64; 2]>;

/// A body built from its spec, with its essential conditions and loads.
#[derive(Debug, Clone)]
pub struct BuiltBody {
    /// The discretised body.
    pub model: BodyModel,
    /// Fixed dof mask.
    pub fixed: Vec<bool>,
    /// Prescribed values on the fixed dofs of the conditions that follow
    /// the steps' `factor`.
    pub u_prescribed: Vec<f64>,
    /// Load vector of the loads that follow the steps' `factor`.
    pub f: Vec<f64>,
    /// The loads and conditions with their own `amplitude`.
    pub parts: Vec<AmplitudePart>,
}

/// A load or a condition that follows its own curve over the steps.
#[derive(Debug, Clone)]
pub struct AmplitudePart {
    /// The total factor at the end of each step.
    pub curve: Vec<f64>,
    /// Its load vector (zero for a condition).
    pub f: Vec<f64>,
    /// Its prescribed values (zero for a load).
    pub u: Vec<f64>,
}

impl BuiltBody {
    /// The total load vector at the end of step `k` (0-based) whose
    /// `factor` is `factor`.
    pub fn load_at(&self, k: usize, factor: f64) -> Vec<f64> {
        self.combine(&self.f, |p| &p.f, |c| c[k], factor)
    }

    /// The total prescribed values at the end of step `k`.
    pub fn prescribed_at(&self, k: usize, factor: f64) -> Vec<f64> {
        self.combine(&self.u_prescribed, |p| &p.u, |c| c[k], factor)
    }

    /// The load increment of step `k`: `df` of the steps' factor, the
    /// change of each part's curve.
    pub fn load_increment(&self, k: usize, df: f64) -> Vec<f64> {
        self.combine(&self.f, |p| &p.f, |c| increment(c, k), df)
    }

    /// The increment of the prescribed values in step `k`.
    pub fn prescribed_increment(&self, k: usize, df: f64) -> Vec<f64> {
        self.combine(&self.u_prescribed, |p| &p.u, |c| increment(c, k), df)
    }

    /// `factor base + sum_p weight(curve_p) part_p`; exactly `factor base`
    /// without parts.
    fn combine(
        &self,
        base: &[f64],
        part: impl Fn(&AmplitudePart) -> &Vec<f64>,
        weight: impl Fn(&[f64]) -> f64,
        factor: f64,
    ) -> Vec<f64> {
        let mut v: Vec<f64> = base.iter().map(|x| factor * x).collect();
        for p in &self.parts {
            let w = weight(&p.curve);
            for (vi, x) in v.iter_mut().zip(part(p)) {
                *vi += w * x;
            }
        }
        v
    }
}

/// The change of `curve` in step `k` (from 0 before the first step).
fn increment(curve: &[f64], k: usize) -> f64 {
    curve[k] - if k == 0 { 0.0 } else { curve[k - 1] }
}

/// Builds body `index` of `scene` (node files relative to `base`).
pub fn build_body(scene: &Scene, index: usize, base: &Path) -> Result<BuiltBody, Error> {
    let b = &scene.bodies[index];
    let p = format!("body[{index}]");
    let g = format!("{p}.geometry");
    let wrap = |e: Error| match e {
        Error::Geometry(m) => Error::scene(&g, m),
        o => o,
    };
    let (domain, mut set) = domain_and_nodes(&b.geometry, base).map_err(wrap)?;
    if let Some(ir) = &b.irregularity {
        nodes::irregularize(&domain, &mut set, ir.alpha_ir, ir.seed).map_err(wrap)?;
    }
    if let Some((i, j, d1, d2)) = nodes::coincident_nodes(&set.points) {
        let (a, c) = (set.points[i], set.points[j]);
        return Err(Error::scene(
            &g,
            format!(
                "nodes {i} at ({}, {}) and {j} at ({}, {}) are {d1:.3e} apart, less than \
                 {:e} of the distance {d2:.3e} to the next node: they are one node given \
                 twice; remove one or move it apart",
                a[0],
                a[1],
                c[0],
                c[1],
                nodes::COINCIDENT_RTOL
            ),
        ));
    }
    let rpim = b.rpim.unwrap_or(scene.rpim);
    let integration = Integration {
        subcell_weight: rpim.subcell_weight,
        contact_subcell_weight: rpim.contact_subcell_weight,
        contact_edges: contact_edges(scene, &b.name, &domain),
    };
    let model = BodyModel::with_integration(
        &b.name,
        domain,
        set.points,
        b.material.material(),
        scene.analysis.plane.mode(),
        rpim.params(),
        &integration,
    )
    .map_err(wrap)?;
    let (fixed, u_prescribed, mut parts) = essential_conditions(scene, &p, b, &model)?;
    let (f, load_parts) = load_vector(scene, b, &model)?;
    parts.extend(load_parts);
    Ok(BuiltBody {
        model,
        fixed,
        u_prescribed,
        f,
        parts,
    })
}

/// The domain and the nodes of a `[body.geometry]`.
fn domain_and_nodes(geometry: &GeometrySpec, base: &Path) -> Result<(Domain, NodeSet), Error> {
    match geometry {
        GeometrySpec::Rectangle {
            origin,
            width,
            height,
            nx,
            ny,
            refine,
        } => match refine {
            None => nodes::rectangle(origin[0], origin[1], *width, *height, *nx, *ny),
            Some(z) => graded_rectangle(
                *origin,
                *width,
                *height,
                rectangle_base(*width, *height, *nx, *ny),
                &refinement(z),
            ),
        },
        GeometrySpec::PlateWithHole {
            origin,
            width,
            height,
            nx,
            ny,
            hole_centre,
            hole_radius,
            hole_nodes,
        } => nodes::plate_with_hole(
            origin[0],
            origin[1],
            *width,
            *height,
            *nx,
            *ny,
            *hole_centre,
            *hole_radius,
            *hole_nodes,
        ),
        GeometrySpec::QuarterPlateWithHole {
            side,
            hole_radius,
            arc_nodes,
            radial_nodes,
            grading,
        } => {
            nodes::quarter_plate_with_hole(*side, *hole_radius, *arc_nodes, *radial_nodes, *grading)
        }
        GeometrySpec::Sector {
            centre,
            radius,
            theta0,
            theta1,
            rings,
            arc_nodes,
            refine,
        } => match refine {
            None => nodes::sector(
                *centre,
                *radius,
                theta0.to_radians(),
                theta1.to_radians(),
                *rings,
                *arc_nodes,
            ),
            Some(z) => graded_sector(
                *centre,
                *radius,
                theta0.to_radians(),
                theta1.to_radians(),
                radius / *rings as f64,
                &refinement(z),
            ),
        },
        GeometrySpec::Polygon {
            outer,
            outer_edges,
            holes,
            nodes_file,
        } => polygon(outer, outer_edges, holes, &base.join(nodes_file)),
    }
}

/// A polygon with holes and its nodes read from `path`; the node spacing is
/// the square root of the bounding box's area per node.
fn polygon(
    outer: &[[f64; 2]],
    outer_edges: &[String],
    holes: &[HoleSpec],
    path: &Path,
) -> Result<(Domain, NodeSet), Error> {
    let mut loops = vec![(outer.to_vec(), outer_edges.to_vec())];
    for h in holes {
        loops.push((h.points.clone(), vec![h.edge.clone(); h.points.len()]));
    }
    let domain = Domain::from_named_loops(loops)?;
    let text = read_regular_file("nodes_file", path, MAX_NODE_FILE_BYTES)?;
    let pts = nodes::parse_nodes(&text)?;
    let (lo, hi) = domain.bbox();
    let h = ((hi[0] - lo[0]) * (hi[1] - lo[1]) / pts.len().max(1) as f64).sqrt();
    Ok((
        domain,
        NodeSet {
            points: pts,
            spacing: [h, h],
        },
    ))
}

/// A body's fixed-dof mask, the prescribed values that follow the steps'
/// factor, and the conditions with their own amplitude.
type Essential = (Vec<bool>, Vec<f64>, Vec<AmplitudePart>);

/// The fixed-dof mask and the prescribed values of body `b` (path `p`):
/// those that follow the steps' factor, and one part per condition with
/// its own amplitude.
fn essential_conditions(
    scene: &Scene,
    p: &str,
    b: &BodySpec,
    model: &BodyModel,
) -> Result<Essential, Error> {
    let n = model.nodes.len();
    let mut fixed = vec![false; 2 * n];
    let mut base = vec![0.0; 2 * n];
    let mut parts = Vec::new();
    for (k, bc) in b.bcs.iter().enumerate() {
        let mut own = bc.amplitude.as_ref().map(|a| AmplitudePart {
            curve: amplitude::curve(scene, a),
            f: vec![0.0; 2 * n],
            u: vec![0.0; 2 * n],
        });
        let list: Vec<u32> = match (&bc.edge, &bc.point) {
            (Some(e), _) => model
                .nodes_on_edge(e)
                .map_err(|e| Error::scene(format!("{p}.bc[{k}].edge"), e.to_string()))?,
            (None, Some(pt)) => {
                let i = model.shapes.index().nearest(*pt).unwrap_or(0);
                // Within a spacing of the body, not snapped from afar.
                let spacing = (model.domain.area().abs() / n as f64).sqrt();
                let d = crate::geometry::dist(*pt, model.nodes[i as usize]);
                if d > spacing {
                    return Err(Error::scene(
                        format!("{p}.bc[{k}].point"),
                        format!(
                            "({}, {}) is {d:.3e} from the nearest node of body '{}', more than \
                             its mean spacing {spacing:.3e}: put the point on the body",
                            pt[0], pt[1], b.name
                        ),
                    ));
                }
                vec![i]
            }
            _ => unreachable!("validated"),
        };
        for i in list {
            let x = model.nodes[i as usize];
            for (c, v) in [(0, bc.ux), (1, bc.uy)] {
                if let Some(v) = v {
                    let d = 2 * i as usize + c;
                    fixed[d] = true;
                    // A later condition on the same unknown replaces it.
                    base[d] = 0.0;
                    for q in parts.iter_mut() {
                        let q: &mut AmplitudePart = q;
                        q.u[d] = 0.0;
                    }
                    match own.as_mut() {
                        Some(q) => q.u[d] = v.at(x),
                        None => base[d] = v.at(x),
                    }
                }
            }
        }
        parts.extend(own);
    }
    Ok((fixed, base, parts))
}

/// The load vector of body `b` that follows the steps' factor (its edge
/// loads without an amplitude, and its body force), and one part per load
/// with its own amplitude.
fn load_vector(
    scene: &Scene,
    b: &BodySpec,
    model: &BodyModel,
) -> Result<(Vec<f64>, Vec<AmplitudePart>), Error> {
    let mut f = model.zero_load();
    let mut parts = Vec::new();
    for l in &b.loads {
        let t: TractionFn = if let Some(pr) = l.pressure {
            Box::new(move |_, n| [-pr * n[0], -pr * n[1]])
        } else if let Some(t) = l.traction {
            Box::new(move |_, _| t)
        } else if let Some(tp) = l.traction_poly {
            Box::new(move |x, _| tp.at(x))
        } else {
            unreachable!("validated")
        };
        match &l.amplitude {
            None => model.add_traction(&mut f, &l.edge, &*t)?,
            Some(a) => {
                let mut own = model.zero_load();
                model.add_traction(&mut own, &l.edge, &*t)?;
                parts.push(AmplitudePart {
                    curve: amplitude::curve(scene, a),
                    u: vec![0.0; own.f.len()],
                    f: own.f,
                });
            }
        }
    }
    match (b.body_force, &b.body_force_amplitude) {
        (Some(bf), None) => f.add_body_force(&model.cells, bf),
        (Some(bf), Some(a)) => {
            let mut own = model.zero_load();
            own.add_body_force(&model.cells, bf);
            parts.push(AmplitudePart {
                curve: amplitude::curve(scene, a),
                u: vec![0.0; own.f.len()],
                f: own.f,
            });
        }
        (None, _) => {}
    }
    Ok((f.f, parts))
}

/// The contact law of an `[[interface]]`: its friction and adhesion.
pub fn interface_law(spec: &InterfaceSpec) -> InterfaceLaw {
    InterfaceLaw {
        mu: spec.mu,
        a_n: spec.a_n,
        a_s: spec.a_s,
    }
}

/// The load steps as `(total load factor, rigid moves)`: the `[[step]]`
/// tables, or one step of factor 1 without moves when there are none.
pub fn load_steps(scene: &Scene) -> Vec<(f64, Vec<RigidMove>)> {
    if scene.steps.is_empty() {
        vec![(1.0, vec![])]
    } else {
        scene
            .steps
            .iter()
            .map(|s| (s.factor, s.moves.clone()))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::RECTANGLE_EDGES;
    use crate::scene::contact::RigidSpec;
    use crate::scene::{parse_scene, rigid_domain};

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
        assert_eq!(load_steps(&scene("")), vec![(1.0, vec![])]);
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
        assert_eq!(load_steps(&s), vec![(0.5, vec![]), (1.0, vec![up])]);
    }
}

/// The edges of body `name` that an interface names (indices into its
/// domain's edges; a name the domain lacks is reported where the
/// interface is built).
fn contact_edges(scene: &Scene, name: &str, domain: &Domain) -> Vec<usize> {
    let mut edges: Vec<usize> = scene
        .interfaces
        .iter()
        .flat_map(|i| [(&i.body1, &i.edge1), (&i.body2, &i.edge2)])
        .filter(|(body, _)| body.as_str() == name)
        .filter_map(|(_, edge)| domain.edge_id(edge))
        .collect();
    edges.sort_unstable();
    edges.dedup();
    edges
}
