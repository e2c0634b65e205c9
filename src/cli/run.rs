//! `lcrpim run SCENE [--out DIR]`.
//!
//! Exit status: 0 success; 1 the physics or a solver failed (the message
//! says why); 2 bad input (the scene, a node file, the output path).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use lcrpim::Error;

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

/// Runs the scene, prints what was written.
pub fn run(args: &RunArgs) -> ExitCode {
    let options = lcrpim::simulation::RunOptions { force: args.force };
    match lcrpim::simulation::run_scene_with(&args.scene, &args.out, &options) {
        Ok(s) => {
            for b in &s.bodies {
                println!(
                    "body {}: {} nodes, max |u| = {:.6e}, residual = {:.2e}",
                    b.name, b.nodes, b.max_displacement, b.residual
                );
            }
            for f in &s.files {
                println!("wrote {}", f.display());
            }
            println!("done in {:.3} s", s.seconds);
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(exit_code(&e))
        }
    }
}
