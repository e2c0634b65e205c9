//! The independent checks' bars do not grow with rigid travel: gaps are
//! judged on the deformation (plus 1e-5 of the travel, which their
//! round-off needs), and a body's balance on `K` times its deformation, not
//! on `E` times its travel. Scenes in `tests/data/scales/`.

mod common;
use common::*;

use lcrpim::scene::parse_scene;
use lcrpim::simulation::simulate;

fn run(name: &str, text: Option<String>) -> Result<lcrpim::simulation::Results, String> {
    let text = text.unwrap_or_else(|| {
        std::fs::read_to_string(crate_path(&format!("tests/data/scales/{name}"))).unwrap()
    });
    let scene = parse_scene(&text, std::path::Path::new(name)).unwrap();
    simulate(&scene, std::path::Path::new(".")).map_err(|e| e.to_string())
}

#[test]
fn a_stiff_body_that_travels_far_is_not_judged_on_its_travel() {
    // It used to pass with a contact force of 3.99 against the load 4.0
    // (force balance 6e-19: E |u| with |u| = 1.0 was its scale).
    let err = run("stiff-block-travels.toml", None).unwrap_err();
    assert!(err.contains("its forces are known only to about"), "{err}");
    assert!(
        err.contains("cannot resolve its deformation beside its travel"),
        "{err}"
    );
}

#[test]
fn penetration_is_judged_on_the_deformation_whatever_the_travel() {
    // The strip used to fail its checks on the floor and pass 1000 above
    // it with 3.7e-6 of penetration: the bar grew with the travel. Now the
    // bar is the deformation plus 1e-5 of the travel (the round-off of
    // gaps that are differences of numbers 1000 large), and both runs pass
    // with the same pressures; a planted penetration 1000 above fails
    // (`simulation::verify` unit tests).
    // With the contact cells on their sub-cells too (opt-in): their
    // centroids were summed about the origin, and 1000 above it the
    // pressures moved by 3.3e-5; summed about each cell's vertex, 2.3e-9.
    let scene =
        std::fs::read_to_string(crate_path("tests/data/scales/strip-far-above.toml")).unwrap();
    for extra in ["", "\n[rpim]\ncontact_subcell_weight = 1.0\n"] {
        let far = format!("{scene}{extra}");
        let near = far.replace("origin = [0.0, 1001.0]", "origin = [0.0, 1.0]");
        assert_ne!(far, near);
        let mut pressures = Vec::new();
        for (what, text) in [("on the floor", near), ("1000 above", far)] {
            let r = run(what, Some(text)).unwrap_or_else(|e| panic!("{what}: {e}"));
            let checks = &r.summary.steps[0].checks;
            println!(
                "{what}{extra:?}: penetration {:.1e}, gap of a closed pair {:.1e} (of the bar)",
                checks.penetration.value, checks.closed_gap.value
            );
            pressures.push(r.pairs[0][0].iter().map(|p| p.pressure).collect::<Vec<_>>());
        }
        let d = pressures[0]
            .iter()
            .zip(&pressures[1])
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        println!("the travel changed the pressures by {d:.1e}");
        assert!(
            d < 1e-7,
            "{extra:?}: the travel changed the pressures by {d:e}"
        );
    }
}

#[test]
fn a_scene_that_nothing_loads_passes_its_checks() {
    // A clamped block 0.01 above a rigid floor, no load, no adhesion: it
    // used to fail with "traction on an open pair: 2.7e-6 (limit 1e-6)",
    // the round-off of its tractions judged on 1e-12 of its length.
    let text = std::fs::read_to_string(crate_path("tests/data/adhesion/gap-no-load.toml"))
        .unwrap()
        .replace("a_n = 0.5", "");
    assert!(!text.contains("a_n"));
    let r = run("gap-no-load.toml without adhesion", Some(text)).unwrap();
    assert_untouched(&r, 0.01);
}

#[test]
fn a_punch_slid_on_at_zero_gap_then_pressed_is_the_punch_placed_there() {
    let slid = run("punch-slid-on-at-zero-gap.toml", None).unwrap();
    for p in &slid.pairs[0][0] {
        assert_ne!(p.state.as_str(), "bonded", "{p:?}");
        assert!(p.pressure.abs() < 1e-9 && p.shear.abs() < 1e-9, "{p:?}");
    }
    let text = std::fs::read_to_string(crate_path(
        "tests/data/scales/punch-slid-on-at-zero-gap.toml",
    ))
    .unwrap();
    let (head, _) = text.split_once("[[step]]").unwrap();
    let placed = head.replace("origin = [5.0, 2.0]", "origin = [0.3, 2.0]")
        + "[[step]]\nfactor = 1.0\n[[step.move]]\nbody = \"punch\"\ndisplacement = [0.0, -0.01]\n";
    let placed = run("the punch placed over the block", Some(placed)).unwrap();
    let (a, b) = (&slid.pairs[1][0], &placed.pairs[0][0]);
    assert_eq!(a.len(), b.len());
    let scale = worst(b.iter().map(|p| p.pressure.abs()));
    assert!(scale > 0.1, "pressed: {scale}");
    for (p, q) in a.iter().zip(b) {
        assert!(
            (p.pressure - q.pressure).abs() < 1e-8 * scale
                && (p.shear - q.shear).abs() < 1e-8 * scale,
            "slid {p:?} against placed {q:?}"
        );
    }
}
