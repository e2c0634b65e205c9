//! `solve_lcp`'s own overhead (issue 22 goal 4): on random families with a
//! planted solution and on LCP files (e.g. contact LCPs dumped by `lcrpim
//! run SCENE --dump-lcp DIR`), in one run, problem by problem: our `auto`
//! call (its total, the time inside the chosen method, the share of the
//! rest), one LU of M with faer (multithreaded, as block pivoting uses it)
//! and, through `scripts/lcp_overhead_siconos.py` under `/usr/bin/python3`,
//! one LAPACK LU of M (numpy) and Siconos' `lcp_lexicolemke`, `lcp_pgs` and
//! `lcp_psor` on the same file. Medians; prints a markdown table and writes
//! it, with a CSV, to `OUT/overhead.md` and `OUT/overhead.csv`.
//!
//! ```text
//! cargo bench -p lcpsolve --bench overhead                              # n = 1000, 2000
//! LCP_BENCH_FILES=/tmp/lcps LCP_BENCH_SIZES=1000 cargo bench -p lcpsolve --bench overhead
//! scripts/lcp_overhead.sh     # dumps contact LCPs, runs this, puts the table into docs/lcp-benchmarks.md
//! ```
//!
//! Environment (all optional): `LCP_BENCH_SIZES` (default `1000,2000`;
//! empty: none), `LCP_BENCH_FAMILIES` (any of `spd,pd+skew,p-not-pd`),
//! `LCP_BENCH_FILES` (a directory searched recursively for `*.dat`),
//! `LCP_BENCH_REPS` (default 5), `LCP_BENCH_OUT` (default `out/overhead`,
//! under `lcp/` when run by cargo), `LCP_BENCH_SICONOS=0` (ours only),
//! `LCP_BENCH_PYTHON` (default `/usr/bin/python3`).
//!
//! Definitions. *total*: the wall time of `solve_lcp_with` with the
//! default options (certification at 1e-12 on the equilibrated and on the
//! original data). *method*: [`lcpsolve::Attempt::method_seconds`] of the
//! attempt that produced the answer (its solve of the working data, with
//! its own judgement on that data). *overhead*: `(total - method) /
//! total`: the screens, the equilibration, the classification when it
//! runs, failed attempts, the unscaling and the certification on the
//! original data. Siconos' PGS and PSOR run at their tolerances 1e-10 and
//! 1e-12 (1000 sweeps at most); "fastest Siconos" is the fastest of
//! Lemke, PGS and PSOR whose answer has `r <= 1e-10` in our residual.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use lcpsolve::{read_siconos, solve_lcp_with, Lcp, SolveOptions};

#[path = "common/rng.rs"]
mod rng;

#[path = "common/families.rs"]
mod families;
use families::{problem, FAMILIES};

/// What one problem gave.
struct Measured {
    name: String,
    n: usize,
    total: f64,
    method: f64,
    solver: String,
    pivots: usize,
    status: String,
    r: f64,
    faer_lu: f64,
    /// `(method, tolerance, median seconds, r, info)` from the script.
    reference: Vec<(String, String, f64, f64, i64)>,
}

/// The 1-minute load average and the UTC time of day (`HH:MM:SS`).
fn load_now() -> (f64, String) {
    let load = std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next().and_then(|v| v.parse().ok()))
        .unwrap_or(f64::NAN);
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs())
        % 86_400;
    let hms = format!("{:02}:{:02}:{:02}", secs / 3600, secs / 60 % 60, secs % 60);
    (load, hms)
}

