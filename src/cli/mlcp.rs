//! `lcrpim mlcp FILE [--method auto|schur|pivot] [--lcp-solver NAME]
//! [--tolerance T] [--json]` (a Siconos MLCP file) and `lcrpim boxed FILE
//! [--method auto|bpp|mlcp|pgs] [--tolerance T] [--json]` (a Siconos relay
//! file).
//!
//! The JSON keys are those of `lcrpim lcp` where they apply: `z` is the
//! complementary unknown (v for the MLCP, z for the boxed LCP), `w` its
//! partner, `solver` the method of the answer; the MLCP adds `u` (the free
//! unknowns), `equality` (`A u + C v + a`), `lcp_solver`,
//! `residual_equality` and `residual_complementarity`; the boxed LCP adds
//! `bound_violation`. Exit status as `lcp`: 0 solved, 1 not solved, 2 bad
//! input.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::Args;
use lcp::{
    read_mlcp, read_relay, solve_boxed, solve_mlcp, BoxedMethod, BoxedOptions, LcpStatus, Method,
    MlcpMethod, MlcpOptions, SolveOptions,
};

/// Arguments of `lcrpim mlcp`.
#[derive(Args)]
pub struct MlcpArgs {
    /// A mixed LCP in the Siconos MLCP format.
    file: PathBuf,
    /// The method: `schur` eliminates u through A (A invertible), `pivot`
    /// pivots on a complementary set too (A singular), `auto` tries both.
    #[arg(long, value_parser = mlcp_method_parser(), default_value_t = MlcpMethod::Auto)]
    method: MlcpMethod,
    /// The method for the reduced LCP (the names of `lcrpim lcp --solver`).
    #[arg(long, value_parser = lcp_method_parser(), default_value_t = Method::Auto)]
    lcp_solver: Method,
    /// The bar for "solved": residual <= T, with T in (0, 1); default 1e-12.
    #[arg(long, value_name = "T", allow_hyphen_values = true, default_value_t = lcp::SOLVED_TOLERANCE)]
    tolerance: f64,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    json: bool,
}

/// Arguments of `lcrpim boxed`.
#[derive(Args)]
pub struct BoxedArgs {
    /// A boxed LCP in the Siconos relay format.
    file: PathBuf,
    /// The method: `bpp` (block pivoting with bounds), `mlcp` (rewritten
    /// as a mixed LCP), `pgs` (projected Gauss-Seidel), `auto` (bpp, then
    /// mlcp).
    #[arg(long, value_parser = boxed_method_parser(), default_value_t = BoxedMethod::Auto)]
    method: BoxedMethod,
    /// The bar for "solved": residual <= T, with T in (0, 1); default 1e-12.
    #[arg(long, value_name = "T", allow_hyphen_values = true, default_value_t = lcp::SOLVED_TOLERANCE)]
    tolerance: f64,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    json: bool,
}

fn mlcp_method_parser() -> impl TypedValueParser<Value = MlcpMethod> {
    PossibleValuesParser::new(MlcpMethod::names())
        .map(|name| name.parse().expect("a possible value is a method name"))
}

fn boxed_method_parser() -> impl TypedValueParser<Value = BoxedMethod> {
    PossibleValuesParser::new(BoxedMethod::names())
        .map(|name| name.parse().expect("a possible value is a method name"))
}

fn lcp_method_parser() -> impl TypedValueParser<Value = Method> {
    PossibleValuesParser::new(Method::names())
        .map(|name| name.parse().expect("a possible value is a registered name"))
}

/// Prints a bad-input error and returns exit status 2.
fn bad(e: lcp::LcpError) -> ExitCode {
    eprintln!("error: {e}");
    ExitCode::from(2)
}

