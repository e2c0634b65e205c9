//! The `lcrpim` command line: a thin layer over the library.

pub mod lcp;
pub mod progress;
pub mod run;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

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
    /// Run a scene file and write nodes.csv, <body>.vtk and summary.json
    /// (and, with load steps, per-step files and
    /// contact_<interface>_step<k>.csv/.svg).
    Run(run::RunArgs),
    /// Solve an LCP read from a Siconos-format file.
    Lcp(lcp::LcpArgs),
}

/// Parses the arguments and runs the command.
pub fn main() -> ExitCode {
    match Cli::parse().command {
        Commands::Run(args) => run::run(&args),
        Commands::Lcp(args) => lcp::run(&args),
    }
}
