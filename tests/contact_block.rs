//! Paper Sec. 5.1: the block on a rigid foundation. Frictionless, the exact
//! answer is a uniform pressure 1.0 and a slip `u_x = nu x / E` (the slip of
//! the block along `s = (-1, 0)` is `-nu x / E`).

use std::path::Path;

use lcrpim::contact::PairState;
use lcrpim::simulation::{simulate_with, Results as ContactResults, SimulationOptions};

fn solve_with_alpha(
    scene: &lcrpim::scene::Scene,
    base: &Path,
    alpha_sd: Option<f64>,
) -> Result<ContactResults, lcrpim::Error> {
    solve_with_sd_passes(scene, base, alpha_sd, lcrpim::simulation::MAX_SD_PASSES)
}

fn solve_with_sd_passes(
    scene: &lcrpim::scene::Scene,
    base: &Path,
    alpha_sd: Option<f64>,
    max_sd_passes: usize,
) -> Result<ContactResults, lcrpim::Error> {
    let options = SimulationOptions {
        alpha_sd,
        max_sd_passes,
    };
    simulate_with(scene, base, &options)
}
use lcrpim::scene::parse_scene;

const E: f64 = 100.0;
const NU: f64 = 0.35;

fn block_scene(n: usize, alpha_ir: f64, iface: &str, contact: &str) -> String {
    let irr = if alpha_ir > 0.0 {
        format!("irregularity = {{ alpha_ir = {alpha_ir}, seed = 7 }}\n")
    } else {
        String::new()
    };
    format!(
        r#"
[analysis]
plane = "plane_stress"

[[body]]
name = "block"
material = {{ E = {E}, nu = {NU} }}
geometry = {{ shape = "rectangle", origin = [0.0, 1.0], width = 4.0, height = 4.0, nx = {n}, ny = {n} }}
{irr}
[[body.bc]]
edge = "left"
ux = 0.0

[[body.load]]
edge = "top"
pressure = 1.0

[[rigid]]
name = "foundation"
origin = [0.0, 0.0]
width = 5.0
height = 1.0

[[interface]]
name = "base"
body1 = "foundation"
edge1 = "top"
body2 = "block"
edge2 = "bottom"
{iface}

[contact]
{contact}
"#
    )
}

fn solve(text: &str, alpha: Option<f64>) -> ContactResults {
    let scene = parse_scene(text, Path::new("<test>")).unwrap();
    solve_with_alpha(&scene, Path::new("."), alpha).unwrap()
}

fn check_frictionless(n: usize, alpha_ir: f64) {
    let r = solve(
        &block_scene(n, alpha_ir, "", "solver = \"auto\"\nqp_cross_check = true"),
        None,
    );
    let step = &r.summary.steps[0];
    let total = step.normal_force[0];
    let recs = &r.pairs[0][0];
    let mut ep: f64 = 0.0;
    let mut es: f64 = 0.0;
    for p in recs {
        ep = ep.max((p.pressure - 1.0).abs());
        es = es.max((p.slip + NU * p.x[0] / E).abs());
    }
    println!(
        "block {n}x{n} alpha_ir {alpha_ir}: pairs {}, |sum - 4| = {:.3e}, max |p - 1| = {ep:.3e}, \
         max |slip - exact| = {es:.3e}, sd passes {}, qp diff {:?}",
        recs.len(),
        (total - 4.0).abs(),
        step.sd_passes,
        step.lcp.as_ref().unwrap().cross_check
    );
    assert_eq!(r.summary.lcp_rows, n, "one LCP row per frictionless pair");
    assert!(
        (total - 4.0).abs() <= 1e-10 * 4.0,
        "total contact force {total}"
    );
    assert!(ep <= 1e-6, "pressure error {ep}");
    assert!(es <= 1e-6, "slip error {es}");
    assert!(recs.iter().all(|p| p.state == PairState::Slip));
}

#[test]
fn block_frictionless_regular_11_and_21() {
    check_frictionless(11, 0.0);
    check_frictionless(21, 0.0);
}

#[test]
fn block_frictionless_irregular() {
    check_frictionless(11, 0.2);
    check_frictionless(11, 0.4);
    check_frictionless(21, 0.2);
    check_frictionless(21, 0.4);
}

