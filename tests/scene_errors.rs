//! Bad scenes give a clear `Err` naming the field, never a panic.
#![allow(clippy::needless_range_loop)]
use lcrpim::scene::{build_body, parse_scene};
use lcrpim::Error;
use std::path::Path;

const GOOD: &str = r#"
[analysis]
plane = "plane_stress"

[[body]]
name = "b"
material = { E = 100.0, nu = 0.3 }

[body.geometry]
shape = "rectangle"
origin = [0.0, 0.0]
width = 2.0
height = 1.0
nx = 5
ny = 3

[[body.bc]]
edge = "left"
ux = 0.0
uy = 0.0

[[body.load]]
edge = "right"
traction = [1.0, 0.0]
"#;

fn err(text: &str) -> String {
    match parse_scene(text, Path::new("test.toml")) {
        Ok(s) => match build_body(&s, 0, Path::new(".")) {
            Ok(_) => panic!("scene accepted:\n{text}"),
            Err(e) => e.to_string(),
        },
        Err(e) => e.to_string(),
    }
}

#[test]
fn good_scene_parses_and_builds() {
    let s = parse_scene(GOOD, Path::new("good.toml")).unwrap();
    build_body(&s, 0, Path::new(".")).unwrap();
}

#[test]
fn errors_name_the_field() {
    // (replace this, by that, the message must contain)
    let cases: &[(&str, &str, &str)] = &[
        // malformed TOML
        ("nx = 5", "nx = ", "nx"),
        // unknown field
        ("ny = 3", "ny = 3\nnz = 4", "nz"),
        // NaN
        ("E = 100.0", "E = nan", "body[0].material.E"),
        // nu >= 0.5
        ("nu = 0.3", "nu = 0.5", "body[0].material.nu"),
        // negative E
        ("E = 100.0", "E = -1.0", "body[0].material.E"),
        // missing edge name (bc)
        ("edge = \"left\"", "edge = \"west\"", "body[0].bc[0].edge"),
        // missing edge name (load)
        (
            "edge = \"right\"",
            "edge = \"east\"",
            "body[0].load[0].edge",
        ),
        // nx < 2
        ("nx = 5", "nx = 1", "body[0].geometry.nx"),
        // memory guard
        ("nx = 5", "nx = 100000000", "body[0].geometry"),
        // negative width
        ("width = 2.0", "width = -2.0", "body[0].geometry.width"),
        // unknown shape
        ("shape = \"rectangle\"", "shape = \"blob\"", "blob"),
        // bad plane mode
        ("plane_stress", "plane_stretch", "plane_stretch"),
        // missing material
        ("material = { E = 100.0, nu = 0.3 }", "", "material"),
        // bad alpha_s
        (
            "[analysis]",
            "[rpim]\nalpha_s = 0.0\n[analysis]",
            "rpim.alpha_s",
        ),
        // integer MQ exponent
        ("[analysis]", "[rpim]\nq = 1.0\n[analysis]", "rpim.q"),
        // traction with NaN
        (
            "traction = [1.0, 0.0]",
            "traction = [nan, 0.0]",
            "body[0].load[0].traction",
        ),
        // two load kinds
        (
            "traction = [1.0, 0.0]",
            "traction = [1.0, 0.0]\npressure = 1.0",
            "body[0].load[0]",
        ),
        // bad irregularity
        (
            "[[body.bc]]",
            "[body.irregularity]\nalpha_ir = 0.7\n[[body.bc]]",
            "alpha_ir",
        ),
    ];
    for (from, to, want) in cases {
        assert!(GOOD.contains(from), "case source missing: {from}");
        let text = GOOD.replacen(from, to, 1);
        let msg = err(&text);
        assert!(
            msg.contains(want),
            "message for {to:?} does not name {want:?}: {msg}"
        );
    }
}

#[test]
fn node_file_errors() {
    let text = r#"
[analysis]
plane = "plane_strain"
[[body]]
name = "p"
material = { E = 1.0, nu = 0.2 }
[body.geometry]
shape = "polygon"
outer = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
outer_edges = ["b", "r", "t", "l"]
nodes_file = "does-not-exist.txt"
"#;
    let s = parse_scene(text, Path::new("p.toml")).unwrap();
    let e = build_body(&s, 0, Path::new("/nonexistent")).unwrap_err();
    assert!(matches!(e, Error::Io { .. }), "{e}");
    assert!(e.to_string().contains("does-not-exist.txt"));
}
