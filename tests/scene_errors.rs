//! Bad scenes, bodies and contact tables alike, give a clear `Err` naming
//! the field, never a panic.
#![allow(clippy::needless_range_loop)]
mod common;
use common::*;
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
fn a_graded_rectangle_builds_the_nodes_the_guard_counted() {
    let text = GOOD.replacen(
        "ny = 3",
        "ny = 3\nrefine = { point = [2.0, 0.0], spacing = 0.05, growth = 0.5 }",
        1,
    );
    let s = parse_scene(&text, Path::new("graded.toml")).unwrap();
    let body = build_body(&s, 0, Path::new(".")).unwrap();
    let problem = lcrpim::scene::Problem::from_scene(&s, Path::new(".")).unwrap();
    let estimate = lcrpim::simulation::resources::estimate(&problem, None).unwrap();
    let n = body.model.nodes.len();
    assert_eq!(estimate.bodies[0].nodes, n as u64);
    // Finer than the uniform 5 x 3 (spacing 0.5) towards the corner (2, 0):
    // its neighbour is about 0.05 away.
    let corner = body
        .model
        .nodes
        .iter()
        .filter(|p| **p != [2.0, 0.0])
        .map(|p| (p[0] - 2.0).hypot(p[1]))
        .fold(f64::INFINITY, f64::min);
    assert!(corner < 0.075, "{corner}");
}

