//! Library entry point: run a scene file and write its outputs.

use crate::error::Error;
use crate::output::{csv, vtk, write_atomic};
use crate::scene::{build_body, load_scene};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Per-body summary of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct BodySummary {
    /// Body name.
    pub name: String,
    /// Number of nodes.
    pub nodes: usize,
    /// Largest displacement magnitude.
    pub max_displacement: f64,
    /// Relative residual: `||K u - f||` on the free dofs over `||(f, K u)||` on all dofs.
    pub residual: f64,
}

/// What [`run_scene`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// One entry per body.
    pub bodies: Vec<BodySummary>,
    /// Files written.
    pub files: Vec<PathBuf>,
    /// Wall time in seconds.
    pub seconds: f64,
}

/// Runs the scene at `path` and writes `nodes.csv` and `<body>.vtk` into
/// `out_dir` (created if needed).
pub fn run_scene(path: &Path, out_dir: &Path) -> Result<RunSummary, Error> {
    let t0 = Instant::now();
    let scene = load_scene(path)?;
    let base = path.parent().unwrap_or(Path::new("."));
    if !scene.interfaces.is_empty() || !scene.rigids.is_empty() || !scene.steps.is_empty() {
        return crate::contact::run::run_contact_scene(&scene, base, out_dir);
    }
    let mut results = Vec::new();
    for i in 0..scene.bodies.len() {
        let b = build_body(&scene, i, base)?;
        let named = |e: Error| match e {
            Error::Numerical(m) => {
                Error::numerical(format!("body '{}': {m}", scene.bodies[i].name))
            }
            e => e,
        };
        let fk = b.model.factorize(b.fixed.clone()).map_err(named)?;
        let (u, residual) = fk.solve_checked(&b.f, &b.u_prescribed).map_err(named)?;
        let stress = b.model.stresses_of(&u);
        let maxu = (0..u.len() / 2)
            .map(|k| u[2 * k].hypot(u[2 * k + 1]))
            .fold(0.0, f64::max);
        results.push((
            b,
            u,
            stress,
            BodySummary {
                name: scene.bodies[i].name.clone(),
                nodes: 0,
                max_displacement: maxu,
                residual,
            },
        ));
    }
    std::fs::create_dir_all(out_dir).map_err(|e| Error::io(out_dir, e))?;
    let mut files = Vec::new();
    if scene.output.csv {
        let rows: Vec<csv::BodyResult<'_>> = results
            .iter()
            .map(|(b, u, s, _)| csv::BodyResult {
                name: &b.model.name,
                nodes: &b.model.nodes,
                u,
                stress: s,
            })
            .collect();
        let p = out_dir.join("nodes.csv");
        write_atomic(&p, csv::nodes_csv(&rows).as_bytes())?;
        files.push(p);
    }
    if scene.output.vtk {
        for (b, u, s, _) in &results {
            let p = out_dir.join(format!("{}.vtk", b.model.name));
            write_atomic(&p, vtk::model_vtk(&b.model, u, s).as_bytes())?;
            files.push(p);
        }
    }
    let bodies = results
        .into_iter()
        .map(|(b, _, _, mut s)| {
            s.nodes = b.model.nodes.len();
            s
        })
        .collect();
    Ok(RunSummary {
        bodies,
        files,
        seconds: t0.elapsed().as_secs_f64(),
    })
}
