//! The one driver of every scene, elastic or with contact: a scene in, one
//! [`Results`] value out ([`simulate`]), written by one writer
//! ([`write::write_results`]).
//!
//! A scene without interfaces, rigid bodies or `[[step]]` tables is solved
//! body by body (`K u = f`, Eq. 4.18); any of those makes it a load-step
//! run (`stepping::solve_steps`): the condensed LCP per step, the
//! debonding loop and, for suspended bodies, the alpha_sd fixed point
//! ([`suspension`]).

mod detection;
mod dump;
mod equilibrium;
mod free_rigid;
mod hertz;
pub mod linear_solver;
pub mod master_end;
mod overlap;
mod pair_results;
mod pairing;
pub(crate) mod progress;
pub mod resources;
mod rigid_hold;
mod rigid_loads;
mod setup;
mod step_checks;
pub(crate) mod stepping;
pub(crate) mod summary;
pub mod suspension;
pub(crate) mod verify;
pub mod volume;
pub mod write;

use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use crate::contact::record::PairRecord;
use crate::error::Error;
use crate::mechanics::FactorSize;
use crate::output::dir::OutputDir;
use crate::scene::{load_scene, BuiltBody, LinearSolverChoice, Problem, Scene};

pub use equilibrium::EQUILIBRIUM_RTOL;
pub use progress::{Progress, Silent};
pub use summary::{
    BodySummary, Effects, InterfaceProfile, InterfaceSummary, LinearSolverReport, MemoryReport,
    RunSummary, StageTimes, StepSummary, Summary,
};
pub use suspension::MAX_SD_PASSES;

/// Settings of a run that are not part of the scene.
#[derive(Clone)]
pub struct SimulationOptions {
    /// Overrides the scene's `contact.alpha_sd` (Eq. 4.20).
    pub alpha_sd: Option<f64>,
    /// Passes of the alpha_sd fixed point at most.
    pub max_sd_passes: usize,
    /// Memory limit in bytes for the resource guard (none: the memory
    /// available on this machine; see [`resources`]).
    pub max_memory: Option<f64>,
    /// Told of the stages and steps as they run.
    pub progress: Arc<dyn Progress>,
    /// Write each step's condensed contact LCP (its last solve) into this
    /// directory as `step<k>.dat`, Siconos dense format, and the failing
    /// step's as `step<k>-failed.dat` (`--dump-lcp`); the directory has the
    /// rules of an output directory ([`OutputDir`]).
    pub dump_lcp: Option<std::path::PathBuf>,
    /// Accept a `dump_lcp` directory that holds files lcrpim did not write
    /// (`--force`).
    pub dump_lcp_force: bool,
    /// Turns the warm start of the load steps' LCP solves off, whatever
    /// the scene's `[contact] warm_start` says (`--no-warm-start`).
    pub no_warm_start: bool,
}

impl std::fmt::Debug for SimulationOptions {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SimulationOptions")
            .field("alpha_sd", &self.alpha_sd)
            .field("max_sd_passes", &self.max_sd_passes)
            .field("max_memory", &self.max_memory)
            .field("dump_lcp", &self.dump_lcp)
            .field("dump_lcp_force", &self.dump_lcp_force)
            .field("no_warm_start", &self.no_warm_start)
            .finish_non_exhaustive()
    }
}

impl Default for SimulationOptions {
    fn default() -> Self {
        Self {
            alpha_sd: None,
            max_sd_passes: MAX_SD_PASSES,
            max_memory: None,
            progress: Arc::new(Silent),
            dump_lcp: None,
            dump_lcp_force: false,
            no_warm_start: false,
        }
    }
}

/// Everything a run computed, in memory.
#[derive(Debug, Clone)]
pub struct Results {
    /// The summary written to `summary.json`.
    pub summary: Summary,
    /// `[step][interface][pair]`.
    pub pairs: Vec<Vec<Vec<PairRecord>>>,
    /// Final total displacement per deformable body.
    pub u: Vec<Vec<f64>>,
    /// `[step][body]`: total displacement per deformable body after each step.
    pub u_steps: Vec<Vec<Vec<f64>>>,
    /// Per body, its relative equilibrium residual after the last step
    /// (see [`BodySummary::residual`]).
    pub residuals: Vec<f64>,
    /// Whether the run went through load steps (per-step outputs are
    /// written).
    pub stepped: bool,
    /// The bodies, for the outputs.
    pub bodies: Vec<BuiltBody>,
}

