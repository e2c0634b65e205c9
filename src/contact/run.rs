//! Running a scene with contact: bodies, pairs, load steps, outputs.
//!
//! Stages: build the deformable bodies (cells, shape functions, `K`),
//! factorise each `K` once (faer sparse Cholesky), build the point-pairs of
//! every interface, compute `K^-1 G^T` and `S` once, then per load step solve
//! the condensed LCP (with the debonding loop) and write the outputs.
//!
//! Suspended bodies (supports that leave rigid-body modes `R` free) get the
//! Eq. 4.20 regularisation `alpha_sd E A_j` on node `j`'s diagonal (the
//! nodal shape functions are Kronecker deltas, so `N_j^T N_j` at node `j` is
//! the identity on its two unknowns), which makes `K_sd` factorisable. The
//! free modes are then removed exactly (`ContactModel::with_rigid_modes`):
//! the body's flexibility only ever sees loads balanced against `R`, the
//! contact must balance the rest (`R^T (F + C tau) = 0`), and the modes'
//! amplitude comes from the closed pairs. What remains of `alpha_sd` is an
//! `O(alpha_sd)` softening of the elastic part; the step is repeated with
//! the spring forces `alpha_sd E A u_perp` of the previous pass added to the
//! load, a fixed point of `K u = F + C tau`, which converges at the rate
//! `alpha_sd E A / E` in a few passes. The results agree to round-off for
//! every `alpha_sd` in the paper's range 1e-5 .. 1e-10.
#![allow(non_snake_case)]

use std::path::Path;
use std::rc::Rc;
use std::time::Instant;

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use crate::contact::pairs::{build_pairs, ContactPair, Side};
use crate::contact::{law::InterfaceLaw, solver::solver_by_name};
use crate::contact::{
    BlockFlexibility, ContactDriver, ContactModel, Flexibility, LcpReport, StepLoad,
};
use crate::error::Error;
use crate::geometry::{Domain, Loop};
use crate::mechanics::FactorizedStiffness;
use crate::output::{csv, vtk, write_atomic};
use crate::run::{BodySummary, RunSummary};
use crate::scene::contact::{RigidSpec, DEFAULT_ALPHA_SD};
use crate::scene::{build_body, BuiltBody, Scene};

/// A tangent component below this counts as zero when deciding whether the
/// supports fix a node's tangential motion.
pub const TANGENT_FIXED_TOL: f64 = 1e-12;

/// A run fails when a step's relative equilibrium residual
/// `||K u - F - C tau|| / ||(F, C tau)||` over the free unknowns exceeds
/// this: its results would be wrong, so none are written.
pub const EQUILIBRIUM_RTOL: f64 = 1e-8;

/// Passes of the alpha_sd fixed point at most.
pub const MAX_SD_PASSES: usize = 8;
/// The alpha_sd fixed point stops when the displacement increment changes
/// by less than this, relative to its size.
pub const SD_RTOL: f64 = 1e-9;

/// A body's factorisation as a [`Flexibility`] (fixed unknowns give zero).
/// For a suspended body, `proj = (R, D R (R^T D R)^-1)` makes it
/// `F_perp = K_sd^-1 (I - D R (R^T D R)^-1 R^T)` (see
/// `ContactModel::with_rigid_modes`).
struct BodyFlex(
    Rc<FactorizedStiffness>,
    Option<(DMatrix<f64>, DMatrix<f64>)>,
);

impl Flexibility for BodyFlex {
    fn ndof(&self) -> usize {
        self.0.ndof()
    }
    fn solve_in_place(&self, rhs: &mut DMatrix<f64>) {
        if let Some((R, DRW)) = &self.1 {
            let rt = R.transpose() * &*rhs;
            *rhs -= DRW * rt;
        }
        let (n, m) = rhs.shape();
        let mut x = faer::Mat::<f64>::from_fn(n, m, |i, j| rhs[(i, j)]);
        self.0.solve_in_place(x.as_mut());
        for j in 0..m {
            for i in 0..n {
                rhs[(i, j)] = x[(i, j)];
            }
        }
        if let Some((R, DRW)) = &self.1 {
            // Exactly, R^T D u = 0. The solve's round-off error, amplified
            // by cond(K_sd) ~ 1 / alpha_sd, lies along the soft modes R:
            // project it out.
            let c = DRW.transpose() * &*rhs;
            *rhs -= R * c;
        }
    }
}

/// Which effects a run had to model.
#[derive(Debug, Clone, Default, Serialize)]
pub struct Effects {
    /// Any contact pair.
    pub contact: bool,
    /// Some interface has `mu > 0`.
    pub friction: bool,
    /// Some interface has tangential adhesion.
    pub tangential_adhesion: bool,
    /// Some interface has normal adhesion.
    pub normal_adhesion: bool,
    /// Adhesion present: the debonding loop runs.
    pub debonding_loop: bool,
    /// Some body needed the Eq. 4.20 regularisation.
    pub suspended_regularisation: bool,
    /// Some rigid body moves.
    pub rigid_motion: bool,
    /// Number of load steps.
    pub steps: usize,
}

