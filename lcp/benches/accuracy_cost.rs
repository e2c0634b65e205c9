//! What accuracy costs in time: every method and tolerance on random
//! problems with a planted solution and on LCP files (e.g. contact LCPs
//! dumped by `lcrpim run SCENE --dump-lcp DIR`), with a table, a CSV and a
//! log-log SVG plot of error against time.
//!
//! ```text
//! cargo bench -p lcpsolve --bench accuracy_cost                  # n = 100, 500, 1000, 2000
//! cargo bench -p lcpsolve --bench accuracy_cost -- --quick       # n = 50, 100; 1 rep
//! LCP_BENCH_SIZES=100,500 LCP_BENCH_REPS=3 cargo bench -p lcpsolve --bench accuracy_cost
//! LCP_BENCH_FILES=/tmp/lcp-dumps LCP_BENCH_SIZES= cargo bench -p lcpsolve --bench accuracy_cost
//! LCP_BENCH_MERGE=1 cargo bench -p lcpsolve --bench accuracy_cost   # table + plot of OUT/*.csv
//! ```
//!
//! Environment (all optional):
//!
//! - `LCP_BENCH_SIZES`: sizes of the random problems (empty: none);
//! - `LCP_BENCH_FAMILIES`: any of `spd,pd+skew,p-not-pd` (default all);
//! - `LCP_BENCH_FILES`: a directory searched (recursively) for `*.dat`
//!   Siconos files, each a problem named `<parent dir>/<stem>`;
//! - `LCP_BENCH_REPS`: repetitions (default 3; a method whose first solve
//!   takes over `LCP_BENCH_MAX_SECS`, default 5 s, runs once);
//! - `LCP_BENCH_PGS_SWEEPS`: PGS's sweep limit (default 1000);
//! - `LCP_BENCH_QP_MAX_N`: the QP runs only up to this n (default 500:
//!   Clarabel factorises the dense KKT system, 1-9 s per solve at n = 500
//!   on the 2-core machine, growing as n^3);
//! - `LCP_BENCH_METHODS`: any of `lemke,dantzig,bpp,auto,qp,pgs` (default all);
//! - `LCP_BENCH_WRITE=0`: do not write the problems (large n);
//! - `LCP_BENCH_MEMORY=1`: print, for every solve, the peak resident memory
//!   above what the process held before it (Linux: `/proc/self/clear_refs`
//!   resets the peak, `VmHWM` in `/proc/self/status` reads it), i.e. the
//!   solver's memory beyond M and q;
//! - `LCP_BENCH_OUT`: output directory (default `out/accuracy_cost`, under
//!   `lcp/` when run by cargo); the rows go to `OUT/ours-<tag>.csv`
//!   (`LCP_BENCH_TAG`, default `run`), the random problems to
//!   `OUT/problems/<stem>_n<n>.dat` (Siconos dense format) with their
//!   planted solutions in `.zstar`, so that `scripts/siconos_time.py` times
//!   Siconos on the same data;
//! - `LCP_BENCH_MERGE=1`: solve nothing; read every `OUT/ours-*.csv` and
//!   `OUT/siconos-*.csv` row (ours
//!   and Siconos', same columns), print one table with the ratios to
//!   Siconos, write `OUT/accuracy_cost.csv` and `OUT/accuracy_cost.svg`.
//!
//! Families (planted solution: a random half of the indices has `z*_i` in
//! [0.5, 1.5] and `w*_i = 0`, the rest `z*_i = 0`, `w*_i` in [0.5, 1.5];
//! `q = w* - M z*`): `spd` `A^T A / n + I`; `pd+skew` that plus
//! `(B - B^T) / (2 sqrt n)`; `p-not-pd` the pd+skew matrix with its rows
//! scaled by `10^u`, `u` uniform in [-1.5, 1.5] (a P-matrix, not positive
//! definite: the bench prints what `MatrixClass` finds).
//!
//! Methods: `lemke`, `dantzig`, `bpp` (block pivoting alone, no fallback),
//! `auto` (the whole `solve_lcp` call) at the default bar 1e-12 (their cost
//! does not depend on it); `qp` (Clarabel, not polished) at tolerances 1e-4,
//! 1e-6, 1e-8, 1e-10 and `pgs` (projected Gauss-Seidel, omega = 1, from
//! z = 0) at 1e-4 .. 1e-12, each judged `solved` against its own tolerance.
//! The error is the forward error `|z - z*|_inf / |z*|_inf` where a planted
//! solution is known, else the residual `r = |min(z, w)|_inf / |q|_inf`.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use lcpsolve::{
    BlockPivoting, Dantzig, Lcp, LcpSolution, LcpSolver, Lemke, MatrixClass, PgsSettings,
    ProjectedGaussSeidel, QpSettings, QpSolver, SolveOptions,
};
use nalgebra::DVector;
use plotters::prelude::*;

