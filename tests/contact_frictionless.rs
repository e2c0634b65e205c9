//! Paper Sec. 5.1, frictionless: the block on a rigid foundation, on a
//! moving foundation and on a deformable base. The exact answer is a
//! uniform pressure 1.0 and a slip `u_x = nu x / E` (the slip of the block
//! along `s = (-1, 0)` is `-nu x / E`); the LCP solvers agree on it.

mod common;
use common::*;

use lcrpim::contact::PairState;
use lcrpim::simulation::Results;

fn check_frictionless(n: usize, alpha_ir: f64) {
    let r = simulate_text(
        &block_scene(n, alpha_ir, "", "solver = \"auto\"\nqp_cross_check = true"),
        None,
    );
    let step = &r.summary.steps[0];
    let total = step.normal_force[0];
    let recs = &r.pairs[0][0];
    let ep = worst(recs.iter().map(|p| (p.pressure - 1.0).abs()));
    let es = worst(
        recs.iter()
            .map(|p| (p.slip + BLOCK_NU * p.x[0] / BLOCK_E).abs()),
    );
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
        // Worst of all blocks: reaches 1.8e-15, 8.0e-14 (pressure) and
        // 4.4e-16 (slip).
        (total - 4.0).abs() <= 1e-13,
        "total contact force {total}"
    );
    assert!(ep <= 5e-12, "pressure error {ep}");
    assert!(es <= 4e-14, "slip error {es}");
    assert!(recs.iter().all(|p| p.state == PairState::Closed));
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

#[test]
fn block_frictionless_31() {
    check_frictionless(31, 0.0);
    check_frictionless(31, 0.2);
    check_frictionless(31, 0.4);
}

#[test]
fn solvers_agree_on_the_block() {
    let trac = |r: &Results| -> Vec<(f64, f64)> {
        r.pairs[0][0]
            .iter()
            .map(|p| (p.pressure, p.shear))
            .collect()
    };
    // Frictionless: Lemke, Dantzig, QP.
    let qp = simulate_text(&block_scene(11, 0.2, "", "solver = \"qp\""), None);
    for s in ["lemke", "dantzig", "auto"] {
        let r = simulate_text(
            &block_scene(11, 0.2, "", &format!("solver = \"{s}\"")),
            None,
        );
        let d = worst(
            trac(&r)
                .iter()
                .zip(trac(&qp))
                .map(|(a, b)| (a.0 - b.0).abs() / b.0.abs().max(1.0)),
        );
        println!("frictionless block, {s} vs qp: {d:.2e}");
        // Reaches 0.
        assert!(d <= 1e-12, "{s} vs qp: {d:e}");
    }
    // Frictional (nonsymmetric M): Lemke and Dantzig where Dantzig applies.
    let lem = simulate_text(
        &block_scene(11, 0.0, "a_s = 0.15\nmu = 0.2", "solver = \"lemke\""),
        None,
    );
    // Dantzig does solve this one (its M is nonsymmetric but it applies):
    // a failure here is a regression, not "does not apply".
    let dan = try_simulate(
        &block_scene(11, 0.0, "a_s = 0.15\nmu = 0.2", "solver = \"dantzig\""),
        None,
        lcrpim::simulation::MAX_SD_PASSES,
    )
    .expect("Dantzig solves the frictional block");
    assert_eq!(dan.summary.steps[0].lcp.as_ref().unwrap().solver, "dantzig");
    let d = worst(
        trac(&dan)
            .iter()
            .zip(trac(&lem))
            .map(|(a, b)| (a.0 - b.0).abs().max((a.1 - b.1).abs()) / b.0.abs().max(1.0)),
    );
    println!("frictional block, dantzig vs lemke: {d:.2e}");
    // Reaches 0.
    assert!(d <= 1e-12, "dantzig vs lemke: {d:e}");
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
    let r = simulate_text(&text, None);
    assert!(r.summary.effects.rigid_motion);
    for (k, p) in [0.1, 0.25].iter().enumerate() {
        let e = worst(r.pairs[k][0].iter().map(|rec| (rec.pressure - p).abs()));
        println!("moved foundation, step {}: max |p - {p}| = {e:.2e}", k + 1);
        // Reaches 2.2e-15.
        assert!(e < 1e-13, "step {}: {e:e}", k + 1);
    }
}

