//! Contact tables in scene files: misuse is an error naming the field; a
//! scene without contact builds no LCP; outputs are written.

use std::path::Path;

use lcrpim::scene::parse_scene;
use lcrpim::simulation::simulate as solve_contact_scene;

const BASE: &str = r#"
[analysis]
plane = "plane_stress"

[[body]]
name = "block"
material = { E = 100.0, nu = 0.35 }
geometry = { shape = "rectangle", origin = [0.0, 1.0], width = 4.0, height = 4.0, nx = 6, ny = 6 }
[[body.bc]]
edge = "left"
ux = 0.0
[[body.bc]]
edge = "bottom"
uy = 0.0
[[body.load]]
edge = "top"
pressure = 1.0

[[rigid]]
name = "foundation"
origin = [0.0, 0.0]
width = 5.0
height = 1.0
"#;

const IFACE: &str = r#"
[[interface]]
name = "base"
body1 = "foundation"
edge1 = "top"
body2 = "block"
edge2 = "bottom"
"#;

/// A second rigid body's header, and a polygon for it.
const R2: &str = "[[rigid]]\nname = \"r2\"\n";
const POLY: &str =
    "outer = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]\nouter_edges = [\"a\", \"b\", \"c\"]\n";

fn err(extra: &str) -> String {
    let text = format!("{BASE}{extra}");
    match parse_scene(&text, Path::new("<test>")) {
        Ok(_) => panic!("accepted: {extra}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn misuse_names_the_field() {
    // (extra TOML, part of the message): what branch it exercises.
    let cases = [
        (IFACE.replace("body2 = \"block\"", "body2 = \"nope\""), "interface[0].body2"),
        (IFACE.replace("edge2 = \"bottom\"", "edge2 = \"bottom\"\nmu = -1.0"), "interface[0].mu"),
        (format!("{IFACE}\n[contact]\nsolver = \"simplex\"\n"), "contact.solver"),
        (format!("{IFACE}\n[contact]\nalpha_sd = 0.0\n"), "contact.alpha_sd"),
        (
            format!("{IFACE}\n[[step]]\nfactor = 1.0\n[[step.move]]\nbody = \"block\"\ndisplacement = [0.0, 1.0]\n"),
            "step[0].move[0].body",
        ),
        ("[[rigid]]\nname = \"block\"\norigin = [0.0, 0.0]\nwidth = 1.0\nheight = 1.0\n".to_string(), "rigid[1].name"),
        (format!("{IFACE}{IFACE}"), "interface[1].name"),
        // Caught up front, not after the bodies are built:
        // a misspelt edge (used to be "interface 'base'"),
        (IFACE.replace("edge2 = \"bottom\"", "edge2 = \"botom\""), "interface[0].edge2"),
        (IFACE.replace("edge1 = \"top\"", "edge1 = \"hole\""), "interface[0].edge1"),
        // a NaN rigid origin (used to be "geometry: loop 0: non-finite vertex"),
        (format!("{R2}origin = [nan, 0.0]\nwidth = 1.0\nheight = 1.0\n"), "rigid[1].origin"),
        // a rectangle and a polygon at once (outer used to be ignored),
        (
            format!("{R2}origin = [0.0, 0.0]\nwidth = 1.0\nheight = 1.0\n{POLY}"),
            "`rigid[1]`: give a rectangle (origin, width, height) or a polygon (outer, outer_edges), not both",
        ),
        // a partial rectangle, a partial polygon,
        (format!("{R2}origin = [0.0, 0.0]\nwidth = 1.0\n"), "rigid[1].height"),
        (format!("{R2}outer = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]\n"), "rigid[1].outer_edges"),
        // a non-finite polygon vertex, a bad width.
        (
            format!("{R2}{}", POLY.replace("[1.0, 0.0]", "[inf, 0.0]")),
            "rigid[1].outer[1]",
        ),
        (format!("{R2}origin = [0.0, 0.0]\nwidth = -1.0\nheight = 1.0\n"), "rigid[1].width"),
        (IFACE.replace("edge2 = \"bottom\"", "edge2 = \"bottom\"\ngap = nan"), "interface[0].gap"),
    ];
    for (extra, field) in cases {
        let e = err(&extra);
        assert!(e.contains(field), "{e} should name {field}");
    }
}

#[test]
fn a_rigid_body_touching_nothing_builds_no_lcp() {
    // The block is supported on its bottom: with no interface it is a plain
    // elastic solve, even though a rigid body is present.
    let scene = parse_scene(BASE, Path::new("<test>")).unwrap();
    let r = solve_contact_scene(&scene, Path::new(".")).unwrap();
    assert!(!r.summary.effects.contact);
    assert_eq!(r.summary.lcp_rows, 0);
    assert!(r.summary.steps[0].lcp.is_none());
    assert!(r.summary.steps[0].equilibrium_residual < 1e-12);
}

#[test]
fn a_suspended_body_with_no_pairs_is_an_error() {
    // Only ux = 0 on the left edge, a rigid body but no interface: the
    // y translation is free and nothing holds it. This used to exit Ok with
    // an equilibrium residual of 0.418.
    let text = BASE.replace("[[body.bc]]\nedge = \"bottom\"\nuy = 0.0\n", "");
    assert_ne!(text, BASE);
    let scene = parse_scene(&text, Path::new("<test>")).unwrap();
    let e = solve_contact_scene(&scene, Path::new("."))
        .expect_err("a suspended body held by nothing must fail")
        .to_string();
    assert!(e.contains("body[0] 'block'"), "{e}");
    assert!(e.contains("translation y"), "{e}");
    assert!(!e.contains("rotation"), "{e}");
}

#[test]
fn run_writes_the_contact_outputs() {
    let dir = std::env::temp_dir().join(format!("lcrpim-contact-{}", std::process::id()));
    let scene = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/block-frictionless.toml"
    ));
    // Per-step files of an earlier run with more steps must not survive;
    // other files are left alone.
    std::fs::create_dir_all(&dir).unwrap();
    for f in [
        "contact_base_step7.csv",
        "nodes_step7.csv",
        "block_step7.vtk",
        "notes.txt",
    ] {
        std::fs::write(dir.join(f), "stale").unwrap();
    }
    let s = lcrpim::simulation::run_scene(scene, &dir).unwrap();
    for f in [
        "contact_base_step1.csv",
        "contact_base_step1.svg",
        "summary.json",
        "nodes.csv",
        "nodes_step1.csv",
        "block.vtk",
        "block_step1.vtk",
        "notes.txt",
    ] {
        assert!(dir.join(f).exists(), "missing {f}");
    }
    for f in [
        "contact_base_step7.csv",
        "nodes_step7.csv",
        "block_step7.vtk",
    ] {
        assert!(!dir.join(f).exists(), "stale {f} survived");
    }
    assert_eq!(
        std::fs::read(dir.join("nodes.csv")).unwrap(),
        std::fs::read(dir.join("nodes_step1.csv")).unwrap()
    );
    // No staging directory is left beside the output.
    let parent = dir.parent().unwrap();
    let name = dir.file_name().unwrap().to_string_lossy().into_owned();
    assert!(std::fs::read_dir(parent).unwrap().all(|e| !e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .starts_with(&format!(".{name}."))));
    let csv = std::fs::read_to_string(dir.join("contact_base_step1.csv")).unwrap();
    assert!(csv.starts_with("pair,x,y,pressure,shear,gap,slip,state\n"));
    assert_eq!(csv.lines().count(), 22);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(json["lcp_rows"], 21);
    assert_eq!(json["effects"]["friction"], false);
    assert!(s.bodies[0].residual < 1e-10);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn three_bodies_balance_their_loads() {
    // scenes/three-bodies.toml (paper Sec. 5.4, dimensions chosen): A and B
    // have no supports; contact and friction hold them. Per body the contact
    // forces must balance the loads: Py = 5 on both 2 m tops, Px = 2 on A's
    // 2 m left side; A pushes B across the 0.002 gap.
    let path = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/three-bodies.toml"
    ));
    let scene = lcrpim::scene::load_scene(path).unwrap();
    let r = solve_contact_scene(&scene, path.parent().unwrap()).unwrap();
    let s = &r.summary.steps[0];
    let (na, nb, nab) = (s.normal_force[0], s.normal_force[1], s.normal_force[2]);
    let (ta, tb) = (s.tangential_force[0].abs(), s.tangential_force[1].abs());
    println!("three bodies: N_A = {na:.6}, N_B = {nb:.6}, N_AB = {nab:.6}, T_A = {ta:.6}, T_B = {tb:.6}, states {:?}", s.states);
    assert!(r.summary.effects.friction && r.summary.effects.suspended_regularisation);
    assert!((na + nb - 20.0).abs() < 1e-9, "vertical balance");
    assert!(
        (ta + nab - 4.0).abs() < 1e-9,
        "A: Px = friction on the base + push on B"
    );
    assert!((tb - nab).abs() < 1e-9, "B: held by friction on the base");
    assert!(nab > 0.0, "the gap closed");
    assert!(s.equilibrium_residual < 1e-10);
    for (it, recs) in scene.interfaces.iter().zip(&r.pairs[0]) {
        for p in recs {
            assert!(
                p.shear.abs() <= it.mu * p.pressure + 1e-9,
                "{}: Coulomb bound",
                it.name
            );
        }
    }
}

