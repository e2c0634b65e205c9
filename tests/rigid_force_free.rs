//! Force-controlled rigid bodies beyond free translations (issue 21): a
//! free rotation about the reference point driven by a moment, friction
//! on the body's interfaces, forces following an amplitude. Each
//! force-controlled run is checked against the motion-controlled run moved
//! by the motion it found (same pressures and shears to 1e-8), its
//! force and moment against the applied ones, recomputed here from the
//! pairs' records; bad input is a scene error naming the field.

mod common;
use common::*;

use lcrpim::contact::record::PairRecord;
use lcrpim::scene::contact::RigidMove;
use lcrpim::scene::{load_scene, parse_scene, Scene};
use lcrpim::simulation::{simulate, Results};

fn scene(name: &str) -> Scene {
    load_scene(&crate_path(&format!("tests/data/rigid-force/{name}.toml"))).unwrap()
}

fn run(scene: &Scene) -> Results {
    simulate(scene, std::path::Path::new(".")).unwrap()
}

fn text(name: &str) -> String {
    std::fs::read_to_string(crate_path(&format!("tests/data/rigid-force/{name}.toml"))).unwrap()
}

/// The largest difference of `a` and `b` relative to `b`'s largest value.
fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

fn field(r: &Results, step: usize, f: fn(&PairRecord) -> f64) -> Vec<f64> {
    r.pairs[step][0].iter().map(f).collect()
}

/// The punch moved, step by step, by the motion the force run found.
fn motion_controlled(mut s: Scene, forced: &Results) -> Scene {
    s.rigids[0].free.clear();
    let (mut d0, mut t0) = ([0.0; 2], 0.0);
    for (step, summary) in s.steps.iter_mut().zip(&forced.summary.steps) {
        let rb = &summary.rigid_bodies[0];
        step.forces.clear();
        step.moves = vec![RigidMove {
            body: "punch".into(),
            displacement: [rb.displacement[0] - d0[0], rb.displacement[1] - d0[1]],
            rotation: rb.rotation - t0,
        }];
        (d0, t0) = (rb.displacement, rb.rotation);
    }
    s
}

/// The force and the moment about `c` of the pairs on the punch (body 1
/// of the interface: the pairs push it along `-n`), from the records, with
/// the sum of the pairs' moment magnitudes.
fn load_on_punch(records: &[PairRecord], c: [f64; 2]) -> ([f64; 2], f64, f64) {
    let (mut f, mut m, mut m_scale) = ([0.0; 2], 0.0, 0.0);
    for p in records {
        let (n, t) = (p.normal, [-p.normal[1], p.normal[0]]);
        let g = [
            -p.length * (p.pressure * n[0] + p.shear * t[0]),
            -p.length * (p.pressure * n[1] + p.shear * t[1]),
        ];
        let arm = [p.x[0] - c[0], p.x[1] - c[1]];
        f = [f[0] + g[0], f[1] + g[1]];
        m += arm[0] * g[1] - arm[1] * g[0];
        m_scale += arm[0].hypot(arm[1]) * g[0].hypot(g[1]);
    }
    (f, m, m_scale)
}

/// Same pressures (and shears) as the motion-controlled run, force and
/// moment balanced, every check passed.
fn assert_matches_motion(forced: &Results, moved: &Results) {
    for k in 0..forced.summary.steps.len() {
        let s = &forced.summary.steps[k];
        assert!(s.checks.failures().is_empty(), "{:?}", s.checks.failures());
        let dp = rel_diff(
            &field(forced, k, |p| p.pressure),
            &field(moved, k, |p| p.pressure),
        );
        // Shears against the peak pressure (they vanish without friction).
        let shear_scale = field(moved, k, |p| p.pressure)
            .iter()
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        let shear_diff = field(forced, k, |p| p.shear)
            .iter()
            .zip(field(moved, k, |p| p.shear))
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
            / shear_scale;
        eprintln!(
            "step {}: pressures differ by {dp:.2e}, shears by {shear_diff:.2e} (of the peak \
             pressure)",
            k + 1
        );
        assert!(dp <= 1e-8 && shear_diff <= 1e-8, "step {}", k + 1);
        let states = |r: &Results| -> Vec<String> {
            r.pairs[k][0]
                .iter()
                .map(|p| format!("{:?}", p.state))
                .collect()
        };
        assert_eq!(states(forced), states(moved), "step {}", k + 1);
        let rb = &s.rigid_bodies[0];
        let (f, m, m_scale) = load_on_punch(&forced.pairs[k][0], rb.reference);
        let scale = rb.applied_force[0].hypot(rb.applied_force[1]);
        for d in 0..2 {
            if rb.free.iter().any(|n| n == ["x", "y"][d]) {
                assert!(
                    (f[d] + rb.applied_force[d]).abs() <= 1e-8 * scale,
                    "{d}: {f:?} {rb:?}"
                );
            }
        }
        if rb.free.iter().any(|n| n == "rotation") {
            // Against the applied moment, or the pairs' moments when it is 0.
            let scale = rb.applied_moment.abs().max(m_scale);
            assert!((m + rb.applied_moment).abs() <= 1e-8 * scale, "{m} {rb:?}");
            assert!((m - rb.contact_moment).abs() <= 1e-12 * scale, "{m} {rb:?}");
        }
        eprintln!(
            "step {}: force {f:?} (applied {:?}), moment {m:.12e} (applied {:.12e}), \
             motion {:?} rotation {:.6e}",
            k + 1,
            rb.applied_force,
            rb.applied_moment,
            rb.displacement,
            rb.rotation
        );
    }
}

