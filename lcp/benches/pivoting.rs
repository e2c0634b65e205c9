//! Lemke, Cottle-Dantzig, block principal pivoting and `solve_lcp` (auto,
//! the whole call: classification, equilibration, every attempt) on
//! well-conditioned random problems, side by side in one run.
//!
//! ```text
//! cargo bench -p lcpsolve --bench pivoting                 # n = 50 .. 1000
//! cargo bench -p lcpsolve --bench pivoting -- --quick      # n = 50, 100, 200
//! LCP_BENCH_SIZES=100,500 LCP_BENCH_REPS=3 cargo bench -p lcpsolve --bench pivoting
//! LCP_BENCH_SOLVERS=bpp,auto cargo bench -p lcpsolve --bench pivoting  # Lemke and these
//! LCP_BENCH_WRITE_DIR=out/bench cargo bench -p lcpsolve --bench pivoting
//! ```
//!
//! Two families, each with a planted solution so that half the constraints
//! are active:
//!
//! - `spd`: `M = A^T A / n + I`, `A_ij` uniform in [-1, 1] (symmetric,
//!   eigenvalues in [1, about 5]);
//! - `pd+skew`: `M = S + K`, `S` as above, `K = (B - B^T) / (2 sqrt n)`
//!   skew with `B_ij` uniform in [-1, 1] (nonsymmetric, positive definite).
//!
//! `q = w* - M z*` where a random half of the indices has `z*_i` in
//! [0.5, 1.5], `w*_i = 0` and the other half `z*_i = 0`, `w*_i` in [0.5, 1.5]:
//! q has mixed signs and the unique solution is `z*`.
//!
//! Each problem is solved `reps` times (5; 3 when one solve takes over 2 s),
//! the solvers alternating, and the table shows the median wall time, the
//! pivots (factorisations for bpp), the shared residual `r` of the answer,
//! `|z - z*|_inf` and each median over Lemke's, measured side by side in
//! one run, as a markdown table with the load average. `auto:bpp` is `solve_lcp` and the method whose answer it kept.
//!
//! With `LCP_BENCH_WRITE_DIR` set, every problem is also written there in
//! the dense Siconos format (`<family>_n<n>.dat`, `lcpsolve::to_siconos_dense`)
//! for timing other codes on the same data, e.g.
//! `/usr/bin/python3 /work/shared/bench/siconos_lemke_time.py DIR/spd_n100.dat`.

use std::time::{Duration, Instant};

use lcpsolve::{AutoSolver, BlockPivoting, Dantzig, Lcp, LcpSolution, LcpSolver, Lemke};
use nalgebra::{DMatrix, DVector};

#[path = "common/rng.rs"]
mod rng;
use rng::Rng;

#[path = "common/load.rs"]
mod load;
use load::load_average;

#[derive(Clone, Copy, PartialEq)]
enum Family {
    Spd,
    PdSkew,
}

impl Family {
    fn name(self) -> &'static str {
        match self {
            Family::Spd => "spd",
            Family::PdSkew => "pd+skew",
        }
    }
    fn file_stem(self) -> &'static str {
        match self {
            Family::Spd => "spd",
            Family::PdSkew => "pdskew",
        }
    }
}

/// The problem and its planted solution.
fn problem(family: Family, n: usize, seed: u64) -> (Lcp, DVector<f64>) {
    let mut rng = Rng(seed ^ ((n as u64) << 32) ^ (family as u64));
    let a = rng.matrix(n);
    let mut m = a.transpose() * &a / n as f64 + DMatrix::identity(n, n);
    if family == Family::PdSkew {
        let b = rng.matrix(n);
        m += (&b - b.transpose()) / (2.0 * (n as f64).sqrt());
    }
    // A random half of the indices is active (z* > 0, w* = 0).
    let (z, w) = rng.planted_half(n);
    let q = &w - &m * &z;
    (Lcp::new(m, q).expect("finite data"), z)
}

struct Stats {
    median: Duration,
    last: LcpSolution,
}

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn env_usize_list(name: &str) -> Option<Vec<usize>> {
    let s = std::env::var(name).ok()?;
    let v: Vec<usize> = s
        .split(',')
        .filter(|t| !t.trim().is_empty())
        .map(|t| {
            t.trim()
                .parse()
                .unwrap_or_else(|_| panic!("{name}: `{t}` is not a size"))
        })
        .collect();
    Some(v)
}

