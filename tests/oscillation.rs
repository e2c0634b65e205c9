//! Issue 8, item 7: pair-to-pair oscillation of the contact pressure in
//! the interior of a smooth pressure field, and the interior pressure
//! against the CalculiX 2.20 reference runs (`tests/data/oscillation/`,
//! copied from `shared/reference/ccx/`, see the README there), for both
//! pair schemes (`pairs = "tributary"`, the default against a rigid body,
//! and `pairs = "dual"`, the default between two deformable bodies,
//! `src/contact/pairs.rs`).
//!
//! The measures, over the closed pairs whose `x` lies in a fixed interior
//! window (away from the symmetry corner `x = 0` and the singular edge
//! `x = 1`; the same window at every density, so that the figures can be
//! compared under refinement):
//!
//! - oscillation: the root mean square of the second difference
//!   `d2_i = p_i - (w_- p_{i-1} + w_+ p_{i+1})` (`w_-+` the linear
//!   interpolation weights at `x_i`, 1/2 on uniform pairs) over the window,
//!   relative to the mean pressure there; the largest `|d2_i|` is printed
//!   too. A smooth profile contributes about `h^2 p'' / 2`; the same
//!   measure of the reference, interpolated at the pairs' `x`, is printed as
//!   that floor (at most 0.08 % here);
//! - error: the largest `|p_i / p_ref(x_i) - 1|` over the window against the
//!   finest reference mesh.

mod common;

use common::{crate_path, num, read_csv, simulate_text};

/// `(x, pressure)` of a reference file.
fn reference(name: &str) -> Vec<(f64, f64)> {
    let (_, rows) = read_csv(&crate_path(&format!("tests/data/oscillation/{name}.csv")));
    rows.iter().map(|r| (num(r, 0), num(r, 1))).collect()
}

/// The mean of the reference pressure over `[x - w, x + w]` (trapezoids on
/// the piecewise linear interpolant; `w = 0` interpolates). The
/// non-matching FE nodal pressures scatter by about 0.5 % from node to
/// node, so the two-body comparison uses a window of one lower spacing of
/// the finest reference, as the reference's `p_window_stations`.
fn reference_at(r: &[(f64, f64)], x: f64, w: f64) -> f64 {
    let interp = |x: f64| {
        let k = r.partition_point(|p| p.0 < x).clamp(1, r.len() - 1);
        let (a, b) = (r[k - 1], r[k]);
        a.1 + (b.1 - a.1) * (x - a.0) / (b.0 - a.0)
    };
    if w == 0.0 {
        return interp(x);
    }
    let (lo, hi) = ((x - w).max(r[0].0), x + w);
    let n = 64;
    let dx = (hi - lo) / n as f64;
    (0..n)
        .map(|i| 0.5 * (interp(lo + i as f64 * dx) + interp(lo + (i + 1) as f64 * dx)))
        .sum::<f64>()
        / n as f64
}

/// Oscillation and reference figures of one run (all printed).
#[derive(Debug)]
#[allow(dead_code)]
struct Figures {
    /// RMS of the second difference over the window, over the mean pressure.
    oscillation: f64,
    /// Largest `|d2_i|` over the window, over the mean pressure.
    max_d2: f64,
    /// Where it is largest.
    x_max_d2: f64,
    /// The oscillation measure of the reference at the same `x`.
    reference_floor: f64,
    /// Largest `|p_i / p_ref(x_i) - 1|` over the window.
    reference_error: f64,
    /// Where it is largest.
    x_reference: f64,
    /// Pairs in the window.
    pairs: usize,
}

/// Whether `x` is in `[lo, hi]` (pairs on the ends, up to round-off, count).
fn in_window(x: f64, lo: f64, hi: f64) -> bool {
    x >= lo - 1e-9 && x <= hi + 1e-9
}