#[path = "common/rng.rs"]
mod rng;

#[path = "common/families.rs"]
mod families;
use families::{problem, FAMILIES};

/// One line of the table and the CSV.
#[derive(Clone, Debug)]
struct Row {
    source: String,
    family: String,
    n: usize,
    method: String,
    tolerance: Option<f64>,
    median_s: f64,
    residual: f64,
    forward: Option<f64>,
    status: String,
    pivots: usize,
    reps: usize,
}

const HEADER: &str =
    "source,family,n,method,tolerance,median_s,residual,forward_error,status,pivots,reps";

fn opt(v: Option<f64>) -> String {
    v.map(|x| format!("{x:e}")).unwrap_or_default()
}

impl Row {
    fn csv(&self) -> String {
        format!(
            "{},{},{},{},{},{:e},{:e},{},{},{},{}",
            self.source,
            self.family,
            self.n,
            self.method,
            opt(self.tolerance),
            self.median_s,
            self.residual,
            opt(self.forward),
            self.status,
            self.pivots,
            self.reps
        )
    }

    fn parse(line: &str, at: &str) -> Result<Row, String> {
        let f: Vec<&str> = line.trim().split(',').collect();
        if f.len() != 11 {
            return Err(format!("{at}: {} fields, expected 11", f.len()));
        }
        let num = |i: usize, what: &str| -> Result<f64, String> {
            f[i].parse::<f64>()
                .map_err(|_| format!("{at}: {what} `{}` is not a number", f[i]))
        };
        let maybe = |i: usize, what: &str| -> Result<Option<f64>, String> {
            if f[i].is_empty() {
                Ok(None)
            } else {
                num(i, what).map(Some)
            }
        };
        Ok(Row {
            source: f[0].into(),
            family: f[1].into(),
            n: f[2]
                .parse()
                .map_err(|_| format!("{at}: n `{}` is not a count", f[2]))?,
            method: f[3].into(),
            tolerance: maybe(4, "tolerance")?,
            median_s: num(5, "median_s")?,
            residual: num(6, "residual")?,
            forward: maybe(7, "forward_error")?,
            status: f[8].into(),
            pivots: f[9]
                .parse()
                .map_err(|_| format!("{at}: pivots `{}` is not a count", f[9]))?,
            reps: f[10]
                .parse()
                .map_err(|_| format!("{at}: reps `{}` is not a count", f[10]))?,
        })
    }

    /// The plotted error: forward error if known, else the residual.
    fn error(&self) -> f64 {
        self.forward.unwrap_or(self.residual)
    }

    fn label(&self) -> String {
        if self.source == "ours" {
            self.method.clone()
        } else {
            format!("{}-{}", self.source, self.method)
        }
    }
}

/// A method at one tolerance, on our side.
struct Case {
    method: &'static str,
    tolerance: Option<f64>,
    solver: Box<dyn Fn(&Lcp) -> LcpSolution>,
}

/// Whether a case runs on a problem of dimension n.
fn runs_at(c: &Case, n: usize, qp_max_n: usize) -> bool {
    c.method != "qp" || n <= qp_max_n
}

