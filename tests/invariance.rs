//! Invariance of the discretisation on regular grids (issue 8, item 6).
//!
//! On a regular grid many choices tie exactly: nodes equidistant from a
//! point (`d_c`), support members at the support radius, four co-circular
//! nodes per Delaunay square (degenerate Voronoi vertices). Round-off then
//! decides them, so translating a scene, scaling its lengths or perturbing
//! its width by 1e-13 used to change the answer by up to 5.6e-4 (displacement)
//! and 8e-3 (stress), and a mirror-symmetric scene gave an asymmetric answer
//! (6e-4). Every tie-dependent choice is now made with a relative tolerance,
//! so these differences are round-off.
use std::path::Path;

mod common;

use lcrpim::scene::parse_scene;
use lcrpim::simulation::simulate;

/// Largest relative change allowed by the issue.
const INVARIANCE_RTOL: f64 = 1e-10;

/// A block `width x height` at `origin` with `nx x ny` nodes, clamped
/// bottom, pressure on top and (if `right`) a uniform traction on the
/// right edge.
fn block(origin: [f64; 2], width: f64, height: f64, nx: usize, ny: usize, right: bool) -> String {
    let right = if right {
        "[[body.load]]\nedge = \"right\"\ntraction = [0.3, 0.5]\n"
    } else {
        ""
    };
    format!(
        r#"
[analysis]
plane = "plane_stress"

[[body]]
name = "block"
material = {{ E = 100.0, nu = 0.3 }}
geometry = {{ shape = "rectangle", origin = [{ox:?}, {oy:?}], width = {width:?}, height = {height:?}, nx = {nx}, ny = {ny} }}

[[body.bc]]
edge = "bottom"
ux = 0.0
uy = 0.0

[[body.load]]
edge = "top"
pressure = 1.0

{right}
"#,
        ox = origin[0],
        oy = origin[1],
    )
}

/// Nodes, displacement (interleaved) and cell stresses of a scene.
struct Solved {
    nodes: Vec<[f64; 2]>,
    u: Vec<f64>,
    stress: Vec<[f64; 3]>,
}

fn solve(text: &str) -> Solved {
    let scene = parse_scene(text, Path::new("invariance.toml")).expect("scene parses");
    let r = simulate(&scene, Path::new(".")).expect("scene solves");
    let b = &r.bodies[0];
    Solved {
        nodes: b.model.nodes.clone(),
        u: r.u[0].clone(),
        stress: b.model.stresses_of(&r.u[0]),
    }
}

fn max_abs(v: impl Iterator<Item = f64>) -> f64 {
    v.map(f64::abs).fold(0.0, f64::max)
}

/// Relative differences (displacement, stress) of `b` against `a`, with `b`'s
/// displacement divided by `u_scale` and its nodes mapped by `map`, the
/// components' signs by `sign_u` and `sign_s` (for mirror images).
fn differences(
    a: &Solved,
    b: &Solved,
    u_scale: f64,
    map: impl Fn(usize) -> usize,
    sign_u: [f64; 2],
    sign_s: [f64; 3],
) -> (f64, f64) {
    let n = a.nodes.len();
    assert_eq!(n, b.nodes.len());
    let du = max_abs((0..n).flat_map(|i| {
        let j = map(i);
        (0..2).map(move |k| a.u[2 * i + k] - sign_u[k] * b.u[2 * j + k] / u_scale)
    }));
    let ds = max_abs((0..n).flat_map(|i| {
        let j = map(i);
        (0..3).map(move |k| a.stress[i][k] - sign_s[k] * b.stress[j][k])
    }));
    let su = max_abs(a.u.iter().copied());
    let ss = max_abs(a.stress.iter().flat_map(|s| s.iter().copied()));
    (du / su, ds / ss)
}

fn same(a: &Solved, b: &Solved, u_scale: f64) -> (f64, f64) {
    differences(a, b, u_scale, |i| i, [1.0; 2], [1.0; 3])
}

fn check(what: &str, (du, ds): (f64, f64)) {
    println!("{what}: displacement {du:e}, stress {ds:e}");
    assert!(
        du <= INVARIANCE_RTOL && ds <= INVARIANCE_RTOL,
        "{what}: displacement {du:e}, stress {ds:e} (relative)"
    );
}

fn reference() -> Solved {
    solve(&block([0.0, 0.0], 4.0, 4.0, 21, 21, true))
}

#[test]
fn translation_leaves_a_regular_grid_result_unchanged() {
    let a = reference();
    let b = solve(&block([0.1234, -0.567], 4.0, 4.0, 21, 21, true));
    check("translation by (0.1234, -0.567)", same(&a, &b, 1.0));
}

#[test]
fn scaling_lengths_scales_the_displacement_only() {
    let a = reference();
    // Same stresses (the pressures stay), displacements 1000 times larger.
    let b = solve(&block([0.0, 0.0], 4000.0, 4000.0, 21, 21, true));
    check("lengths scaled by 1000", same(&a, &b, 1000.0));
}

#[test]
fn a_width_perturbation_of_1e_13_changes_nothing() {
    let a = reference();
    let b = solve(&block([0.0, 0.0], 4.0000000000004, 4.0, 21, 21, true));
    check("width 4 -> 4.0000000000004", same(&a, &b, 1.0));
}

