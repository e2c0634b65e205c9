//! The `lcrpim` command line: a thin layer over the library.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod lcp_command;

#[derive(Parser)]
#[command(
    name = "lcrpim",
    version,
    about = "LC-RPIM meshfree frictional contact and LCP solvers"
)]
struct Cli {
    #[command(subcommand)]
    command: Commands,
}

#[derive(Subcommand)]
enum Commands {
    /// Solve an LCP read from a Siconos-format file.
    Lcp(lcp_command::LcpArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Commands::Lcp(args) => lcp_command::run(&args),
    }
}