/// Per interface in the summary.
#[derive(Debug, Clone, Serialize)]
pub struct InterfaceSummary {
    /// Name.
    pub name: String,
    /// Point-pairs.
    pub pairs: usize,
    /// LCP rows (1 per pair frictionless, 3 otherwise).
    pub lcp_rows: usize,
    /// Pairs whose tangential row was dropped because the supports already
    /// fix their slip (e.g. on a symmetry line); they carry no shear.
    pub tangential_dropped: usize,
    /// The law.
    pub law: InterfaceLaw,
}

/// Per step in the summary.
#[derive(Debug, Clone, Serialize)]
pub struct StepSummary {
    /// Step number (1-based).
    pub step: usize,
    /// Load factor at its end.
    pub factor: f64,
    /// The LCP of the last pass.
    pub lcp: Option<LcpReport>,
    /// Passes of the alpha_sd fixed point (1 without suspended bodies).
    pub sd_passes: usize,
    /// Whether the alpha_sd fixed point met [`SD_RTOL`] within
    /// [`MAX_SD_PASSES`] (true without suspended bodies). A run whose fixed
    /// point does not converge fails, so a written summary always says true.
    pub sd_converged: bool,
    /// Total normal contact force `sum L_c tau_n` per interface.
    pub normal_force: Vec<f64>,
    /// Total tangential force `sum L_c tau_s` per interface.
    pub tangential_force: Vec<f64>,
    /// Pairs per state name.
    pub states: std::collections::BTreeMap<String, usize>,
    /// Relative equilibrium residual `||K u - F - C tau|| / ||(F, C tau, E u)||`
    /// over the free unknowns of the deformable bodies, with the
    /// unregularised `K`. A run fails when it exceeds [`EQUILIBRIUM_RTOL`].
    pub equilibrium_residual: f64,
}

/// Stage wall times in seconds.
#[derive(Debug, Clone, Default, Serialize)]
pub struct StageTimes {
    /// Cells, shape functions, stiffness assembly.
    pub bodies: f64,
    /// Sparse Cholesky factorisations.
    pub factorisation: f64,
    /// Point-pairs.
    pub pairs: f64,
    /// `K^-1 G^T`, `S` and its factorisation.
    pub condensation: f64,
    /// Load steps (LCP solves, recovery).
    pub steps: f64,
    /// Of which in the LCP solver.
    pub lcp: f64,
    /// Writing files.
    pub output: f64,
}

/// The `summary.json` of a contact run.
#[derive(Debug, Clone, Serialize)]
pub struct ContactSummary {
    /// Active effects.
    pub effects: Effects,
    /// The solver named by the scene.
    pub solver: String,
    /// LCP size of one solve (rows).
    pub lcp_rows: usize,
    /// Interfaces.
    pub interfaces: Vec<InterfaceSummary>,
    /// Steps.
    pub steps: Vec<StepSummary>,
    /// Stage times.
    pub stage_seconds: StageTimes,
    /// alpha_sd used (when a body needed it).
    pub alpha_sd: Option<f64>,
}

/// One interface's pairs after a step, for output and tests.
#[derive(Debug, Clone, Serialize)]
pub struct PairRecord {
    /// Index within its interface.
    pub pair: usize,
    /// Reference point.
    pub x: [f64; 2],
    /// Pressure (positive in compression).
    pub pressure: f64,
    /// Shear on body 2 along `s = (-n_y, n_x)`.
    pub shear: f64,
    /// Normal gap.
    pub gap: f64,
    /// Accumulated tangential slip of body 2 relative to body 1 along `s`.
    pub slip: f64,
    /// State name.
    pub state: String,
    /// Tributary length.
    pub length: f64,
}

/// Everything a contact run computed, in memory.
#[derive(Debug, Clone)]
pub struct ContactResults {
    /// The summary written to `summary.json`.
    pub summary: ContactSummary,
    /// `[step][interface][pair]`.
    pub pairs: Vec<Vec<Vec<PairRecord>>>,
    /// Final total displacement per deformable body.
    pub u: Vec<Vec<f64>>,
    /// `[step][body]`: total displacement per deformable body after each step.
    pub u_steps: Vec<Vec<Vec<f64>>>,
}

