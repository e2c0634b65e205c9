//! The discretisation of a deformable body: its geometry kind's domain
//! and nodes ([`super::kinds`]), its model, supports and loads.

use std::path::Path;

use super::amplitude;
use super::kinds;
use super::schema::*;
use crate::error::Error;
use crate::geometry::nodes;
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
    let (domain, mut set) = kinds::of(&b.geometry)
        .domain_and_nodes(base)
        .map_err(wrap)?;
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
    let model = BodyModel::with_subcell_weight(
        &b.name,
        domain,
        set.points,
        b.material.material(),
        scene.analysis.plane.mode(),
        rpim.params(),
        rpim.subcell_weight,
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
