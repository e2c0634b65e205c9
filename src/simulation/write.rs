//! The one writer of results, for every scene.
//!
//! A run owns its output directory through a manifest, [`MANIFEST`], the
//! list of the files it wrote. Before anything is solved,
//! [`check_output_dir`] accepts a directory that does not exist, is empty,
//! or holds a manifest, and refuses any other (a file, or a directory of
//! files lcrpim did not write) unless forced. Nothing is written unless the
//! solve and its checks succeeded. The files are first written into a
//! staging directory inside `out_dir` (so on its file system); only when all
//! are written are the files of the earlier run's manifest that this run
//! does not write again removed, the new files renamed in (each rename
//! atomic) and the new manifest written. A run that fails before that point
//! leaves `out_dir` as it was, and the staging directory is removed.

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::contact::profile::hertz_line_contact;
use crate::contact::record::PairRecord;
use crate::error::Error;
use crate::mechanics::PlaneMode;
use crate::output::{contact as contact_out, csv, plot, vtu, write_atomic};
use crate::scene::{load_steps, rigid_domain, Scene};
use crate::simulation::Results;

/// The manifest of a run's output directory: a JSON list of the files the
/// last run wrote there.
pub const MANIFEST: &str = ".lcrpim-manifest.json";

/// Checks, before a run, that it may write into `out_dir`: absent, empty,
/// or written by an earlier run (it holds [`MANIFEST`]); with `force`, any
/// directory. A path that is a file is always refused.
pub fn check_output_dir(out_dir: &Path, force: bool) -> Result<(), Error> {
    let refuse = |message: String| Error::Output {
        path: out_dir.to_path_buf(),
        message,
    };
    if !out_dir.exists() {
        return Ok(());
    }
    if !out_dir.is_dir() {
        return Err(refuse(
            "is not a directory: --out names the directory the results go into".into(),
        ));
    }
    if force || out_dir.join(MANIFEST).is_file() {
        return Ok(());
    }
    // A staging directory left by a run that was killed does not count.
    let mut foreign = false;
    for entry in std::fs::read_dir(out_dir).map_err(|e| Error::io(out_dir, e))? {
        let entry = entry.map_err(|e| Error::io(out_dir, e))?;
        foreign |= !is_staging(&entry.file_name().to_string_lossy());
    }
    if !foreign {
        return Ok(());
    }
    Err(refuse(format!(
        "holds files that lcrpim did not write (no {MANIFEST}): choose an empty or new \
         directory, or pass --force to write into it anyway"
    )))
}

/// Whether `name` is a staging directory of a run ([`write_results`]).
fn is_staging(name: &str) -> bool {
    name.starts_with(STAGING_PREFIX)
}

/// Whether the run that owns staging directory `name` may still be running:
/// its process exists (`/proc/<pid>`), or this cannot be known (no
/// `/proc`), in which case its directory is left alone.
fn run_is_alive(name: &str) -> bool {
    let proc = Path::new("/proc");
    match name[STAGING_PREFIX.len()..].parse::<u32>() {
        Ok(pid) if proc.is_dir() => proc.join(pid.to_string()).exists(),
        Ok(_) => true,
        Err(_) => false,
    }
}

/// Staging directories are `DIR/.lcrpim-staging-<pid>`.
const STAGING_PREFIX: &str = ".lcrpim-staging-";

/// The files the earlier run's manifest lists (none without one).
fn earlier_files(out_dir: &Path) -> Vec<String> {
    std::fs::read(out_dir.join(MANIFEST))
        .ok()
        .and_then(|b| serde_json::from_slice::<Vec<String>>(&b).ok())
        .unwrap_or_default()
        .into_iter()
        // Only plain names in the directory itself.
        .filter(|n| !n.is_empty() && !n.contains(['/', '\\']) && n != ".." && n != ".")
        .collect()
}

/// Writes `results` of `scene` into `out_dir`; returns the files written.
///
/// The files: `nodes.csv` (and `nodes_step<k>.csv` with load steps); with
/// `[output] vtk`, per step `k` a `.vtu` per deformable body and rigid body
/// (`<name>_step<k>.vtu`) and per interface
/// (`contact_<interface>_step<k>.pairs.vtu`, a name no body can have, as
/// body names hold no `.`), and [`COLLECTION`] over them all; with load
/// steps, per interface `contact_<interface>_step<k>.csv` and one plot
/// `contact_<interface>.svg`; `summary.json`.
pub fn write_results(
    scene: &Scene,
    results: &mut Results,
    out_dir: &Path,
) -> Result<Vec<PathBuf>, Error> {
    let t = Instant::now();
    std::fs::create_dir_all(out_dir).map_err(|e| Error::io(out_dir, e))?;
    let stage = out_dir.join(format!("{STAGING_PREFIX}{}", std::process::id()));
    if stage.exists() {
        std::fs::remove_dir_all(&stage).map_err(|e| Error::io(&stage, e))?;
    }
    std::fs::create_dir_all(&stage).map_err(|e| Error::io(&stage, e))?;
    let names = match write_all(scene, results, &stage, t) {
        Ok(n) => n,
        Err(e) => {
            let _ = std::fs::remove_dir_all(&stage);
            return Err(e);
        }
    };
    let committed = commit(out_dir, &stage, &names);
    let _ = std::fs::remove_dir_all(&stage);
    committed
}

