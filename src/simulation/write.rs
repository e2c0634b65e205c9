//! The one writer of results, for every scene.
//!
//! A run owns its output directory ([`OutputDir`]): opened, checked and
//! locked before anything is solved, the files staged inside it, and put
//! in place with a manifest ([`MANIFEST`]) only when the solve and its
//! checks succeeded and every file is written. A run that fails before
//! that point leaves the directory as it was.

use std::path::PathBuf;
use std::time::Instant;

use crate::contact::record::PairRecord;
use crate::error::Error;
use crate::output::{contact as contact_out, csv, plot, vtu};
use crate::scene::Problem;
use crate::simulation::Results;

pub use crate::output::dir::{check_output_dir, OutputDir, MANIFEST};

/// Writes `results` of `scene` into `out` and commits them; returns the
/// files written.
///
/// The files: `nodes.csv` (and `nodes_step<k>.csv` with load steps); with
/// `[output] vtk`, per step `k` a `.vtu` per deformable body and rigid body
/// (`<name>_step<k>.vtu`) and per interface
/// (`contact_<interface>_step<k>.pairs.vtu`, a name no body can have, as
/// body names hold no `.`), and [`COLLECTION`] over them all; with load
/// steps, per interface `contact_<interface>_step<k>.csv` and one plot
/// `contact_<interface>.svg`; `summary.json`.
pub fn write_results(
    problem: &Problem,
    results: &mut Results,
    mut out: OutputDir,
) -> Result<Vec<PathBuf>, Error> {
    let t = Instant::now();
    write_all(problem, results, &mut out, t)?;
    out.commit()
}

/// Writes files given in memory (`(name, contents)`, plain names) into
/// `out` the way [`write_results`] writes a run, and commits them.
pub fn write_files(mut out: OutputDir, files: &[(String, Vec<u8>)]) -> Result<Vec<PathBuf>, Error> {
    for (name, contents) in files {
        out.put(name, contents)?;
    }
    out.commit()
}

/// The ParaView collection of a run.
pub const COLLECTION: &str = "results.pvd";

/// Stages every output of a solved run in `out`.
fn write_all(
    problem: &Problem,
    res: &mut Results,
    out: &mut OutputDir,
    t: Instant,
) -> Result<(), Error> {
    let dir = out.path().to_path_buf();
    let mut put = |name: String, contents: &[u8]| out.put(&name, contents);
    let in_memory = |name: &str, e: std::io::Error| Error::io(dir.join(name), e);
    let steps = problem.load_steps();
    let factor = |k: usize| steps.get(k).map_or(1.0, |s| s.0);
    if res.stepped {
        for (name, bytes) in contact_files(problem, res, &dir)? {
            put(name, &bytes)?;
        }
    }
    // Node CSV with the total displacements: per step when the run had load
    // steps, and final.
    let nsteps = res.u_steps.len();
    let mut collection = Vec::new();
    let rigid_loops: Vec<Vec<Vec<[f64; 2]>>> = if problem.output.vtk && res.stepped {
        problem
            .rigids
            .iter()
            .map(|r| r.domain.loops.iter().map(|l| l.points.clone()).collect())
            .collect()
    } else {
        Vec::new()
    };
    let mut rigid_total = vec![([0.0; 2], 0.0); rigid_loops.len()];
    for (k, us) in res.u_steps.iter().enumerate() {
        let last = k + 1 == nsteps;
        let stresses: Vec<Vec<[f64; 3]>> = res
            .bodies
            .iter()
            .zip(us)
            .map(|(b, u)| b.model.stresses_of(u))
            .collect();
        if problem.output.csv && (res.stepped || last) {
            let rows: Vec<csv::BodyResult<'_>> = res
                .bodies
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
            let bytes = csv::nodes_csv(&rows).map_err(|e| in_memory("nodes.csv", e))?;
            if res.stepped {
                put(format!("nodes_step{}.csv", k + 1), &bytes)?;
            }
            if last {
                put("nodes.csv".into(), &bytes)?;
            }
        }
        if !problem.output.vtk {
            continue;
        }
        // ParaView: one piece per body, rigid body and interface per step.
        let (step, f) = (k + 1, factor(k));
        let mut part = 0;
        let mut piece = |name: &str, file: String, p: &vtu::Piece| -> Result<(), Error> {
            put(file.clone(), vtu::vtu(p).as_bytes())?;
            collection.push(vtu::CollectionEntry {
                step,
                part,
                name: name.to_string(),
                file,
            });
            part += 1;
            Ok(())
        };
        for ((b, u), s) in res.bodies.iter().zip(us).zip(&stresses) {
            let m = &b.model;
            let strain = m.strains_of(u);
            let fields = vtu::BodyFields {
                cells: &m.cells,
                nodes: &m.nodes,
                u,
                stress: s,
                strain: &strain,
                point_values: Some(&m.strains.point_values),
                material: &m.material,
                mode: m.mode,
            };
            let p = vtu::body_piece(&fields, step, f);
            piece(&m.name, format!("{}_step{step}.vtu", m.name), &p)?;
        }
        let moves = steps.get(k).map(|s| s.1.as_slice()).unwrap_or(&[]);
        for ((r, loops), total) in problem
            .rigids
            .iter()
            .zip(&rigid_loops)
            .zip(&mut rigid_total)
        {
            for m in moves.iter().filter(|m| m.body == r.name) {
                total.0[0] += m.displacement[0];
                total.0[1] += m.displacement[1];
                total.1 += m.rotation;
            }
            // A force-controlled body's total motion, its free part solved.
            let solved = res.summary.steps.get(k).and_then(|s| {
                s.rigid_bodies
                    .iter()
                    .find(|b| b.name == r.name)
                    .map(|b| (b.displacement, b.rotation))
            });
            let (d, theta) = solved.unwrap_or(*total);
            let p = vtu::rigid_piece(loops, (d, (theta, r.reference)), step, f);
            piece(&r.name, format!("{}_step{step}.vtu", r.name), &p)?;
        }
        if res.stepped {
            let step_pairs = res.pairs.get(k).map(Vec::as_slice).unwrap_or(&[]);
            for (it, recs) in problem.interfaces.iter().zip(step_pairs) {
                let p = vtu::pairs_piece(recs, step, f);
                let name = format!("contact_{}", it.name);
                piece(&name, format!("{name}_step{step}.pairs.vtu"), &p)?;
            }
        }
    }
    if problem.output.vtk {
        put(COLLECTION.into(), vtu::pvd(&collection).as_bytes())?;
    }
    res.summary.stage_seconds.output = t.elapsed().as_secs_f64();
    let json = serde_json::to_string_pretty(&res.summary)
        .map_err(|e| Error::numerical(format!("summary.json: {e}")))?;
    put("summary.json".into(), json.as_bytes())
}