/// `(rms d2 / mean, max |d2| / mean, where)` of `(x, p)` over the points
/// with `x` in `[lo, hi]` that have neighbours on both sides.
fn second_difference(p: &[(f64, f64)], lo: f64, hi: f64) -> (f64, f64, f64, usize) {
    let inside: Vec<usize> = (1..p.len() - 1)
        .filter(|&i| in_window(p[i].0, lo, hi))
        .collect();
    let mean = inside.iter().map(|&i| p[i].1).sum::<f64>() / inside.len() as f64;
    let (mut ss, mut worst, mut at) = (0.0, 0.0, 0.0);
    for &i in &inside {
        let (xa, x, xb) = (p[i - 1].0, p[i].0, p[i + 1].0);
        let wb = (x - xa) / (xb - xa);
        let d2 = (p[i].1 - ((1.0 - wb) * p[i - 1].1 + wb * p[i + 1].1)) / mean;
        ss += d2 * d2;
        if d2.abs() > worst {
            (worst, at) = (d2.abs(), x);
        }
    }
    ((ss / inside.len() as f64).sqrt(), worst, at, inside.len())
}

/// The figures of the closed pairs `(x, p)` (ordered by `x`) over `[lo, hi]`.
fn figures(pairs: &[(f64, f64)], lo: f64, hi: f64, r: &[(f64, f64)], w: f64) -> Figures {
    let (oscillation, max_d2, x_max_d2, n) = second_difference(pairs, lo, hi);
    let on_ref: Vec<(f64, f64)> = pairs
        .iter()
        .map(|&(x, _)| (x, reference_at(r, x, w)))
        .collect();
    let (reference_floor, ..) = second_difference(&on_ref, lo, hi);
    let mut f = Figures {
        oscillation,
        max_d2,
        x_max_d2,
        reference_floor,
        reference_error: 0.0,
        x_reference: 0.0,
        pairs: n,
    };
    for &(x, p) in pairs.iter().filter(|q| in_window(q.0, lo, hi)) {
        let e = (p / reference_at(r, x, w) - 1.0).abs();
        if e > f.reference_error {
            (f.reference_error, f.x_reference) = (e, x);
        }
    }
    f
}

fn scene(file: &str, scheme: &str, replace: &[(&str, String)]) -> String {
    let mut text =
        std::fs::read_to_string(crate_path(&format!("tests/data/oscillation/{file}"))).unwrap();
    for (a, b) in replace {
        assert!(text.contains(a), "{file}: no '{a}'");
        text = text.replace(a, b);
    }
    assert!(text.contains("mu = 0.0\n"));
    if scheme == "auto" {
        // The default.
        return text;
    }
    text.replacen(
        "mu = 0.0\n",
        &format!("mu = 0.0\npairs = \"{scheme}\"\n"),
        1,
    )
}

/// `(x, p)` of interface 0 after the last step, closed pairs only, by `x`.
fn closed_pairs(r: &lcrpim::simulation::Results) -> Vec<(f64, f64)> {
    let mut v: Vec<(f64, f64)> = r.pairs.last().unwrap()[0]
        .iter()
        .filter(|p| !p.state.is_open())
        .map(|p| (p.x[0], p.pressure))
        .collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    v
}

/// The punch's interior window.
const PUNCH_WINDOW: (f64, f64) = (0.2, 0.5);
/// The two bodies' interior window.
const TWOBODY_WINDOW: (f64, f64) = (0.15, 0.75);

fn punch_text(nx: usize, scheme: &str) -> String {
    let ny = (nx - 1) / 2 + 1;
    scene(
        "punch.toml",
        scheme,
        &[("nx = 81, ny = 41", format!("nx = {nx}, ny = {ny}"))],
    )
}

/// The punch on a block of `nx x (nx + 1) / 2` nodes (spacing `4 / (nx - 1)`).
fn punch(nx: usize, scheme: &str) -> Figures {
    let r = simulate_text(&punch_text(nx, scheme), None);
    let p = closed_pairs(&r);
    let (lo, hi) = PUNCH_WINDOW;
    let f = figures(&p, lo, hi, &reference("punch_n160_mu0"), 0.0);
    println!("punch {nx}, {scheme}: {f:?}");
    f
}