/// Writes files given in memory (`(name, contents)`, plain names) into
/// `out_dir` the way [`write_results`] writes a run: staged inside
/// `out_dir`, renamed in when all are written, the earlier manifest's
/// files that are not written again removed, a new [`MANIFEST`]. Call
/// [`check_output_dir`] first.
pub fn write_files(out_dir: &Path, files: &[(String, Vec<u8>)]) -> Result<Vec<PathBuf>, Error> {
    std::fs::create_dir_all(out_dir).map_err(|e| Error::io(out_dir, e))?;
    let stage = out_dir.join(format!("{STAGING_PREFIX}{}", std::process::id()));
    if stage.exists() {
        std::fs::remove_dir_all(&stage).map_err(|e| Error::io(&stage, e))?;
    }
    std::fs::create_dir_all(&stage).map_err(|e| Error::io(&stage, e))?;
    let mut names = Vec::new();
    for (name, contents) in files {
        if name.is_empty() || name.contains(['/', '\\']) || name.starts_with('.') {
            let _ = std::fs::remove_dir_all(&stage);
            return Err(Error::Output {
                path: out_dir.join(name),
                message: "an output name must be a plain file name".into(),
            });
        }
        if let Err(e) = write_atomic(&stage.join(name), contents) {
            let _ = std::fs::remove_dir_all(&stage);
            return Err(e);
        }
        names.push(name.clone());
    }
    let committed = commit(out_dir, &stage, &names);
    let _ = std::fs::remove_dir_all(&stage);
    committed
}

/// Removes the earlier run's files that this run does not write again,
/// moves the staged files in, then records them in the manifest.
fn commit(out_dir: &Path, stage: &Path, names: &[String]) -> Result<Vec<PathBuf>, Error> {
    for old in earlier_files(out_dir) {
        let path = out_dir.join(&old);
        if !names.contains(&old) && path.is_file() {
            std::fs::remove_file(&path).map_err(|e| Error::io(&path, e))?;
        }
    }
    let mut files = Vec::new();
    for name in names {
        let to = out_dir.join(name);
        std::fs::rename(stage.join(name), &to).map_err(|e| Error::io(&to, e))?;
        files.push(to);
    }
    let manifest = serde_json::to_vec_pretty(names)
        .map_err(|e| Error::numerical(format!("{MANIFEST}: {e}")))?;
    write_atomic(&out_dir.join(MANIFEST), &manifest)?;
    // Staging directories of runs that were killed before they could
    // remove their own.
    let own = stage.file_name().map(|n| n.to_string_lossy().into_owned());
    for entry in std::fs::read_dir(out_dir).map_err(|e| Error::io(out_dir, e))? {
        let entry = entry.map_err(|e| Error::io(out_dir, e))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if is_staging(&name)
            && Some(&name) != own.as_ref()
            && entry.path().is_dir()
            && !run_is_alive(&name)
        {
            let _ = std::fs::remove_dir_all(entry.path());
        }
    }
    Ok(files)
}

/// The ParaView collection of a run.
pub const COLLECTION: &str = "results.pvd";

