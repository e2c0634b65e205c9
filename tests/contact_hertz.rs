//! Paper Sec. 5.2: the Hertz cylinder on a rigid plane, against the
//! CalculiX 2.20 reference runs of the same geometry
//! (`shared/reference/ccx/`, `hertz_fine_F*.json`).
//!
//! The contact half-width `a` and peak `p0` are the run summary's
//! (`InterfaceProfile::hertz_fit`): the Hertz ellipse
//! `p^2 = p0^2 (1 - x^2 / a^2)` (linear in `x^2`) fitted by least squares
//! to the pairs in compression, `x` along the plane from the scene's
//! declared first contact point, leaving out the last pair, whose
//! tributary straddles the contact edge. The largest pair pressure (at the
//! first pair's centroid `x = h/4`) is checked too.

use std::path::Path;

use lcrpim::scene::parse_scene;
use lcrpim::simulation::simulate as solve_contact_scene;

/// (F, p0, a) of the CalculiX fine runs.
const CCX: [(f64, f64, f64); 3] = [
    (1.0, 2.610, 0.2426),
    (1.5, 3.176, 0.2972),
    (2.0, 3.646, 0.3437),
];
const E: f64 = 20.0;
/// Regression bars against CalculiX (relative); the acceptance bars
/// are 2 % for p0 and 3.5 % for a.
const REGRESSION_P0: f64 = 0.003;
const REGRESSION_A: f64 = 0.003;
const REGRESSION_PMAX: f64 = 0.005;
const NU: f64 = 0.3;

fn hertz_scene(f: f64) -> String {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/hertz.toml")).unwrap();
    text.replace("pressure = 0.5", &format!("pressure = {}", f / 2.0))
}

#[test]
fn hertz_against_calculix() {
    for (f, p0_ref, a_ref) in CCX {
        let scene = parse_scene(&hertz_scene(f), Path::new("hertz.toml")).unwrap();
        let r = solve_contact_scene(&scene, Path::new(".")).unwrap();
        let step = &r.summary.steps[0];
        assert!(
            // Reaches 2.0e-15.
            (step.normal_force[0] - f / 2.0).abs() < 1e-13,
            "load balance {}",
            step.normal_force[0]
        );
        // The run summary's fit (`summary.json`, the report's tables).
        let profile = &step.profiles[0];
        let (p0, a) = (
            profile.hertz_fit.unwrap().peak,
            profile.hertz_fit.unwrap().half_width,
        );
        let (pmax, nc) = (profile.peak_pressure, profile.pairs_in_compression);
        let a_h = 2.0 * (f * (1.0 - NU * NU) / (std::f64::consts::PI * E)).sqrt();
        let p0_h = 2.0 * f / (std::f64::consts::PI * a_h);
        println!(
            "F = {f}: {nc} closed pairs; p0 = {p0:.4} ({:+.2} % vs CalculiX {p0_ref}, {:+.2} % vs Hertz {p0_h:.4}), \
             max pair pressure {pmax:.4} ({:+.2} %); a = {a:.4} ({:+.2} % vs CalculiX {a_ref}, {:+.2} % vs Hertz {a_h:.4})",
            100.0 * (p0 / p0_ref - 1.0),
            100.0 * (p0 / p0_h - 1.0),
            100.0 * (pmax / p0_ref - 1.0),
            100.0 * (a / a_ref - 1.0),
            100.0 * (a / a_h - 1.0),
        );
        assert!((p0 / p0_ref - 1.0).abs() < 0.02, "p0 {p0} vs {p0_ref}");
        assert!(
            (pmax / p0_ref - 1.0).abs() < 0.02,
            "max pressure {pmax} vs {p0_ref}"
        );
        assert!((a / a_ref - 1.0).abs() < 0.035, "a {a} vs {a_ref}");
        // Regression bars, far inside the acceptance bars above: the current
        // run gives p0 within 0.05 %, a within 0.07 % and the largest
        // pair pressure within 0.25 % of CalculiX at every F.
        assert!(
            (p0 / p0_ref - 1.0).abs() < REGRESSION_P0,
            "regression: p0 {p0} vs {p0_ref}"
        );
        assert!(
            (a / a_ref - 1.0).abs() < REGRESSION_A,
            "regression: a {a} vs {a_ref}"
        );
        assert!(
            (pmax / p0_ref - 1.0).abs() < REGRESSION_PMAX,
            "regression: max pressure {pmax} vs {p0_ref}"
        );
    }
}