/// (slip pairs, max shear excess over the bound, max |slip| of stuck pairs).
fn friction_stats(r: &ContactResults, mu: f64, a_s: f64) -> (usize, f64, f64) {
    let recs = &r.pairs[0][0];
    let slip = recs.iter().filter(|p| p.state == PairState::Slip).count();
    let excess = recs
        .iter()
        .map(|p| p.shear.abs() - (a_s + mu * p.pressure))
        .fold(f64::NEG_INFINITY, f64::max);
    // Pair 0 sits on the symmetry line x = 0 where u_x is fixed: the support
    // carries its shear and it has no tangential LCP row (summary:
    // `tangential_dropped`); its tributary-mean slip is not a friction slip.
    assert_eq!(r.summary.interfaces[0].tangential_dropped, 1);
    let stuck = recs[1..]
        .iter()
        .filter(|p| p.state == PairState::Stick)
        .map(|p| p.slip.abs())
        .fold(0.0, f64::max);
    (slip, excess, stuck)
}

#[test]
fn friction_shrinks_the_slip_region() {
    let mut last = usize::MAX;
    for mu in [0.1, 0.3, 0.7] {
        let r = solve(
            &block_scene(21, 0.0, &format!("mu = {mu}"), "solver = \"auto\""),
            None,
        );
        assert_eq!(
            r.summary.lcp_rows,
            3 * 21 - 2,
            "friction triples the LCP (less the symmetry pair's two tangential rows)"
        );
        let (slip, excess, stuck) = friction_stats(&r, mu, 0.0);
        let recs = &r.pairs[0][0];
        let (first, corner) = (&recs[0], recs.last().unwrap());
        println!(
            "mu = {mu}: {slip} of 21 pairs slip; p(x={:.2}) = {:.4}, p(x={:.2}) = {:.4}, shear there {:.4}; \
             max(|shear| - mu p) = {excess:.2e}; max stuck |slip| = {stuck:.2e}; solver {}",
            first.x[0],
            first.pressure,
            corner.x[0],
            corner.pressure,
            corner.shear,
            r.summary.steps[0].lcp.as_ref().unwrap().solver
        );
        assert!(excess <= 1e-9, "shear above the Coulomb bound by {excess}");
        assert!(stuck <= 1e-12, "a stuck pair slipped by {stuck}");
        assert!(slip <= last, "slip region grew with mu");
        assert!((r.summary.steps[0].normal_force[0] - 4.0).abs() < 1e-9);
        last = slip;
    }
    assert_eq!(
        last, 0,
        "mu = 0.7: the whole interface sticks (CalculiX agrees)"
    );
}

#[test]
fn tangential_adhesion_shrinks_the_slip_region() {
    let mut last = usize::MAX;
    let mut counts = Vec::new();
    for a_s in [0.1, 0.15, 0.2, 0.25] {
        let r = solve(
            &block_scene(21, 0.0, &format!("a_s = {a_s}"), "solver = \"auto\""),
            None,
        );
        assert_eq!(r.summary.lcp_rows, 3 * 21 - 2);
        let (slip, excess, stuck) = friction_stats(&r, 0.0, a_s);
        let max_slip = r.pairs[0][0]
            .iter()
            .map(|p| p.slip.abs())
            .fold(0.0, f64::max);
        println!(
            "a_s = {a_s}: {slip} of 21 pairs slip, max |slip| = {max_slip:.4e}, \
             max(|shear| - a_s) = {excess:.2e}, max stuck |slip| = {stuck:.2e}"
        );
        assert!(excess <= 1e-9);
        assert!(stuck <= 1e-12);
        assert!(slip <= last);
        last = slip;
        counts.push(slip);
    }
    assert!(
        counts[0] > counts[3],
        "the slip region must shrink: {counts:?}"
    );
}