/// The contact CSVs per interface and step and each interface's plot,
/// as `(file name, contents)`.
fn contact_files(
    problem: &Problem,
    res: &Results,
    dir: &std::path::Path,
) -> Result<Vec<(String, Vec<u8>)>, Error> {
    let in_memory = |name: &str, e: std::io::Error| Error::io(dir.join(name), e);
    let steps = problem.load_steps();
    let factor = |k: usize| steps.get(k).map_or(1.0, |s| s.0);
    let mut files = Vec::new();
    for (k, step) in res.pairs.iter().enumerate() {
        for (it, recs) in problem.interfaces.iter().zip(step) {
            let name = format!("contact_{}_step{}.csv", it.name, k + 1);
            let bytes = contact_out::pairs_csv(recs).map_err(|e| in_memory(&name, e))?;
            files.push((name, bytes));
        }
    }
    for (i, it) in problem.interfaces.iter().enumerate() {
        let per_step: Vec<plot::StepPairs<'_>> = res
            .pairs
            .iter()
            .enumerate()
            .filter_map(|(k, step)| {
                let recs = step.get(i)?;
                Some(plot::StepPairs {
                    step: k + 1,
                    factor: factor(k),
                    recs,
                    hertz: hertz_curve(problem, res, i, k, recs),
                })
            })
            .collect();
        let name = format!("contact_{}.svg", it.name);
        let defaults = plot::PlotUnits::default();
        let units = plot::PlotUnits {
            length: problem.units.length.clone().unwrap_or(defaults.length),
            stress: problem.units.stress.clone().unwrap_or(defaults.stress),
        };
        let svg =
            plot::interface_svg(&it.name, &per_step, &units).map_err(|e| in_memory(&name, e))?;
        files.push((name, svg.into_bytes()));
    }
    Ok(files)
}

/// Interface `i`'s Hertz curve at step `k` (0-based) for its plot: the
/// formula's `(a, p0)` of the step's summary profile, centred at the
/// interface's declared first contact point.
fn hertz_curve(
    problem: &Problem,
    res: &Results,
    i: usize,
    k: usize,
    recs: &[PairRecord],
) -> Option<plot::HertzCurve> {
    let centre = problem.interfaces.get(i)?.hertz.as_ref()?.centre;
    let h = res
        .summary
        .steps
        .get(k)?
        .profiles
        .get(i)?
        .hertz_formula
        .as_ref()?;
    Some(plot::HertzCurve {
        centre: plot::Abscissa::of(recs).coordinate(centre),
        half_width: h.half_width,
        peak: h.peak,
    })
}