fn rigid_domain(r: &RigidSpec) -> Result<Domain, Error> {
    if let (Some(o), Some(w), Some(h)) = (r.origin, r.width, r.height) {
        let pts = vec![o, [o[0] + w, o[1]], [o[0] + w, o[1] + h], [o[0], o[1] + h]];
        let names = ["bottom", "right", "top", "left"]
            .map(String::from)
            .to_vec();
        return Domain::new(
            vec![Loop {
                points: pts,
                edge_of_segment: vec![0, 1, 2, 3],
            }],
            names,
        );
    }
    let (outer, edges) = (r.outer.clone().unwrap(), r.outer_edges.clone().unwrap());
    let mut names: Vec<String> = Vec::new();
    let ids = edges
        .iter()
        .map(|e| match names.iter().position(|n| n == e) {
            Some(i) => i,
            None => {
                names.push(e.clone());
                names.len() - 1
            }
        })
        .collect();
    Domain::new(
        vec![Loop {
            points: outer,
            edge_of_segment: ids,
        }],
        names,
    )
}

/// Relative size below which a rigid-body mode counts as untouched by the
/// supports.
pub const RIGID_MODE_RTOL: f64 = 1e-10;

/// The rigid-body modes (translations and the rotation about the centroid)
/// that the supports leave free: columns over the body's unknowns, zero on
/// the supported ones, orthonormal.
fn free_rigid_modes(nodes: &[[f64; 2]], fixed: &[bool]) -> DMatrix<f64> {
    let n = nodes.len();
    let c = nodes
        .iter()
        .fold([0.0, 0.0], |a, p| [a[0] + p[0], a[1] + p[1]]);
    let c = [c[0] / n as f64, c[1] / n as f64];
    let mut C = DMatrix::zeros(2 * n, 3);
    for (j, p) in nodes.iter().enumerate() {
        C[(2 * j, 0)] = 1.0;
        C[(2 * j + 1, 1)] = 1.0;
        C[(2 * j, 2)] = -(p[1] - c[1]);
        C[(2 * j + 1, 2)] = p[0] - c[0];
    }
    // Null space of the modes restricted to the supported unknowns.
    let mut A = DMatrix::<f64>::zeros(3, 3);
    for d in 0..2 * n {
        if fixed[d] {
            let r = C.row(d);
            A += r.transpose() * r;
        }
    }
    let scale = (0..3)
        .map(|k| C.column(k).norm_squared())
        .fold(0.0, f64::max);
    let eig = A.symmetric_eigen();
    let mut cols = Vec::new();
    for k in 0..3 {
        if eig.eigenvalues[k] <= RIGID_MODE_RTOL * scale {
            cols.push(&C * eig.eigenvectors.column(k));
        }
    }
    let mut R = DMatrix::zeros(2 * n, cols.len());
    for (k, v) in cols.iter().enumerate() {
        let mut v = v.clone();
        for d in 0..2 * n {
            if fixed[d] {
                v[d] = 0.0;
            }
        }
        R.set_column(k, &v.normalize());
    }
    R
}

/// Names the free rigid-body modes `R` (columns of [`free_rigid_modes`])
/// for an error message: "translation x", "translation y", "rotation", or
/// the mix of the three when a mode is not aligned with one of them.
fn describe_modes(nodes: &[[f64; 2]], R: &DMatrix<f64>) -> String {
    let n = nodes.len();
    let c = nodes
        .iter()
        .fold([0.0, 0.0], |a, p| [a[0] + p[0], a[1] + p[1]]);
    let c = [c[0] / n as f64, c[1] / n as f64];
    let mut names = Vec::new();
    for k in 0..R.ncols() {
        // Components along the unit translations and the rotation.
        let mut a = [0.0; 3];
        for (j, p) in nodes.iter().enumerate() {
            let (ux, uy) = (R[(2 * j, k)], R[(2 * j + 1, k)]);
            a[0] += ux;
            a[1] += uy;
            a[2] += -(p[1] - c[1]) * ux + (p[0] - c[0]) * uy;
        }
        let norm = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        let labels = ["translation x", "translation y", "rotation"];
        let main = (0..3).find(|&i| a[i].abs() >= (1.0 - 1e-9) * norm);
        names.push(match main {
            Some(i) => labels[i].to_string(),
            None => format!(
                "a mix of translation x, translation y and rotation ({:.3}, {:.3}, {:.3})",
                a[0] / norm,
                a[1] / norm,
                a[2] / norm
            ),
        });
    }
    names.join(", ")
}

fn body_index(scene: &Scene, name: &str) -> Option<usize> {
    scene.bodies.iter().position(|b| b.name == name)
}

/// Runs a scene with contact and returns the results without writing files.
pub fn solve_contact_scene(scene: &Scene, base: &Path) -> Result<ContactResults, Error> {
    solve_with_alpha(scene, base, None)
}

/// As [`solve_contact_scene`] with `alpha_sd` forced (for the independence test).
pub fn solve_with_alpha(
    scene: &Scene,
    base: &Path,
    alpha_override: Option<f64>,
) -> Result<ContactResults, Error> {
    solve_with_sd_passes(scene, base, alpha_override, MAX_SD_PASSES)
}