#[test]
fn solvers_agree_on_the_block() {
    let trac = |r: &ContactResults| -> Vec<(f64, f64)> {
        r.pairs[0][0]
            .iter()
            .map(|p| (p.pressure, p.shear))
            .collect()
    };
    // Frictionless: Lemke, Dantzig, QP.
    let qp = solve(&block_scene(11, 0.2, "", "solver = \"qp\""), None);
    for s in ["lemke", "dantzig", "auto"] {
        let r = solve(
            &block_scene(11, 0.2, "", &format!("solver = \"{s}\"")),
            None,
        );
        for (a, b) in trac(&r).iter().zip(trac(&qp)) {
            assert!(
                (a.0 - b.0).abs() <= 1e-8 * b.0.abs().max(1.0),
                "{s}: {} vs qp {}",
                a.0,
                b.0
            );
        }
    }
    // Frictional (nonsymmetric M): Lemke and Dantzig where Dantzig applies.
    let lem = solve(
        &block_scene(11, 0.0, "a_s = 0.15\nmu = 0.2", "solver = \"lemke\""),
        None,
    );
    let scene = parse_scene(
        &block_scene(11, 0.0, "a_s = 0.15\nmu = 0.2", "solver = \"dantzig\""),
        Path::new("<test>"),
    )
    .unwrap();
    // Dantzig does solve this one (its M is nonsymmetric but it applies):
    // a failure here is a regression, not "does not apply".
    let dan = solve_with_alpha(&scene, Path::new("."), None)
        .expect("Dantzig solves the frictional block");
    assert_eq!(dan.summary.steps[0].lcp.as_ref().unwrap().solver, "dantzig");
    for (a, b) in trac(&dan).iter().zip(trac(&lem)) {
        assert!((a.0 - b.0).abs() <= 1e-8 * b.0.abs().max(1.0));
        assert!((a.1 - b.1).abs() <= 1e-8 * b.0.abs().max(1.0));
    }
}

#[test]
fn alpha_sd_independence() {
    // The block is suspended vertically: held only by the contact.
    let text = block_scene(11, 0.2, "mu = 0.3", "solver = \"lemke\"");
    let a = solve(&text, Some(1e-5));
    let b = solve(&text, Some(1e-8));
    let c = solve(&text, Some(1e-10));
    let rel = |x: &ContactResults, y: &ContactResults| {
        x.pairs[0][0]
            .iter()
            .zip(&y.pairs[0][0])
            .map(|(p, q)| {
                (p.pressure - q.pressure)
                    .abs()
                    .max((p.shear - q.shear).abs())
            })
            .fold(0.0, f64::max)
    };
    let (ab, ac) = (rel(&a, &b), rel(&a, &c));
    println!("alpha_sd 1e-5 vs 1e-8: {ab:.2e}; 1e-5 vs 1e-10: {ac:.2e} (tractions ~1)");
    assert!(a.summary.effects.suspended_regularisation);
    assert!(ab < 1e-6, "1e-5 vs 1e-8 changed tractions by {ab}");
    assert!(ac < 1e-6, "1e-5 vs 1e-10 changed tractions by {ac}");
    for r in [&a, &b, &c] {
        assert!(r.summary.steps.iter().all(|s| s.sd_converged));
    }
}

#[test]
fn alpha_sd_fixed_point_that_stops_early_is_an_error() {
    // The suspended block needs more than one pass at alpha_sd = 1e-5:
    // capped at one, the run must fail instead of returning the first pass.
    let text = block_scene(11, 0.2, "mu = 0.3", "solver = \"lemke\"");
    let scene = parse_scene(&text, Path::new("<test>")).unwrap();
    let ok = solve_with_sd_passes(&scene, Path::new("."), Some(1e-5), 8).unwrap();
    assert!(ok.summary.steps[0].sd_passes > 1);
    let e = solve_with_sd_passes(&scene, Path::new("."), Some(1e-5), 1)
        .expect_err("an unconverged fixed point must fail")
        .to_string();
    assert!(e.contains("alpha_sd fixed point did not converge"), "{e}");
}