/// The two-body case: lower `nx x (nx + 3) / 4` nodes, upper (the slave)
/// `n_upper x n_upper`.
fn twobody(nx: usize, n_upper: usize, scheme: &str) -> Figures {
    let ny = (nx - 1) / 4 + 1;
    let text = scene(
        "twobody.toml",
        scheme,
        &[
            ("nx = 81, ny = 21", format!("nx = {nx}, ny = {ny}")),
            (
                "nx = 34, ny = 34",
                format!("nx = {n_upper}, ny = {n_upper}"),
            ),
        ],
    );
    let p = closed_pairs(&simulate_text(&text, None));
    let (lo, hi) = TWOBODY_WINDOW;
    let f = figures(&p, lo, hi, &reference("twobody_h0p0125"), 0.0125);
    println!("two bodies {nx} / {n_upper}, {scheme}: {f:?}");
    f
}

/// Asserts `f` within the bars `(oscillation, reference error)`.
fn check(name: &str, f: &Figures, bars: (f64, f64)) {
    assert!(
        f.oscillation < bars.0,
        "{name}: oscillation {:.4} (bar {})",
        f.oscillation,
        bars.0
    );
    assert!(
        f.reference_error < bars.1,
        "{name}: error vs CalculiX {:.4} at x = {} (bar {})",
        f.reference_error,
        f.x_reference,
        bars.1
    );
}

// Bars: about 1.3 times the measured figures (in the comments), which
// are `(oscillation, error)` over the windows above. The goal is an
// oscillation under 1 % and an error under 2 %, converging.

#[test]
fn punch_default_pairs() {
    // The default: tributary pairs against the rigid punch (`pairs =
    // "auto"`), sub-cell weight 0.1. Reach (2.05 %, 2.36 %), (0.23 %,
    // 0.30 %) and (0.038 %, 0.25 %) at 41, 81 and 161 nodes across (with
    // SCNI alone: (6.93 %, 5.84 %) and (3.22 %, 2.20 %) at 41 and 81).
    // Before the tributaries were cut at the punch edge (issue 19, item 5):
    // (2.58 %, 2.51 %), (0.23 %, 0.24 %), (0.038 %, 0.24 %); the wider
    // window below gained more than this one lost.
    let f = [punch(41, "auto"), punch(81, "auto"), punch(161, "auto")];
    check("punch 41, default", &f[0], (0.034, 0.033));
    check("punch 81, default", &f[1], (0.0031, 0.0045));
    check("punch 161, default", &f[2], (0.0005, 0.0040));
    for w in f.windows(2) {
        assert!(w[1].oscillation < 0.3 * w[0].oscillation, "{w:?}");
    }
}

/// Issue 19, item 7: the same figures over 0.2 <= x <= 0.8 of the half
/// width, towards the singular edge. Reach (10.4 %, 6.24 %), (3.81 %,
/// 3.58 %) and (0.46 %, 1.27 %) at 41, 81 and 161 nodes across (with the
/// slave paired in its reference geometry (8.57 %, 5.13 %), (3.26 %,
/// 3.51 %), (0.42 %, 1.46 %)); before the tributaries were cut at the
/// punch edge (16.6 %, 12.7 %), (4.48 %, 3.60 %) and (0.47 %, 1.22 %). The goal (under 1 % and 2 % from
/// 81 nodes on) is met at 161, not at 81.
#[test]
fn punch_towards_the_edge() {
    let wide = |nx: usize| {
        let r = simulate_text(&punch_text(nx, "auto"), None);
        let f = figures(
            &closed_pairs(&r),
            0.2,
            0.8,
            &reference("punch_n160_mu0"),
            0.0,
        );
        println!("punch {nx}, auto, x <= 0.8: {f:?}");
        f
    };
    let f = [wide(41), wide(81), wide(161)];
    check("punch 41, x <= 0.8", &f[0], (0.11, 0.067));
    check("punch 81, x <= 0.8", &f[1], (0.043, 0.046));
    check("punch 161, x <= 0.8", &f[2], (0.0055, 0.019));
    for w in f.windows(2) {
        assert!(w[1].oscillation < 0.5 * w[0].oscillation, "{w:?}");
    }
}

