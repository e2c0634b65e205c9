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

use crate::error::Error;
use crate::output::{contact as contact_out, csv, vtk, write_atomic};
use crate::scene::Scene;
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
    if res.stepped {
        for (k, step) in res.pairs.iter().enumerate() {
            for (it, recs) in scene.interfaces.iter().zip(step) {
                put(
                    format!("contact_{}_step{}.csv", it.name, k + 1),
                    contact_out::pairs_csv(recs).as_bytes(),
                )?;
                let title = format!("{} step {}", it.name, k + 1);
                put(
                    format!("contact_{}_step{}.svg", it.name, k + 1),
                    contact_out::pairs_svg(&title, recs).as_bytes(),
                )?;
            }
        }
    }
    // Node CSV and VTK with the total displacements: per step when the run
    // had load steps, and final.
    let nsteps = res.u_steps.len();
    for (k, us) in res.u_steps.iter().enumerate() {
        let last = k + 1 == nsteps;
        if !(res.stepped || last) {
            continue;
        }
        let stresses: Vec<Vec<[f64; 3]>> = res
            .bodies
            .iter()
            .zip(us)
            .map(|(b, u)| b.model.stresses_of(u))
            .collect();
        if scene.output.csv {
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
            let text = csv::nodes_csv(&rows);
            if res.stepped {
                put(format!("nodes_step{}.csv", k + 1), text.as_bytes())?;
            }
            if last {
                put("nodes.csv".into(), text.as_bytes())?;
            }
        }
        if scene.output.vtk {
            for ((b, u), s) in res.bodies.iter().zip(us).zip(&stresses) {
                let text = vtk::model_vtk(&b.model, u, s);
                if res.stepped {
                    put(
                        format!("{}_step{}.vtk", b.model.name, k + 1),
                        text.as_bytes(),
                    )?;
                }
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
