//! Unloading to zero, partial unloading and reloading, with and without
//! friction and adhesion (issue 20 item 3): at zero load every pair is
//! open or at zero traction, a degenerate LCP whose `q` vanishes; it is
//! judged on the run's scale, not on its own round-off, with no
//! `accept_residual`.

mod common;
use common::*;

use lcrpim::scene::parse_scene;
use lcrpim::simulation::{simulate, Results};

const STEPS: &str = "\n[[step]]\nfactor = 1.0\n[[step]]\nfactor = 0.0\n[[step]]\nfactor = 0.5\n[[step]]\nfactor = 1.0\n";

fn run(text: &str) -> Results {
    let scene = parse_scene(text, std::path::Path::new("<test>")).unwrap();
    simulate(&scene, std::path::Path::new(".")).unwrap_or_else(|e| panic!("{e}"))
}

fn block(nodes: usize, law: &str) -> String {
    std::fs::read_to_string(scene_path("block-frictionless"))
        .unwrap()
        .replace("nx = 21, ny = 21", &format!("nx = {nodes}, ny = {nodes}"))
        .replace("edge2 = \"bottom\"", &format!("edge2 = \"bottom\"\n{law}"))
        + STEPS
}

#[test]
fn the_block_unloads_to_zero_and_reloads_with_any_law() {
    for nodes in [11, 21] {
        for law in ["", "mu = 0.3", "a_n = 0.2", "a_s = 0.1\nmu = 0.2"] {
            let r = run(&block(nodes, law));
            let force: Vec<f64> = r.summary.steps.iter().map(|s| s.normal_force[0]).collect();
            println!(
                "{nodes}x{nodes} [{}]: normal force per step {force:?}",
                law.replace('\n', ", ")
            );
            for (f, want) in force.iter().zip([4.0, 0.0, 2.0, 4.0]) {
                assert!(
                    (f - want).abs() <= 1e-12 * 4.0,
                    "{nodes} [{law}]: {force:?}"
                );
            }
            // At zero load no pair carries anything.
            let zero = &r.pairs[1][0];
            assert!(worst(zero.iter().map(|p| p.pressure.abs().max(p.shear.abs()))) <= 1e-12);
            assert!(r.summary.accept_residual.is_none());
            for s in &r.summary.steps {
                assert!(!s.lcp.as_ref().unwrap().accepted_by_residual);
            }
            // Frictionless, the path does not matter: reloaded to 1.0 the
            // pressures are those of step 1.
            if law.is_empty() {
                let (a, b) = (&r.pairs[0][0], &r.pairs[3][0]);
                let d = worst(
                    a.iter()
                        .zip(b)
                        .map(|(x, y)| (x.pressure - y.pressure).abs()),
                );
                assert!(d <= 1e-10, "{nodes}: reloaded pressures differ by {d}");
            }
        }
    }
}

#[test]
fn two_bodies_unload_to_zero() {
    let text = std::fs::read_to_string(scene_path("paper/twobody")).unwrap() + STEPS;
    let r = run(&text);
    let zero = &r.pairs[1][0];
    assert!(worst(zero.iter().map(|p| p.pressure.abs())) <= 1e-12);
    let f: Vec<f64> = r.summary.steps.iter().map(|s| s.normal_force[0]).collect();
    assert!((f[3] - f[0]).abs() <= 1e-10 * f[0].abs(), "{f:?}");
}