#[test]
fn hertz_in_steps_ends_where_one_step_does() {
    // Frictionless contact is path independent: F = 1 in steps 0.4, 1.0
    // (the contact zone grows; normal gaps and pressures carry over).
    let one = parse_scene(&hertz_scene(1.0), Path::new("hertz.toml")).unwrap();
    let one = solve_contact_scene(&one, Path::new(".")).unwrap();
    let text = hertz_scene(1.0) + "\n[[step]]\nfactor = 0.4\n[[step]]\nfactor = 1.0\n";
    let two = parse_scene(&text, Path::new("hertz.toml")).unwrap();
    let two = solve_contact_scene(&two, Path::new(".")).unwrap();
    let closed =
        |r: &[lcrpim::contact::record::PairRecord]| r.iter().filter(|p| !p.state.is_open()).count();
    assert!(
        closed(&two.pairs[0][0]) < closed(&two.pairs[1][0]),
        "the contact zone grows"
    );
    for (p, q) in one.pairs[0][0].iter().zip(&two.pairs[1][0]) {
        assert!(
            // Reaches 1.1e-14.
            (p.pressure - q.pressure).abs() < 1e-12,
            "x {}: {} vs {}",
            p.x[0],
            p.pressure,
            q.pressure
        );
        // Reaches 1.4e-17.
        assert!((p.gap - q.gap).abs() < 1e-15);
    }
}

#[test]
fn hertz_solvers_agree_and_rows_are_pairs() {
    let mut results = Vec::new();
    for s in ["lemke", "dantzig", "qp"] {
        let text = hertz_scene(1.0).replace("solver = \"auto\"", &format!("solver = \"{s}\""));
        let scene = parse_scene(&text, Path::new("hertz.toml")).unwrap();
        let r = solve_contact_scene(&scene, Path::new(".")).unwrap();
        assert_eq!(
            r.summary.lcp_rows, r.summary.interfaces[0].pairs,
            "frictionless: one row per pair"
        );
        results.push(r);
    }
    let qp = &results[2].pairs[0][0];
    for r in &results[..2] {
        for (p, q) in r.pairs[0][0].iter().zip(qp) {
            // Reaches 0 (the QP answer is identical).
            assert!((p.pressure - q.pressure).abs() <= 1e-12 * q.pressure.abs().max(1.0));
        }
    }
}

#[test]
fn the_symmetry_line_pair_of_a_frictional_cylinder_sticks() {
    // Its tangential row is dropped (u_x fixed on the symmetry line), so it
    // carries no shear, and its slip is its node's own motion against the
    // rigid master: exactly zero. (It used to be the interpolation at the
    // tributary point, 2.0e-9 here and 1.3e-5 on a 16 x 33 mesh, which the
    // neighbours' motion leaks into while the node is held.)
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/hertz.toml"))
        .unwrap()
        .replace("max_gap = 0.1", "max_gap = 0.1\nmu = 0.3");
    let scene = lcrpim::scene::parse_scene(&text, Path::new("<hertz mu>")).unwrap();
    let r = solve_contact_scene(&scene, Path::new(".")).unwrap();
    let first = &r.pairs[0][0][0];
    println!(
        "symmetry-line pair: slip {:e}, state {:?}",
        first.slip, first.state
    );
    assert_eq!(r.summary.interfaces[0].tangential_dropped, 1);
    assert_eq!(first.shear, 0.0);
    assert_eq!(first.slip, 0.0);
    assert_eq!(first.state, lcrpim::contact::PairState::Stick);
}

/// Nodes graded towards the contact: `rings = 16` and `refine` with the
/// spacing 1/256 at the first contact point, growing by `growth` per unit
/// distance to the base 1/16.
fn graded(growth: f64) -> String {
    format!(
        "rings = 16, arc_nodes = 26, refine = {{ point = [0.0, 0.0], spacing = 0.00390625, growth = {growth} }}"
    )
}

/// Hertz's `(p0, a)` at the line load `f` on the bundled cylinder.
fn hertz_formula(f: f64) -> (f64, f64) {
    let e_star = E / (1.0 - NU * NU);
    let a = (4.0 * f / (std::f64::consts::PI * e_star)).sqrt();
    (2.0 * f / (std::f64::consts::PI * a), a)
}

