//! The `lcrpim` command line: a thin layer over the library.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod lcp_command;

#[derive(Parser)]
#[command(
    name = "lcrpim",
    version,
    about = "LC-RPIM meshfree elasticity, frictional contact and LCP solvers"
)]
struct Cli {
    #[command(subcommand)]
    command: Commands,
}

#[derive(Subcommand)]
enum Commands {
    /// Run a scene file and write nodes.csv and <body>.vtk (and, with
    /// contact, contact_<interface>_step<k>.csv/.svg and summary.json).
    Run {
        /// Scene file (TOML).
        scene: PathBuf,
        /// Output directory.
        #[arg(long, default_value = "out")]
        out: PathBuf,
    },
    /// Solve an LCP read from a Siconos-format file.
    Lcp(lcp_command::LcpArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Commands::Run { scene, out } => match lcrpim::simulation::run_scene(&scene, &out) {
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
                ExitCode::FAILURE
            }
        },
        Commands::Lcp(args) => lcp_command::run(&args),
    }
}