#[test]
fn an_off_centre_force_tilts_the_punch_as_the_motion_it_finds() {
    let s = scene("punch-tilt-force");
    let forced = run(&s);
    let rb = &forced.summary.steps[1].rigid_bodies[0];
    assert_eq!(rb.reference, [0.0, 2.25], "the rectangle's centre");
    assert_eq!(rb.applied_moment, -0.04);
    // The force right of the centre turns the punch clockwise, down on
    // the right: more pressure there.
    assert!(rb.rotation < 0.0, "{rb:?}");
    // The block's surface slides under the punch's corners, so the pairs
    // change within each step while the punch turns and moves by the
    // motion it solves (an error before re-pairing with force-controlled
    // and rotated bodies).
    for st in &forced.summary.steps {
        assert!(
            st.detection_passes > 1,
            "step {}: {}",
            st.step,
            st.detection_passes
        );
    }
    let p = field(&forced, 1, |p| p.pressure);
    let x = field(&forced, 1, |p| p.x[0]);
    let side = |right: bool| -> f64 {
        p.iter()
            .zip(&x)
            .filter(|(_, &x)| (x > 0.1) == right && x.abs() > 0.1)
            .map(|(p, _)| p)
            .sum()
    };
    assert!(side(true) > 1.2 * side(false), "{p:?}");
    let moved = run(&motion_controlled(scene("punch-tilt-motion"), &forced));
    assert_matches_motion(&forced, &moved);
    // The outline written is the punch moved and turned: its corners at
    // p + d + theta e_z x (p - c).
    let out = fresh_dir("rigid-force-tilt");
    let scene_file = crate_path("tests/data/rigid-force/punch-tilt-force.toml");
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
    let vtu = read_vtu(&out.join("punch_step2.vtu"));
    let (d, theta, c) = (rb.displacement, rb.rotation, rb.reference);
    let corners = [[-0.5, 2.0], [0.5, 2.0], [0.5, 2.5], [-0.5, 2.5]];
    assert_eq!(vtu.points.len(), 4);
    for (q, p) in vtu.points.iter().zip(corners) {
        let want = [
            p[0] + d[0] - theta * (p[1] - c[1]),
            p[1] + d[1] + theta * (p[0] - c[0]),
        ];
        assert!(
            (q[0] - want[0]).abs() <= 1e-15 && (q[1] - want[1]).abs() <= 1e-15,
            "{q:?} {want:?}"
        );
    }
}

#[test]
fn a_centred_force_does_not_turn_the_punch() {
    let forced = run(&parse_scene(
        &text("punch-tilt-force")
            .replace("moment = -0.02", "moment = 0.0")
            .replace("moment = -0.04", "moment = 0.0"),
        std::path::Path::new("<test>"),
    )
    .unwrap());
    for s in &forced.summary.steps {
        let rb = &s.rigid_bodies[0];
        // The rotation against the tilt a 1e-16 relative force would make.
        let turn = rb.rotation.abs() * 0.5 / rb.displacement[1].abs();
        eprintln!(
            "step {}: rotation {:.3e}, {turn:.1e} of uy / half-width",
            s.step, rb.rotation
        );
        assert!(turn <= 1e-12, "{rb:?}");
        assert!(rb.contact_moment.abs() <= 1e-12 * rb.contact_force[1].abs());
    }
}

#[test]
fn a_plate_pressed_then_pushed_within_friction_matches_the_motion_it_finds() {
    let forced = run(&scene("punch-slide-force"));
    let states = &forced.summary.steps[1].states;
    eprintln!("step 2 states: {states:?}");
    // Partial slip: some pairs stick, some slip.
    assert!(states.get("stick").copied().unwrap_or(0) > 0, "{states:?}");
    assert!(states.get("slip").copied().unwrap_or(0) > 0, "{states:?}");
    let rb = &forced.summary.steps[1].rigid_bodies[0];
    assert_eq!(rb.applied_force, [0.06, -0.4]);
    assert!(rb.displacement[0] > 0.0, "{rb:?}");
    assert!((forced.summary.steps[1].tangential_force[0].abs() - 0.06).abs() <= 1e-8 * 0.06);
    let moved = run(&motion_controlled(scene("punch-slide-force"), &forced));
    assert_matches_motion(&forced, &moved);
}