fn cases(pgs_sweeps: usize) -> Vec<Case> {
    let mut v: Vec<Case> = vec![
        Case {
            method: "lemke",
            tolerance: None,
            solver: Box::new(|p| Lemke::default().solve(p).expect("valid settings")),
        },
        Case {
            method: "dantzig",
            tolerance: None,
            solver: Box::new(|p| Dantzig::default().solve(p).expect("valid settings")),
        },
        Case {
            method: "bpp",
            tolerance: None,
            solver: Box::new(|p| BlockPivoting::default().solve(p).expect("valid settings")),
        },
        Case {
            method: "auto",
            tolerance: None,
            solver: Box::new(|p| {
                lcpsolve::solve_lcp_with(p, &SolveOptions::default())
                    .expect("valid settings")
                    .solution
            }),
        },
    ];
    for t in [1e-4, 1e-6, 1e-8, 1e-10] {
        v.push(Case {
            method: "qp",
            tolerance: Some(t),
            solver: Box::new(move |p| {
                QpSolver::new(QpSettings {
                    tolerance: t,
                    polish: false,
                    ..Default::default()
                })
                .solve(p)
                .expect("valid settings")
                .judged(t)
            }),
        });
    }
    for t in [1e-4, 1e-6, 1e-8, 1e-10, 1e-12] {
        v.push(Case {
            method: "pgs",
            tolerance: Some(t),
            solver: Box::new(move |p| {
                ProjectedGaussSeidel::new(PgsSettings {
                    tolerance: Some(t),
                    max_sweeps: Some(pgs_sweeps),
                    relaxation: 1.0,
                    ..Default::default()
                })
                .solve(p)
                .expect("valid settings")
            }),
        });
    }
    v
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// `VmHWM` and `VmRSS` of this process in bytes (Linux), after resetting
/// the peak when `reset`.
fn memory(reset: bool) -> Option<(u64, u64)> {
    if reset {
        std::fs::write("/proc/self/clear_refs", "5").ok()?;
    }
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let field = |name: &str| -> Option<u64> {
        let line = status.lines().find(|l| l.starts_with(name))?;
        let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
        Some(kb * 1024)
    };
    Some((field("VmHWM:")?, field("VmRSS:")?))
}

/// Where `auto`'s time goes (`LCP_BENCH_PARTS=1`): medians of the whole
/// call, of block pivoting alone, of one classification (`MatrixClass::of`)
/// and of one accurate residual, printed on stderr.
fn parts(family: &str, lcp: &Lcp, reps: usize) {
    let time = |f: &dyn Fn()| -> f64 {
        let mut t = Vec::new();
        for _ in 0..reps.max(3) {
            let t0 = Instant::now();
            f();
            t.push(t0.elapsed().as_secs_f64());
        }
        median(t)
    };
    let z = BlockPivoting::default().solve(lcp).expect("valid").z;
    let auto = time(&|| {
        lcpsolve::solve_lcp_with(lcp, &SolveOptions::default()).expect("valid");
    });
    let bpp = time(&|| {
        BlockPivoting::default().solve(lcp).expect("valid");
    });
    let class = time(&|| {
        MatrixClass::of(lcp);
    });
    let residual = time(&|| {
        lcpsolve::Residual::of_accurate(lcp, &z);
    });
    eprintln!(
        "parts {family} n = {}: auto {:.1} ms, bpp {:.1} ms, classification {:.1} ms, accurate residual {:.1} ms",
        lcp.dim(),
        auto * 1e3,
        bpp * 1e3,
        class * 1e3,
        residual * 1e3
    );
}

/// Runs every case on `lcp`, interleaved over the repetitions.
fn run_problem(
    family: &str,
    lcp: &Lcp,
    z_star: Option<&DVector<f64>>,
    cases: &[Case],
    reps: usize,
    max_secs: f64,
    qp_max_n: usize,
) -> Vec<Row> {
    let n = lcp.dim();
    let cases: Vec<&Case> = cases.iter().filter(|c| runs_at(c, n, qp_max_n)).collect();
    let mut times: Vec<Vec<f64>> = vec![Vec::new(); cases.len()];
    let mut last: Vec<Option<LcpSolution>> = vec![None; cases.len()];
    for rep in 0..reps {
        for (k, c) in cases.iter().enumerate() {
            if rep > 0 && times[k][0] > max_secs {
                continue;
            }
            let track = std::env::var("LCP_BENCH_MEMORY").is_ok_and(|v| v != "0");
            let before = if track { memory(true) } else { None };
            let t0 = Instant::now();
            let sol = (c.solver)(lcp);
            times[k].push(t0.elapsed().as_secs_f64());
            if let (Some((_, rss)), Some((peak, _))) = (before, memory(false).filter(|_| track)) {
                let m_bytes = (n * n * 8) as f64;
                eprintln!(
                    "memory {family} n = {n} {}: peak {:.1} MB above the {:.1} MB held before (M is {:.1} MB; n^2 x 8 bytes x {:.2})",
                    c.method,
                    peak.saturating_sub(rss) as f64 / 1e6,
                    rss as f64 / 1e6,
                    m_bytes / 1e6,
                    peak.saturating_sub(rss) as f64 / m_bytes
                );
            }
            last[k] = Some(sol);
        }
    }
    let z_inf = z_star.map(|z| z.amax().max(f64::MIN_POSITIVE));
    cases
        .iter()
        .zip(times)
        .zip(last)
        .map(|((c, t), sol)| {
            let sol = sol.expect("at least one repetition");
            let method = if c.method == "auto" {
                format!("auto:{}", sol.solver)
            } else {
                c.method.to_string()
            };
            Row {
                source: "ours".into(),
                family: family.into(),
                n,
                method,
                tolerance: c.tolerance,
                reps: t.len(),
                median_s: median(t),
                residual: sol.residual.natural,
                forward: z_star.map(|z| {
                    sol.z
                        .iter()
                        .zip(z.iter())
                        .fold(0.0_f64, |a, (x, y)| a.max((x - y).abs()))
                        / z_inf.unwrap_or(1.0)
                }),
                status: sol.status.as_str().into(),
                pivots: sol.pivots,
            }
        })
        .collect()
}

fn dat_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        panic!("LCP_BENCH_FILES: cannot read {}", dir.display());
    };
    let mut entries: Vec<PathBuf> = entries.flatten().map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            dat_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "dat") {
            out.push(p);
        }
    }
}

