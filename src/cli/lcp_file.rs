//! `lcrpim lcp FILE [--solver auto|lemke|dantzig|bpp|qp|enumerate] [--json]
//! [--cross-check] [--classify] [--max-pivots N] [--tolerance T]`.
//!
//! Exit status: 0 solved, 1 no solution found, 2 bad input.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::Args;
use lcp::{read_siconos, solve_lcp_with, Method, SolveOptions};

/// Arguments of `lcrpim lcp`.
#[derive(Args)]
pub struct LcpArgs {
    /// A problem in the Siconos LCP format (dense or sparse-block).
    file: PathBuf,
    /// The method; `auto` chooses from the matrix and falls back on failure;
    /// `bpp` (block pivoting) is followed by Lemke when it fails;
    /// `enumerate` (every complementary basis) is limited to n <= 16;
    /// `pgs` (projected Gauss-Seidel) proves nothing when it fails, and
    /// `auto` tries it last.
    #[arg(long, value_parser = method_parser(), default_value_t = Method::Auto)]
    solver: Method,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// With `auto`: also solve by the QP (PSD M) and report the difference.
    #[arg(long)]
    cross_check: bool,
    /// Classify M (symmetric, PSD, PD, P) even when the method order does
    /// not need it (one Cholesky of size n); reported as `class`.
    #[arg(long)]
    classify: bool,
    /// The pivot limit of every pivoting method (> 0); default `50 n + 1000`.
    /// With `--solver pgs`, its sweep limit; default 10 000.
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    max_pivots: Option<usize>,
    /// The bar for "solved": residual r <= T, with T in (0, 1); default 1e-12.
    #[arg(long, value_name = "T", allow_hyphen_values = true, default_value_t = lcp::SOLVED_TOLERANCE)]
    tolerance: f64,
}

/// The names of the `lcp` crate's registry, so that `--help` lists them and
/// every method that a scene accepts works here too.
fn method_parser() -> impl clap::builder::TypedValueParser<Value = Method> {
    PossibleValuesParser::new(Method::names()).map(|name| {
        name.parse::<Method>()
            .expect("a possible value is a registered name")
    })
}

/// Runs the command and maps the outcome to the exit status.
pub fn run(args: &LcpArgs) -> ExitCode {
    let lcp = match read_siconos(&args.file) {
        Ok(l) => l,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let options = SolveOptions {
        solver: args.solver,
        cross_check: args.cross_check,
        classify: args.classify,
        max_pivots: args.max_pivots,
        tolerance: args.tolerance,
        pgs: lcp::PgsSettings {
            max_sweeps: args.max_pivots,
            ..Default::default()
        },
        ..Default::default()
    };
    let report = match solve_lcp_with(&lcp, &options) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let s = &report.solution;
    if args.json {
        let value = serde_json::json!({
            "file": args.file.display().to_string(),
            "n": lcp.dim(),
            "solver": s.solver,
            "status": s.status,
            "z": s.z.as_slice(),
            "w": s.w.as_slice(),
            "pivots": s.pivots,
            "residual": s.residual.natural,
            "residual_row_relative": s.residual.row_relative,
            "residual_siconos": s.residual.siconos,
            "min_z": s.residual.min_z,
            "min_w": s.residual.min_w,
            "max_complementarity": s.residual.max_complementarity,
            "seconds": s.seconds,
            "class": report.class,
            "attempts": report.attempts,
            "cross_check": report.cross_check,
            "equilibrated": report.equilibrated,
            "residual_equilibrated": report.residual_equilibrated,
        });
        println!("{value}");
    } else {
        println!("file      {}", args.file.display());
        println!("n         {}", lcp.dim());
        println!("solver    {}", s.solver);
        println!("status    {}", s.status);
        println!("pivots    {}", s.pivots);
        println!(
            "residual  {:.3e}  (row-relative {:.3e}, siconos {:.3e}, min z {:.3e}, min w {:.3e}, max |z w| {:.3e})",
            s.residual.natural,
            s.residual.row_relative,
            s.residual.siconos,
            s.residual.min_z,
            s.residual.min_w,
            s.residual.max_complementarity
        );
        println!("seconds   {:.6}", s.seconds);
        for a in &report.attempts {
            println!(
                "attempt   {:9} {:18} r = {:.3e}",
                a.solver,
                a.status.as_str(),
                a.residual
            );
        }
        if let Some(c) = &report.cross_check {
            println!(
                "qp check  {} r = {:.3e}, |z - z_qp| = {:.3e}",
                c.qp_status, c.qp_residual, c.z_difference
            );
        }
        let show = lcp.dim().min(20);
        println!(
            "z         {:?}{}",
            &s.z.as_slice()[..show],
            if lcp.dim() > show { " ..." } else { "" }
        );
    }
    if s.status.is_solved() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}
