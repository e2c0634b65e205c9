//! Times `solve_mlcp` (MLCP files) or `solve_boxed` (files under a `relay`
//! directory) in one process, after one untimed run, and prints one CSV row per file:
//! `file,kind,n,m,solver,median_s,reps,status,residual,residual_siconos`
//! (the rows of `scripts/mlcp_siconos_time.py`, which runs this).
//! `cargo run --release -p lcpsolve --example mlcp_time -- [--reps K] FILE...`
use std::path::Path;
use std::time::Instant;

use lcpsolve::{
    read_mlcp, read_relay, solve_boxed, solve_mlcp, BoxedOptions, LcpStatus, MlcpOptions,
};

fn median(mut t: Vec<f64>) -> f64 {
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

fn row(path: &Path, reps: usize) -> Result<String, String> {
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    let relay = path
        .parent()
        .and_then(|p| p.file_name())
        .is_some_and(|d| d == "relay");
    let mut times = Vec::with_capacity(reps);
    let (kind, n, m, solver, status, r, rs): (_, _, String, String, LcpStatus, f64, f64);
    if relay {
        let p = read_relay(path).map_err(|e| e.to_string())?;
        let mut last = None;
        // One untimed warm-up run, then `reps` timed ones.
        for k in 0..=reps {
            let t0 = Instant::now();
            let out = solve_boxed(&p, &BoxedOptions::default()).map_err(|e| e.to_string())?;
            if k > 0 {
                times.push(t0.elapsed().as_secs_f64());
            }
            last = Some(out);
        }
        let out = last.expect("reps > 0");
        (kind, n, m) = ("boxed", p.dim(), String::new());
        (solver, status) = (out.method, out.status);
        (r, rs) = (out.residual.natural, out.residual.siconos);
    } else {
        let p = read_mlcp(path).map_err(|e| e.to_string())?;
        let mut last = None;
        // One untimed warm-up run, then `reps` timed ones.
        for k in 0..=reps {
            let t0 = Instant::now();
            let out = solve_mlcp(&p, &MlcpOptions::default()).map_err(|e| e.to_string())?;
            if k > 0 {
                times.push(t0.elapsed().as_secs_f64());
            }
            last = Some(out);
        }
        let out = last.expect("reps > 0");
        (kind, n, m) = ("mlcp", p.n(), p.m().to_string());
        (solver, status) = (out.method, out.status);
        (r, rs) = (out.residual.natural, out.residual.siconos);
    }
    Ok(format!(
        "{name},{kind},{n},{m},ours_{solver},{:.3e},{reps},{status},{r:.2e},{rs:.2e}",
        median(times)
    ))
}

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut reps = 11;
    if args.first().is_some_and(|a| a == "--reps") && args.len() > 1 {
        reps = args[1].parse().expect("--reps K, K > 0");
        args.drain(..2);
    }
    assert!(reps > 0, "--reps K, K > 0");
    for path in &args {
        match row(Path::new(path), reps) {
            Ok(line) => println!("{line}"),
            Err(e) => {
                let name = Path::new(path)
                    .file_name()
                    .unwrap_or_default()
                    .to_string_lossy();
                println!("{name},,,,ours,,{reps},refused: {},,", e.replace(',', ";"));
            }
        }
    }
}