#[test]
fn normal_adhesion_debonds_for_good() {
    // Top pulled up by a prescribed u_y = factor * 0.01; uniform stress
    // 25 u_y (E = 100 over the height 4), a_n = 0.2.
    let text = block_scene(11, 0.0, "a_n = 0.2", "solver = \"auto\"")
        .replace(
            "[[body.load]]\nedge = \"top\"\npressure = 1.0\n",
            "[[body.bc]]\nedge = \"top\"\nuy = 0.01\n",
        )
        + "\n[[step]]\nfactor = 0.5\n[[step]]\nfactor = 2.0\n[[step]]\nfactor = 0.5\n[[step]]\nfactor = -1.0\n";
    let r = solve(&text, None);
    assert!(!r.summary.effects.suspended_regularisation);
    assert!(r.summary.effects.debonding_loop);
    // (state, pressure, gap) per step.
    let expect = [
        ("bonded", -0.125, 0.0),  // tension 0.125 < a_n: held
        ("debonded", 0.0, 0.02),  // tension 0.5 > a_n: lets go
        ("debonded", 0.0, 0.005), // back to 0.125: stays open
        ("slip", 0.25, 0.0),      // pushed shut: plain contact
    ];
    for (k, (state, p, g)) in expect.iter().enumerate() {
        for rec in &r.pairs[k][0] {
            assert_eq!(rec.state.as_str(), *state, "step {}", k + 1);
            assert!(
                (rec.pressure - p).abs() < 1e-8,
                "step {}: p = {}",
                k + 1,
                rec.pressure
            );
            assert!(
                (rec.gap - g).abs() < 1e-10,
                "step {}: gap = {}",
                k + 1,
                rec.gap
            );
        }
    }
    assert_eq!(r.summary.steps[1].lcp.as_ref().unwrap().solves, 2);
}

#[test]
fn rigid_motion_of_the_foundation() {
    // Top held at u_y = 0, foundation pushed up by 0.01 in two steps:
    // uniform compression 25 * u (E = 100 over the height 4).
    let text = block_scene(11, 0.0, "", "solver = \"auto\"")
        .replace(
            "[[body.load]]\nedge = \"top\"\npressure = 1.0\n",
            "[[body.bc]]\nedge = \"top\"\nuy = 0.0\n",
        )
        + "\n[[step]]\nfactor = 1.0\n[[step.move]]\nbody = \"foundation\"\ndisplacement = [0.0, 0.004]\n\
           [[step]]\nfactor = 1.0\n[[step.move]]\nbody = \"foundation\"\ndisplacement = [0.0, 0.006]\n";
    let r = solve(&text, None);
    assert!(r.summary.effects.rigid_motion);
    for (k, p) in [0.1, 0.25].iter().enumerate() {
        for rec in &r.pairs[k][0] {
            assert!(
                (rec.pressure - p).abs() < 1e-9,
                "step {}: {}",
                k + 1,
                rec.pressure
            );
        }
    }
}

fn two_deformable_bodies(base_nx: usize, alpha_ir: f64) -> (usize, f64, f64) {
    // A 4 x 4 block (11 x 11 nodes) on a 4 x 1 deformable base
    // (base_nx x 5 nodes), frictionless, same material, both optionally
    // irregular. The exact state is a uniform pressure 1.0.
    let irr = if alpha_ir > 0.0 {
        format!("irregularity = {{ alpha_ir = {alpha_ir}, seed = 3 }}\n")
    } else {
        String::new()
    };
    let text = format!(
        r#"
[analysis]
plane = "plane_stress"

[[body]]
name = "base"
material = {{ E = {E}, nu = {NU} }}
geometry = {{ shape = "rectangle", origin = [0.0, 0.0], width = 4.0, height = 1.0, nx = {base_nx}, ny = 5 }}
{irr}[[body.bc]]
edge = "bottom"
uy = 0.0
[[body.bc]]
edge = "left"
ux = 0.0

[[body]]
name = "block"
material = {{ E = {E}, nu = {NU} }}
geometry = {{ shape = "rectangle", origin = [0.0, 1.0], width = 4.0, height = 4.0, nx = 11, ny = 11 }}
{irr}[[body.bc]]
edge = "left"
ux = 0.0
[[body.load]]
edge = "top"
pressure = 1.0

[[interface]]
name = "joint"
body1 = "base"
edge1 = "top"
body2 = "block"
edge2 = "bottom"
"#
    );
    let r = solve(&text, None);
    let recs = &r.pairs[0][0];
    let ep = recs
        .iter()
        .map(|p| (p.pressure - 1.0).abs())
        .fold(0.0, f64::max);
    (
        recs.len(),
        ep,
        (r.summary.steps[0].normal_force[0] - 4.0).abs(),
    )
}

