//! End to end: scene file -> run_scene -> CSV and VTK, for the shipped
//! example scenes and an L-shaped body read from a node file.
#![allow(clippy::needless_range_loop)]
use lcrpim::simulation::run_scene;
use std::path::{Path, PathBuf};

fn out_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("lcrpim-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn l_shape_from_node_file_reproduces_linear_field() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = out_dir("ell");
    let s = run_scene(&root.join("tests/data/l-shape.toml"), &out).unwrap();
    assert_eq!(s.bodies.len(), 1);
    let csv = std::fs::read_to_string(out.join("nodes.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("body,node,x,y,ux,uy,sxx,syy,sxy"));
    let mut worst: f64 = 0.0;
    let mut rows = 0;
    for l in lines {
        let v: Vec<f64> = l.split(',').skip(2).map(|x| x.parse().unwrap()).collect();
        let (x, y) = (v[0], v[1]);
        let ux = 0.01 + 0.02 * x - 0.01 * y;
        let uy = 0.005 * x + 0.03 * y;
        worst = worst.max((v[2] - ux).abs()).max((v[3] - uy).abs());
        rows += 1;
    }
    assert_eq!(rows, s.bodies[0].nodes);
    assert!(worst < 1e-10 * 0.07, "patch error {worst:e}");
    let vtk = std::fs::read_to_string(out.join("ell.vtk")).unwrap();
    assert!(vtk.starts_with("# vtk DataFile Version 3.0"));
    assert!(
        vtk.contains("CELL_TYPES")
            && vtk.contains("VECTORS displacement double")
            && vtk.contains("UNSTRUCTURED_GRID")
    );
    // Point data on every point (cell points and nodes): the displacement
    // for Warp By Vector, the RPIM interpolation of the linear field, so exact.
    let lines: Vec<&str> = vtk.lines().collect();
    let at = |head: &str| lines.iter().position(|l| l.starts_with(head)).unwrap();
    let np: usize = lines[at("POINTS ")]
        .split(' ')
        .nth(1)
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(lines[at("POINT_DATA ")], format!("POINT_DATA {np}"));
    let pd = at("POINT_DATA ");
    assert_eq!(lines[pd + 1], "VECTORS displacement double");
    let nums = |l: &str| -> Vec<f64> { l.split(' ').map(|x| x.parse().unwrap()).collect() };
    let mut worst: f64 = 0.0;
    for i in 0..np {
        let (x, d) = (nums(lines[at("POINTS ") + 1 + i]), nums(lines[pd + 2 + i]));
        let ux = 0.01 + 0.02 * x[0] - 0.01 * x[1];
        let uy = 0.005 * x[0] + 0.03 * x[1];
        worst = worst.max((d[0] - ux).abs()).max((d[1] - uy).abs());
    }
    assert!(worst < 1e-10 * 0.07, "point displacement error {worst:e}");
    assert!(lines[pd + 2 + np].starts_with("SCALARS sxx double 1"));
    // No temporary files left behind.
    assert!(std::fs::read_dir(&out).unwrap().all(|e| !e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .ends_with(".tmp")));
}

#[test]
fn example_scenes_run() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for name in [
        "patch-rectangle",
        "cantilever",
        "plate-hole",
        "cylinder",
        "kirsch",
    ] {
        let out = out_dir(name);
        let s = run_scene(&root.join(format!("scenes/{name}.toml")), &out)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        for b in &s.bodies {
            assert!(b.residual < 1e-9, "{name}: residual {}", b.residual);
            assert!(b.max_displacement.is_finite() && b.max_displacement > 0.0);
        }
        assert!(out.join("nodes.csv").exists());
    }
}

#[test]
fn failing_scene_writes_nothing() {
    let out = out_dir("bad");
    let dir = std::env::temp_dir().join(format!("lcrpim-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("bad.toml");
    std::fs::write(&p, "[analysis]\nplane = \"plane_stress\"\n").unwrap();
    assert!(run_scene(&p, &out).is_err());
    assert!(!out.join("nodes.csv").exists());
}

#[test]
fn two_bodies_in_one_scene() {
    let dir = std::env::temp_dir().join(format!("lcrpim-two-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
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
    let out = out_dir("two");
    let s = run_scene(&p, &out).unwrap();
    assert_eq!(s.bodies.len(), 2);
    let csv = std::fs::read_to_string(out.join("nodes.csv")).unwrap();
    let blocks = csv.lines().filter(|l| l.starts_with("block,")).count();
    let disks = csv.lines().filter(|l| l.starts_with("disk,")).count();
    assert_eq!((blocks, disks), (s.bodies[0].nodes, s.bodies[1].nodes));
    assert!(out.join("block.vtk").exists() && out.join("disk.vtk").exists());
    // Uniform pressure on a block clamped at the bottom: syy = -1 away from
    // the clamped edge (plane strain, lateral edges free).
    let syy_top: Vec<f64> = csv
        .lines()
        .filter(|l| l.starts_with("block,"))
        .map(|l| l.split(',').map(String::from).collect::<Vec<_>>())
        .filter(|v| v[3].parse::<f64>().unwrap() > 2.9)
        .map(|v| v[7].parse::<f64>().unwrap())
        .collect();
    assert!(syy_top.iter().all(|s| (s + 1.0).abs() < 0.1), "{syy_top:?}");
}

#[test]
fn pinned_plate_under_shear_is_an_error() {
    // The review's case: one node pinned, shear on the right edge; it used
    // to run with max |u| = 7.5e12 and residual 0.85 and write the results.
    let dir = std::env::temp_dir().join(format!("lcrpim-pin-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("pin.toml");
    std::fs::write(
        &p,
        r#"
[analysis]
plane = "plane_stress"
[[body]]
name = "plate"
material = { E = 100.0, nu = 0.3 }
[body.geometry]
shape = "rectangle"
origin = [0.0, 0.0]
width = 2.0
height = 1.0
nx = 9
ny = 5
[[body.bc]]
point = [0.0, 0.0]
ux = 0.0
uy = 0.0
[[body.load]]
edge = "right"
traction = [0.0, 1.0]
"#,
    )
    .unwrap();
    let out = out_dir("pin");
    let e = run_scene(&p, &out).unwrap_err().to_string();
    assert!(
        e.contains("body 'plate'") && e.contains("free to rotate"),
        "{e}"
    );
    assert!(!out.join("nodes.csv").exists());
}