/// Issue 19, item 7, with the contact cells on their sub-cells
/// (`[rpim] contact_subcell_weight = 1`, opt-in; `mechanics::smoothing`):
/// over 0.2 <= x <= 0.8 the goal (oscillation under 1 %, error
/// under 2 % against the finest CalculiX mesh) is met from 81 nodes
/// across on. Reach (0.73 %, 0.89 %) at 81 and (0.19 %, 0.85 %) at 161,
/// against (3.81 %, 3.58 %) and (0.46 %, 1.27 %) at the default above;
/// over x <= 0.5, (0.14 %, 0.21 %) and (0.035 %, 0.16 %). The error at
/// x = 0.8 is the tributary mean's next to the singular edge (the dual
/// pairs reach 0.14 % there at 81).
#[test]
fn punch_towards_the_edge_with_contact_cells() {
    let run = |nx: usize| {
        let text = punch_text(nx, "auto") + "\n[rpim]\ncontact_subcell_weight = 1.0\n";
        let r = simulate_text(&text, None);
        let p = closed_pairs(&r);
        let reference = reference("punch_n160_mu0");
        let wide = figures(&p, 0.2, 0.8, &reference, 0.0);
        let (lo, hi) = PUNCH_WINDOW;
        let inner = figures(&p, lo, hi, &reference, 0.0);
        println!("punch {nx}, contact cells, x <= 0.8: {wide:?}");
        println!("punch {nx}, contact cells, x <= 0.5: {inner:?}");
        (wide, inner)
    };
    let default_81 = figures(
        &closed_pairs(&simulate_text(&punch_text(81, "auto"), None)),
        0.2,
        0.8,
        &reference("punch_n160_mu0"),
        0.0,
    );
    for nx in [81, 161] {
        let (wide, inner) = run(nx);
        check(
            &format!("punch {nx}, contact cells, x <= 0.8"),
            &wide,
            (0.01, 0.02),
        );
        check(
            &format!("punch {nx}, contact cells, x <= 0.5"),
            &inner,
            (0.01, 0.005),
        );
        if nx == 81 {
            assert!(wide.oscillation < 0.3 * default_81.oscillation);
        }
    }
}

/// The mechanism: SCNI (`subcell_weight = 0`, the paper's integration)
/// gives no energy to a displacement that alternates from node to node on
/// a regular grid (its interpolant vanishes at the cell vertices and edge
/// midpoints, where the smoothed strains sample it), so the stiffness lets
/// a zigzag of the punch pressure through; the sub-cells see it.
#[test]
fn punch_zigzag_is_the_scni_mode() {
    let scni = |nx: usize| {
        let text = punch_text(nx, "tributary") + "\n[rpim]\nsubcell_weight = 0.0\n";
        let r = simulate_text(&text, None);
        let (lo, hi) = PUNCH_WINDOW;
        let f = figures(&closed_pairs(&r), lo, hi, &reference("punch_n160_mu0"), 0.0);
        println!("punch {nx}, SCNI: {f:?}");
        f
    };
    // Reach 3.22 % with SCNI, 0.23 % with the default sub-cells.
    let (before, after) = (scni(81), punch(81, "tributary"));
    assert!(before.oscillation > 0.025, "{before:?}");
    assert!(after.oscillation < 0.1 * before.oscillation, "{after:?}");
}

#[test]
fn punch_dual_converges() {
    // Reach (0.80 %, 0.84 %), (0.17 %, 0.09 %) and (0.04 %, 0.16 %): the
    // oscillation at the reference's own floor (printed) from 81 on; the
    // error at 161 is that of the finest reference mesh (n160) itself.
    let f = [punch(41, "dual"), punch(81, "dual"), punch(161, "dual")];
    check("punch 41, dual", &f[0], (0.0105, 0.011));
    check("punch 81, dual", &f[1], (0.0022, 0.0013));
    check("punch 161, dual", &f[2], (0.00046, 0.0021));
    for w in f.windows(2) {
        assert!(w[1].oscillation < 0.3 * w[0].oscillation, "{w:?}");
    }
}