#[test]
fn matching_deformable_bodies_node_to_node() {
    // Same nodes on both sides of the joint: the master's cell-edge rule is
    // the slave's, so the uniform pressure is exact.
    let (n, ep, ef) = two_deformable_bodies(11, 0.0);
    println!("matching: {n} pairs, max |p - 1| = {ep:.3e}, |sum - 4| = {ef:.3e}");
    assert_eq!(n, 11);
    assert!(ep < 1e-8 && ef < 1e-9, "{ep} {ef}");
}

#[test]
fn non_matching_deformable_bodies() {
    // A finer base (16 nodes on the joint): node-to-projected-point pairs on
    // the base. The master (the block) is integrated mortar-style: each of
    // its cell-edge points gives each pair the part of its interval that
    // the pair's tributary covers, so the master sees its own three-point
    // rule and a uniform pressure is exact, regular or irregular.
    for alpha_ir in [0.0, 0.3] {
        let (n, ep, ef) = two_deformable_bodies(16, alpha_ir);
        println!("non-matching, alpha_ir {alpha_ir}: {n} pairs, max |p - 1| = {ep:.3e}, |sum - 4| = {ef:.3e}");
        assert_eq!(n, 16, "pairs on the finer side (the base's top)");
        assert!(ef < 1e-9);
        assert!(ep < 1e-8, "pressure error {ep}");
    }
}

#[test]
fn block_frictionless_31() {
    check_frictionless(31, 0.0);
    check_frictionless(31, 0.2);
    check_frictionless(31, 0.4);
}

#[test]
fn load_steps_carry_tractions_and_gaps() {
    // mu = 0.7: the whole interface sticks, so the problem is linear and two
    // half steps must end where one full step does (shear carried over).
    let one = solve(
        &block_scene(11, 0.0, "mu = 0.7", "solver = \"lemke\""),
        None,
    );
    let two = solve(
        &(block_scene(11, 0.0, "mu = 0.7", "solver = \"lemke\"")
            + "\n[[step]]\nfactor = 0.5\n[[step]]\nfactor = 1.0\n"),
        None,
    );
    let (a, b) = (&one.pairs[0][0], &two.pairs[1][0]);
    for (p, q) in a.iter().zip(b) {
        assert!(
            (p.pressure - q.pressure).abs() < 1e-10,
            "{} vs {}",
            p.pressure,
            q.pressure
        );
        assert!(
            (p.shear - q.shear).abs() < 1e-10,
            "{} vs {}",
            p.shear,
            q.shear
        );
        assert_eq!(p.state, q.state);
    }
    // The first half step carries half the tractions.
    for (p, h) in a.iter().zip(&two.pairs[0][0]) {
        assert!((0.5 * p.pressure - h.pressure).abs() < 1e-10);
    }
}

#[test]
fn friction_against_calculix() {
    // mu = 0.7 on 21 x 21 nodes against the CalculiX 20 x 20 run (the same
    // nodes on the interface). Away from the corner singularity (x <= 3).
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/ccx/block_n20_mu07.csv"
    ))
    .unwrap();
    let reference: Vec<(f64, f64, f64)> = text
        .lines()
        .skip(1)
        .map(|l| {
            let c: Vec<f64> = l.split(',').take(4).map(|v| v.parse().unwrap()).collect();
            (c[0], c[2], c[3])
        })
        .collect();
    let r = solve(&block_scene(21, 0.0, "mu = 0.7", "solver = \"auto\""), None);
    let mut worst: f64 = 0.0;
    for p in r.pairs[0][0]
        .iter()
        .filter(|p| p.x[0] <= 3.0 && p.x[0] > 0.1)
    {
        let q = reference
            .iter()
            .min_by(|a, b| (a.0 - p.x[0]).abs().total_cmp(&(b.0 - p.x[0]).abs()))
            .unwrap();
        let e = (p.pressure / q.1 - 1.0).abs();
        worst = worst.max(e);
        assert!(
            (p.shear + q.2).abs() < 0.02,
            "x {}: shear {} vs CalculiX {}",
            p.x[0],
            p.shear,
            -q.2
        );
        assert_eq!(p.state, PairState::Stick);
    }
    println!(
        "mu = 0.7 vs CalculiX, x <= 3: worst pressure difference {:.2} %",
        100.0 * worst
    );
    assert!(worst < 0.02);
}
