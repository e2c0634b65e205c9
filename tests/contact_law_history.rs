//! The contact law over time: adhesion is a bond between surfaces in
//! contact (a pair carries it only once closed, from the start or at the
//! end of an earlier step), and a body that nothing holds is named.
//! Scenes in `tests/data/adhesion/`.

mod common;
use common::*;

use lcrpim::scene::parse_scene;
use lcrpim::simulation::{simulate, Results};

fn run(name: &str) -> Result<Results, String> {
    let text = std::fs::read_to_string(crate_path(&format!("tests/data/adhesion/{name}"))).unwrap();
    let scene = parse_scene(&text, std::path::Path::new(name)).unwrap();
    simulate(&scene, std::path::Path::new(".")).map_err(|e| e.to_string())
}

#[test]
fn adhesion_does_not_pull_bodies_across_an_open_gap() {
    // It reported 11 bonded pairs in tension and the block stretched 0.01
    // down onto the floor.
    let r = run("gap-no-load.toml").unwrap();
    assert_eq!(r.pairs[0][0].len(), 11);
    assert_untouched(&r, 0.01);
}

#[test]
fn a_pair_that_closes_bonds_from_the_next_step() {
    // The clamped block's top moved down 0.02 (closing the gap of 0.01 in
    // the first step, without adhesion), then back up: in the second step
    // the pairs are bonded and hold the tension a_n allows.
    let text = std::fs::read_to_string(crate_path("tests/data/adhesion/gap-no-load.toml"))
        .unwrap()
        .replace("ux = 0.0\nuy = 0.0", "ux = 0.0\nuy = -0.02")
        + "\n[[step]]\nfactor = 1.0\n[[step]]\nfactor = 0.45\n";
    let scene = parse_scene(&text, std::path::Path::new("<test>")).unwrap();
    let r = simulate(&scene, std::path::Path::new(".")).unwrap();
    let states =
        |k: usize| -> Vec<&str> { r.pairs[k][0].iter().map(|p| p.state.as_str()).collect() };
    assert!(states(0).iter().all(|s| *s == "closed"), "{:?}", states(0));
    // Top at -0.009: 0.001 of stretch over the height 4 (E = 100): a
    // tension of about 0.025 < a_n = 0.5 holds.
    assert!(states(1).iter().all(|s| *s == "bonded"), "{:?}", states(1));
    assert!(r.pairs[1][0]
        .iter()
        .all(|p| p.pressure < 0.0 && p.gap.abs() < 1e-12));
}

#[test]
fn a_body_pulled_off_its_only_contact_is_named_with_its_load() {
    // It used to end with only "lemke ray_termination".
    let err = run("suspended-pulled.toml").unwrap_err();
    for w in [
        "body 'block' has no support",
        "net load (0.0000e0, 1.2000e0)",
        "nothing holds it",
    ] {
        assert!(err.contains(w), "'{w}' missing in {err}");
    }
}

#[test]
fn what_holds_nothing_is_said_with_what_to_add() {
    // Issue 20 item 8. An elastic body without supports was told to "add
    // the Eq. 4.20 suspension term", which a scene cannot set.
    let elastic = r#"
[analysis]
plane = "plane_stress"
[[body]]
name = "free"
material = { E = 100.0, nu = 0.3 }
geometry = { shape = "rectangle", origin = [0.0, 0.0], width = 2.0, height = 1.0, nx = 5, ny = 3 }
[[body.load]]
edge = "right"
traction = [1.0, 0.0]
"#;
    let scene = parse_scene(elastic, std::path::Path::new("<test>")).unwrap();
    let e = simulate(&scene, std::path::Path::new("."))
        .unwrap_err()
        .to_string();
    assert!(!e.contains("Eq. 4.20") && e.contains("[[body.bc]]"), "{e}");
    // Two suspended bodies in frictional contact with each other only were
    // told "its contact rows can hold them all".
    let pair = r#"
[analysis]
plane = "plane_stress"
[[body]]
name = "lower"
material = { E = 100.0, nu = 0.3 }
geometry = { shape = "rectangle", origin = [0.0, 0.0], width = 2.0, height = 1.0, nx = 9, ny = 5 }
[[body]]
name = "upper"
material = { E = 100.0, nu = 0.3 }
geometry = { shape = "rectangle", origin = [0.0, 1.0], width = 2.0, height = 1.0, nx = 9, ny = 5 }
[[body.load]]
edge = "top"
pressure = 1.0
[[interface]]
name = "joint"
body1 = "lower"
edge1 = "top"
body2 = "upper"
edge2 = "bottom"
mu = 0.3
"#;
    let scene = parse_scene(pair, std::path::Path::new("<test>")).unwrap();
    let e = simulate(&scene, std::path::Path::new("."))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("bodies 'lower', 'upper' have no support")
            && e.contains("together they are free"),
        "{e}"
    );
}

