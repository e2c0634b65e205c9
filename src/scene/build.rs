//! The discretisation of a deformable body: its geometry kind's domain
//! and nodes ([`super::kinds`]), its model, supports and loads.

use std::path::Path;

use super::amplitude;
use super::kinds;
use super::schema::*;
use crate::error::Error;
use crate::geometry::nodes;
use crate::mechanics::smoothing::Integration;
use crate::mechanics::{Material, PlaneMode};
use crate::model::BodyModel;
use crate::rpim::RpimParams;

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

/// What a deformable body is made of: its material and plane mode, and
/// the integration settings of its stiffness (RPIM parameters and the
/// sub-cell weights).
#[derive(Debug, Clone, PartialEq)]
pub struct BodySettings {
    /// Material.
    pub material: Material,
    /// Plane stress or plane strain.
    pub plane: PlaneMode,
    /// Shape functions' parameters.
    pub rpim: RpimParams,
    /// Sub-cell weight `beta` of the stiffness (0: the paper's SCNI).
    pub subcell_weight: f64,
    /// Sub-cell weight of the cells on a contact edge (`None`: as the
    /// others; `mechanics::smoothing::Integration`).
    pub contact_subcell_weight: Option<f64>,
    /// The body's edges that an interface names.
    pub contact_edges: Vec<String>,
}

/// What a body's discretisation needs beyond its settings, its defaults
/// applied and its amplitudes resolved to factors.
#[derive(Debug, Clone)]
pub(super) struct Recipe {
    /// The body's index in the scene (its errors name `body[index]`).
    index: usize,
    geometry: GeometrySpec,
    irregularity: Option<IrregularitySpec>,
    conditions: Vec<Condition>,
    loads: Vec<EdgeLoad>,
    /// The body force and its own curve over the steps.
    body_force: Option<([f64; 2], Option<Vec<f64>>)>,
}

/// An essential condition on an edge or on the node nearest a point.
#[derive(Debug, Clone)]
struct Condition {
    edge: Option<String>,
    point: Option<[f64; 2]>,
    ux: Option<Prescribed>,
    uy: Option<Prescribed>,
    curve: Option<Vec<f64>>,
}

/// An edge load.
#[derive(Debug, Clone)]
struct EdgeLoad {
    edge: String,
    traction: Traction,
    curve: Option<Vec<f64>>,
}

/// A traction's form.
#[derive(Debug, Clone, Copy)]
enum Traction {
    Pressure(f64),
    Uniform([f64; 2]),
    Quadratic(TractionPoly),
}

/// Body `index` of `scene`: its settings, its name and its recipe.
pub(super) fn resolve_body(scene: &Scene, index: usize) -> (String, BodySettings, Recipe) {
    let b = &scene.bodies[index];
    let rpim = b.rpim.unwrap_or(scene.rpim);
    let curve = |a: &Option<AmplitudeRef>| a.as_ref().map(|a| amplitude::curve(scene, a));
    let settings = BodySettings {
        material: b.material.material(),
        plane: scene.analysis.plane.mode(),
        rpim: rpim.params(),
        subcell_weight: rpim.subcell_weight,
        contact_subcell_weight: rpim.contact_subcell_weight,
        contact_edges: contact_edges(scene, &b.name),
    };
    let conditions = b
        .bcs
        .iter()
        .map(|bc| Condition {
            edge: bc.edge.clone(),
            point: bc.point,
            ux: bc.ux,
            uy: bc.uy,
            curve: curve(&bc.amplitude),
        })
        .collect();
    let loads = b
        .loads
        .iter()
        .map(|l| EdgeLoad {
            edge: l.edge.clone(),
            traction: match (l.pressure, l.traction, l.traction_poly) {
                (Some(p), _, _) => Traction::Pressure(p),
                (None, Some(t), _) => Traction::Uniform(t),
                (None, None, Some(tp)) => Traction::Quadratic(tp),
                _ => unreachable!("validated"),
            },
            curve: curve(&l.amplitude),
        })
        .collect();
    let recipe = Recipe {
        index,
        geometry: b.geometry.clone(),
        irregularity: b.irregularity,
        conditions,
        loads,
        body_force: b.body_force.map(|bf| (bf, curve(&b.body_force_amplitude))),
    };
    (b.name.clone(), settings, recipe)
}

/// Builds body `index` of `scene` (node files relative to `base`).
pub fn build_body(scene: &Scene, index: usize, base: &Path) -> Result<BuiltBody, Error> {
    let (name, settings, recipe) = resolve_body(scene, index);
    discretise(&name, &settings, &recipe, base)
}