fn file_family(path: &Path) -> String {
    let stem = path.file_stem().unwrap_or_default().to_string_lossy();
    match path.parent().and_then(|p| p.file_name()) {
        Some(d) => format!("{}/{stem}", d.to_string_lossy()),
        None => stem.into_owned(),
    }
}

fn env_list(name: &str) -> Option<Vec<String>> {
    let s = std::env::var(name).ok()?;
    Some(
        s.split(',')
            .map(|t| t.trim().to_string())
            .filter(|t| !t.is_empty())
            .collect(),
    )
}

fn env_num<T: std::str::FromStr>(name: &str, default: T) -> T {
    match std::env::var(name) {
        Ok(v) => v
            .trim()
            .parse()
            .unwrap_or_else(|_| panic!("{name}: `{v}` is not a number")),
        Err(_) => default,
    }
}

/// The CSV of `rows`, with its header.
fn rows_csv(rows: &[Row]) -> String {
    let mut csv = String::from(HEADER);
    csv.push('\n');
    for r in rows {
        csv.push_str(&r.csv());
        csv.push('\n');
    }
    csv
}

fn print_rows(rows: &[Row]) {
    // Siconos' medians per problem: lexicolemke, and PGS per tolerance.
    let mut lemke: BTreeMap<(String, usize), f64> = BTreeMap::new();
    let mut pgs: BTreeMap<(String, usize, String), f64> = BTreeMap::new();
    for r in rows.iter().filter(|r| r.source == "siconos") {
        let key = (r.family.clone(), r.n);
        if r.method == "lexicolemke" {
            lemke.insert(key, r.median_s);
        } else if r.method == "pgs" {
            pgs.insert((r.family.clone(), r.n, opt(r.tolerance)), r.median_s);
        }
    }
    println!(
        "{:<22} {:>5} {:<20} {:>7} {:>11} {:>9} {:>9} {:<17} {:>7} {:>8}",
        "family", "n", "method", "tol", "median_s", "r", "fwd err", "status", "pivots", "/siconos"
    );
    for r in rows {
        let reference = if r.source == "siconos" {
            None
        } else if r.method == "pgs" {
            pgs.get(&(r.family.clone(), r.n, opt(r.tolerance)))
        } else {
            lemke.get(&(r.family.clone(), r.n))
        };
        let ratio = reference
            .map(|s| format!("{:.3}", r.median_s / s))
            .unwrap_or_else(|| "-".into());
        println!(
            "{:<22} {:>5} {:<20} {:>7} {:>11.4e} {:>9.2e} {:>9} {:<17} {:>7} {:>8}",
            r.family,
            r.n,
            r.label(),
            r.tolerance
                .map(|t| format!("{t:.0e}"))
                .unwrap_or("-".into()),
            r.median_s,
            r.residual,
            r.forward
                .map(|f| format!("{f:.2e}"))
                .unwrap_or_else(|| "-".into()),
            r.status,
            r.pivots,
            ratio
        );
    }
}