fn two_deformable_bodies(base_nx: usize, alpha_ir: f64, pairs: &str) -> (usize, f64, f64) {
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
material = {{ E = {BLOCK_E}, nu = {BLOCK_NU} }}
geometry = {{ shape = "rectangle", origin = [0.0, 0.0], width = 4.0, height = 1.0, nx = {base_nx}, ny = 5 }}
{irr}[[body.bc]]
edge = "bottom"
uy = 0.0
[[body.bc]]
edge = "left"
ux = 0.0

[[body]]
name = "block"
material = {{ E = {BLOCK_E}, nu = {BLOCK_NU} }}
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
pairs = "{pairs}"
"#
    );
    let r = simulate_text(&text, None);
    let recs = &r.pairs[0][0];
    let ep = worst(recs.iter().map(|p| (p.pressure - 1.0).abs()));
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
    let (n, ep, ef) = two_deformable_bodies(11, 0.0, "tributary");
    println!("matching: {n} pairs, max |p - 1| = {ep:.3e}, |sum - 4| = {ef:.3e}");
    assert_eq!(n, 11);
    // Reaches 5.1e-15 and 8.9e-16.
    assert!(ep < 5e-13 && ef < 1e-13, "{ep} {ef}");
}

#[test]
fn non_matching_deformable_bodies() {
    // A finer base (16 nodes on the joint): node-to-projected-point pairs on
    // the base. The master (the block) is integrated mortar-style: each of
    // its cell-edge points gives each pair the part of its interval that
    // the pair's tributary covers, so the master sees its own three-point
    // rule and a uniform pressure is exact, regular or irregular.
    for alpha_ir in [0.0, 0.3] {
        let (n, ep, ef) = two_deformable_bodies(16, alpha_ir, "tributary");
        println!("non-matching, alpha_ir {alpha_ir}: {n} pairs, max |p - 1| = {ep:.3e}, |sum - 4| = {ef:.3e}");
        assert_eq!(n, 16, "pairs on the finer side (the base's top)");
        // Reaches 8.9e-16 and 2.4e-14.
        assert!(ef < 1e-13);
        assert!(ep < 2e-12, "pressure error {ep}");
    }
}

#[test]
fn non_matching_deformable_bodies_dual_pairs() {
    // The same with `pairs = "dual"`: the master rows are corrected so that
    // the master gets the transfer's loads (src/contact/pairs.rs,
    // corrected_master); without the correction, the master's shape
    // functions at the slave points give |p - 1| up to 3.6e-2.
    for (base_nx, alpha_ir) in [(11, 0.0), (16, 0.0), (11, 0.3), (16, 0.3)] {
        let (n, ep, ef) = two_deformable_bodies(base_nx, alpha_ir, "dual");
        println!("dual, base {base_nx}, alpha_ir {alpha_ir}: {n} pairs, max |p - 1| = {ep:.3e}, |sum - 4| = {ef:.3e}");
        // Reach 1.3e-14 and 1.3e-15.
        assert!(ef < 1e-13);
        assert!(ep < 2e-12, "pressure error {ep}");
    }
}

#[test]
fn a_rigid_body_touching_nothing_builds_no_lcp() {
    // The block is supported on its bottom: with no interface it is a plain
    // elastic solve, even though a rigid body is present.
    let r = simulate_text(RIGID_BASE, None);
    assert!(!r.summary.effects.contact);
    assert_eq!(r.summary.lcp_rows, 0);
    assert!(r.summary.steps[0].lcp.is_none());
    let e = r.summary.steps[0].equilibrium_residual;
    println!("no contact: equilibrium residual {e:.2e}");
    // Reaches 3.9e-16.
    assert!(e < 1e-14);
}
