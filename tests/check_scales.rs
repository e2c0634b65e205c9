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