#[test]
fn sandwich_carries_the_load_through_both_interfaces() {
    // scenes/plate-hole-sandwich.toml (paper Sec. 5.3, dimensions chosen):
    // the holed plate and the top plate are held only by frictional contact.
    let path = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/plate-hole-sandwich.toml"
    ));
    let scene = lcrpim::scene::load_scene(path).unwrap();
    let r = solve_contact_scene(&scene, path.parent().unwrap()).unwrap();
    let s = &r.summary.steps[0];
    assert_eq!(
        r.summary.lcp_rows,
        3 * (31 + 31),
        "friction: three rows per pair"
    );
    for k in 0..2 {
        assert!(
            (s.normal_force[k] - 6.0).abs() < 1e-9,
            "interface {k}: {}",
            s.normal_force[k]
        );
        assert!(s.tangential_force[k].abs() < 1e-9);
    }
    assert!(s.equilibrium_residual < 1e-10);
    // The hole makes the pressure non-uniform, still compressive everywhere.
    let upper = &r.pairs[0][1];
    let (lo, hi) = upper.iter().fold((f64::MAX, 0.0_f64), |(a, b), p| {
        (a.min(p.pressure), b.max(p.pressure))
    });
    assert!(lo > 0.0 && hi > 1.1 && lo < 0.9, "{lo} {hi}");
}