#[test]
fn a_plate_free_in_all_three_motions_with_friction_matches_the_motion_it_finds() {
    // Pushed at its reference point 0.25 above the contact, the plate also
    // turns: the friction and the pressures hold its moment.
    let s = parse_scene(
        &text("punch-slide-force").replace(
            "free = [\"x\", \"y\"]",
            "free = [\"x\", \"y\", \"rotation\"]",
        ),
        std::path::Path::new("<test>"),
    )
    .unwrap();
    let forced = run(&s);
    let rb = &forced.summary.steps[1].rigid_bodies[0];
    eprintln!(
        "step 2: {rb:?}, states {:?}",
        forced.summary.steps[1].states
    );
    assert!(rb.rotation < 0.0 && rb.displacement[0] > 0.0, "{rb:?}");
    let moved = run(&motion_controlled(s, &forced));
    assert_matches_motion(&forced, &moved);
}

#[test]
fn a_push_beyond_friction_is_refused_naming_the_body_and_direction() {
    // Q = 1.2 mu P = 0.144: no friction holds it.
    let bad = text("punch-slide-force").replace("force = [0.06, -0.4]", "force = [0.144, -0.4]");
    let e = match parse_scene(&bad, std::path::Path::new("<test>"))
        .and_then(|s| simulate(&s, std::path::Path::new(".")))
    {
        Ok(_) => panic!("accepted"),
        Err(e) => e.to_string(),
    };
    eprintln!("{e}");
    assert!(
        e.contains("`step[1].force[0].force`")
            && e.contains("rigid body 'punch'")
            && e.contains("along x")
            && e.contains("cannot be held"),
        "{e}"
    );
    let dir = fresh_dir("rigid-force-beyond-friction");
    let f = dir.join("bad.toml");
    std::fs::write(&f, &bad).unwrap();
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
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot be held"));
}

/// The tilt scene with its per-step forces replaced by `[[rigid.load]]`
/// (and whatever else `extra` adds at the end).
fn with_rigid_load(load: &str, steps: &str) -> Scene {
    let t = text("punch-tilt-force");
    let head = &t[..t.find("[[interface]]").unwrap()];
    let tail = &t[t.find("[[interface]]").unwrap()..t.find("[[step]]").unwrap()];
    parse_scene(
        &format!("{head}{load}\n{tail}{steps}"),
        std::path::Path::new("<test>"),
    )
    .unwrap()
}

