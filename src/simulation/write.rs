//! The one writer of results, for every scene.
//!
//! Nothing is written unless the solve succeeded. The files are first
//! written into a staging directory inside `out_dir` (so on its file
//! system); only when all are written are the per-step outputs of earlier
//! runs removed from `out_dir` and the new files renamed into it (each
//! rename atomic). A run that fails before that point leaves `out_dir` as
//! it was, and the staging directory is removed.

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::error::Error;
use crate::output::{contact as contact_out, csv, vtk, write_atomic};
use crate::scene::Scene;
use crate::simulation::Results;

/// Writes `results` of `scene` into `out_dir`; returns the files written.
pub fn write_results(
    scene: &Scene,
    results: &mut Results,
    out_dir: &Path,
) -> Result<Vec<PathBuf>, Error> {
    let t = Instant::now();
    std::fs::create_dir_all(out_dir).map_err(|e| Error::io(out_dir, e))?;
    let stage = out_dir.join(format!(".lcrpim-staging-{}", std::process::id()));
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

/// Drops stale per-step outputs from `out_dir`, then moves the staged
/// files in.
fn commit(out_dir: &Path, stage: &Path, names: &[String]) -> Result<Vec<PathBuf>, Error> {
    let entries = std::fs::read_dir(out_dir).map_err(|e| Error::io(out_dir, e))?;
    for entry in entries {
        let entry = entry.map_err(|e| Error::io(out_dir, e))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if is_step_output(&name) && !names.contains(&name) {
            std::fs::remove_file(entry.path()).map_err(|e| Error::io(entry.path(), e))?;
        }
    }
    let mut files = Vec::new();
    for name in names {
        let to = out_dir.join(name);
        std::fs::rename(stage.join(name), &to).map_err(|e| Error::io(&to, e))?;
        files.push(to);
    }
    Ok(files)
}

/// Whether `name` is a per-step output a run writes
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