#[test]
fn each_step_writes_its_node_results() {
    // Two load steps: nodes_step1.csv (half the load) differs from
    // nodes_step2.csv, which nodes.csv repeats; the same for the VTK.
    let path = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/block-frictionless.toml"
    ));
    let text = std::fs::read_to_string(path).unwrap()
        + "\n[[step]]\nfactor = 0.5\n[[step]]\nfactor = 1.0\n";
    let scene = parse_scene(&text, path).unwrap();
    let dir = std::env::temp_dir().join(format!("lcrpim-contact-steps-{}", std::process::id()));
    lcrpim::simulation::run(&scene, path.parent().unwrap(), &dir).unwrap();
    let read = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap();
    assert_ne!(read("nodes_step1.csv"), read("nodes_step2.csv"));
    assert_eq!(read("nodes_step2.csv"), read("nodes.csv"));
    assert_eq!(read("block_step2.vtk"), read("block.vtk"));
    assert!(dir.join("block_step1.vtk").exists());
    assert!(dir.join("contact_base_step2.csv").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn pairs_that_do_not_hold_a_suspended_body_name_it() {
    // No support at all and a frictionless interface: the pairs hold y and
    // the rotation but not the x translation. The error names the body.
    let text = BASE
        .replace("[[body.bc]]\nedge = \"bottom\"\nuy = 0.0\n", "")
        .replace("[[body.bc]]\nedge = \"left\"\nux = 0.0\n", "")
        + IFACE;
    let scene = parse_scene(&text, Path::new("<test>")).unwrap();
    let e = solve_contact_scene(&scene, Path::new("."))
        .expect_err("nothing holds the x translation")
        .to_string();
    assert!(e.contains("body[0] 'block'"), "{e}");
    assert!(e.contains("translation x"), "{e}");
}
