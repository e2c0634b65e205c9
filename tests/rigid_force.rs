//! Force-controlled rigid bodies (issue 21): a `[[rigid]]` body whose
//! translation is free, driven by a force per step and solved with the
//! contact exactly (the mixed LCP, `docs/contact.md`). The flat punch
//! pressed by the force the motion-controlled punch reaches gives the same
//! pressures and the same motion; bad input and a free body nothing holds
//! are clear errors naming the field.

mod common;
use common::*;

use lcrpim::scene::{load_scene, parse_scene, Scene};
use lcrpim::simulation::{simulate, Results};

fn scene(name: &str) -> Scene {
    load_scene(&crate_path(&format!("tests/data/rigid-force/{name}.toml"))).unwrap()
}

fn run(scene: &Scene) -> Results {
    simulate(scene, std::path::Path::new(".")).unwrap()
}

fn pressures(r: &Results, step: usize) -> Vec<f64> {
    r.pairs[step][0].iter().map(|p| p.pressure).collect()
}

fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

#[test]
fn a_punch_pressed_by_a_force_matches_the_punch_moved_to_that_force() {
    let motion = run(&scene("punch-motion"));
    let mut forced = scene("punch-force");
    let reached: Vec<f64> = motion
        .summary
        .steps
        .iter()
        .map(|s| s.normal_force[0])
        .collect();
    assert!(reached[1] > reached[0] && reached[0] > 0.0, "{reached:?}");
    for (s, p) in forced.steps.iter_mut().zip(&reached) {
        s.forces[0].force = [0.0, -p];
    }
    let force = run(&forced);
    for (k, &p) in reached.iter().enumerate() {
        let d = rel_diff(&pressures(&force, k), &pressures(&motion, k));
        eprintln!(
            "step {}: force {p:.12}, pressures differ by {d:.2e} relative",
            k + 1
        );
        assert!(d <= 1e-8, "step {}: {d:e}", k + 1);
        let rb = &force.summary.steps[k].rigid_bodies;
        assert_eq!(rb.len(), 1);
        assert_eq!(rb[0].name, "punch");
        assert_eq!(rb[0].free, vec!["y".to_string()]);
        // The motion: 0.005 down per step, the x translation held.
        let uy = -0.005 * (k + 1) as f64;
        let du = (rb[0].displacement[1] - uy).abs() / uy.abs();
        eprintln!(
            "step {}: punch uy {:.12e} ({du:.1e} relative)",
            k + 1,
            rb[0].displacement[1]
        );
        assert!(du <= 1e-8, "{:?}", rb[0]);
        assert_eq!(rb[0].displacement[0], 0.0);
        // The applied force and the reaction of the pairs balance.
        assert_eq!(rb[0].applied_force, [0.0, -p]);
        assert!(
            (rb[0].contact_force[1] - p).abs() <= 1e-8 * p,
            "{:?}",
            rb[0]
        );
        assert!(force.summary.steps[k].checks.failures().is_empty());
    }
}