impl Results {
    /// Per body: name, nodes, largest displacement, residual.
    pub fn body_summaries(&self) -> Vec<BodySummary> {
        self.bodies
            .iter()
            .zip(&self.u)
            .zip(&self.residuals)
            .map(|((b, u), &residual)| BodySummary {
                name: b.model.name.clone(),
                nodes: b.model.nodes.len(),
                max_displacement: (0..u.len() / 2)
                    .map(|k| u[2 * k].hypot(u[2 * k + 1]))
                    .fold(0.0, f64::max),
                residual,
            })
            .collect()
    }
}

/// The scene's length scale: the largest bounding-box diagonal of its
/// bodies.
pub(crate) fn length_scale(bodies: &[BuiltBody]) -> f64 {
    bodies
        .iter()
        .map(|b| {
            let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
            for p in &b.model.nodes {
                for k in 0..2 {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
            (hi[0] - lo[0]).hypot(hi[1] - lo[1])
        })
        .fold(0.0, f64::max)
}

/// Solves `scene` (node files relative to `base`) without writing files.
pub fn simulate(scene: &Scene, base: &Path) -> Result<Results, Error> {
    simulate_with(scene, base, &SimulationOptions::default())
}

/// As [`simulate`] with options.
pub fn simulate_with(
    scene: &Scene,
    base: &Path,
    options: &SimulationOptions,
) -> Result<Results, Error> {
    let problem = Problem::from_scene(scene, base)?;
    let estimate = resources::check(&problem, options.max_memory)?;
    simulate_estimated(&problem, options, &estimate)
}

/// As [`simulate_with`], for a scene whose estimate `estimate` passed the
/// resource guard.
fn simulate_estimated(
    problem: &Problem,
    options: &SimulationOptions,
    estimate: &resources::Estimate,
) -> Result<Results, Error> {
    // Opened (checked, locked) before the work starts.
    let dump = match &options.dump_lcp {
        Some(d) => {
            let out = OutputDir::open(d, options.dump_lcp_force)?;
            for note in out.stale_notes() {
                options.progress.note(&note);
            }
            Some(out)
        }
        None => None,
    };
    let mut times = StageTimes::default();
    let t = Instant::now();
    let nodes: u64 = estimate.bodies.iter().map(|b| b.nodes).sum();
    options.progress.stage(
        "bodies",
        &format!(
            "{} bodies, about {nodes} nodes (estimated memory {} of {})",
            problem.bodies.len(),
            resources::human_bytes(estimate.bytes),
            resources::human_bytes(estimate.limit)
        ),
    );
    let built: Vec<BuiltBody> = (0..problem.bodies.len())
        .map(|i| problem.build_body(i))
        .collect::<Result<_, _>>()?;
    times.bodies = t.elapsed().as_secs_f64();
    let mut guard = resources::Guard::new(estimate);
    let mut results = if problem.has_load_steps() {
        stepping::solve_steps(problem, built, options, times, dump, &mut guard)?
    } else {
        let results = solve_elastic(problem, built, times, options.progress.as_ref(), &mut guard)?;
        // No LCP to dump: an empty manifest.
        if let Some(d) = dump {
            d.commit()?;
        }
        results
    };
    results.summary.schema_version = summary::SUMMARY_SCHEMA_VERSION;
    results.summary.units = problem.units.clone();
    results.summary.bodies = results.body_summaries();
    results.summary.memory = guard.report();
    Ok(results)
}

/// A scene without contact or steps: each body on its own, `K u = f`.
fn solve_elastic(
    problem: &Problem,
    built: Vec<BuiltBody>,
    mut times: StageTimes,
    progress: &dyn Progress,
    guard: &mut resources::Guard,
) -> Result<Results, Error> {
    progress.stage("factorisation", "K u = f per body");
    let t = Instant::now();
    let mut u_bodies = Vec::new();
    let mut ku_bodies = Vec::new();
    let mut residuals = Vec::new();
    let mut loads = Vec::new();
    let mut solvers = Vec::new();
    for (i, b) in built.iter().enumerate() {
        let named = |e: Error| match e {
            Error::Numerical(m) => {
                Error::numerical(format!("body '{}': {m}", problem.bodies[i].name))
            }
            e => e,
        };
        let (f, up) = (b.load_at(0, 1.0), b.prescribed_at(0, 1.0));
        // Each body's factor is dropped before the next one's.
        let method = guard.early().bodies[i].linear_solver;
        let mut check = |size| guard.before_numeric(&[(i, size)]);
        let direct = |check: &mut dyn FnMut(FactorSize) -> Result<(), Error>| {
            let fk = b
                .model
                .factorize_checked(b.fixed.clone(), check)
                .map_err(named)?;
            let (u, residual) = fk
                .solve_checked(&f, &up)
                .map_err(|e| named(b.model.explain_near_singular(e)))?;
            let ku = fk.stiffness().mul_vec(&u);
            let report = summary::LinearSolverReport::of(&b.model.name, &fk);
            Ok::<_, Error>((u, ku, residual, report))
        };
        let iterative = |check: &mut dyn FnMut(FactorSize) -> Result<(), Error>| {
            let k = b
                .model
                .iterative_checked(b.fixed.clone(), check)
                .map_err(named)?;
            let (u, ku, residual, report) = k.solve_checked(&f, &up).map_err(named)?;
            let report = summary::LinearSolverReport::of_iterative(&b.model.name, &k, report);
            Ok::<_, Error>((u, ku, residual, report))
        };
        let (u, ku, residual, report) = match method {
            linear_solver::LinearMethod::Direct => direct(&mut check)?,
            linear_solver::LinearMethod::Iterative => match iterative(&mut check) {
                Ok(x) => x,
                // `auto` chose them: where they fail (a preconditioner that
                // is not definite, no convergence), the Cholesky decides,
                // and the summary says why.
                Err(Error::Numerical(why)) if problem.linear_solver == LinearSolverChoice::Auto => {
                    let (u, ku, residual, mut report) = direct(&mut check)?;
                    report.fallback = Some(why);
                    (u, ku, residual, report)
                }
                Err(e) => return Err(e),
            },
        };
        ku_bodies.push(ku);
        solvers.push(report);
        u_bodies.push(u);
        loads.push(f);
        residuals.push(residual);
    }
    times.steps = t.elapsed().as_secs_f64();
    let mut checks = verify::StepChecks::default();
    let mut scales = verify::CheckScales::new(built.len());
    for (i, (b, u)) in built.iter().zip(&u_bodies).enumerate() {
        let no_contact = vec![0.0; u.len()];
        let ku = &ku_bodies[i];
        let travel = u.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        verify::check_balance(
            &mut checks,
            (b, i),
            (u, ku, travel),
            &loads[i],
            &no_contact,
            &mut scales,
        );
    }
    // Bodies with no interface between them may still pass through each
    // other: the geometric check looks at every pair of bodies.
    if built.len() + problem.rigids.len() > 1 {
        for u in &u_bodies {
            scales.include_deformation(&equilibrium::without_translation(u));
        }
        let outlines = overlap::SceneOutlines::new(problem, &built)?;
        let models: Vec<&crate::model::BodyModel> = built.iter().map(|b| &b.model).collect();
        checks.overlap = outlines.check((&models, &u_bodies), length_scale(&built), &scales);
    }
    let failures = checks.failures();
    if !failures.is_empty() {
        return Err(Error::Check { step: 1, failures });
    }
    let summary = Summary {
        effects: Effects {
            steps: 1,
            ..Effects::default()
        },
        solver: problem.contact.solver.clone(),
        lcp_rows: 0,
        interfaces: Vec::new(),
        steps: vec![StepSummary {
            step: 1,
            factor: 1.0,
            lcp: None,
            sd_passes: 1,
            detection_passes: 1,
            pairs: Vec::new(),
            sd_converged: true,
            normal_force: Vec::new(),
            tangential_force: Vec::new(),
            states: Default::default(),
            profiles: Vec::new(),
            checks,
            equilibrium_residual: residuals.iter().copied().fold(0.0, f64::max),
            rigid_bodies: Vec::new(),
        }],
        stage_seconds: times,
        alpha_sd: None,
        accept_residual: None,
        linear_solver: solvers,
        ..Summary::default()
    };
    Ok(Results {
        summary,
        pairs: vec![Vec::new()],
        u_steps: vec![u_bodies.clone()],
        u: u_bodies,
        residuals,
        stepped: false,
        bodies: built,
    })
}

/// Whether `a` and `b` name one directory (both existing).
fn same_directory(a: &Path, b: &Path) -> bool {
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

/// How a run treats its output directory, and the simulation's options.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Write into a directory that holds files lcrpim did not write (see
    /// [`OutputDir::open`]).
    pub force: bool,
    /// The limits of the output volume guard ([`volume`]).
    pub volume: volume::VolumeLimits,
    /// The simulation's options.
    pub simulation: SimulationOptions,
}

/// Runs the scene at `path` and writes its outputs into `out_dir` (created
/// if needed): `nodes.csv`, the ParaView files (`<body>_step<k>.vtu`,
/// `results.pvd`), `summary.json`, and with load steps the per-step files
/// (see [`write::write_results`]).
pub fn run_scene(path: &Path, out_dir: &Path) -> Result<RunSummary, Error> {
    run_scene_with(path, out_dir, &RunOptions::default())
}

/// As [`run_scene`] with options.
pub fn run_scene_with(
    path: &Path,
    out_dir: &Path,
    options: &RunOptions,
) -> Result<RunSummary, Error> {
    let t0 = Instant::now();
    let scene = load_scene(path)?;
    let base = path.parent().unwrap_or(Path::new("."));
    let mut summary = run_with(&scene, base, out_dir, options)?;
    summary.seconds = t0.elapsed().as_secs_f64();
    Ok(summary)
}

/// As [`run_scene`] for a scene already read (node files relative to
/// `base`).
pub fn run(scene: &Scene, base: &Path, out_dir: &Path) -> Result<RunSummary, Error> {
    run_with(scene, base, out_dir, &RunOptions::default())
}

/// As [`run`] with options.
pub fn run_with(
    scene: &Scene,
    base: &Path,
    out_dir: &Path,
    options: &RunOptions,
) -> Result<RunSummary, Error> {
    let t0 = Instant::now();
    let progress = &options.simulation.progress;
    let out = OutputDir::open(out_dir, options.force)?;
    for note in out.stale_notes() {
        progress.note(&note);
    }
    if let Some(d) = &options.simulation.dump_lcp {
        if same_directory(d, out_dir) {
            return Err(Error::Output {
                path: d.clone(),
                message: "--dump-lcp names the --out directory: give the LCPs a directory \
                          of their own"
                    .into(),
            });
        }
    }
    let problem = Problem::from_scene(scene, base)?;
    let estimate = resources::check(&problem, options.simulation.max_memory)?;
    volume::check(&problem, &estimate, out_dir, &options.volume)?;
    let mut results = simulate_estimated(&problem, &options.simulation, &estimate)?;
    progress.stage("output", &out_dir.display().to_string());
    let files = write::write_results(&problem, &mut results, out)?;
    let summary = &results.summary;
    Ok(RunSummary {
        bodies: results.body_summaries(),
        files,
        seconds: t0.elapsed().as_secs_f64(),
        stages: summary.stage_seconds.clone(),
        lcp_rows: summary.lcp_rows,
        steps: summary.steps.len(),
        pivots: summary
            .steps
            .iter()
            .filter_map(|s| s.lcp.as_ref().map(|l| l.pivots))
            .sum(),
        memory: summary.memory.clone(),
    })
}