/// As [`solve_with_alpha`] with the cap on the alpha_sd fixed point's passes
/// (default [`MAX_SD_PASSES`]); a test lowers it to see the failure.
pub fn solve_with_sd_passes(
    scene: &Scene,
    base: &Path,
    alpha_override: Option<f64>,
    max_sd_passes: usize,
) -> Result<ContactResults, Error> {
    let mut times = StageTimes::default();
    let t = Instant::now();
    let built: Vec<BuiltBody> = (0..scene.bodies.len())
        .map(|i| build_body(scene, i, base))
        .collect::<Result<_, _>>()?;
    let rigid: Vec<Domain> = scene
        .rigids
        .iter()
        .map(rigid_domain)
        .collect::<Result<_, _>>()?;
    times.bodies = t.elapsed().as_secs_f64();

    // Factorise, regularising suspended bodies (Eq. 4.20).
    let t = Instant::now();
    let alpha = alpha_override
        .or(scene.contact.alpha_sd)
        .unwrap_or(DEFAULT_ALPHA_SD);
    let mut offsets = Vec::new();
    let mut ndof = 0;
    let mut facs = Vec::new();
    let mut sd_diag: Vec<f64> = Vec::new();
    let mut any_sd = false;
    let mut projections = Vec::new();
    let mut modes = Vec::new();
    for b in &built {
        offsets.push(ndof);
        ndof += b.model.ndof();
        let mut k = b.model.stiffness();
        let mut diag = vec![0.0; b.model.ndof()];
        let R = free_rigid_modes(&b.model.nodes, &b.fixed);
        let suspended = R.ncols() > 0;
        if suspended {
            any_sd = true;
            for (j, c) in b.model.cells.cells.iter().enumerate() {
                let v = alpha * b.model.material.E * c.area;
                diag[2 * j] = v;
                diag[2 * j + 1] = v;
            }
            let areas: Vec<f64> = b.model.cells.cells.iter().map(|c| c.area).collect();
            k.add_suspension(alpha, b.model.material.E, &areas);
        }
        if suspended {
            let D = DVector::from_column_slice(&diag);
            let DR = DMatrix::from_fn(R.nrows(), R.ncols(), |i, j| D[i] * R[(i, j)]);
            let W = (R.transpose() * &DR)
                .try_inverse()
                .ok_or_else(|| Error::numerical("R^T D R is singular"))?;
            projections.push(Some((R.clone(), DR * W)));
        } else {
            projections.push(None);
        }
        modes.push(R);
        sd_diag.extend(diag);
        facs.push(Rc::new(FactorizedStiffness::new(k, b.fixed.clone())?));
    }
    times.factorisation = t.elapsed().as_secs_f64();

    // Point-pairs.
    let t = Instant::now();
    let side = |name: &str| -> Side<'_> {
        match body_index(scene, name) {
            Some(i) => Side::Deformable {
                body: &built[i].model,
                dof_offset: offsets[i],
            },
            None => {
                let r = scene
                    .rigids
                    .iter()
                    .position(|r| r.name == name)
                    .expect("validated");
                Side::Rigid { domain: &rigid[r] }
            }
        }
    };
    let mut ifaces: Vec<Vec<ContactPair>> = Vec::new();
    for it in &scene.interfaces {
        let law = InterfaceLaw {
            mu: it.mu,
            a_n: it.a_n,
            a_s: it.a_s,
        };
        let pairs = build_pairs(
            side(&it.body1),
            &it.edge1,
            side(&it.body2),
            &it.edge2,
            law,
            it.gap,
            it.max_gap.unwrap_or(f64::INFINITY),
        )
        .map_err(|e| Error::scene(format!("interface '{}'", it.name), e.to_string()))?;
        ifaces.push(pairs);
    }
    times.pairs = t.elapsed().as_secs_f64();

    // A suspended body must be held by some pair: otherwise nothing fixes
    // its free modes (and Eq. 4.20 alone would give an alpha_sd-sized answer).
    for (i, b) in built.iter().enumerate() {
        if modes[i].ncols() == 0 {
            continue;
        }
        let name = &scene.bodies[i].name;
        let held: usize = scene
            .interfaces
            .iter()
            .zip(&ifaces)
            .filter(|(it, _)| &it.body1 == name || &it.body2 == name)
            .map(|(_, p)| p.len())
            .sum();
        if held == 0 {
            return Err(Error::scene(
                format!("body[{i}] '{name}'"),
                format!(
                    "the supports leave its rigid-body modes free ({}) and no contact pair \
                     holds it: add a support or an interface",
                    describe_modes(&b.model.nodes, &modes[i])
                ),
            ));
        }
    }

    let t = Instant::now();
    // A slave node whose tangential motion the supports fix leaves the shear
    // to the support: mark its pair normal-only.
    for (it, pairs) in scene.interfaces.iter().zip(ifaces.iter_mut()) {
        for p in pairs.iter_mut() {
            let slave = if p.slave_is_body2 {
                &it.body2
            } else {
                &it.body1
            };
            let Some(bi) = body_index(scene, slave) else {
                continue;
            };
            let fixed = &built[bi].fixed;
            let j = p.slave_node as usize;
            let s = [-p.normal[1], p.normal[0]];
            let free_x = !fixed[2 * j] && s[0].abs() > TANGENT_FIXED_TOL;
            let free_y = !fixed[2 * j + 1] && s[1].abs() > TANGENT_FIXED_TOL;
            p.rows.tangential_fixed = !(free_x || free_y);
        }
    }
    let rows: Vec<_> = ifaces.iter().flatten().map(|p| p.rows.clone()).collect();
    let flex = BlockFlexibility::new(
        facs.iter()
            .zip(&projections)
            .map(|(f, p)| Box::new(BodyFlex(f.clone(), p.clone())) as Box<dyn Flexibility>)
            .collect(),
    );
    // The free rigid-body modes of all bodies, as global columns.
    let r_total: usize = modes.iter().map(|m| m.ncols()).sum();
    let mut R_global = DMatrix::zeros(ndof, r_total);
    let mut col = 0;
    for (i, m) in modes.iter().enumerate() {
        R_global
            .view_mut((offsets[i], col), (m.nrows(), m.ncols()))
            .copy_from(m);
        col += m.ncols();
    }
    let body_flex: Vec<BodyFlex> = facs
        .iter()
        .zip(&projections)
        .map(|(f, p)| BodyFlex(f.clone(), p.clone()))
        .collect();
    // Name the suspended bodies and their free modes: when the pairs do not
    // hold them, the condensation's error alone cannot say which body.
    let suspended: Vec<String> = built
        .iter()
        .enumerate()
        .filter(|(i, _)| modes[*i].ncols() > 0)
        .map(|(i, b)| {
            format!(
                "body[{i}] '{}' ({})",
                scene.bodies[i].name,
                describe_modes(&b.model.nodes, &modes[i])
            )
        })
        .collect();
    let model =
        ContactModel::with_rigid_modes(Box::new(flex), rows, Some(R_global)).map_err(|e| {
            let held = if suspended.is_empty() {
                String::new()
            } else {
                format!("; suspended: {}", suspended.join(", "))
            };
            Error::numerical(format!("contact condensation: {e}{held}"))
        })?;
    times.condensation = t.elapsed().as_secs_f64();
    let layout_rows = model.lcp_rows();
    let mut driver = ContactDriver::new(model);

    let solver = solver_by_name(&scene.contact.solver)
        .map_err(|e| Error::scene("contact.solver", e.to_string()))?;
    let qp = lcp::QpSolver::default();
    let cross: Option<&dyn lcp::LcpSolver> = if scene.contact.qp_cross_check {
        Some(&qp)
    } else {
        None
    };

    let steps: Vec<(f64, Vec<crate::scene::contact::RigidMove>)> = if scene.steps.is_empty() {
        vec![(1.0, vec![])]
    } else {
        scene
            .steps
            .iter()
            .map(|s| (s.factor, s.moves.clone()))
            .collect()
    };
    let t = Instant::now();
    let mut prev_factor = 0.0;
    let mut step_summaries = Vec::new();
    let mut records = Vec::new();
    let mut u_steps = Vec::new();
    let mut lcp_seconds = 0.0;
    let f_total: Vec<f64> = built.iter().flat_map(|b| b.f.iter().copied()).collect();
    let sd = DVector::from_vec(sd_diag);
    for (k, (factor, moves)) in steps.iter().enumerate() {
        let df = factor - prev_factor;
        prev_factor = *factor;
        // Rigid motions as local gap increments per pair.
        let mut rigid_gap = Vec::new();
        for (ii, it) in scene.interfaces.iter().enumerate() {
            let d = |name: &str| {
                moves
                    .iter()
                    .filter(|m| m.body == name)
                    .fold([0.0; 2], |a, m| {
                        [a[0] + m.displacement[0], a[1] + m.displacement[1]]
                    })
            };
            let (d1, d2) = (d(&it.body1), d(&it.body2));
            let rel = [d2[0] - d1[0], d2[1] - d1[1]];
            for p in &ifaces[ii] {
                let n = p.normal;
                rigid_gap.push([
                    n[0] * rel[0] + n[1] * rel[1],
                    -n[1] * rel[0] + n[0] * rel[1],
                ]);
            }
        }
        let start = driver.snapshot();
        let mut extra = DVector::<f64>::zeros(ndof);
        let mut passes = 0;
        let mut last_u: Option<DVector<f64>> = None;
        let mut sd_converged = true;
        let report = loop {
            passes += 1;
            let mut force = DVector::zeros(ndof);
            let mut free = DVector::zeros(ndof);
            for (i, b) in built.iter().enumerate() {
                let o = offsets[i];
                let fb: Vec<f64> = (0..b.f.len()).map(|d| df * b.f[d] + extra[o + d]).collect();
                let up: Vec<f64> = b.u_prescribed.iter().map(|v| df * v).collect();
                if projections[i].is_some() {
                    // Unbalanced load of a suspended body: b = f - K u_p on
                    // the free unknowns, response F_perp b + u_p.
                    let kup = facs[i].stiffness().mul_vec(&up);
                    let mut bcol = DMatrix::from_fn(fb.len(), 1, |d, _| {
                        if b.fixed[d] {
                            0.0
                        } else {
                            fb[d] - kup[d]
                        }
                    });
                    for d in 0..fb.len() {
                        force[o + d] = bcol[(d, 0)];
                    }
                    body_flex[i].solve_in_place(&mut bcol);
                    for d in 0..fb.len() {
                        free[o + d] = if b.fixed[d] { up[d] } else { bcol[(d, 0)] };
                    }
                } else {
                    let ub = facs[i].solve(&fb, &up);
                    for d in 0..fb.len() {
                        force[o + d] = fb[d];
                        free[o + d] = ub[d];
                    }
                }
            }
            let load = StepLoad {
                force,
                rigid_gap: rigid_gap.clone(),
                free_response: Some(free),
            };
            let r = driver
                .step(&load, solver.as_ref(), cross)
                .map_err(|e| Error::numerical(format!("step {}: {e}", k + 1)))?;
            if !any_sd {
                break r;
            }
            let done = last_u.as_ref().is_some_and(|lu| {
                (&r.u_increment - lu).amax()
                    <= SD_RTOL * r.u_increment.amax().max(f64::MIN_POSITIVE)
            });
            if done {
                break r;
            }
            if passes >= max_sd_passes {
                sd_converged = false;
                break r;
            }
            // Spring forces of the elastic part only: the free rigid-body
            // motion R c is exact and loads no spring (K R = 0).
            let mut u_perp = r.u_increment.clone();
            for (i, p) in projections.iter().enumerate() {
                if let Some((R, DRW)) = p {
                    let o = offsets[i];
                    let n_b = R.nrows();
                    let ub = u_perp.rows(o, n_b).clone_owned();
                    let c = DRW.transpose() * &ub;
                    u_perp.rows_mut(o, n_b).copy_from(&(ub - R * c));
                }
            }
            extra = sd.component_mul(&u_perp);
            last_u = Some(r.u_increment.clone());
            driver.restore(start.clone());
        };
        if !sd_converged {
            return Err(Error::numerical(format!(
                "step {}: the alpha_sd fixed point did not converge to {SD_RTOL:e} in \
                 {max_sd_passes} passes (alpha_sd = {alpha:e}; a smaller alpha_sd converges faster)",
                k + 1
            )));
        }
        if let Some(l) = &report.lcp {
            lcp_seconds += l.seconds;
        }
        // Records and forces per interface.
        let mut off = 0;
        let mut step_records = Vec::new();
        let mut nf = Vec::new();
        let mut tf = Vec::new();
        let mut states = std::collections::BTreeMap::new();
        let mut fc = DVector::<f64>::zeros(ndof);
        for pairs in &ifaces {
            let mut recs = Vec::new();
            let (mut sn, mut st) = (0.0, 0.0);
            for (j, p) in pairs.iter().enumerate() {
                let r = report.pairs[off + j];
                sn += p.rows.length * r.pressure;
                st += p.rows.length * r.shear;
                for &(d, v) in &p.rows.normal {
                    fc[d] += p.rows.length * r.pressure * v;
                }
                for &(d, v) in &p.rows.tangential {
                    fc[d] += p.rows.length * r.shear * v;
                }
                *states.entry(r.state.as_str().to_string()).or_insert(0) += 1;
                recs.push(PairRecord {
                    pair: j,
                    x: p.x,
                    pressure: r.pressure,
                    shear: r.shear,
                    gap: r.gap,
                    slip: r.slip,
                    state: r.state.as_str().to_string(),
                    length: p.rows.length,
                });
            }
            off += pairs.len();
            nf.push(sn);
            tf.push(st);
            step_records.push(recs);
        }
        // Equilibrium with the unregularised K: K u - F - C tau on free dofs.
        let mut r2 = 0.0;
        let mut s2 = 0.0;
        for (i, b) in built.iter().enumerate() {
            let o = offsets[i];
            let u: Vec<f64> = (0..b.model.ndof()).map(|d| driver.u[o + d]).collect();
            let k0 = b.model.stiffness();
            let ku = k0.mul_vec(&u);
            let E = b.model.material.E;
            for d in 0..u.len() {
                if !b.fixed[d] {
                    let f = factor * f_total[o + d];
                    r2 += (ku[d] - f - fc[o + d]).powi(2);
                    // E u_d: the size of K u (2-D stiffness entries scale
                    // with E whatever the mesh), so that a step whose loads
                    // all vanish (a debonded body moved rigidly) is judged
                    // against its motion, not against round-off.
                    s2 += f * f + fc[o + d].powi(2) + (E * u[d]).powi(2);
                }
            }
        }
        let equilibrium_residual = if s2 > 0.0 {
            (r2 / s2).sqrt()
        } else {
            r2.sqrt()
        };
        if equilibrium_residual.is_nan() || equilibrium_residual > EQUILIBRIUM_RTOL {
            return Err(Error::numerical(format!(
                "step {}: relative equilibrium residual {equilibrium_residual:.3e} exceeds \
                 {EQUILIBRIUM_RTOL:e}; no results are written",
                k + 1
            )));
        }
        step_summaries.push(StepSummary {
            step: k + 1,
            factor: *factor,
            lcp: report.lcp.clone(),
            sd_passes: passes,
            sd_converged,
            normal_force: nf,
            tangential_force: tf,
            states,
            equilibrium_residual,
        });
        records.push(step_records);
        u_steps.push(
            (0..built.len())
                .map(|i| {
                    (0..built[i].model.ndof())
                        .map(|d| driver.u[offsets[i] + d])
                        .collect()
                })
                .collect::<Vec<Vec<f64>>>(),
        );
    }
    times.steps = t.elapsed().as_secs_f64();
    times.lcp = lcp_seconds;

    let effects = Effects {
        contact: !ifaces.is_empty(),
        friction: scene.interfaces.iter().any(|i| i.mu > 0.0),
        tangential_adhesion: scene.interfaces.iter().any(|i| i.a_s > 0.0),
        normal_adhesion: scene.interfaces.iter().any(|i| i.a_n > 0.0),
        debonding_loop: scene.interfaces.iter().any(|i| i.a_n > 0.0 || i.a_s > 0.0),
        suspended_regularisation: any_sd,
        rigid_motion: steps.iter().any(|s| !s.1.is_empty()),
        steps: steps.len(),
    };
    let dropped = driver.model().tangential_dropped().to_vec();
    let forms = driver
        .model()
        .layout()
        .map(|l| l.forms.clone())
        .unwrap_or_default();
    let mut first = 0;
    let mut interfaces = Vec::new();
    for (it, p) in scene.interfaces.iter().zip(&ifaces) {
        let range = first..first + p.len();
        interfaces.push(InterfaceSummary {
            name: it.name.clone(),
            pairs: p.len(),
            lcp_rows: forms[range.clone()].iter().map(|f| f.rows()).sum(),
            tangential_dropped: dropped.iter().filter(|d| range.contains(d)).count(),
            law: InterfaceLaw {
                mu: it.mu,
                a_n: it.a_n,
                a_s: it.a_s,
            },
        });
        first += p.len();
    }
    let u = built
        .iter()
        .enumerate()
        .map(|(i, b)| {
            (0..b.model.ndof())
                .map(|d| driver.u[offsets[i] + d])
                .collect()
        })
        .collect();
    Ok(ContactResults {
        summary: ContactSummary {
            effects,
            solver: scene.contact.solver.clone(),
            lcp_rows: layout_rows,
            interfaces,
            steps: step_summaries,
            stage_seconds: times,
            alpha_sd: if any_sd { Some(alpha) } else { None },
        },
        pairs: records,
        u,
        u_steps,
    })
}