#[test]
fn twobody_tributary() {
    // Reach (0.34 %, 0.75 %), (0.29 %, 0.62 %) and, matching, (0.18 %,
    // 0.26 %) (with SCNI: (0.68 %, 1.41 %), (0.43 %, 1.22 %), (0.14 %,
    // 0.13 %)).
    let n = "two bodies, tributary";
    check(n, &twobody(81, 34, "tributary"), (0.0045, 0.0098));
    check(n, &twobody(161, 67, "tributary"), (0.0038, 0.0081));
    check(n, &twobody(81, 21, "tributary"), (0.0024, 0.0034));
}

#[test]
fn twobody_default_pairs_converge() {
    // The default between two deformable bodies: dual pairs. Reach
    // (0.065 %, 0.27 %), (0.013 %, 0.16 %) and, matching, (0.12 %, 0.22 %)
    // (before the master correction weighed its entries, docs/scale.md:
    // (0.073 %, 0.30 %), (0.010 %, 0.16 %), (0.11 %, 0.22 %)):
    // the goal (under 1 % and 2 %) on both non-matching meshes, the
    // oscillation below the reference's own (printed).
    let n = "two bodies, default (dual)";
    let (f05, f025) = (twobody(81, 34, "auto"), twobody(161, 67, "auto"));
    check(n, &f05, (0.00095, 0.0039));
    check(n, &f025, (0.00014, 0.0022));
    check(n, &twobody(81, 21, "auto"), (0.0015, 0.0029));
    assert!(f025.oscillation < f05.oscillation);
    assert!(f025.reference_error < f05.reference_error);
}

/// `scenes/plate-hole-sandwich.toml` (mu = 0.5, two suspended bodies), the
/// upper interface (slave: the top plate, spacing 0.2, against the holed
/// plate's 0.25): the oscillation over `x` in `[0.5, 5.5]`, no reference.
/// `refined`: both densities doubled.
fn sandwich(scheme: &str, refined: bool) -> f64 {
    let text = std::fs::read_to_string(crate_path("scenes/plate-hole-sandwich.toml")).unwrap();
    let mut text = text.replace("mu = 0.5\n", &format!("mu = 0.5\npairs = \"{scheme}\"\n"));
    if refined {
        for (a, b) in [
            ("nx = 31, ny = 6", "nx = 61, ny = 11"),
            ("nx = 25, ny = 25", "nx = 49, ny = 49"),
            ("hole_nodes = 48", "hole_nodes = 96"),
        ] {
            assert!(text.contains(a));
            text = text.replace(a, b);
        }
    }
    let r = simulate_text(&text, None);
    let mut p: Vec<(f64, f64)> = r.pairs[0][1].iter().map(|p| (p.x[0], p.pressure)).collect();
    p.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (osc, max_d2, at, n) = second_difference(&p, 0.5, 5.5);
    println!("sandwich, {scheme}, refined {refined}: oscillation {osc:.4}, max |d2| {max_d2:.4} at {at} ({n} pairs)");
    osc
}

#[test]
fn sandwich_upper_interface() {
    // Reach 6.48 % and 0.80 % (0.79 % before the master correction
    // weighed its entries), and with both densities doubled 7.04 % and
    // 0.17 %: tributary pairs, then the default (dual between the two
    // deformable plates), with friction and suspended bodies. The
    // tributary zigzag here is the pairs' (the mean over a tributary
    // segment that straddles master cells of another spacing), not the
    // stiffness's: the sub-cells leave it (6.01 % with SCNI).
    let (t, d) = (sandwich("tributary", false), sandwich("auto", false));
    let (tr, dr) = (sandwich("tributary", true), sandwich("auto", true));
    assert!(t < 0.085 && tr < 0.092, "tributary {t}, {tr}");
    assert!(d < 0.0103 && dr < 0.0023, "default {d}, {dr}");
    assert!(dr < d);
}