/// Discretises the body `name` of `settings` and `recipe` (node files
/// relative to `base`) with its supports and loads.
pub(super) fn discretise(
    name: &str,
    settings: &BodySettings,
    recipe: &Recipe,
    base: &Path,
) -> Result<BuiltBody, Error> {
    let p = format!("body[{}]", recipe.index);
    let g = format!("{p}.geometry");
    let wrap = |e: Error| match e {
        Error::Geometry(m) => Error::scene(&g, m),
        o => o,
    };
    let (domain, mut set) = kinds::of(&recipe.geometry)
        .domain_and_nodes(base)
        .map_err(wrap)?;
    if let Some(ir) = &recipe.irregularity {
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
    let integration = Integration {
        subcell_weight: settings.subcell_weight,
        contact_subcell_weight: settings.contact_subcell_weight,
        contact_edges: settings
            .contact_edges
            .iter()
            .filter_map(|e| domain.edge_id(e))
            .collect(),
    };
    let model = BodyModel::with_integration(
        name,
        domain,
        set.points,
        settings.material,
        settings.plane,
        settings.rpim,
        &integration,
    )
    .map_err(wrap)?;
    let (fixed, u_prescribed, mut parts) = essential_conditions(&p, name, recipe, &model)?;
    let (f, load_parts) = load_vector(recipe, &model)?;
    parts.extend(load_parts);
    Ok(BuiltBody {
        model,
        fixed,
        u_prescribed,
        f,
        parts,
    })
}

/// A body's fixed-dof mask, the prescribed values that follow the steps'
/// factor, and the conditions with their own amplitude.
type Essential = (Vec<bool>, Vec<f64>, Vec<AmplitudePart>);

/// The fixed-dof mask and the prescribed values of the body `name` (path
/// `p`) of `recipe`:
/// those that follow the steps' factor, and one part per condition with
/// its own amplitude.
fn essential_conditions(
    p: &str,
    name: &str,
    recipe: &Recipe,
    model: &BodyModel,
) -> Result<Essential, Error> {
    let n = model.nodes.len();
    let mut fixed = vec![false; 2 * n];
    let mut base = vec![0.0; 2 * n];
    let mut parts = Vec::new();
    // Which condition holds each unknown, at what value and on what curve.
    let mut holder: Vec<Option<(usize, f64)>> = vec![None; 2 * n];
    for (k, bc) in recipe.conditions.iter().enumerate() {
        let mut own = bc.curve.as_ref().map(|curve| AmplitudePart {
            curve: curve.clone(),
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
                            pt[0], pt[1], name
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
                    let value = v.at(x);
                    if let Some((j, held)) = holder[d] {
                        // Two conditions on one unknown must agree: the
                        // same value on the same curve (or both zero).
                        let same_curve = recipe.conditions[j].curve == bc.curve;
                        if !(held == value && (same_curve || value == 0.0)) {
                            let u = ["ux", "uy"][c];
                            return Err(Error::scene(
                                format!("{p}.bc[{k}].{u}"),
                                format!(
                                    "prescribes {u} = {value:e}{} at node {i} ({}, {}) of body \
                                     '{name}', which {p}.bc[{j}] holds at {held:e}{}: two \
                                     conditions on one unknown must agree (remove one, or \
                                     leave the shared node to one of them)",
                                    if bc.curve.is_some() {
                                        " on its own amplitude"
                                    } else {
                                        ""
                                    },
                                    x[0],
                                    x[1],
                                    if recipe.conditions[j].curve.is_some() {
                                        " on its own amplitude"
                                    } else {
                                        ""
                                    },
                                ),
                            ));
                        }
                        continue;
                    }
                    holder[d] = Some((k, value));
                    fixed[d] = true;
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

/// The load vector of the body of `recipe` that follows the steps' factor (its edge
/// loads without an amplitude, and its body force), and one part per load
/// with its own amplitude.
fn load_vector(
    recipe: &Recipe,
    model: &BodyModel,
) -> Result<(Vec<f64>, Vec<AmplitudePart>), Error> {
    let mut f = model.zero_load();
    let mut parts = Vec::new();
    for l in &recipe.loads {
        let t: TractionFn = match l.traction {
            Traction::Pressure(pr) => Box::new(move |_, n| [-pr * n[0], -pr * n[1]]),
            Traction::Uniform(t) => Box::new(move |_, _| t),
            Traction::Quadratic(tp) => Box::new(move |x, _| tp.at(x)),
        };
        match &l.curve {
            None => model.add_traction(&mut f, &l.edge, &*t)?,
            Some(curve) => {
                let mut own = model.zero_load();
                model.add_traction(&mut own, &l.edge, &*t)?;
                parts.push(AmplitudePart {
                    curve: curve.clone(),
                    u: vec![0.0; own.f.len()],
                    f: own.f,
                });
            }
        }
    }
    match &recipe.body_force {
        Some((bf, None)) => f.add_body_force(&model.cells, *bf),
        Some((bf, Some(curve))) => {
            let mut own = model.zero_load();
            own.add_body_force(&model.cells, *bf);
            parts.push(AmplitudePart {
                curve: curve.clone(),
                u: vec![0.0; own.f.len()],
                f: own.f,
            });
        }
        None => {}
    }
    Ok((f.f, parts))
}

/// The edges of body `name` that an interface names.
fn contact_edges(scene: &Scene, name: &str) -> Vec<String> {
    let mut edges: Vec<String> = scene
        .interfaces
        .iter()
        .flat_map(|i| [(&i.body1, &i.edge1), (&i.body2, &i.edge2)])
        .filter(|(body, _)| body.as_str() == name)
        .map(|(_, edge)| edge.clone())
        .collect();
    edges.sort_unstable();
    edges.dedup();
    edges
}