#[test]
fn the_bundled_force_scene_runs_and_reports_the_punch() {
    let r = run(&scene("punch-force"));
    for (k, total) in [0.2, 0.4].into_iter().enumerate() {
        let s = &r.summary.steps[k];
        assert!((s.normal_force[0] - total).abs() <= 1e-12 * total, "{s:?}");
        let rb = &s.rigid_bodies[0];
        assert_eq!(rb.applied_force, [0.0, -total]);
        assert!((rb.contact_force[1] - total).abs() <= 1e-12 * total);
        assert!(rb.displacement[1] < 0.0);
    }
    // Twice the force, nearly twice the motion: the block's surface is
    // paired where it moves, so the part of it under the punch's corner
    // grows as the surface slides inwards with the load (2.1e-4 of the
    // motion here). The strict comparison is with the punch moved to
    // the same force (above).
    let (u1, u2) = (
        r.summary.steps[0].rigid_bodies[0].displacement[1],
        r.summary.steps[1].rigid_bodies[0].displacement[1],
    );
    let nonlinear = (u2 - 2.0 * u1).abs() / u2.abs();
    assert!(nonlinear > 1e-6 && nonlinear <= 1e-3, "{u1} {u2}");
    // The summary file carries them.
    let out = fresh_dir("rigid-force");
    let scene_file = crate_path("tests/data/rigid-force/punch-force.toml");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_lcrpim"))
        .args([
            "run",
            scene_file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(status.status.success(), "{status:?}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let rb = &v["steps"][1]["rigid_bodies"][0];
    assert_eq!(rb["name"], "punch");
    assert_eq!(rb["applied_force"][1], -0.4);
}

/// The force scene's text with `from` replaced by `to`.
fn edited(from: &str, to: &str) -> String {
    let text =
        std::fs::read_to_string(crate_path("tests/data/rigid-force/punch-force.toml")).unwrap();
    assert!(text.contains(from), "{from}");
    text.replacen(from, to, 1)
}

fn error_of(text: &str) -> String {
    let parsed = parse_scene(text, std::path::Path::new("<test>"));
    match parsed.and_then(|s| simulate(&s, std::path::Path::new("."))) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_input_names_the_field() {
    let cases = [
        (
            "free = [\"y\"]",
            "free = [\"z\"]",
            "rigid[0].free",
            "unknown direction",
        ),
        (
            "free = [\"y\"]",
            "free = [\"y\", \"y\"]",
            "rigid[0].free",
            "twice",
        ),
        (
            "force = [0.0, -0.2]",
            "force = [0.1, -0.2]",
            "step[0].force[0].force",
            "'x' free",
        ),
        (
            "force = [0.0, -0.2]",
            "force = [0.0, nan]",
            "step[0].force[0].force",
            "",
        ),
        (
            "body = \"punch\"\nforce = [0.0, -0.2]",
            "body = \"block\"\nforce = [0.0, -0.2]",
            "step[0].force[0].body",
            "no rigid body",
        ),
        (
            "free = [\"y\"]\n",
            "",
            "step[0].force[0].body",
            "no free motion",
        ),
        (
            "force = [0.0, -0.2]",
            "force = [0.0, -0.2]\n[[step.move]]\nbody = \"punch\"\ndisplacement = [0.0, -0.001]",
            "step[0].move[0].displacement",
            "'y' motion free there",
        ),
    ];
    for (from, to, field, words) in cases {
        let e = error_of(&edited(from, to));
        assert!(
            e.contains(&format!("`{field}`")) && e.contains(words),
            "{to}: {e}"
        );
    }
    // The CLI's scene error: exit status 2, the field named.
    let dir = fresh_dir("rigid-force-bad");
    let f = dir.join("bad.toml");
    std::fs::write(&f, edited("free = [\"y\"]", "free = [\"z\"]")).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_lcrpim"))
        .args([
            "run",
            f.to_str().unwrap(),
            "--out",
            dir.join("out").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("rigid[0].free"));
}

#[test]
fn a_free_translation_nothing_holds_is_an_error_naming_it() {
    // The flat punch's normals have no x component: nothing holds x.
    let e = error_of(&edited("free = [\"y\"]", "free = [\"x\", \"y\"]"));
    assert!(
        e.contains("`rigid[0].free`") && e.contains("nothing holds the free 'x' translation"),
        "{e}"
    );
    // The punch lifted out of the interface's reach: no pair at all.
    let e = error_of(
        &edited("origin = [0.0, 2.0]", "origin = [0.0, 2.5]").replacen(
            "mu = 0.0",
            "mu = 0.0\nmax_gap = 0.1",
            1,
        ),
    );
    assert!(
        e.contains("`rigid[0].free`") && e.contains("nothing holds the free 'y' translation"),
        "{e}"
    );
}
