//! Running the studies: every case of the chosen studies simulated, one
//! after another, then the report written the way a run writes its outputs
//! (staged, then renamed in, with a manifest;
//! [`lcrpim::simulation::write`]).
//!
//! A case that fails (a check refuses it, the LCP is not solved) does not
//! stop the others: the report says which failed and why.

use std::path::{Path, PathBuf};
use std::time::Instant;

use lcrpim::error::Error;
use lcrpim::simulation::{simulate_with, write, SimulationOptions};

use super::case::CaseRun;
use super::manifest::{load_manifest, Manifest};
use super::markdown;

/// Told of the cases as they run.
pub trait CaseProgress: Send + Sync {
    /// Case `k` of `n` (0-based) starts.
    fn case_start(&self, _study: &str, _case: &str, _k: usize, _n: usize) {}
    /// It ended after `seconds`; `error` is its failure, if it failed.
    fn case_done(&self, _study: &str, _case: &str, _seconds: f64, _error: Option<&str>) {}
    /// Something the user should know that is not an error (a stale
    /// staging directory removed).
    fn note(&self, _message: &str) {}
}

/// What `reproduce` did.
#[derive(Debug)]
pub struct ReproduceSummary {
    /// Studies run.
    pub studies: usize,
    /// Cases run, and of them failed.
    pub cases: usize,
    /// Cases that failed.
    pub failed: usize,
    /// Files written.
    pub files: Vec<PathBuf>,
    /// Wall time of the cases.
    pub seconds: f64,
}

/// Which studies and cases run.
#[derive(Debug, Clone, Copy, Default)]
pub struct Selection<'a> {
    /// Only the study of this name (all when `None`).
    pub only: Option<&'a str>,
    /// Also the cases marked `fine = true`.
    pub fine: bool,
}

/// Runs the studies of the manifest at `manifest_path` that `selection`
/// picks, one case after another.
pub fn run_studies(
    manifest_path: &Path,
    selection: Selection<'_>,
    progress: &dyn CaseProgress,
) -> Result<(Manifest, Vec<CaseRun>), Error> {
    let only = selection.only;
    let (manifest, prepared) = load_manifest(manifest_path)?;
    if let Some(name) = only {
        if !manifest.study.iter().any(|s| s.name == name) {
            let names: Vec<&str> = manifest.study.iter().map(|s| s.name.as_str()).collect();
            return Err(Error::scene(
                "--only",
                format!(
                    "no study '{name}' in {}; studies: {}",
                    manifest_path.display(),
                    names.join(", ")
                ),
            ));
        }
    }
    let base = manifest_path.parent().unwrap_or(Path::new("."));
    let chosen: Vec<_> = prepared
        .into_iter()
        .filter(|p| only.is_none_or(|n| manifest.study[p.study].name == n))
        .filter(|p| selection.fine || !manifest.study[p.study].case[p.case].fine)
        .collect();
    let n = chosen.len();
    let mut runs = Vec::new();
    for (k, p) in chosen.into_iter().enumerate() {
        let st = &manifest.study[p.study];
        let case = &st.case[p.case];
        progress.case_start(&st.name, &case.name, k, n);
        let t = Instant::now();
        let results =
            simulate_with(&p.scene, base, &SimulationOptions::default()).map_err(|e| e.to_string());
        let seconds = t.elapsed().as_secs_f64();
        progress.case_done(
            &st.name,
            &case.name,
            seconds,
            results.as_ref().err().map(|s| s.as_str()),
        );
        runs.push(CaseRun {
            study: p.study,
            case: p.case,
            scene: p.scene,
            results,
            seconds,
        });
    }
    Ok((manifest, runs))
}

/// Runs the studies `selection` picks and writes the report into `out_dir` (refused when it
/// holds files lcrpim did not write, unless `force`).
pub fn reproduce(
    manifest_path: &Path,
    selection: Selection<'_>,
    out_dir: &Path,
    force: bool,
    progress: &dyn CaseProgress,
) -> Result<ReproduceSummary, Error> {
    // Checked and locked before the cases run.
    let out = write::OutputDir::open(out_dir, force)?;
    for note in out.stale_notes() {
        progress.note(&note);
    }
    let t = Instant::now();
    let (manifest, runs) = run_studies(manifest_path, selection, progress)?;
    let seconds = t.elapsed().as_secs_f64();
    let base = manifest_path.parent().unwrap_or(Path::new("."));
    let files = markdown::build(&manifest, &runs, base, seconds)?;
    let written = write::write_files(out, &files)?;
    Ok(ReproduceSummary {
        studies: {
            let mut s: Vec<usize> = runs.iter().map(|r| r.study).collect();
            s.dedup();
            s.len()
        },
        cases: runs.len(),
        failed: runs.iter().filter(|r| r.results.is_err()).count(),
        files: written,
        seconds,
    })
}