/// The light-load cylinder (F = 0.1) with `geometry` in place of the
/// bundled rings and `extra` appended: its node count and profile.
fn light_load(geometry: &str, extra: &str) -> (usize, lcrpim::simulation::InterfaceProfile) {
    let text = hertz_scene(0.1).replace("rings = 64, arc_nodes = 101", geometry) + extra;
    let scene = parse_scene(&text, Path::new("hertz.toml")).unwrap();
    let r = solve_contact_scene(&scene, Path::new(".")).unwrap();
    (
        r.summary.bodies[0].nodes,
        r.summary.steps[0].profiles[0].clone(),
    )
}

/// A light load (F = 0.1, a/R about 0.08) needs nodes graded towards the
/// contact: with growth 0.05 under 2,000 nodes put 14 pairs in contact and
/// meet Hertz's formula (which the light load reaches: the quarter model's
/// finite size matters less) to 0.5 % in p0 and 1 % in a (the summary's
/// fit, from the declared first contact point); uniform rings of 1,863
/// nodes (48 x 75) close 4 pairs and miss p0 by more than 1 %.
#[test]
fn graded_nodes_reach_hertz_at_light_load() {
    let (p0, a) = hertz_formula(0.1);
    let (nodes, graded) = light_load(&graded(0.05), "");
    let fit_p0 = graded.hertz_fit.unwrap().peak / p0 - 1.0;
    let fit_a = graded.hertz_fit.unwrap().half_width / a - 1.0;
    println!(
        "graded: {nodes} nodes, {} pairs in contact, p0 {:+.3} %, a {:+.3} %",
        graded.pairs_in_compression,
        100.0 * fit_p0,
        100.0 * fit_a
    );
    assert!(nodes <= 3000, "{nodes}");
    assert!(graded.pairs_in_compression >= 10, "{graded:?}");
    assert!(fit_p0.abs() < 0.005 && fit_a.abs() < 0.01, "{graded:?}");
    let (nodes, uniform) = light_load("rings = 48, arc_nodes = 75", "");
    let uniform_p0 = uniform.hertz_fit.unwrap().peak / p0 - 1.0;
    println!(
        "uniform: {nodes} nodes, {} pairs in contact, p0 {:+.3} %",
        uniform.pairs_in_compression,
        100.0 * uniform_p0
    );
    assert!(uniform.pairs_in_compression < 10 && uniform_p0.abs() > 0.01);
}

/// The price of the sub-cell weight (`[rpim] subcell_weight`, default
/// 0.1) on graded nodes, whose cells near the arc are elongated: from SCNI
/// (0) to 0.5 the light-load p0 stays within 0.5 % and a within 1 % of
/// Hertz's formula at growth 0.05; at growth 0.1 (coarser at the contact
/// edge, a +1.7 %) the weight moves a by under 1 % too. (A fit measured
/// from the peak pair, half a spacing off the centre, once read this as
/// -6.7 % in a at 0.5.)
#[test]
fn graded_nodes_and_the_subcell_weight() {
    let (p0, a) = hertz_formula(0.1);
    let fit = |growth: f64, weight: f64| {
        let extra = format!("\n[rpim]\nsubcell_weight = {weight}\n");
        let (_, profile) = light_load(&graded(growth), &extra);
        let e_p0 = profile.hertz_fit.unwrap().peak / p0 - 1.0;
        let e_a = profile.hertz_fit.unwrap().half_width / a - 1.0;
        println!(
            "graded, growth {growth}, subcell_weight {weight}: p0 {:+.3} %, a {:+.3} %",
            100.0 * e_p0,
            100.0 * e_a
        );
        (e_p0, e_a)
    };
    for weight in [0.0, 0.1, 0.5] {
        let (e_p0, e_a) = fit(0.05, weight);
        assert!(e_p0.abs() < 0.005 && e_a.abs() < 0.01, "weight {weight}");
    }
    let (_, a_default) = fit(0.1, 0.1);
    let (_, a_half) = fit(0.1, 0.5);
    assert!((a_half - a_default).abs() < 0.01, "{a_default} vs {a_half}");
}