const COLOURS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// The series of the plot: one marker and colour per method.
fn series_of(label: &str) -> usize {
    let base = label.split(':').next().unwrap_or(label);
    match base {
        "lemke" => 0,
        "dantzig" => 1,
        "bpp" => 2,
        "auto" => 3,
        "qp" => 4,
        "pgs" => 5,
        "siconos-lexicolemke" => 6,
        _ => 7,
    }
}

type LogChart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<
        plotters::coord::combinators::LogCoord<f64>,
        plotters::coord::combinators::LogCoord<f64>,
    >,
>;

/// One method's points: circles for the exact methods, triangles for the
/// approximate ones and Siconos; filled when solved, hollow when not.
fn draw_marker<'a, 'b: 'a>(
    chart: &mut LogChart<'a, 'b>,
    points: Vec<((f64, f64), bool)>,
    series: usize,
    name: &str,
) {
    let colour = COLOURS[series];
    chart
        .draw_series(points.into_iter().map(move |(c, solved)| {
            let s = if solved {
                colour.filled()
            } else {
                colour.stroke_width(1)
            };
            if series < 4 {
                Circle::new(c, 4, s).into_dyn()
            } else {
                TriangleMarker::new(c, 5, s).into_dyn()
            }
        }))
        .expect("svg")
        .label(name)
        .legend(move |(x, y)| {
            if series < 4 {
                Circle::new((x + 8, y), 4, colour.filled()).into_dyn()
            } else {
                TriangleMarker::new((x + 8, y), 5, colour.filled()).into_dyn()
            }
        });
}

