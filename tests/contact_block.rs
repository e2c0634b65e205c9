//! Paper Sec. 5.1: the block on a rigid foundation. Frictionless, the exact
//! answer is a uniform pressure 1.0 and a slip `u_x = nu x / E` (the slip of
//! the block along `s = (-1, 0)` is `-nu x / E`).

use std::path::Path;

use lcrpim::contact::run::{solve_with_alpha, ContactResults};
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
    assert!(recs.iter().all(|p| p.state == "slip"));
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
#[ignore]
fn explore_alpha() {
    for a in [1e-2, 1e-3, 1e-5, 1e-7, 1e-10] {
        let r = solve(&block_scene(21, 0.0, "", "solver = \"lemke\""), Some(a));
        let recs = &r.pairs[0][0];
        let ep = recs
            .iter()
            .map(|p| (p.pressure - 1.0).abs())
            .fold(0.0, f64::max);
        println!(
            "alpha {a:e}: |sum-4| {:.3e} max|p-1| {ep:.3e} passes {}",
            (r.summary.steps[0].normal_force[0] - 4.0).abs(),
            r.summary.steps[0].sd_passes
        );
    }
}
