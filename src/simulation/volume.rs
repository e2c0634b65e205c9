//! The output volume guard: the files and bytes a run will write,
//! estimated from the scene and the resource guard's node and contact-row
//! counts before anything is built, compared with limits (the free space
//! of the output directory's file system and [`DEFAULT_MAX_FILES`] unless
//! `--max-output` and `--max-files` say otherwise). A run beyond either is
//! refused with exit status 2.
//!
//! Bytes per node and per pair are upper figures measured on the bundled
//! scenes (`lcrpim run scenes/hertz.toml`, `scenes/block-frictionless.toml`
//! at `nx = ny = 200`): a node's CSV row, its share of a body's `.vtu`
//! (cells and point data, base64), a pair's CSV row and `.vtu` point, and
//! a pair's points in the interface's plot, which overlays every step.

use std::path::Path;

use crate::error::Error;
use crate::scene::Problem;
use crate::simulation::resources::{human_bytes, Estimate};

/// The file limit unless `--max-files` sets another.
pub const DEFAULT_MAX_FILES: u64 = 100_000;

/// Bytes of a node's row of `nodes.csv`.
const NODE_CSV_BYTES: f64 = 200.0;
/// Bytes per node of a body's `.vtu`.
const NODE_VTU_BYTES: f64 = 2000.0;
/// Bytes of a pair's row of `contact_<interface>_step<k>.csv`.
const PAIR_CSV_BYTES: f64 = 160.0;
/// Bytes per pair of `contact_<interface>_step<k>.pairs.vtu`.
const PAIR_VTU_BYTES: f64 = 200.0;
/// Bytes per pair and step of the interface's plot.
const PAIR_SVG_BYTES: f64 = 400.0;
/// Bytes of a file besides its rows (headers, a rigid outline, a plot's
/// axes, a step's entry of `summary.json`).
const FILE_BYTES: f64 = 20_000.0;

/// The limits of the guard (`None`: the defaults).
#[derive(Debug, Clone, Copy, Default)]
pub struct VolumeLimits {
    /// Most files (default [`DEFAULT_MAX_FILES`]).
    pub max_files: Option<u64>,
    /// Most bytes (default: the free space where the output goes).
    pub max_bytes: Option<f64>,
}

/// What a run will write.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Volume {
    /// Files.
    pub files: u64,
    /// Bytes, about.
    pub bytes: f64,
    /// Load steps.
    pub steps: u64,
}

/// The files and bytes `scene` will write, from the resource guard's
/// `estimate` of its nodes and contact rows.
pub fn volume(problem: &Problem, estimate: &Estimate) -> Volume {
    let stepped =
        !problem.interfaces.is_empty() || !problem.rigids.is_empty() || !problem.steps.is_empty();
    let steps = problem.load_steps().len() as u64;
    let nodes: f64 = estimate.bodies.iter().map(|b| b.nodes as f64).sum();
    // A pair has 1 or 3 rows: the rows bound the pairs.
    let pairs = estimate.contact_rows as f64;
    let (bodies, rigids, interfaces) = (
        problem.bodies.len() as u64,
        problem.rigids.len() as u64,
        problem.interfaces.len() as u64,
    );
    let mut files = 2; // summary.json, the manifest
    let mut bytes = 2.0 * FILE_BYTES + steps as f64 * FILE_BYTES;
    let s = steps as f64;
    if problem.output.csv {
        let per_file = NODE_CSV_BYTES * nodes + FILE_BYTES;
        let count = 1 + if stepped { steps } else { 0 };
        files += count;
        bytes += count as f64 * per_file;
    }
    if problem.output.vtk {
        let per_step = bodies + rigids + if stepped { interfaces } else { 0 };
        files += steps * per_step + 1;
        bytes += s * (NODE_VTU_BYTES * nodes + per_step as f64 * FILE_BYTES);
        if stepped {
            bytes += s * PAIR_VTU_BYTES * pairs;
        }
        bytes += FILE_BYTES + s * per_step as f64 * 200.0; // the collection
    }
    if stepped {
        files += steps * interfaces + interfaces;
        bytes += s * (PAIR_CSV_BYTES + PAIR_SVG_BYTES) * pairs;
        bytes += (s + 1.0) * interfaces as f64 * FILE_BYTES;
    }
    Volume {
        files,
        bytes,
        steps,
    }
}

/// Refuses `scene` when what it will write into `out_dir` exceeds
/// `limits`; returns the volume otherwise.
pub fn check(
    problem: &Problem,
    estimate: &Estimate,
    out_dir: &Path,
    limits: &VolumeLimits,
) -> Result<Volume, Error> {
    let v = volume(problem, estimate);
    let max_files = limits.max_files.unwrap_or(DEFAULT_MAX_FILES);
    let (max_bytes, source) = match limits.max_bytes {
        Some(b) => (b, "--max-output".to_string()),
        None => match fs4::available_space(out_dir) {
            Ok(b) => (b as f64, "the free space of its file system".to_string()),
            Err(_) => (f64::INFINITY, String::new()),
        },
    };
    let refuse = |what: String| Error::Output {
        path: out_dir.to_path_buf(),
        message: format!(
            "the run would write {what} ({} load steps); use fewer load steps, turn \
             `[output] vtk` or `csv` off, or raise the limit with --max-files / --max-output",
            v.steps
        ),
    };
    if v.files > max_files {
        let set = if limits.max_files.is_some() {
            "--max-files"
        } else {
            "the default"
        };
        return Err(refuse(format!(
            "{} files, more than the limit of {max_files} ({set})",
            v.files
        )));
    }
    if v.bytes > max_bytes {
        return Err(refuse(format!(
            "about {}, more than the limit of {} ({source})",
            human_bytes(v.bytes),
            human_bytes(max_bytes)
        )));
    }
    Ok(v)
}