/// A log-log plot of error against median time, random problems (forward
/// error) on the left, files (residual) on the right.
fn plot(rows: &[Row], path: &Path) {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1200, 560)).into_drawing_area();
        root.fill(&WHITE).expect("svg");
        let panels = root.split_evenly((1, 2));
        let floor = 1e-17;
        for (k, area) in panels.iter().enumerate() {
            let mine: Vec<&Row> = rows
                .iter()
                .filter(|r| (r.forward.is_some()) == (k == 0))
                .collect();
            let (caption, ylabel) = if k == 0 {
                (
                    "random problems (planted solution)",
                    "forward error |z - z*| / |z*|",
                )
            } else {
                ("LCP files (contact LCPs)", "residual r")
            };
            let tmin = mine
                .iter()
                .map(|r| r.median_s)
                .fold(f64::INFINITY, f64::min)
                .max(1e-7);
            let tmax = mine.iter().map(|r| r.median_s).fold(1e-6, f64::max);
            let emax = mine
                .iter()
                .map(|r| r.error())
                .filter(|e| e.is_finite())
                .fold(1e-6, f64::max)
                .min(1e3);
            let mut chart = ChartBuilder::on(area)
                .caption(caption, ("sans-serif", 16))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d(
                    (tmin / 2.0..tmax * 2.0).log_scale(),
                    (floor..emax * 10.0).log_scale(),
                )
                .expect("svg");
            chart
                .configure_mesh()
                .x_desc("median seconds")
                .y_desc(ylabel)
                .x_label_formatter(&|v| format!("{v:.0e}"))
                .y_label_formatter(&|v| format!("{v:.0e}"))
                .draw()
                .expect("svg");
            #[allow(clippy::type_complexity)] // series index -> (name, ((cost, error), certified))
            let mut by: BTreeMap<usize, (String, Vec<((f64, f64), bool)>)> = BTreeMap::new();
            for r in &mine {
                let s = series_of(&r.label());
                let name = match s {
                    3 => "auto".to_string(),
                    _ => r.label(),
                };
                let e = r.error();
                let e = if e.is_finite() {
                    e.clamp(floor, emax * 5.0)
                } else {
                    emax * 5.0
                };
                by.entry(s)
                    .or_insert_with(|| (name, Vec::new()))
                    .1
                    .push(((r.median_s, e), r.status == "solved"));
            }
            for (s, (name, pts)) in by {
                draw_marker(&mut chart, pts, s, &name);
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()
                .expect("svg");
        }
        root.present().expect("svg");
    }
    let mut text = svg;
    let _ = write!(
        text,
        "\n<!-- filled: solved at the method's tolerance; hollow: not solved -->\n"
    );
    std::fs::write(path, text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
}