/// One line on the load over the run, from samples taken before each
/// problem and at the end.
fn load_line(samples: &[(f64, String)]) -> String {
    let lo = samples.iter().map(|s| s.0).fold(f64::INFINITY, f64::min);
    let hi = samples
        .iter()
        .map(|s| s.0)
        .fold(f64::NEG_INFINITY, f64::max);
    let (first, last) = (&samples[0].1, &samples[samples.len() - 1].1);
    format!(
        "Load average (1 minute) over the run: {lo:.2} to {hi:.2} ({} samples, {first} to {last} UTC; {} cores).",
        samples.len(),
        std::thread::available_parallelism().map_or(0, |n| n.get())
    )
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// One LU of M with faer (the copy into faer's matrix included: O(n^2)).
fn faer_lu(lcp: &Lcp) -> f64 {
    let t = Instant::now();
    let lu = lcp.m().to_owned().partial_piv_lu();
    let s = t.elapsed().as_secs_f64();
    std::hint::black_box(&lu);
    s
}

fn measure(name: &str, lcp: &Lcp, file: &Path, reps: usize, siconos: Option<&str>) -> Measured {
    let options = SolveOptions::default();
    let (mut totals, mut methods, mut lus) = (Vec::new(), Vec::new(), Vec::new());
    let mut last = None;
    for _ in 0..reps {
        let t = Instant::now();
        let report = solve_lcp_with(lcp, &options).expect("valid problem");
        totals.push(t.elapsed().as_secs_f64());
        let chosen = report
            .attempts
            .iter()
            .rev()
            .find(|a| a.solver == report.solution.solver)
            .expect("the answer's attempt");
        methods.push(chosen.method_seconds);
        last = Some(report);
        lus.push(faer_lu(lcp));
    }
    let report = last.expect("reps >= 1");
    let reference = siconos.map_or_else(Vec::new, |python| reference(python, file, reps));
    Measured {
        name: name.to_string(),
        n: lcp.dim(),
        total: median(totals),
        method: median(methods),
        solver: report.solution.solver.clone(),
        pivots: report.solution.pivots,
        status: report.solution.status.to_string(),
        r: report.solution.residual.natural,
        faer_lu: median(lus),
        reference,
    }
}

/// The script's lines for `file`.
fn reference(python: &str, file: &Path, reps: usize) -> Vec<(String, String, f64, f64, i64)> {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scripts/lcp_overhead_siconos.py");
    let out = Command::new(python)
        .arg(&script)
        .args(["--reps", &reps.to_string()])
        .arg(file)
        .stderr(std::process::Stdio::null())
        .output()
        .unwrap_or_else(|e| panic!("{python} {}: {e}", script.display()));
    assert!(
        out.status.success(),
        "{}: {:?}",
        script.display(),
        out.status
    );
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| {
            let f: Vec<&str> = l.split('\t').collect();
            (f.len() >= 5).then(|| {
                (
                    f[0].to_string(),
                    f[1].to_string(),
                    f[2].parse().unwrap_or(f64::NAN),
                    f[3].parse().unwrap_or(f64::NAN),
                    f[4].parse().unwrap_or(-1),
                )
            })
        })
        .collect()
}

fn ms(s: f64) -> String {
    if s.is_nan() {
        "-".into()
    } else {
        format!("{:.3}", s * 1e3)
    }
}

/// The fastest Siconos method (not the LU) with `r <= 1e-10` and info 0.
fn fastest_siconos(m: &Measured) -> Option<(String, f64)> {
    m.reference
        .iter()
        .filter(|(name, _, _, r, info)| name != "numpy_lu" && *r <= 1e-10 && *info == 0)
        .min_by(|a, b| a.2.total_cmp(&b.2))
        .map(|(name, tol, s, _, _)| {
            let label = if tol.is_empty() {
                name.clone()
            } else {
                format!("{name} {tol}")
            };
            (label, *s)
        })
}

fn reference_cell(m: &Measured, name: &str, tol: &str) -> String {
    m.reference
        .iter()
        .find(|(n, t, ..)| n == name && t == tol)
        .map_or("-".into(), |(_, _, s, r, info)| {
            let flag = if *info != 0 {
                format!(", info {info}")
            } else {
                String::new()
            };
            format!("{} ({r:.0e}{flag})", ms(*s))
        })
}

fn table(rows: &[Measured]) -> String {
    let mut t = String::new();
    t.push_str(
        "| problem | n | auto ms | chosen method (pivots) | method ms | overhead | r | faer LU ms | numpy LU ms | Siconos Lemke ms (r) | PGS 1e-10 ms (r) | PGS 1e-12 ms (r) | PSOR 1e-10 ms (r) | auto / fastest Siconos r <= 1e-10 | auto / faer LU | auto / numpy LU |\n",
    );
    t.push_str("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for m in rows {
        let numpy = m
            .reference
            .iter()
            .find(|x| x.0 == "numpy_lu")
            .map_or(f64::NAN, |x| x.2);
        let fastest = fastest_siconos(m).map_or("-".into(), |(label, s)| {
            format!("{:.2} ({label})", m.total / s)
        });
        let _ = writeln!(
            t,
            "| {} | {} | {} | {} ({}) | {} | {:.0} % | {:.1e} {} | {} | {} | {} | {} | {} | {} | {} | {:.2} | {} |",
            m.name,
            m.n,
            ms(m.total),
            m.solver,
            m.pivots,
            ms(m.method),
            100.0 * (m.total - m.method) / m.total,
            m.r,
            m.status,
            ms(m.faer_lu),
            ms(numpy),
            reference_cell(m, "lemke", ""),
            reference_cell(m, "pgs", "1e-10"),
            reference_cell(m, "pgs", "1e-12"),
            reference_cell(m, "psor", "1e-10"),
            fastest,
            m.total / m.faer_lu,
            if numpy.is_nan() {
                "-".into()
            } else {
                format!("{:.2}", m.total / numpy)
            },
        );
    }
    t
}