/// Writes every output of a solved run into `dir`; returns the file names.
fn write_all(
    scene: &Scene,
    res: &mut Results,
    dir: &Path,
    t: Instant,
) -> Result<Vec<String>, Error> {
    let mut names = Vec::new();
    let mut put = |name: String, contents: &[u8]| -> Result<(), Error> {
        write_atomic(&dir.join(&name), contents)?;
        names.push(name);
        Ok(())
    };
    let in_memory = |name: &str, e: std::io::Error| Error::io(dir.join(name), e);
    let steps = load_steps(scene);
    let factor = |k: usize| steps.get(k).map_or(1.0, |s| s.0);
    if res.stepped {
        for (k, step) in res.pairs.iter().enumerate() {
            for (it, recs) in scene.interfaces.iter().zip(step) {
                let name = format!("contact_{}_step{}.csv", it.name, k + 1);
                let bytes = contact_out::pairs_csv(recs).map_err(|e| in_memory(&name, e))?;
                put(name, &bytes)?;
            }
        }
        for (i, it) in scene.interfaces.iter().enumerate() {
            let hertz = hertz_spec_curve(scene, res, i);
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
                        hertz: hertz.as_ref().and_then(|h| h(factor(k), recs)),
                    })
                })
                .collect();
            let name = format!("contact_{}.svg", it.name);
            let defaults = plot::PlotUnits::default();
            let units = plot::PlotUnits {
                length: scene.units.length.clone().unwrap_or(defaults.length),
                stress: scene.units.stress.clone().unwrap_or(defaults.stress),
            };
            let svg = plot::interface_svg(&it.name, &per_step, &units)
                .map_err(|e| in_memory(&name, e))?;
            put(name, svg.as_bytes())?;
        }
    }
    // Node CSV with the total displacements: per step when the run had load
    // steps, and final.
    let nsteps = res.u_steps.len();
    let mut collection = Vec::new();
    let rigid_loops: Vec<Vec<Vec<[f64; 2]>>> = if scene.output.vtk && res.stepped {
        scene
            .rigids
            .iter()
            .map(|r| rigid_domain(r).map(|d| d.loops.into_iter().map(|l| l.points).collect()))
            .collect::<Result<_, _>>()?
    } else {
        Vec::new()
    };
    let mut rigid_total = vec![[0.0; 2]; rigid_loops.len()];
    for (k, us) in res.u_steps.iter().enumerate() {
        let last = k + 1 == nsteps;
        let stresses: Vec<Vec<[f64; 3]>> = res
            .bodies
            .iter()
            .zip(us)
            .map(|(b, u)| b.model.stresses_of(u))
            .collect();
        if scene.output.csv && (res.stepped || last) {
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
        if !scene.output.vtk {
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
        for ((r, loops), total) in scene.rigids.iter().zip(&rigid_loops).zip(&mut rigid_total) {
            for m in moves.iter().filter(|m| m.body == r.name) {
                total[0] += m.displacement[0];
                total[1] += m.displacement[1];
            }
            let p = vtu::rigid_piece(loops, *total, step, f);
            piece(&r.name, format!("{}_step{step}.vtu", r.name), &p)?;
        }
        if res.stepped {
            let step_pairs = res.pairs.get(k).map(Vec::as_slice).unwrap_or(&[]);
            for (it, recs) in scene.interfaces.iter().zip(step_pairs) {
                let p = vtu::pairs_piece(recs, step, f);
                let name = format!("contact_{}", it.name);
                piece(&name, format!("{name}_step{step}.pairs.vtu"), &p)?;
            }
        }
    }
    if scene.output.vtk {
        put(COLLECTION.into(), vtu::pvd(&collection).as_bytes())?;
    }
    res.summary.stage_seconds.output = t.elapsed().as_secs_f64();
    let json = serde_json::to_string_pretty(&res.summary)
        .map_err(|e| Error::numerical(format!("summary.json: {e}")))?;
    put("summary.json".into(), json.as_bytes())?;
    Ok(names)
}

/// A Hertz curve for one step of interface `i`
/// (`(load factor, the step's pairs) -> curve`).
type HertzOfStep = Box<dyn Fn(f64, &[PairRecord]) -> Option<plot::HertzCurve>>;

/// Interface `i`'s Hertz curve per step, when the scene declares one
/// (`hertz = { radius, load, centre }`): `E*` from the materials of its
/// deformable bodies (a rigid body adds nothing) and the plane mode; the
/// load scales with the step's factor; centred at `centre` along the plot's
/// abscissa of the step's pairs.
fn hertz_spec_curve(scene: &Scene, res: &Results, i: usize) -> Option<HertzOfStep> {
    let it = scene.interfaces.get(i)?;
    let h = it.hertz.clone()?;
    let mut compliance = 0.0;
    for name in [&it.body1, &it.body2] {
        if let Some(b) = res.bodies.iter().find(|b| &b.model.name == name) {
            let (e, nu) = (b.model.material.E, b.model.material.nu);
            compliance += match b.model.mode {
                PlaneMode::PlaneStrain => (1.0 - nu * nu) / e,
                PlaneMode::PlaneStress => 1.0 / e,
            };
        }
    }
    if compliance.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        // Two rigid bodies: no elastic contact to compare with.
        return None;
    }
    let e_star = 1.0 / compliance;
    Some(Box::new(move |factor, recs| {
        // No curve for a step without load (unloading to zero).
        let load = h.load * factor;
        (load > 0.0).then(|| {
            let (a, p0) = hertz_line_contact(load, h.radius, e_star);
            plot::HertzCurve {
                centre: plot::Abscissa::of(recs).coordinate(h.centre),
                half_width: a,
                peak: p0,
            }
        })
    }))
}