fn merge(out: &Path) {
    let mut files: Vec<PathBuf> = std::fs::read_dir(out)
        .unwrap_or_else(|e| panic!("LCP_BENCH_OUT {}: {e}", out.display()))
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            // The rows of ours and of scripts/siconos_time.py, not the
            // other CSVs of the run (the MLCP timings, the load average).
            let name = p
                .file_name()
                .map_or(String::new(), |f| f.to_string_lossy().into_owned());
            name.ends_with(".csv") && (name.starts_with("ours-") || name.starts_with("siconos-"))
        })
        .collect();
    files.sort();
    let mut rows = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        for (i, line) in text.lines().enumerate() {
            if i == 0 || line.trim().is_empty() {
                continue;
            }
            match Row::parse(line, &format!("{}:{}", f.display(), i + 1)) {
                Ok(r) => rows.push(r),
                Err(e) => panic!("{e}"),
            }
        }
    }
    // Random families first, then files; by n, then ours before Siconos.
    rows.sort_by(|a, b| {
        (a.forward.is_none(), &a.family, a.n, a.source != "ours").cmp(&(
            b.forward.is_none(),
            &b.family,
            b.n,
            b.source != "ours",
        ))
    });
    print_rows(&rows);
    let csv = rows_csv(&rows);
    let csv_path = out.join("accuracy_cost.csv");
    std::fs::write(&csv_path, csv).unwrap_or_else(|e| panic!("{}: {e}", csv_path.display()));
    let svg_path = out.join("accuracy_cost.svg");
    plot(&rows, &svg_path);
    println!(
        "{} rows from {} files; wrote {} and {}",
        rows.len(),
        files.len(),
        csv_path.display(),
        svg_path.display()
    );
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let out = PathBuf::from(std::env::var("LCP_BENCH_OUT").unwrap_or("out/accuracy_cost".into()));
    std::fs::create_dir_all(&out).unwrap_or_else(|e| panic!("{}: {e}", out.display()));
    if std::env::var("LCP_BENCH_MERGE").is_ok_and(|v| v != "0") {
        merge(&out);
        return;
    }
    let sizes: Vec<usize> = env_list("LCP_BENCH_SIZES")
        .map(|v| {
            v.iter()
                .map(|t| {
                    t.parse()
                        .unwrap_or_else(|_| panic!("LCP_BENCH_SIZES: `{t}` is not a size"))
                })
                .collect()
        })
        .unwrap_or_else(|| {
            if quick {
                vec![50, 100]
            } else {
                vec![100, 500, 1000, 2000]
            }
        });
    let families: Vec<String> = env_list("LCP_BENCH_FAMILIES")
        .unwrap_or_else(|| FAMILIES.iter().map(|f| f.0.to_string()).collect());
    for f in &families {
        if !FAMILIES.iter().any(|g| g.0 == f) {
            panic!("LCP_BENCH_FAMILIES: unknown family `{f}` (spd, pd+skew, p-not-pd)");
        }
    }
    let reps = if quick {
        1
    } else {
        env_num("LCP_BENCH_REPS", 3usize).max(1)
    };
    let max_secs = env_num("LCP_BENCH_MAX_SECS", 5.0f64);
    let sweeps = env_num("LCP_BENCH_PGS_SWEEPS", 1000usize).max(1);
    let qp_max_n = env_num("LCP_BENCH_QP_MAX_N", 500usize);
    let tag = std::env::var("LCP_BENCH_TAG").unwrap_or("run".into());
    let methods = env_list("LCP_BENCH_METHODS");
    let cases: Vec<Case> = cases(sweeps)
        .into_iter()
        .filter(|c| {
            methods
                .as_ref()
                .is_none_or(|m| m.iter().any(|x| x == c.method))
        })
        .collect();
    let write = std::env::var("LCP_BENCH_WRITE").map_or(true, |v| v != "0");
    let problems_dir = out.join("problems");
    std::fs::create_dir_all(&problems_dir).expect("problems directory");
    let mut rows = Vec::new();
    let seed = 20_261_216_u64;
    for n in &sizes {
        for f in &families {
            let (lcp, z_star) = problem(f, *n, seed);
            let stem = FAMILIES.iter().find(|g| g.0 == f).expect("family").1;
            if write {
                let path = problems_dir.join(format!("{stem}_n{n}.dat"));
                std::fs::write(&path, lcpsolve::to_siconos_dense(&lcp))
                    .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                let zs: String = z_star.iter().map(|v| format!("{v:e}\n")).collect();
                std::fs::write(path.with_extension("zstar"), zs).expect("zstar");
            }
            let class = MatrixClass::of(&lcp);
            eprintln!(
                "{f} n = {n}: positive definite {}, P {}, symmetric {}",
                class.positive_definite, class.p_matrix, class.symmetric
            );
            if std::env::var("LCP_BENCH_PARTS").is_ok_and(|v| v != "0") {
                parts(f, &lcp, reps);
            }
            rows.extend(run_problem(
                f,
                &lcp,
                Some(&z_star),
                &cases,
                reps,
                max_secs,
                qp_max_n,
            ));
        }
    }
    if let Some(dir) = std::env::var_os("LCP_BENCH_FILES").filter(|d| !d.is_empty()) {
        let mut files = Vec::new();
        dat_files(Path::new(&dir), &mut files);
        for path in files {
            let lcp = match lcpsolve::read_siconos(&path) {
                Ok(l) => l,
                Err(e) => panic!("{}: {e}", path.display()),
            };
            let family = file_family(&path);
            eprintln!("{family}: n = {}", lcp.dim());
            rows.extend(run_problem(
                &family, &lcp, None, &cases, reps, max_secs, qp_max_n,
            ));
        }
    }
    print_rows(&rows);
    let csv = rows_csv(&rows);
    let path = out.join(format!("ours-{tag}.csv"));
    std::fs::write(&path, csv).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    println!("wrote {} ({} rows)", path.display(), rows.len());
}