fn exit(status: LcpStatus) -> ExitCode {
    if status.is_solved() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

/// The first entries of a vector, for the text output.
fn head(x: &[f64]) -> String {
    let show = x.len().min(20);
    format!(
        "{:?}{}",
        &x[..show],
        if x.len() > show { " ..." } else { "" }
    )
}

/// Runs `lcrpim mlcp`.
pub fn run_mlcp(args: &MlcpArgs) -> ExitCode {
    let p = match read_mlcp(&args.file) {
        Ok(p) => p,
        Err(e) => return bad(e),
    };
    let options = MlcpOptions {
        method: args.method,
        tolerance: args.tolerance,
        lcp: SolveOptions {
            solver: args.lcp_solver,
            ..Default::default()
        },
        ..Default::default()
    };
    let r = match solve_mlcp(&p, &options) {
        Ok(r) => r,
        Err(e) => return bad(e),
    };
    let res = &r.residual;
    if args.json {
        let value = serde_json::json!({
            "file": args.file.display().to_string(),
            "n": p.n(),
            "m": p.m(),
            "solver": r.method,
            "lcp_solver": r.lcp_solver,
            "status": r.status,
            "z": r.v.as_slice(),
            "w": r.w.as_slice(),
            "u": r.u.as_slice(),
            "equality": r.equality.as_slice(),
            "pivots": r.pivots,
            "residual": res.natural,
            "residual_row_relative": res.row_relative,
            "residual_siconos": res.siconos,
            "residual_equality": res.equality,
            "residual_complementarity": res.complementarity,
            "min_z": res.min_v,
            "min_w": res.min_w,
            "max_complementarity": res.max_complementarity,
            "seconds": r.seconds,
            "attempts": r.attempts,
        });
        println!("{value}");
    } else {
        println!("file      {}", args.file.display());
        println!("n, m      {}, {}", p.n(), p.m());
        println!(
            "solver    {} (LCP: {})",
            r.method,
            r.lcp_solver.as_deref().unwrap_or("none")
        );
        println!("status    {}", r.status);
        println!("pivots    {}", r.pivots);
        println!(
            "residual  {:.3e}  (equality {:.3e}, complementarity {:.3e}, row-relative {:.3e}, siconos {:.3e})",
            res.natural, res.equality, res.complementarity, res.row_relative, res.siconos
        );
        println!("seconds   {:.6}", r.seconds);
        for a in &r.attempts {
            println!(
                "attempt   {:6} |J| = {:3} {:18} r = {:.3e}",
                a.method,
                a.pivot_set,
                a.status.as_str(),
                a.residual
            );
        }
        println!("u         {}", head(&r.u));
        println!("v         {}", head(&r.v));
    }
    exit(r.status)
}

/// Runs `lcrpim boxed`.
pub fn run_boxed(args: &BoxedArgs) -> ExitCode {
    let p = match read_relay(&args.file) {
        Ok(p) => p,
        Err(e) => return bad(e),
    };
    let options = BoxedOptions {
        method: args.method,
        tolerance: args.tolerance,
        ..Default::default()
    };
    let r = match solve_boxed(&p, &options) {
        Ok(r) => r,
        Err(e) => return bad(e),
    };
    let res = &r.residual;
    if args.json {
        let value = serde_json::json!({
            "file": args.file.display().to_string(),
            "n": p.dim(),
            "solver": r.method,
            "status": r.status,
            "z": r.z.as_slice(),
            "w": r.w.as_slice(),
            "pivots": r.pivots,
            "residual": res.natural,
            "residual_row_relative": res.row_relative,
            "residual_siconos": res.siconos,
            "bound_violation": res.bound_violation,
            "seconds": r.seconds,
            "attempts": r.attempts,
        });
        println!("{value}");
    } else {
        println!("file      {}", args.file.display());
        println!("n         {}", p.dim());
        println!("solver    {}", r.method);
        println!("status    {}", r.status);
        println!("pivots    {}", r.pivots);
        println!(
            "residual  {:.3e}  (row-relative {:.3e}, siconos {:.3e}, bound violation {:.3e})",
            res.natural, res.row_relative, res.siconos, res.bound_violation
        );
        println!("seconds   {:.6}", r.seconds);
        for a in &r.attempts {
            println!(
                "attempt   {:6} {:18} r = {:.3e}",
                a.method,
                a.status.as_str(),
                a.residual
            );
        }
        println!("z         {}", head(&r.z));
    }
    exit(r.status)
}