#[test]
fn a_graded_rectangle_of_astronomical_size_is_refused_by_the_guard() {
    // 2e17 x 2e17 base nodes graded to a hundredth of the base spacing:
    // 2e19 columns, more than usize holds. The count saturates (it used
    // to wrap to 0 and pass) and the guard refuses it before anything is
    // built.
    let text = GOOD
        .replacen("nx = 5", "nx = 200000000000000000", 1)
        .replacen(
            "ny = 3",
            "ny = 200000000000000000\nrefine = { point = [0.0, 0.0], spacing = 1.01e-19, growth = 1e-300 }",
            1,
        );
    let s = parse_scene(&text, Path::new("huge.toml")).unwrap();
    let problem = lcrpim::scene::Problem::from_scene(&s, Path::new(".")).unwrap();
    let e = lcrpim::simulation::resources::check(&problem, None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("body[0].geometry") && e.contains("nodes"), "{e}");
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
        // contact cells' weight out of [0, 1]
        (
            "[analysis]",
            "[rpim]\ncontact_subcell_weight = 1.5\n[analysis]",
            "rpim.contact_subcell_weight",
        ),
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
        // names become file names: charset, length, the _step<k> suffix
        ("name = \"b\"", "name = \"a b\"", "body[0].name"),
        ("name = \"b\"", "name = \"a\\nb\"", "body[0].name"),
        ("name = \"b\"", "name = \"a\\u0000\"", "body[0].name"),
        ("name = \"b\"", "name = \"a,b\"", "body[0].name"),
        ("name = \"b\"", "name = \"\"", "body[0].name"),
        (
            "name = \"b\"",
            "name = \"ppppppppppppppppppppppppppppppppppppppppppppppppppppppppppppppppp\"",
            "body[0].name",
        ),
        ("name = \"b\"", "name = \"a_step1\"", "_step<digits>"),
        // bad irregularity
        (
            "[[body.bc]]",
            "[body.irregularity]\nalpha_ir = 0.7\n[[body.bc]]",
            "alpha_ir",
        ),
        // a graded rectangle: spacing above the base (0.5), cells more
        // than 100 times longer than wide, no growth, NaN focus, and the
        // irregularity of Eq. 5.1 (sized by the base spacing)
        (
            "ny = 3",
            "ny = 3\nrefine = { point = [2.0, 0.0], spacing = 0.6 }",
            "body[0].geometry.refine.spacing",
        ),
        (
            "ny = 3",
            "ny = 3\nrefine = { point = [2.0, 0.0], spacing = 0.001 }",
            "times longer than across",
        ),
        (
            "ny = 3",
            "ny = 3\nrefine = { point = [2.0, 0.0], spacing = 0.1, growth = 0.0 }",
            "body[0].geometry.refine.growth",
        ),
        (
            "ny = 3",
            "ny = 3\nrefine = { point = [nan, 0.0], spacing = 0.1 }",
            "body[0].geometry.refine.point[0]",
        ),
        // the far corner beyond f64::MAX: refused at the origin, beyond
        // the magnitude every scene number keeps (1e100)
        (
            "origin = [0.0, 0.0]\nwidth = 2.0",
            "origin = [1e308, 0.0]\nwidth = 1e308",
            "body[0].geometry.origin[0]",
        ),
        (
            "ny = 3",
            "ny = 3\nrefine = { point = [2.0, 0.0], spacing = 0.1 }\n[body.irregularity]\nalpha_ir = 0.2",
            "body[0].irregularity",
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
    // The run's guard counts the file's nodes first: its error names the
    // field (it used to give the bare path).
    let e = lcrpim::scene::Problem::from_scene(&s, Path::new("/nonexistent"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("body[0].geometry.nodes_file") && e.contains("does-not-exist.txt"),
        "{e}"
    );
}

// Contact tables: rigid bodies, interfaces, `[contact]`, step moves.

/// A second rigid body's header, and a polygon for it.
const R2: &str = "[[rigid]]\nname = \"r2\"\n";
const POLY: &str =
    "outer = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]\nouter_edges = [\"a\", \"b\", \"c\"]\n";

fn contact_err(extra: &str) -> String {
    let text = format!("{RIGID_BASE}{extra}");
    match parse_scene(&text, Path::new("<test>")) {
        Ok(_) => panic!("accepted: {extra}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn contact_misuse_names_the_field() {
    // (extra TOML, part of the message): what branch it exercises.
    let cases = [
        (RIGID_IFACE.replace("body2 = \"block\"", "body2 = \"nope\""), "interface[0].body2"),
        (RIGID_IFACE.replace("edge2 = \"bottom\"", "edge2 = \"bottom\"\nmu = -1.0"), "interface[0].mu"),
        (format!("{RIGID_IFACE}\n[contact]\nsolver = \"simplex\"\n"), "contact.solver"),
        (format!("{RIGID_IFACE}\n[contact]\nalpha_sd = 0.0\n"), "contact.alpha_sd"),
        (
            format!("{RIGID_IFACE}\n[[step]]\nfactor = 1.0\n[[step.move]]\nbody = \"block\"\ndisplacement = [0.0, 1.0]\n"),
            "step[0].move[0].body",
        ),
        ("[[rigid]]\nname = \"block\"\norigin = [0.0, 0.0]\nwidth = 1.0\nheight = 1.0\n".to_string(), "rigid[1].name"),
        (format!("{RIGID_IFACE}{RIGID_IFACE}"), "interface[1].name"),
        // Caught up front, not after the bodies are built:
        // a misspelt edge (used to be "interface 'base'"),
        (RIGID_IFACE.replace("edge2 = \"bottom\"", "edge2 = \"botom\""), "interface[0].edge2"),
        (RIGID_IFACE.replace("edge1 = \"top\"", "edge1 = \"hole\""), "interface[0].edge1"),
        // a clockwise rigid polygon (used to be "geometry: loop 0: orientation
        // must be CCW ..." without the field),
        (
            format!("{R2}outer = [[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]]\nouter_edges = [\"a\", \"b\", \"c\", \"d\"]\n"),
            "rigid[1].outer",
        ),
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
        (RIGID_IFACE.replace("edge2 = \"bottom\"", "edge2 = \"bottom\"\ngap = nan"), "interface[0].gap"),
        // a negative search radius (used to blame the body's supports),
        (RIGID_IFACE.replace("edge2 = \"bottom\"", "edge2 = \"bottom\"\nmax_gap = -1.0"), "interface[0].max_gap"),
        // the plots' Hertz table: a radius, a load and a centre
        (
            RIGID_IFACE.replace("edge2 = \"bottom\"", "edge2 = \"bottom\"\nhertz = { radius = 0.0, load = 1.0, centre = [0.0, 0.0] }"),
            "interface[0].hertz.radius",
        ),
        (
            RIGID_IFACE.replace("edge2 = \"bottom\"", "edge2 = \"bottom\"\nhertz = { radius = 1.0, load = -1.0, centre = [0.0, 0.0] }"),
            "interface[0].hertz.load",
        ),
        (
            RIGID_IFACE.replace("edge2 = \"bottom\"", "edge2 = \"bottom\"\nhertz = { radius = 1.0, load = 1.0, centre = [nan, 0.0] }"),
            "interface[0].hertz.centre",
        ),
        (
            RIGID_IFACE.replace("edge2 = \"bottom\"", "edge2 = \"bottom\"\nhertz = { radius = 1.0, load = 1.0 }"),
            "centre",
        ),
    ];
    for (extra, field) in cases {
        let e = contact_err(&extra);
        assert!(e.contains(field), "{e} should name {field}");
    }
}

#[test]
fn absurd_but_finite_numbers_are_refused_naming_the_field() {
    // Issue 20 item 7: these ran into NaN or "bonded pair without
    // adhesion" (exit 1). Every scene number is at most 1e100 in size.
    let punch = std::fs::read_to_string(crate_path("scenes/paper/punch.toml")).unwrap();
    let cases = [
        ("E = 100.0", "E = 1e200", "body[0].material.E"),
        ("E = 100.0", "E = 1e-200", "body[0].material.E"),
        ("mu = 0.0", "mu = 1e308", "interface[0].mu"),
        ("mu = 0.0", "mu = 0.0\ngap = 1e308", "interface[0].gap"),
        ("[0.0, -0.01]", "[0.0, inf]", "step[0].move[0].displacement"),
        (
            "[0.0, -0.01]",
            "[1e300, -0.01]",
            "step[0].move[0].displacement",
        ),
        ("factor = 1.0", "factor = 1e150", "step[0].factor"),
    ];
    for (from, to, field) in cases {
        let text = punch.replacen(from, to, 1);
        assert_ne!(text, punch, "{from}");
        let e = match parse_scene(&text, Path::new("punch.toml")) {
            Ok(_) => panic!("accepted: {to}"),
            Err(e) => e.to_string(),
        };
        assert!(e.contains(field) && e.contains("1e100"), "{to}: {e}");
    }
}

#[test]
fn points_far_from_the_body_are_refused_naming_the_field() {
    // Issue 20 item 9: a point support snapped to the nearest node from
    // [100, -50] on a 2 x 1 body, and a refine focus far outside was
    // accepted.
    let point = GOOD.replace(
        "[[body.bc]]\nedge = \"left\"\nux = 0.0\nuy = 0.0",
        "[[body.bc]]\nedge = \"left\"\nux = 0.0\n[[body.bc]]\npoint = [100.0, -50.0]\nuy = 0.0",
    );
    assert_ne!(point, GOOD);
    let e = err(&point);
    assert!(
        e.contains("body[0].bc[1].point") && e.contains("from the nearest node"),
        "{e}"
    );
    // On the body it is fine.
    let on = point.replace("[100.0, -50.0]", "[0.0, 0.0]");
    let scene = parse_scene(&on, Path::new("test.toml")).unwrap();
    build_body(&scene, 0, Path::new(".")).unwrap();
    let far = GOOD.replace(
        "ny = 3",
        "ny = 3\nrefine = { point = [50.0, 0.5], spacing = 0.1 }",
    );
    let e = err(&far);
    assert!(
        e.contains("body[0].geometry.refine.point") && e.contains("outside the body"),
        "{e}"
    );
}

#[test]
fn nodes_given_twice_are_refused_naming_both() {
    // Issue 20 item 6: nodes 1e-10 .. 1e-6 apart ended in "Cholesky
    // failed" or an equilibrium residual (exit 1).
    let dir = fresh_dir("coincident-nodes");
    for gap in [1e-10, 1e-8, 1e-6] {
        let mut nodes = String::new();
        for j in 0..5 {
            for i in 0..5 {
                nodes.push_str(&format!("{} {}\n", i as f64 * 0.25, j as f64 * 0.25));
            }
        }
        nodes.push_str(&format!("{} 0.5\n", 0.5 + gap));
        std::fs::write(dir.join("nodes.txt"), &nodes).unwrap();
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
nodes_file = "nodes.txt"
"#;
        let s = parse_scene(text, &dir.join("p.toml")).unwrap();
        let e = build_body(&s, 0, &dir).unwrap_err().to_string();
        assert!(
            e.contains("body[0].geometry")
                && e.contains("nodes 12 at (0.5, 0.5) and 25")
                && e.contains("given twice"),
            "{gap}: {e}"
        );
    }
    // A quarter of the spacing apart is a node of its own.
    let mut nodes = String::new();
    for j in 0..5 {
        for i in 0..5 {
            nodes.push_str(&format!("{} {}\n", i as f64 * 0.25, j as f64 * 0.25));
        }
    }
    assert!(lcrpim::geometry::nodes::coincident_nodes(
        &nodes
            .lines()
            .map(|l| {
                let v: Vec<f64> = l.split(' ').map(|x| x.parse().unwrap()).collect();
                [v[0], v[1]]
            })
            .chain([[0.5625, 0.5]])
            .collect::<Vec<_>>()
    )
    .is_none());
}

#[test]
fn a_graded_disk_keeps_its_nodes_inside_its_own_domain() {
    // Issue 20 item 9: graded towards its rim at spacing 3e-4 (growth 0.25)
    // the full disk put ring nodes outside the polygon through its rim
    // nodes, then refused them ("node 1457 ... lies outside the domain").
    for (spacing, growth) in [(3e-4, 0.25), (3e-4, 0.5), (1e-3, 0.25)] {
        let text = format!(
            r#"
[analysis]
plane = "plane_strain"
[[body]]
name = "disk"
material = {{ E = 200.0, nu = 0.3 }}
geometry = {{ shape = "sector", centre = [0.0, 1.0], radius = 1.0, rings = 8, arc_nodes = 48, refine = {{ point = [0.0, 0.0], spacing = {spacing}, growth = {growth} }} }}
"#
        );
        let s = parse_scene(&text, Path::new("disk.toml")).unwrap();
        let b = build_body(&s, 0, Path::new("."))
            .unwrap_or_else(|e| panic!("spacing {spacing}, growth {growth}: {e}"));
        assert!(b.model.nodes.len() > 400);
    }
}

#[test]
fn two_conditions_on_one_unknown_must_agree() {
    // A review (2026-12-25): conflicting values on a shared node were
    // accepted, the later condition winning without a word.
    let with = |extra: &str| GOOD.replacen("[[body.load]]", &format!("{extra}\n[[body.load]]"), 1);
    // The left edge's corner (0, 1) held at ux = 0 and moved by the top edge.
    let e = err(&with("[[body.bc]]\nedge = \"top\"\nux = 0.1"));
    assert!(
        e.contains("body[0].bc[1].ux")
            && e.contains("(0, 1)")
            && e.contains("body[0].bc[0] holds at 0e0"),
        "{e}"
    );
    // The same value twice, or another component, is no conflict.
    for extra in [
        "[[body.bc]]\nedge = \"bottom\"\nuy = 0.0",
        "[[body.bc]]\npoint = [0.0, 0.0]\nux = 0.0",
        "[[body.bc]]\nedge = \"top\"\nuy = 0.0",
    ] {
        let s = parse_scene(&with(extra), Path::new("t.toml")).unwrap();
        build_body(&s, 0, Path::new(".")).unwrap_or_else(|e| panic!("{extra}: {e}"));
    }
    // A zero on its own amplitude is still zero; a non-zero value is not.
    let s = parse_scene(
        &with("[[body.bc]]\nedge = \"left\"\nux = 0.0\namplitude = [1.0]"),
        Path::new("t.toml"),
    )
    .unwrap();
    build_body(&s, 0, Path::new(".")).unwrap();
    let e = err(&with(
        "[[body.bc]]\nedge = \"right\"\nux = 0.1\n[[body.bc]]\npoint = [2.0, 0.0]\nux = 0.1\namplitude = [0.5]",
    ));
    assert!(
        e.contains("body[0].bc[2].ux") && e.contains("on its own amplitude"),
        "{e}"
    );
}

#[test]
fn holes_whose_nodes_are_far_finer_than_the_grid_are_refused_naming_the_field() {
    // A review (2026-12-25): 5000 nodes on a hole in a 41 x 41 grid ran
    // 51 s to a failed Cholesky; a hole of radius 0.01 with 48 nodes ended
    // in "is a rigid mode free?" although the supports hold every mode.
    let plate = |radius: f64, nodes: usize| {
        format!(
            r#"
[analysis]
plane = "plane_stress"
[[body]]
name = "plate"
material = {{ E = 1000.0, nu = 0.25 }}
[body.geometry]
shape = "plate_with_hole"
origin = [0.0, 0.0]
width = 10.0
height = 10.0
nx = 41
ny = 41
hole_centre = [5.0, 5.0]
hole_radius = {radius}
hole_nodes = {nodes}
[[body.bc]]
edge = "left"
ux = 0.0
uy = 0.0
"#
        )
    };
    for (radius, nodes) in [(1.0, 5000), (0.01, 48)] {
        let e = err(&plate(radius, nodes));
        assert!(
            e.contains("body[0].geometry.hole_nodes") && e.contains("times finer than the grid"),
            "{radius} {nodes}: {e}"
        );
    }
    for (radius, nodes) in [(1.0, 48), (1.0, 500), (0.02, 48)] {
        let s = parse_scene(&plate(radius, nodes), Path::new("t.toml")).unwrap();
        build_body(&s, 0, Path::new(".")).unwrap_or_else(|e| panic!("{radius} {nodes}: {e}"));
    }
    // The quarter plate's mapped grid: 100001 arc nodes (minutes before),
    // or a grading that crushes the first ring.
    let quarter = |arc: usize, grading: f64| {
        format!(
            r#"
[analysis]
plane = "plane_stress"
[[body]]
name = "kirsch"
material = {{ E = 1000.0, nu = 0.3 }}
[body.geometry]
shape = "quarter_plate_with_hole"
side = 5.0
hole_radius = 1.0
arc_nodes = {arc}
radial_nodes = 25
grading = {grading}
[[body.bc]]
edge = "bottom"
uy = 0.0
[[body.bc]]
edge = "left"
ux = 0.0
"#
        )
    };
    let e = err(&quarter(100001, 1.4));
    assert!(
        e.contains("body[0].geometry.arc_nodes") && e.contains("longer than wide"),
        "{e}"
    );
    let e = err(&quarter(25, 4.0));
    assert!(
        e.contains("body[0].geometry.radial_nodes") && e.contains("longer than wide"),
        "{e}"
    );
    for (arc, grading) in [(25, 1.4), (301, 1.4), (3, 1.0)] {
        let s = parse_scene(&quarter(arc, grading), Path::new("t.toml")).unwrap();
        build_body(&s, 0, Path::new(".")).unwrap_or_else(|e| panic!("{arc} {grading}: {e}"));
    }
}

#[test]
fn enumeration_on_more_rows_than_it_takes_names_the_setting() {
    // A review (2026-12-25): `solver = "enumerate"` on a 21-row contact
    // LCP ended "invalid setting `n`" with exit 1, naming no scene field.
    let text = block_scene(21, 0.0, "", "solver = \"enumerate\"");
    let e = try_simulate(&text, None, lcrpim::simulation::MAX_SD_PASSES).unwrap_err();
    assert!(matches!(e, Error::Scene { .. }), "{e:?}");
    let e = e.to_string();
    assert!(
        e.contains("contact.solver") && e.contains("step 1") && e.contains("n <= 16, got 21"),
        "{e}"
    );
    // Within the limit it solves.
    try_simulate(
        &block_scene(9, 0.0, "", "solver = \"enumerate\""),
        None,
        lcrpim::simulation::MAX_SD_PASSES,
    )
    .unwrap();
}

#[test]
fn a_singular_moment_matrix_names_the_rpim_settings() {
    // A review (2026-12-25): rpim.q = 100.5 ended "singular RPIM moment
    // matrix" without naming the settings that made it so.
    let text = format!("[rpim]\nq = 100.5\n{GOOD}");
    let s = parse_scene(&text, Path::new("t.toml")).unwrap();
    let e = build_body(&s, 0, Path::new(".")).unwrap_err().to_string();
    assert!(e.contains("q = 100.5") && e.contains("`rpim.q`"), "{e}");
}
