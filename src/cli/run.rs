//! `lcrpim run SCENE [--out DIR]`.
//!
//! Exit status: 0 success; 1 the physics or a solver failed (the message
//! says why); 2 bad input (the scene, a node file, the output path).

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

use clap::Args;
use lcrpim::simulation::resources::human_bytes;
use lcrpim::simulation::volume::VolumeLimits;
use lcrpim::simulation::{RunOptions, RunSummary, SimulationOptions};
use lcrpim::Error;

use super::progress::{TerminalProgress, Verbosity};

/// Arguments of `lcrpim run`.
#[derive(Args)]
pub struct RunArgs {
    /// Scene file (TOML).
    scene: PathBuf,
    /// Output directory: new, empty, or written by an earlier run (it
    /// holds `.lcrpim-manifest.json`); the run replaces that run's files.
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// Write into a directory that holds other files (they are kept).
    #[arg(long)]
    force: bool,
    /// Memory limit of the resource guard, e.g. `32G` or `500M` (default:
    /// the memory available on this machine).
    #[arg(long, value_parser = parse_max_memory)]
    max_memory: Option<f64>,
    /// Most files the run may write (default 100000); a run that would
    /// write more is refused before it starts.
    #[arg(long, value_name = "N")]
    max_files: Option<u64>,
    /// Most bytes the run may write, e.g. `10G` (default: the free space of
    /// the output directory's file system).
    #[arg(long, value_name = "SIZE", value_parser = parse_max_memory)]
    max_output: Option<f64>,
    /// Write each load step's condensed contact LCP into this directory
    /// (`step<k>.dat`, Siconos dense format, readable by `lcrpim lcp`) and,
    /// when a step fails, its LCP as `step<k>-failed.dat`; the directory
    /// has the rules of `--out` (a manifest, `--force`).
    #[arg(long, value_name = "DIR")]
    dump_lcp: Option<PathBuf>,
    /// Solve every load step's LCP from scratch instead of starting from
    /// the previous step's active set (overrides `[contact] warm_start`).
    #[arg(long)]
    no_warm_start: bool,
    /// Print errors only.
    #[arg(long, short, conflicts_with = "verbose")]
    quiet: bool,
    /// Print one line per load step.
    #[arg(long, short)]
    verbose: bool,
}

fn parse_max_memory(s: &str) -> Result<f64, String> {
    lcrpim::simulation::resources::parse_bytes(s)
}

/// Exit status of a failed run: 2 for input the user must fix, 1 for a
/// failure of the physics or of a solver.
fn exit_code(e: &Error) -> u8 {
    match e {
        Error::Scene { .. }
        | Error::Parse { .. }
        | Error::Io { .. }
        | Error::Output { .. }
        | Error::Geometry(_)
        | Error::InvalidParameter { .. } => 2,
        Error::Numerical(_)
        | Error::Contact(_)
        | Error::Step { .. }
        | Error::Condensation { .. }
        | Error::Check { .. }
        | Error::Lcp(_) => 1,
    }
}

/// Runs the scene, prints what was written and where the time went.
pub fn run(args: &RunArgs) -> ExitCode {
    let verbosity = if args.quiet {
        Verbosity::Quiet
    } else if args.verbose {
        Verbosity::Verbose
    } else {
        Verbosity::Normal
    };
    let progress = Arc::new(TerminalProgress::new(verbosity));
    let options = RunOptions {
        force: args.force,
        volume: VolumeLimits {
            max_files: args.max_files,
            max_bytes: args.max_output,
        },
        simulation: SimulationOptions {
            max_memory: args.max_memory,
            progress: progress.clone(),
            dump_lcp: args.dump_lcp.clone(),
            dump_lcp_force: args.force,
            no_warm_start: args.no_warm_start,
            ..SimulationOptions::default()
        },
    };
    let result = lcrpim::simulation::run_scene_with(&args.scene, &args.out, &options);
    progress.finish();
    match result {
        Ok(s) => {
            if verbosity > Verbosity::Quiet {
                print_report(&s);
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(exit_code(&e))
        }
    }
}

/// The bodies, the files, and a table of the stage times and LCP sizes.
fn print_report(s: &RunSummary) {
    for b in &s.bodies {
        println!(
            "body {}: {} nodes, max |u| = {:.6e}, residual = {:.2e}",
            b.name, b.nodes, b.max_displacement, b.residual
        );
    }
    for f in &s.files {
        println!("wrote {}", f.display());
    }
    let t = &s.stages;
    println!("stage            seconds");
    for (name, v) in [
        ("bodies", t.bodies),
        ("factorisation", t.factorisation),
        ("pairs", t.pairs),
        ("condensation", t.condensation),
        ("steps", t.steps),
        ("  of which LCP", t.lcp),
        ("output", t.output),
    ] {
        println!("{name:<16} {v:8.3}");
    }
    if s.lcp_rows > 0 {
        println!(
            "LCP: {} rows, {} load steps, {} pivots in all",
            s.lcp_rows, s.steps, s.pivots
        );
    }
    if let Some(peak) = s.memory.peak_bytes {
        println!(
            "memory: peak {}, estimated {}",
            human_bytes(peak),
            human_bytes(s.memory.estimate_bytes)
        );
    }
    println!("done in {:.3} s", s.seconds);
}
