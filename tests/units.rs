//! The same scene in m/MPa, mm/MPa and m/Pa gives the same answer after
//! conversion (issue 8 item 5): nothing in the formulation may carry a unit,
//! in particular not the suspended-body regularisation of Eq. 4.20.

use std::path::Path;

use lcrpim::scene::parse_scene;
use lcrpim::simulation::{simulate, Results};

/// A block resting on a rigid foundation with no supports (suspended: held
/// by the contact, friction holds it sideways), in lengths `l` and stresses
/// `s` per unit of the reference scene.
fn suspended_block(l: f64, s: f64) -> String {
    format!(
        r#"
[analysis]
plane = "plane_stress"
[[body]]
name = "block"
material = {{ E = {e}, nu = 0.3 }}
geometry = {{ shape = "rectangle", origin = [0.0, {o}], width = {w}, height = {w}, nx = 11, ny = 11 }}
irregularity = {{ alpha_ir = 0.2, seed = 3 }}
[[body.load]]
edge = "top"
pressure = {p}
[[body.load]]
edge = "right"
traction = [{t}, 0.0]
[[rigid]]
name = "foundation"
origin = [0.0, 0.0]
width = {fw}
height = {o}
[[interface]]
name = "base"
body1 = "foundation"
edge1 = "top"
body2 = "block"
edge2 = "bottom"
mu = 0.3
"#,
        e = 100.0 * s,
        o = l,
        w = 4.0 * l,
        fw = 5.0 * l,
        p = s,
        t = -0.1 * s,
    )
}

/// The quarter Hertz cylinder of `scenes/hertz.toml`, coarser, in lengths
/// `l` and stresses `s`.
fn hertz(l: f64, s: f64) -> String {
    format!(
        r#"
[analysis]
plane = "plane_strain"
[[body]]
name = "cylinder"
material = {{ E = {e}, nu = 0.3 }}
geometry = {{ shape = "sector", centre = [0.0, {l}], radius = {l}, theta0 = -90.0, theta1 = 0.0, rings = 16, arc_nodes = 33 }}
[[body.bc]]
edge = "start"
ux = 0.0
[[body.load]]
edge = "end"
pressure = {p}
[[rigid]]
name = "plane"
origin = [{m}, {m}]
width = {w}
height = {h}
[[interface]]
name = "contact"
body1 = "plane"
edge1 = "top"
body2 = "cylinder"
edge2 = "arc"
max_gap = {g}
"#,
        e = 20.0 * s,
        p = 0.5 * s,
        m = -0.5 * l,
        w = 2.0 * l,
        h = 0.5 * l,
        g = 0.1 * l,
    )
}

fn solve(text: &str) -> Results {
    let scene = parse_scene(text, Path::new("<units>")).unwrap();
    simulate(&scene, Path::new(".")).unwrap()
}

/// Largest differences, relative to the reference's largest value, of the
/// displacements (divided by `l`) and the pair pressures and shears
/// (divided by `s`).
fn differences(reference: &Results, other: &Results, l: f64, s: f64) -> (f64, f64) {
    let (mut du, mut umax) = (0.0f64, 0.0f64);
    for (a, b) in reference.u.iter().zip(&other.u) {
        for (x, y) in a.iter().zip(b) {
            du = du.max((x - y / l).abs());
            umax = umax.max(x.abs());
        }
    }
    let (mut dt, mut tmax) = (0.0f64, 0.0f64);
    let last = |r: &Results| r.pairs.last().unwrap().concat();
    for (a, b) in last(reference).iter().zip(&last(other)) {
        dt = dt
            .max((a.pressure - b.pressure / s).abs())
            .max((a.shear - b.shear / s).abs());
        tmax = tmax.max(a.pressure.abs()).max(a.shear.abs());
    }
    (du / umax, dt / tmax)
}

fn check(scene: fn(f64, f64) -> String, name: &str) {
    let reference = solve(&scene(1.0, 1.0));
    for (units, l, s) in [("mm/MPa", 1000.0, 1.0), ("m/Pa", 1.0, 1e6)] {
        let other = solve(&scene(l, s));
        let (du, dt) = differences(&reference, &other, l, s);
        println!("{name} in {units}: displacement {du:.2e}, traction {dt:.2e}");
        assert!(
            du <= 1e-9 && dt <= 1e-9,
            "{name} in {units}: {du:e}, {dt:e}"
        );
    }
}

#[test]
fn a_suspended_block_is_the_same_in_every_unit_system() {
    check(suspended_block, "suspended block");
}

#[test]
fn the_hertz_cylinder_is_the_same_in_every_unit_system() {
    check(hertz, "Hertz cylinder");
}

/// `text` with its interface on the dual-mortar pairs.
fn dual(text: String) -> String {
    assert_eq!(text.matches("edge2 = ").count(), 1);
    text.replace("edge2 = ", "pairs = \"dual\"\nedge2 = ")
}

#[test]
fn with_dual_pairs_too() {
    check(|l, s| dual(suspended_block(l, s)), "suspended block, dual");
    check(|l, s| dual(hertz(l, s)), "Hertz cylinder, dual");
}