#[test]
fn hertz_with_dual_pairs() {
    // The dual pairs' Hertz half-width: within the acceptance bars of
    // tests/contact_hertz.rs (2 % on p0, 3.5 % on a), not its regression
    // bars (0.3 %): a is -0.40 %, -0.22 %, -0.07 % from CalculiX at F = 1,
    // 1.5, 2 (the tributary pairs, the default against a rigid body:
    // within 0.1 %); p0 within 0.05 %. The
    // pressure of the closed pairs next to the contact edge is the nodal
    // reaction over `L_c`, an average over two spacings (src/contact/pairs.rs).
    let text = std::fs::read_to_string(crate_path("scenes/hertz.toml")).unwrap();
    for (f, p0_ref, a_ref) in [
        (1.0, 2.610, 0.2426),
        (1.5, 3.176, 0.2972),
        (2.0, 3.646, 0.3437),
    ] {
        let t = text
            .replace("pressure = 0.5", &format!("pressure = {}", f / 2.0))
            .replace("max_gap = 0.1", "max_gap = 0.1\npairs = \"dual\"");
        let r = simulate_text(&t, None);
        let closed: Vec<(f64, f64)> = r.pairs[0][0]
            .iter()
            .filter(|p| !p.state.is_open())
            .map(|p| (p.x[0], p.pressure))
            .collect();
        let fit = lcrpim::contact::profile::fit_hertz(&closed);
        let (ep, ea) = (fit.p0 / p0_ref - 1.0, fit.a / a_ref - 1.0);
        println!(
            "Hertz F = {f}, dual: p0 {:+.3} %, a {:+.3} %",
            100.0 * ep,
            100.0 * ea
        );
        assert!(ep.abs() < 0.02 && ea.abs() < 0.035);
        assert!(ep.abs() < 0.001 && ea.abs() < 0.0065, "{ep} {ea}");
    }
}

/// Against a rigid master a dual pair is a nodal constraint: with every
/// pair under the punch closed, the punch is the elastic problem with
/// `u_y = -0.01` prescribed on the top nodes `x <= 1`, and the pair forces
/// `p L_c` are that problem's nodal reactions `K u`. So the oscillation
/// left with the dual pairs is the stiffness's own (the nodal integration
/// of the meshfree block), not the pairs'.
#[test]
fn dual_punch_pressure_is_the_stiffness_reaction() {
    let r = simulate_text(&punch_text(81, "dual"), None);
    let model = &r.bodies[0].model;
    let n = model.nodes.len();
    let (mut fixed, mut up) = (vec![false; 2 * n], vec![0.0; 2 * n]);
    for (i, x) in model.nodes.iter().enumerate() {
        if x[1] < 1e-9 {
            (fixed[2 * i], fixed[2 * i + 1]) = (true, true);
        }
        if x[0] < 1e-9 {
            fixed[2 * i] = true;
        }
        if x[1] > 2.0 - 1e-9 && x[0] <= 1.0 + 1e-9 {
            (fixed[2 * i + 1], up[2 * i + 1]) = (true, -0.01);
        }
    }
    let k = model.factorize(fixed).unwrap();
    let u = k.solve(&vec![0.0; 2 * n], &up);
    let f = k.stiffness().mul_vec(&u);
    let recs = &r.pairs[0][0];
    let closed: Vec<_> = recs.iter().filter(|p| !p.state.is_open()).collect();
    let mut worst: f64 = 0.0;
    let mut reaction = Vec::new();
    for p in &closed {
        let j = p.pair;
        let node = model
            .nodes
            .iter()
            .position(|x| (x[0] - p.x[0]).abs() < 1e-12 && (x[1] - p.x[1]).abs() < 1e-12)
            .unwrap_or_else(|| panic!("pair {j} is not at a node"));
        let fr = -f[2 * node + 1];
        worst = worst.max((p.pressure * p.length - fr).abs() / fr.abs());
        reaction.push((p.x[0], fr / p.length));
    }
    reaction.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (osc, max_d2, at, _) = second_difference(&reaction, PUNCH_WINDOW.0, PUNCH_WINDOW.1);
    println!(
        "{} closed pairs; pair force vs K u: {worst:.2e} relative; reactions' oscillation {osc:.4}, max |d2| {max_d2:.4} at {at}",
        closed.len()
    );
    assert!(closed.iter().all(|p| p.x[0] <= 1.0 + 1e-9));
    // Reaches 4.4e-14 relative; the reactions' oscillation is the dual
    // punch's 1.43 %.
    assert!(worst < 1e-11, "pair force vs nodal reaction: {worst:e}");
}