#[test]
fn a_mirror_symmetric_scene_gives_a_mirror_symmetric_result() {
    let (nx, ny) = (41, 21);
    let a = solve(&block([0.0, 0.0], 8.0, 4.0, nx, ny, false));
    // Node (i, j) at index j nx + i mirrors to (nx - 1 - i, j) about x = 4.
    let mirror = |k: usize| (k / nx) * nx + (nx - 1 - k % nx);
    for k in 0..a.nodes.len() {
        let (p, q) = (a.nodes[k], a.nodes[mirror(k)]);
        assert!((p[0] + q[0] - 8.0).abs() < 1e-12 && p[1] == q[1]);
    }
    // u_x and s_xy antisymmetric, u_y, s_xx and s_yy symmetric.
    let d = differences(&a, &a, 1.0, mirror, [-1.0, 1.0], [1.0, 1.0, -1.0]);
    check("mirror symmetry of the 8 x 4 block", d);
}

/// The bar at 1e6 from the origin (ten times it at 1e7): the node
/// coordinates themselves carry their rounding, `eps 1e6 = 2e-10` absolute
/// at 1e6, about 1e-9 of the spacing here.
const FAR_RTOL: f64 = 1e-8;

#[test]
fn a_body_far_from_the_origin_is_built_about_its_centre() {
    // At (1e6, 1e6) the circumcentres of the Voronoi cells lost the digits
    // spent on the offset: a uniform pressure on the block on its floor
    // read 0.99895 to 1.00102, and at 1e7 the cells did not close (exit
    // 2, "interior edge ... must be shared"); and the supports' ties,
    // decided by the coordinates' rounding, moved the elastic block's
    // stresses by 7e-6 at 1e6 and 1.6e-3 at 1e7.
    let a = reference();
    for offset in [1e6, 1e7] {
        let b = solve(&block([offset, offset], 4.0, 4.0, 21, 21, true));
        let (du, ds) = same(&a, &b, 1.0);
        println!("translation by {offset:e}: displacement {du:e}, stress {ds:e}");
        let bar = FAR_RTOL * offset / 1e6;
        assert!(du <= bar && ds <= bar, "offset {offset:e}: {du:e}, {ds:e}");
    }
    // The frictionless block on its floor, both moved by `o`.
    let floor = |o: f64| {
        common::block_scene(21, 0.0, "mu = 0.0", "")
            .replace(
                "origin = [0.0, 1.0]",
                &format!("origin = [{o}, {}]", o + 1.0),
            )
            .replace("origin = [0.0, 0.0]", &format!("origin = [{o}, {o}]"))
    };
    for offset in [0.0, 1e6] {
        let r = common::simulate_text(&floor(offset), None);
        let worst = max_abs(r.pairs[0][0].iter().map(|p| p.pressure - 1.0));
        println!("the block on its floor at {offset:e}: pressure 1 to {worst:e}");
        assert!(worst <= FAR_RTOL.max(1e-12), "offset {offset:e}: {worst:e}");
    }
}

#[test]
fn pairs_keep_their_order_when_the_lengths_are_scaled() {
    // A review (2026-12-25): in the pin-in-hole scene with its lengths
    // x1000, 12 to 24 pairs took other indices (their key `x x n` ties on
    // mirror points of a circle); the values agreed once matched by place.
    let text =
        std::fs::read_to_string(common::crate_path("tests/data/curved/pin-in-hole.toml")).unwrap();
    let scaled = text
        .replace(
            "width = 6.0, height = 6.0",
            "width = 6000.0, height = 6000.0",
        )
        .replace("[3.0, 3.0]", "[3000.0, 3000.0]")
        .replace("hole_radius = 1.5", "hole_radius = 1500.0")
        .replace("radius = 1.5", "radius = 1500.0")
        .replace("[3.0, 4.5]", "[3000.0, 4500.0]")
        .replace("uy = 0.01", "uy = 10.0");
    let (a, b) = (
        common::simulate_text(&text, None),
        common::simulate_text(&scaled, None),
    );
    let (pa, pb) = (&a.pairs[0][0], &b.pairs[0][0]);
    assert_eq!(pa.len(), pb.len());
    let peak = pa.iter().map(|p| p.pressure.abs()).fold(0.0, f64::max);
    for (i, (p, q)) in pa.iter().zip(pb).enumerate() {
        assert!(
            (p.x[0] * 1000.0 - q.x[0]).abs() < 1e-9 && (p.x[1] * 1000.0 - q.x[1]).abs() < 1e-9,
            "pair {i}: at {:?} and {:?}",
            p.x,
            q.x
        );
        assert!((p.pressure - q.pressure).abs() < 1e-8 * peak, "pair {i}");
    }
    // In order along the slave edge: neighbours are a spacing apart.
    let spacing = 2.0 * std::f64::consts::PI * 1.5 / 48.0;
    for w in pa.windows(2) {
        let d = (w[0].x[0] - w[1].x[0]).hypot(w[0].x[1] - w[1].x[1]);
        assert!(d < 1.5 * spacing, "{:?} then {:?}", w[0].x, w[1].x);
    }
}
