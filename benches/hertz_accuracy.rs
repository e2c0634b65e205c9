//! What accuracy costs in time: the Hertz cylinder (paper Sec. 5.2) at
//! increasing nodal densities, error against the CalculiX fine run beside
//! the run time of each stage.
//!
//! ```text
//! cargo bench --bench hertz_accuracy            # F = 1.0 MN/m, 7 densities, a markdown table
//! HERTZ_BENCH_REPS=1 cargo bench --bench hertz_accuracy
//! ```
//!
//! The half-width `a` and the peak pressure `p0` are the run summary's
//! (`InterfaceProfile::hertz_fit`), as in
//! `tests/contact_hertz.rs` and the reproduce report.

use std::path::Path;
use std::time::Instant;

use lcrpim::scene::parse_scene;
use lcrpim::simulation::simulate as solve_contact_scene;

#[path = "../lcp/benches/common/load.rs"]
mod load;
use load::load_average;

/// CalculiX fine run for F = 1.0 MN/m (shared/reference/ccx).
const P0_CCX: f64 = 2.610;
const A_CCX: f64 = 0.2426;
const DENSITIES: [(usize, usize); 7] = [
    (12, 19),
    (16, 25),
    (24, 37),
    (32, 51),
    (48, 75),
    (64, 101),
    (96, 151),
];

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn main() {
    let reps: usize = std::env::var("HERTZ_BENCH_REPS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3);
    let base = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/hertz.toml"))
        .expect("scenes/hertz.toml");
    let (e, nu, f) = (20.0_f64, 0.3_f64, 1.0_f64);
    let a_h = 2.0 * (f * (1.0 - nu * nu) / (std::f64::consts::PI * e)).sqrt();
    let p0_h = 2.0 * f / (std::f64::consts::PI * a_h);
    println!(
        "Load average (1, 5, 15 min) before: {}; {reps} runs per density, medians.",
        load_average()
    );
    println!();
    println!(
        "| rings x arc nodes | nodes | pairs | LCP rows | total s (median) | stages of the last run: bodies s | factorisation s | \
         pairs s | condensation s | LCP s | p0 vs CalculiX | a vs CalculiX | p0 vs Hertz | a vs Hertz |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for (rings, arc) in DENSITIES {
        let text = base
            .replace("rings = 64", &format!("rings = {rings}"))
            .replace("arc_nodes = 101", &format!("arc_nodes = {arc}"));
        let scene = parse_scene(&text, Path::new("hertz.toml")).expect("the bundled scene parses");
        let mut times = Vec::new();
        let mut last = None;
        for _ in 0..reps {
            let t = Instant::now();
            let r = solve_contact_scene(&scene, Path::new(".")).expect("the bundled scene runs");
            times.push(t.elapsed().as_secs_f64());
            last = Some(r);
        }
        let r = last.unwrap();
        let s = &r.summary.stage_seconds;
        let profile = &r.summary.steps[0].profiles[0];
        let nan = f64::NAN;
        let (fit_p0, fit_a) = (
            profile.hertz_fit.map_or(nan, |f| f.peak),
            profile.hertz_fit.map_or(nan, |f| f.half_width),
        );
        let rows: usize = r.summary.interfaces.iter().map(|i| i.lcp_rows).sum();
        println!(
            "| {} x {} | {} | {} | {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.4} | {:+.2} % | {:+.2} % | {:+.2} % | {:+.2} % |",
            rings,
            arc,
            r.u[0].len() / 2,
            r.pairs[0][0].len(),
            rows,
            median(times),
            s.bodies,
            s.factorisation,
            s.pairs,
            s.condensation,
            s.lcp,
            100.0 * (fit_p0 / P0_CCX - 1.0),
            100.0 * (fit_a / A_CCX - 1.0),
            100.0 * (fit_p0 / p0_h - 1.0),
            100.0 * (fit_a / a_h - 1.0),
        );
    }
    println!();
    println!("Load average after: {}", load_average());
}