#[test]
fn an_amplitude_on_the_rigid_force_gives_the_per_step_totals() {
    let totals = run(&scene("punch-tilt-force"));
    let load = "[[rigid.load]]\nforce = [0.0, -0.4]\nmoment = -0.04\n";
    let cases = [
        with_rigid_load(
            &format!("{load}amplitude = \"ramp\"\n"),
            "[[amplitude]]\nname = \"ramp\"\nfactors = [0.5, 1.0]\n[[step]]\n[[step]]\n",
        ),
        with_rigid_load(
            &format!("{load}amplitude = [0.5, 1.0]\n"),
            "[[step]]\n[[step]]\n",
        ),
        // Default: the steps' factor.
        with_rigid_load(load, "[[step]]\nfactor = 0.5\n[[step]]\n"),
    ];
    for s in &cases {
        let r = run(s);
        for k in 0..2 {
            let (a, b) = (
                &r.summary.steps[k].rigid_bodies[0],
                &totals.summary.steps[k].rigid_bodies[0],
            );
            assert_eq!(
                (a.applied_force, a.applied_moment),
                (b.applied_force, b.applied_moment)
            );
            let d = rel_diff(
                &field(&r, k, |p| p.pressure),
                &field(&totals, k, |p| p.pressure),
            );
            let dr = (a.rotation - b.rotation).abs() / b.rotation.abs();
            eprintln!(
                "step {}: pressures {d:.1e}, rotation {dr:.1e} relative",
                k + 1
            );
            assert!(d <= 1e-12 && dr <= 1e-12, "{a:?} {b:?}");
        }
    }
    // A [[rigid.load]] adds to the [[step.force]] totals.
    let both = with_rigid_load(
        "[[rigid.load]]\nforce = [0.0, -0.2]\namplitude = [1.0, 1.0]\n",
        "[[step]]\n[[step.force]]\nbody = \"punch\"\nmoment = -0.02\n\
         [[step]]\n[[step.force]]\nbody = \"punch\"\nforce = [0.0, -0.2]\nmoment = -0.04\n",
    );
    let r = run(&both);
    assert_eq!(
        r.summary.steps[0].rigid_bodies[0].applied_force,
        [0.0, -0.2]
    );
    assert_eq!(
        r.summary.steps[1].rigid_bodies[0].applied_force,
        [0.0, -0.4]
    );
    let d = rel_diff(
        &field(&r, 1, |p| p.pressure),
        &field(&totals, 1, |p| p.pressure),
    );
    assert!(d <= 1e-12, "{d:e}");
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
    let tilt = text("punch-tilt-force");
    let edit = |from: &str, to: &str| {
        assert!(tilt.contains(from), "{from}");
        tilt.replacen(from, to, 1)
    };
    let load = |l: &str| {
        edit(
            "free = [\"y\", \"rotation\"]",
            &format!("free = [\"y\", \"rotation\"]\n[[rigid.load]]\n{l}"),
        )
    };
    let cases = [
        (
            load("force = [0.0, -1.0]\namplitude = \"nope\""),
            "rigid[0].load[0].amplitude",
            "no [[amplitude]] named 'nope'",
        ),
        (
            load("force = [0.0, -1.0]\namplitude = [1.0]"),
            "rigid[0].load[0].amplitude",
            "one factor per step",
        ),
        (load("moment = nan"), "rigid[0].load[0].moment", "finite"),
        (
            load("force = [1.0, 0.0]"),
            "rigid[0].load[0].force",
            "does not have 'x' free",
        ),
        (
            edit("moment = -0.02", "moment = nan"),
            "step[0].force[0].moment",
            "finite",
        ),
        (
            edit("free = [\"y\", \"rotation\"]", "free = [\"y\"]"),
            "step[0].force[0].moment",
            "does not have 'rotation' free",
        ),
        (
            edit(
                "free = [\"y\", \"rotation\"]",
                "free = [\"y\", \"rotation\"]\nreference = [0.0, nan]",
            ),
            "rigid[0].reference",
            "finite",
        ),
        (
            edit(
                "free = [\"y\", \"rotation\"]",
                "free = [\"rotation\", \"rotation\"]",
            ),
            "rigid[0].free",
            "twice",
        ),
        (
            edit("free = [\"y\", \"rotation\"]", "free = [\"spin\"]"),
            "rigid[0].free",
            "\"rotation\"",
        ),
        (
            edit(
                "moment = -0.02",
                "moment = -0.02\n[[step.move]]\nbody = \"punch\"\nrotation = 0.001",
            ),
            "step[0].move[0].rotation",
            "'rotation' motion free",
        ),
        (
            edit("free = [\"y\", \"rotation\"]", "free = [\"y\"]")
                .replace(
                    "moment = -0.02",
                    "[[step.move]]\nbody = \"punch\"\nrotation = nan",
                )
                .replace("moment = -0.04", ""),
            "step[0].move[0].rotation",
            "finite",
        ),
        (
            edit(
                "free = [\"y\", \"rotation\"]\n",
                "[[rigid.load]]\nforce = [0.0, -1.0]\n",
            ),
            "rigid[0].load[0]",
            "no free motion",
        ),
        // e = 0.7 beyond the punch's half-width 0.5: it would tip over.
        (
            edit("moment = -0.02", "moment = -0.14"),
            "step[0].force[0].moment",
            "tips the body over",
        ),
        // Pulled up: its contact cannot pull.
        (
            edit("force = [0.0, -0.2]", "force = [0.0, 0.2]"),
            "step[0].force[0].force",
            "pulls the body off",
        ),
        // Lifted out of the interface's reach: nothing holds the rotation.
        (
            edit("origin = [-0.5, 2.0]", "origin = [-0.5, 2.5]")
                .replace("free = [\"y\", \"rotation\"]", "free = [\"rotation\"]")
                .replace("force = [0.0, -0.2]\n", "")
                .replace("force = [0.0, -0.4]\n", "")
                .replacen("mu = 0.0", "mu = 0.0\nmax_gap = 0.1", 1),
            "rigid[0].free",
            "nothing holds the free rotation of rigid body 'punch'",
        ),
    ];
    for (t, field, words) in &cases {
        let e = error_of(t);
        assert!(
            e.contains(&format!("`{field}`")) && e.contains(words),
            "{field}: {e}"
        );
    }
    // The CLI: exit status 2, the field named, no panic.
    let dir = fresh_dir("rigid-force-free-bad");
    let f = dir.join("bad.toml");
    std::fs::write(&f, &cases[0].0).unwrap();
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
    assert!(String::from_utf8_lossy(&out.stderr).contains("rigid[0].load[0].amplitude"));
}
