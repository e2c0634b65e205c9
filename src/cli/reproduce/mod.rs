//! `lcrpim reproduce [--only NAME] [--fine] --out DIR [--force]`: the
//! paper's Section 5 (and Cattaneo-Mindlin) from one manifest,
//! `scenes/paper/studies.toml` (see [`manifest`]): every case of every
//! study simulated ([`studies`]), then one report (`report.md`, an SVG per
//! figure, a CSV per table; [`markdown`]). An application of its own on
//! top of the library, beside the other commands: the library does not
//! export it.
//!
//! Exit status: 0 every case ran; 1 a case failed (the report says which
//! and why, and is written all the same); 2 bad input (the manifest, a
//! scene, `--only`, the output directory).

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::Args;

mod case;
mod cattaneo;
mod convergence;
mod manifest;
mod markdown;
mod metrics;
mod out;
mod reference;
mod studies;
mod table;
mod tables;
#[cfg(test)]
mod tests;

pub use case::CaseRun;
pub use studies::{reproduce, CaseProgress, Selection};

/// Arguments of `lcrpim reproduce`.
#[derive(Args)]
pub struct ReproduceArgs {
    /// The study manifest.
    #[arg(long, default_value = "scenes/paper/studies.toml")]
    manifest: PathBuf,
    /// Run only this study (its `name` in the manifest).
    #[arg(long)]
    only: Option<String>,
    /// Also run the fine grids (cases marked `fine = true`; longer).
    #[arg(long)]
    fine: bool,
    /// Output directory: new, empty, or written by an earlier run.
    #[arg(long)]
    out: PathBuf,
    /// Write into a directory that holds other files (they are kept).
    #[arg(long)]
    force: bool,
    /// Print errors only.
    #[arg(long, short)]
    quiet: bool,
}

/// One line per case on stderr.
struct Lines {
    start: Instant,
    quiet: bool,
}

impl CaseProgress for Lines {
    fn case_start(&self, study: &str, case: &str, k: usize, n: usize) {
        if !self.quiet {
            eprintln!(
                "[{:8.2} s] case {}/{n}: {study} / {case}",
                self.start.elapsed().as_secs_f64(),
                k + 1
            );
        }
    }
    fn note(&self, message: &str) {
        if !self.quiet {
            eprintln!("note: {message}");
        }
    }
    fn case_done(&self, study: &str, case: &str, seconds: f64, error: Option<&str>) {
        match error {
            Some(e) => eprintln!("  {study} / {case} FAILED after {seconds:.2} s: {e}"),
            None if !self.quiet => eprintln!("  done in {seconds:.2} s"),
            None => {}
        }
    }
}

/// Runs the studies and writes the report.
pub fn run(args: &ReproduceArgs) -> ExitCode {
    let progress = Lines {
        start: Instant::now(),
        quiet: args.quiet,
    };
    match reproduce(
        &args.manifest,
        Selection {
            only: args.only.as_deref(),
            fine: args.fine,
        },
        &args.out,
        args.force,
        &progress,
    ) {
        Ok(s) => {
            if !args.quiet {
                for f in &s.files {
                    println!("wrote {}", f.display());
                }
                println!(
                    "{} studies, {} cases ({} failed) in {:.1} s",
                    s.studies, s.cases, s.failed, s.seconds
                );
            }
            if s.failed > 0 {
                ExitCode::from(1)
            } else {
                ExitCode::SUCCESS
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