fn main() {
    // `cargo bench` passes `--bench`; only `--quick` means something here.
    let quick = std::env::args().any(|a| a == "--quick")
        || std::env::var("LCP_BENCH_QUICK").is_ok_and(|v| v != "0");
    let sizes = env_usize_list("LCP_BENCH_SIZES").unwrap_or_else(|| {
        if quick {
            vec![50, 100, 200]
        } else {
            vec![50, 100, 200, 500, 1000]
        }
    });
    let reps_wanted: usize = std::env::var("LCP_BENCH_REPS")
        .ok()
        .map(|v| v.parse().expect("LCP_BENCH_REPS: a count"))
        .unwrap_or(5)
        .max(1);
    let write_dir = std::env::var_os("LCP_BENCH_WRITE_DIR").map(std::path::PathBuf::from);
    if let Some(dir) = &write_dir {
        std::fs::create_dir_all(dir).expect("LCP_BENCH_WRITE_DIR: cannot create");
    }
    let seed = 20_261_212_u64;

    let all: Vec<Box<dyn LcpSolver>> = vec![
        Box::new(Lemke::default()),
        Box::new(Dantzig::default()),
        Box::new(BlockPivoting::default()),
        Box::new(AutoSolver::default()),
    ];
    // LCP_BENCH_SOLVERS=lemke,bpp picks some; Lemke always runs first (the
    // ratios are to it).
    let wanted: Option<Vec<String>> = std::env::var("LCP_BENCH_SOLVERS")
        .ok()
        .map(|v| v.split(',').map(|t| t.trim().to_string()).collect());
    let solvers: Vec<Box<dyn LcpSolver>> = all
        .into_iter()
        .filter(|s| {
            s.name() == "lemke"
                || wanted
                    .as_ref()
                    .is_none_or(|w| w.iter().any(|x| x == s.name()))
        })
        .collect();
    println!("Load average (1, 5, 15 min) before: {}", load_average());
    println!();
    println!("| family | n | method | reps | median ms | pivots | r | max abs(z - z*) | status | time / Lemke's |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for family in [Family::Spd, Family::PdSkew] {
        for &n in &sizes {
            let (lcp, z_star) = problem(family, n, seed);
            if let Some(dir) = &write_dir {
                let path = dir.join(format!("{}_n{n}.dat", family.file_stem()));
                std::fs::write(&path, lcpsolve::to_siconos_dense(&lcp))
                    .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            }
            let mut times: Vec<Vec<Duration>> = vec![Vec::new(); solvers.len()];
            let mut last: Vec<Option<LcpSolution>> = vec![None; solvers.len()];
            let mut reps = reps_wanted;
            let mut rep = 0;
            while rep < reps {
                for (k, s) in solvers.iter().enumerate() {
                    let t0 = Instant::now();
                    let sol = s.solve(&lcp).expect("default settings are valid");
                    let dt = t0.elapsed();
                    if rep == 0 && dt > Duration::from_secs(2) {
                        reps = reps.min(3);
                    }
                    times[k].push(dt);
                    last[k] = Some(sol);
                }
                rep += 1;
            }
            let stats: Vec<Stats> = times
                .into_iter()
                .zip(last)
                .map(|(t, l)| Stats {
                    median: median(t),
                    last: l.expect("at least one rep"),
                })
                .collect();
            let lemke_median = stats[0].median.as_secs_f64();
            for (k, st) in stats.iter().enumerate() {
                let s = &st.last;
                let name = if solvers[k].name() == "auto" {
                    format!("auto:{}", s.solver)
                } else {
                    s.solver.clone()
                };
                let ratio = st.median.as_secs_f64() / lemke_median;
                println!(
                    "| {} | {} | {} | {} | {:.3} | {} | {:.2e} | {:.2e} | {} | {:.3} |",
                    family.name(),
                    n,
                    name,
                    reps,
                    st.median.as_secs_f64() * 1e3,
                    s.pivots,
                    s.residual.natural,
                    dist(s.z.as_slice(), z_star.as_slice()),
                    s.status.as_str(),
                    ratio
                );
            }
        }
    }
    println!();
    println!("Load average after: {}", load_average());
    if let Some(dir) = &write_dir {
        eprintln!("problems written to {}", dir.display());
    }
}

/// `max_i |a_i - b_i|`.
fn dist(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
}
