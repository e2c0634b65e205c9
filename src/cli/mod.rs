//! The `lcrpim` command line: a thin layer over the library.

pub mod lcp_file;
pub mod mlcp;
pub mod progress;
pub mod reproduce;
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
    /// Run a scene file and write nodes.csv, the ParaView files
    /// (<body>_step<k>.vtu, results.pvd) and summary.json (and, with
    /// contact or load steps, per-step CSV and contact_<interface>.svg).
    Run(run::RunArgs),
    /// Solve an LCP read from a Siconos-format file.
    Lcp(lcp_file::LcpArgs),
    /// Solve a mixed LCP read from a Siconos MLCP file.
    Mlcp(mlcp::MlcpArgs),
    /// Solve a boxed LCP read from a Siconos relay file.
    Boxed(mlcp::BoxedArgs),
    /// Run the paper's Section 5 studies (scenes/paper/studies.toml) and
    /// write DIR/report.md with its plots and tables.
    Reproduce(reproduce::ReproduceArgs),
}

/// On SIGINT or SIGTERM: removes the staging directories of the open
/// output directories (a commit in progress finishes first) and ends the
/// process with status 128 + the signal (130, 143), as a shell reports it.
#[cfg(unix)]
fn clean_up_on_signals() {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM]) else {
        return;
    };
    std::thread::spawn(move || {
        if let Some(signal) = signals.forever().next() {
            lcrpim::output::dir::remove_staging_dirs();
            std::process::exit(128 + signal);
        }
    });
}

/// Parses the arguments and runs the command.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    #[cfg(unix)]
    if !matches!(cli.command, Commands::Lcp(_)) {
        clean_up_on_signals();
    }
    match cli.command {
        Commands::Run(args) => run::run(&args),
        Commands::Lcp(args) => lcp_file::run(&args),
        Commands::Mlcp(args) => mlcp::run_mlcp(&args),
        Commands::Boxed(args) => mlcp::run_boxed(&args),
        Commands::Reproduce(args) => reproduce::run(&args),
    }
}