fn csv(rows: &[Measured]) -> String {
    let mut s = String::from("problem,n,source,method,tolerance,median_s,r,info\n");
    for m in rows {
        let _ = writeln!(
            s,
            "{},{},ours,auto,,{:e},{:e},{}",
            m.name, m.n, m.total, m.r, m.status
        );
        let _ = writeln!(
            s,
            "{},{},ours,method:{},,{:e},,",
            m.name, m.n, m.solver, m.method
        );
        let _ = writeln!(s, "{},{},ours,faer_lu,,{:e},,", m.name, m.n, m.faer_lu);
        for (name, tol, sec, r, info) in &m.reference {
            let src = if name == "numpy_lu" {
                "numpy"
            } else {
                "siconos"
            };
            let _ = writeln!(
                s,
                "{},{},{src},{name},{tol},{sec:e},{r:e},{info}",
                m.name, m.n
            );
        }
    }
    s
}

fn dat_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut paths: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    paths.sort();
    for p in paths {
        if p.is_dir() {
            dat_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "dat") {
            out.push(p);
        }
    }
}

fn env_list(name: &str, default: &str) -> Vec<String> {
    std::env::var(name)
        .unwrap_or_else(|_| default.into())
        .split(',')
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .collect()
}

fn main() {
    let sizes: Vec<usize> = env_list("LCP_BENCH_SIZES", "1000,2000")
        .iter()
        .map(|s| s.parse().expect("LCP_BENCH_SIZES: sizes"))
        .collect();
    let families = env_list("LCP_BENCH_FAMILIES", "spd,pd+skew,p-not-pd");
    let reps: usize = std::env::var("LCP_BENCH_REPS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(5)
        .max(1);
    let out = PathBuf::from(std::env::var("LCP_BENCH_OUT").unwrap_or("out/overhead".into()));
    let python = std::env::var("LCP_BENCH_PYTHON").unwrap_or("/usr/bin/python3".into());
    let siconos = std::env::var("LCP_BENCH_SICONOS").map_or(true, |v| v != "0");
    let siconos = siconos.then_some(python.as_str());
    let problems = out.join("problems");
    std::fs::create_dir_all(&problems).expect("output directory");
    let mut rows = Vec::new();
    let mut loads = Vec::new();
    for &n in &sizes {
        for f in &families {
            let (lcp, _) = problem(f, n, 20_261_216);
            let stem = FAMILIES.iter().find(|g| g.0 == f).expect("family").1;
            let path = problems.join(format!("{stem}_n{n}.dat"));
            std::fs::write(&path, lcpsolve::to_siconos_dense(&lcp)).expect("write problem");
            loads.push(load_now());
            let m = measure(f, &lcp, &path, reps, siconos);
            eprintln!(
                "{f} n = {n}: auto {} ms ({}), method {} ms",
                ms(m.total),
                m.solver,
                ms(m.method)
            );
            rows.push(m);
        }
    }
    let mut files = Vec::new();
    if let Ok(dir) = std::env::var("LCP_BENCH_FILES") {
        dat_files(Path::new(&dir), &mut files);
    }
    for path in files {
        let lcp = read_siconos(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let name = format!(
            "{}/{}",
            path.parent()
                .and_then(|p| p.file_name())
                .map_or("".into(), |s| s.to_string_lossy()),
            path.file_stem().map_or("".into(), |s| s.to_string_lossy())
        );
        loads.push(load_now());
        let m = measure(&name, &lcp, &path, reps, siconos);
        eprintln!(
            "{name}: auto {} ms ({}), method {} ms",
            ms(m.total),
            m.solver,
            ms(m.method)
        );
        rows.push(m);
    }
    loads.push(load_now());
    let t = format!("{}\n{}\n", table(&rows), load_line(&loads));
    println!("{t}");
    std::fs::write(out.join("overhead.md"), &t).expect("write table");
    std::fs::write(out.join("overhead.csv"), csv(&rows)).expect("write csv");
}