#[test]
fn a_bond_holds_when_the_rigid_master_is_lifted() {
    // The punch pressed in, then lifted past where it started: the pairs
    // closed at the end of step 1 are bonded in step 2 and pull the block
    // up. The pairs found again on the lifted punch used to measure their
    // start gap from it and drop the bond (every pair open, exit 0).
    let lifted = run("punch-pressed-then-lifted.toml").unwrap();
    // The same relative motion with the punch held and the block's base
    // moved (no re-pairing): the reference.
    let text = std::fs::read_to_string(crate_path(
        "tests/data/adhesion/punch-pressed-then-lifted.toml",
    ))
    .unwrap();
    let held = text.split("[[step]]").next().unwrap().replace(
        "ux = 0.0\nuy = 0.0",
        "ux = 0.0\nuy = 0.001\namplitude = [1.0, -1.0]",
    ) + "[[step]]\nfactor = 1.0\n[[step]]\nfactor = 1.0\n";
    let scene = parse_scene(&held, std::path::Path::new("<test>")).unwrap();
    let held = simulate(&scene, std::path::Path::new(".")).unwrap();
    let pressures =
        |r: &Results, k: usize| -> Vec<f64> { r.pairs[k][0].iter().map(|p| p.pressure).collect() };
    let scale = worst(pressures(&lifted, 0).iter().map(|p| p.abs()));
    assert!(scale > 0.05, "step 1 presses: {scale}");
    for (k, state) in [(0, "closed"), (1, "bonded")] {
        for r in [&lifted, &held] {
            let states: Vec<&str> = r.pairs[k][0].iter().map(|p| p.state.as_str()).collect();
            assert!(
                states.iter().all(|s| *s == state),
                "step {}: {states:?}",
                k + 1
            );
        }
    }
    let (p1, p2, p2_held) = (
        pressures(&lifted, 0),
        pressures(&lifted, 1),
        pressures(&held, 1),
    );
    for i in 0..p1.len() {
        assert!(
            (p2[i] + p1[i]).abs() < 0.01 * scale && (p2[i] - p2_held[i]).abs() < 0.01 * scale,
            "pair {i}: step 1 {}, step 2 {} (held punch {})",
            p1[i],
            p2[i],
            p2_held[i]
        );
    }
}

#[test]
fn normal_adhesion_beyond_the_friction_cone_is_refused_and_a_bond_within_it_breaks() {
    // A review (2026-12-25): the lifted punch with mu = 0.3 and no a_s
    // ended "lemke ray_termination" (exit 1) for any lift: the cone
    // |tau_s| <= a_s + mu tau_n closes at the tension a_s / mu = 0 < a_n, so
    // a bonded pair that opens at the tension a_n has no state.
    let text = std::fs::read_to_string(crate_path(
        "tests/data/adhesion/punch-pressed-then-lifted.toml",
    ))
    .unwrap()
    .replace("mu = 0.0", "mu = 0.3")
    .replace("displacement = [0.0, 0.002]", "displacement = [0.0, 0.01]");
    let scene = parse_scene(&text, std::path::Path::new("<test>"));
    let e = scene.unwrap_err().to_string();
    assert!(
        e.contains("interface[0].a_n") && e.contains("a_s / mu = 0 / 0.3"),
        "{e}"
    );
    // With a_s = mu a_n (the cone closes at a_n) the lift breaks every
    // bond and the punch lets go, as without friction.
    for law in ["mu = 0.3\na_s = 0.15", "mu = 0.0"] {
        let scene = parse_scene(
            &text.replace("mu = 0.3", law),
            std::path::Path::new("<test>"),
        )
        .unwrap_or_else(|e| panic!("{law}: {e}"));
        let r =
            simulate(&scene, std::path::Path::new(".")).unwrap_or_else(|e| panic!("{law}: {e}"));
        let step2 = &r.pairs[1][0];
        assert!(
            step2
                .iter()
                .all(|p| p.state.as_str() == "debonded" && p.pressure.abs() < 1e-12 && p.gap > 0.0),
            "{law}: {:?}",
            step2
                .iter()
                .map(|p| (p.state.as_str(), p.pressure))
                .collect::<Vec<_>>()
        );
    }
}