/// Whether `name` is a per-step output a contact run writes
/// (`contact_*_step<k>.{csv,svg}`, `nodes_step<k>.csv`, `*_step<k>.vtk`):
/// such files left by an earlier run with more steps or other interfaces
/// are removed, so the directory holds one run's results only.
fn is_step_output(name: &str) -> bool {
    let Some((stem, ext)) = name.rsplit_once('.') else {
        return false;
    };
    let Some((head, k)) = stem.rsplit_once("_step") else {
        return false;
    };
    let numbered = !k.is_empty() && k.bytes().all(|b| b.is_ascii_digit());
    numbered
        && match ext {
            "csv" => head.starts_with("contact_") || head == "nodes",
            "svg" => head.starts_with("contact_"),
            "vtk" => true,
            _ => false,
        }
}

/// Runs a contact scene and writes its outputs into `out_dir`.
///
/// Nothing is written unless the solve succeeds. The files are first
/// written into a staging directory beside `out_dir`; only when all are
/// written are the per-step outputs of earlier runs removed from `out_dir`
/// and the new files renamed into it (each rename atomic). A run that fails
/// before that point leaves `out_dir` as it was.
pub fn run_contact_scene(scene: &Scene, base: &Path, out_dir: &Path) -> Result<RunSummary, Error> {
    let t0 = Instant::now();
    let mut res = solve_contact_scene(scene, base)?;
    let t = Instant::now();
    std::fs::create_dir_all(out_dir).map_err(|e| Error::io(out_dir, e))?;
    let dir_name = out_dir
        .file_name()
        .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    let stage = out_dir.with_file_name(format!(".{dir_name}.lcrpim-{}", std::process::id()));
    if stage.exists() {
        std::fs::remove_dir_all(&stage).map_err(|e| Error::io(&stage, e))?;
    }
    std::fs::create_dir_all(&stage).map_err(|e| Error::io(&stage, e))?;
    let written = write_contact_outputs(scene, base, &stage, &mut res, t);
    let names = match written {
        Ok(n) => n,
        Err(e) => {
            let _ = std::fs::remove_dir_all(&stage);
            return Err(e);
        }
    };
    // All written: drop stale per-step outputs, then move the new ones in.
    let entries = std::fs::read_dir(out_dir).map_err(|e| Error::io(out_dir, e))?;
    for entry in entries {
        let entry = entry.map_err(|e| Error::io(out_dir, e))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if is_step_output(&name) && !names.contains(&name) {
            std::fs::remove_file(entry.path()).map_err(|e| Error::io(entry.path(), e))?;
        }
    }
    let mut files = Vec::new();
    for name in &names {
        let to = out_dir.join(name);
        std::fs::rename(stage.join(name), &to).map_err(|e| Error::io(&to, e))?;
        files.push(to);
    }
    let _ = std::fs::remove_dir_all(&stage);
    let r = res
        .summary
        .steps
        .last()
        .map_or(0.0, |s| s.equilibrium_residual);
    let bodies = scene
        .bodies
        .iter()
        .zip(&res.u)
        .map(|(b, u)| BodySummary {
            name: b.name.clone(),
            nodes: u.len() / 2,
            max_displacement: (0..u.len() / 2)
                .map(|k| u[2 * k].hypot(u[2 * k + 1]))
                .fold(0.0, f64::max),
            residual: r,
        })
        .collect();
    Ok(RunSummary {
        bodies,
        files,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// Writes every output of a solved run into `dir`; returns the file names.
fn write_contact_outputs(
    scene: &Scene,
    base: &Path,
    dir: &Path,
    res: &mut ContactResults,
    t: Instant,
) -> Result<Vec<String>, Error> {
    let mut names = Vec::new();
    let mut put = |name: String, contents: &[u8]| -> Result<(), Error> {
        write_atomic(&dir.join(&name), contents)?;
        names.push(name);
        Ok(())
    };
    for (k, step) in res.pairs.iter().enumerate() {
        for (it, recs) in scene.interfaces.iter().zip(step) {
            put(
                format!("contact_{}_step{}.csv", it.name, k + 1),
                crate::output::contact::pairs_csv(recs).as_bytes(),
            )?;
            let title = format!("{} step {}", it.name, k + 1);
            put(
                format!("contact_{}_step{}.svg", it.name, k + 1),
                crate::output::contact::pairs_svg(&title, recs).as_bytes(),
            )?;
        }
    }
    // Node CSV and VTK with the total displacements, per step and final (the
    // bodies are rebuilt for their geometry; the solve kept none alive).
    let built: Vec<BuiltBody> = (0..scene.bodies.len())
        .map(|i| build_body(scene, i, base))
        .collect::<Result<_, _>>()?;
    let nsteps = res.u_steps.len();
    for (k, us) in res.u_steps.iter().enumerate() {
        let stresses: Vec<Vec<[f64; 3]>> = built
            .iter()
            .zip(us)
            .map(|(b, u)| b.model.stresses_of(u))
            .collect();
        let last = k + 1 == nsteps;
        if scene.output.csv {
            let rows: Vec<csv::BodyResult<'_>> = built
                .iter()
                .zip(us)
                .zip(&stresses)
                .map(|((b, u), s)| csv::BodyResult {
                    name: &b.model.name,
                    nodes: &b.model.nodes,
                    u,
                    stress: s,
                })
                .collect();
            let text = csv::nodes_csv(&rows);
            put(format!("nodes_step{}.csv", k + 1), text.as_bytes())?;
            if last {
                put("nodes.csv".into(), text.as_bytes())?;
            }
        }
        if scene.output.vtk {
            for ((b, u), s) in built.iter().zip(us).zip(&stresses) {
                let text = vtk::body_vtk(&b.model.name, &b.model.cells, &b.model.nodes, u, s);
                put(
                    format!("{}_step{}.vtk", b.model.name, k + 1),
                    text.as_bytes(),
                )?;
                if last {
                    put(format!("{}.vtk", b.model.name), text.as_bytes())?;
                }
            }
        }
    }
    res.summary.stage_seconds.output = t.elapsed().as_secs_f64();
    let json = serde_json::to_string_pretty(&res.summary)
        .map_err(|e| Error::numerical(format!("summary.json: {e}")))?;
    put("summary.json".into(), json.as_bytes())?;
    Ok(names)
}
