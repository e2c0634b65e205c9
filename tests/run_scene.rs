//! End to end: scene file -> run_scene -> CSV and ParaView files, for the shipped
//! example scenes, an L-shaped body read from a node file and two bodies
//! in one scene.
#![allow(clippy::needless_range_loop)]
mod common;
use common::*;

use lcrpim::simulation::run_scene;

#[test]
fn l_shape_from_node_file_reproduces_linear_field() {
    let out = fresh_path("ell");
    let s = run_scene(&crate_path("tests/data/l-shape.toml"), &out).unwrap();
    assert_eq!(s.bodies.len(), 1);
    let (header, rows) = read_csv(&out.join("nodes.csv"));
    assert_eq!(header, "body,node,x,y,ux,uy,sxx,syy,sxy");
    let err = worst(rows.iter().map(|v| {
        let (x, y) = (num(v, 2), num(v, 3));
        let ux = 0.01 + 0.02 * x - 0.01 * y;
        let uy = 0.005 * x + 0.03 * y;
        (num(v, 4) - ux).abs().max((num(v, 5) - uy).abs())
    }));
    assert_eq!(rows.len(), s.bodies[0].nodes);
    println!("l-shape nodes.csv: max displacement error {err:.2e} (field ~0.07)");
    // Reaches 1.4e-16.
    assert!(err < 1e-14, "patch error {err:e}");
    // The ParaView piece: point data on every point (cell points and
    // nodes), the displacement for Warp By Vector the RPIM interpolation of
    // the linear field, so exact; the stress of the linear field uniform.
    let v = read_vtu(&out.join("ell_step1.vtu"));
    let d = &v.point_data["displacement"].values;
    let mut ep: f64 = 0.0;
    for (i, x) in v.points.iter().enumerate() {
        let ux = 0.01 + 0.02 * x[0] - 0.01 * x[1];
        let uy = 0.005 * x[0] + 0.03 * x[1];
        ep = ep.max((d[3 * i] - ux).abs()).max((d[3 * i + 1] - uy).abs());
        assert_eq!(d[3 * i + 2], 0.0);
    }
    println!("l-shape .vtu: max point displacement error {ep:.2e}");
    // Reaches 1.4e-16.
    assert!(ep < 1e-14, "point displacement error {ep:e}");
    let sxx = &v.point_data["sxx"].values;
    let spread = worst(sxx.iter().map(|s| (s - sxx[0]).abs()));
    assert!(
        spread < 1e-12 * sxx[0].abs().max(1.0),
        "sxx spread {spread:e}"
    );
    assert_eq!(
        read_pvd(&out.join("results.pvd")),
        [(1, 0, "ell".to_string(), "ell_step1.vtu".to_string())]
    );
    // No temporary files left behind.
    assert!(std::fs::read_dir(&out).unwrap().all(|e| !e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .ends_with(".tmp")));
}

#[test]
fn example_scenes_run() {
    // (scene, residual bar): reach 5.0e-15, 3.0e-13, 2.2e-14, 2.1e-14, 1.2e-14.
    for (name, bar) in [
        ("patch-rectangle", 5e-13),
        ("cantilever", 2e-11),
        ("plate-hole", 2e-12),
        ("cylinder", 2e-12),
        ("kirsch", 1e-12),
    ] {
        let out = fresh_path(name);
        let s = run_scene(&scene_path(name), &out).unwrap_or_else(|e| panic!("{name}: {e}"));
        for b in &s.bodies {
            println!("{name} {}: residual {:.2e}", b.name, b.residual);
            assert!(b.residual < bar, "{name}: residual {}", b.residual);
            assert!(b.max_displacement.is_finite() && b.max_displacement > 0.0);
        }
        assert!(out.join("nodes.csv").exists());
    }
}

#[test]
fn two_bodies_in_one_scene() {
    let dir = fresh_dir("two-scene");
    let p = dir.join("two.toml");
    std::fs::write(
        &p,
        r#"
[analysis]
plane = "plane_strain"

[[body]]
name = "block"
material = { E = 100.0, nu = 0.35 }
[body.geometry]
shape = "rectangle"
origin = [0.0, 1.0]
width = 4.0
height = 2.0
nx = 9
ny = 5
[[body.bc]]
edge = "bottom"
ux = 0.0
uy = 0.0
[[body.load]]
edge = "top"
pressure = 1.0

[[body]]
name = "disk"
material = { E = 20.0, nu = 0.3 }
body_force = [0.0, -0.5]
[body.geometry]
shape = "sector"
centre = [0.0, -2.0]
radius = 1.0
rings = 4
arc_nodes = 24
[[body.bc]]
point = [0.0, -3.0]
ux = 0.0
uy = 0.0
[[body.bc]]
point = [0.0, -1.0]
ux = 0.0
"#,
    )
    .unwrap();
    let out = fresh_path("two");
    let s = run_scene(&p, &out).unwrap();
    assert_eq!(s.bodies.len(), 2);
    let (_, rows) = read_csv(&out.join("nodes.csv"));
    let blocks = rows.iter().filter(|v| v[0] == "block").count();
    let disks = rows.iter().filter(|v| v[0] == "disk").count();
    assert_eq!((blocks, disks), (s.bodies[0].nodes, s.bodies[1].nodes));
    assert!(out.join("block_step1.vtu").exists() && out.join("disk_step1.vtu").exists());
    // Uniform pressure on a block clamped at the bottom: syy = -1 away from
    // the clamped edge (plane strain, lateral edges free).
    let syy_top: Vec<f64> = rows
        .iter()
        .filter(|v| v[0] == "block" && num(v, 3) > 2.9)
        .map(|v| num(v, 7))
        .collect();
    let e = worst(syy_top.iter().map(|s| (s + 1.0).abs()));
    println!("two bodies: max |syy + 1| near the top {e:.2e}");
    assert!(e < 0.1, "{syy_top:?}");
}
