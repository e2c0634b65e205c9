//! The factorised stiffness: many right-hand sides, reuse of the symbolic
//! factorisation, nested dissection, a body force against the exact column;
//! supports that leave a rigid-body mode free are an error, at the
//! factorisation, at the solve and from a scene.
#![allow(clippy::needless_range_loop)]
mod common;
use common::*;
use lcrpim::mechanics::ordering::nested_dissection;
use lcrpim::mechanics::{FactorizedStiffness, Material, PlaneMode, Stiffness};
use lcrpim::simulation::run_scene;

#[test]
fn multi_rhs_refactor_and_orderings_agree() {
    let (d, s) = rect(15, 8, 0.3, 4);
    let m = model("r", d, s, PlaneMode::PlaneStrain);
    let n = m.nodes.len();
    let mut fixed = vec![false; 2 * n];
    for k in m.nodes_on_edge("left").unwrap() {
        fixed[2 * k as usize] = true;
        fixed[2 * k as usize + 1] = true;
    }
    let k = m.stiffness();
    let amd = FactorizedStiffness::new(k.clone(), fixed.clone()).unwrap();
    let nd = FactorizedStiffness::with_ordering(
        k.clone(),
        fixed.clone(),
        Some(nested_dissection(&k, &m.nodes)),
    )
    .unwrap();
    // Three right-hand sides at once.
    let mut b = faer::Mat::<f64>::zeros(2 * n, 3);
    for j in 0..3 {
        for i in 0..2 * n {
            b[(i, j)] = ((i * 7 + j * 3) % 11) as f64 - 5.0;
        }
    }
    let mut x1 = b.clone();
    let mut x2 = b.clone();
    amd.solve_in_place(x1.as_mut());
    nd.solve_in_place(x2.as_mut());
    for j in 0..3 {
        let xj: Vec<f64> = (0..2 * n).map(|i| x1[(i, j)]).collect();
        let kx = k.mul_vec(&xj);
        let mut r: f64 = 0.0;
        let mut sc: f64 = 0.0;
        for i in 0..2 * n {
            if fixed[i] {
                assert_eq!(xj[i], 0.0, "homogeneous condition on fixed dofs");
            } else {
                r = r.max((kx[i] - b[(i, j)]).abs());
                sc = sc.max(b[(i, j)].abs());
            }
            // Reaches 8.5e-14.
            assert!((x1[(i, j)] - x2[(i, j)]).abs() <= 5e-12 * (1.0 + x1[(i, j)].abs()));
        }
        // Reaches 6.4e-14.
        assert!(r < 5e-12 * sc, "residual {r}");
    }
    // Refactor with a stiffer material: same pattern, solution scales by 1/2.
    let mut f = amd.clone();
    let k2 = Stiffness::assemble(
        &m.strains,
        &Material {
            E: 2.0 * MAT.E,
            nu: MAT.nu,
        },
        PlaneMode::PlaneStrain,
    );
    f.refactor(k2).unwrap();
    let mut x3 = b.clone();
    f.solve_in_place(x3.as_mut());
    for i in 0..2 * n {
        // Reaches 2.3e-14.
        assert!((2.0 * x3[(i, 0)] - x1[(i, 0)]).abs() <= 2e-12 * (1.0 + x1[(i, 0)].abs()));
    }
}

#[test]
fn body_force_column() {
    // Column [0,1]x[0,4] clamped at the bottom, own weight b = -1 per unit
    // area, nu = 0 so that the exact solution is 1D:
    // uy = b/E (H y - y^2/2), ux = 0.
    use lcrpim::geometry::nodes;
    use lcrpim::rpim::RpimParams;
    let mat = Material { E: 100.0, nu: 0.0 };
    let (d, s) = nodes::rectangle(0.0, 0.0, 1.0, 4.0, 6, 21).unwrap();
    let m = lcrpim::BodyModel::new(
        "col",
        d,
        s.points,
        mat,
        PlaneMode::PlaneStress,
        RpimParams::default(),
    )
    .unwrap();
    let mut f = m.zero_load();
    f.add_body_force(&m.cells, [0.0, -1.0]);
    let total: f64 = f.f.iter().skip(1).step_by(2).sum();
    // Reaches 8.9e-16.
    assert!((total + 4.0).abs() < 5e-14, "total load {total}");
    let n = m.nodes.len();
    let mut fixed = vec![false; 2 * n];
    for k in m.nodes_on_edge("bottom").unwrap() {
        fixed[2 * k as usize] = true;
        fixed[2 * k as usize + 1] = true;
    }
    let u = m.factorize(fixed).unwrap().solve(&f.f, &vec![0.0; 2 * n]);
    let exact = |y: f64| -1.0 / mat.E * (4.0 * y - 0.5 * y * y);
    let mut worst: f64 = 0.0;
    for k in 0..n {
        worst = worst.max((u[2 * k + 1] - exact(m.nodes[k][1])).abs());
    }
    // The clamped bottom (ux = 0) is exact for nu = 0; the error is the
    // discretisation error of a quadratic field (2.97e-3 of the tip).
    assert!(
        worst < 5e-3 * exact(4.0).abs(),
        "max error {worst:e} vs tip {:e}",
        exact(4.0)
    );
}

#[test]
fn unsupported_body_is_an_error() {
    let (d, s) = rect(5, 3, 0.0, 0);
    let m = model("free", d, s, PlaneMode::PlaneStress);
    assert!(m.factorize(vec![false; m.ndof()]).is_err());
}

/// Fixed-dof mask from `(node nearest to point, fix ux, fix uy)` and edges.
fn mask(
    m: &lcrpim::BodyModel,
    points: &[([f64; 2], bool, bool)],
    edges: &[(&str, bool, bool)],
) -> Vec<bool> {
    let mut fixed = vec![false; m.ndof()];
    for &(p, fx, fy) in points {
        let k = m.shapes.index().nearest(p).unwrap() as usize;
        fixed[2 * k] |= fx;
        fixed[2 * k + 1] |= fy;
    }
    for &(e, fx, fy) in edges {
        for k in m.nodes_on_edge(e).unwrap() {
            fixed[2 * k as usize] |= fx;
            fixed[2 * k as usize + 1] |= fy;
        }
    }
    fixed
}

#[test]
fn free_rotation_is_an_error() {
    // The review's case: a 9x5 plate pinned at one node, shear on the right
    // edge. It used to factorise and return max |u| ~ 1e12, residual 0.85.
    let (d, s) = rect(9, 5, 0.0, 0);
    let m = model("pin", d, s, PlaneMode::PlaneStress);
    let pin = mask(&m, &[([0.0, 0.0], true, true)], &[]);
    let err = m.factorize(pin.clone()).unwrap_err().to_string();
    assert!(
        err.contains("free to rotate about [0.000000e0, 0.000000e0]"),
        "{err}"
    );
    // Bypassing the rigid-mode check, the matrix is singular (one exact
    // zero mode, the rotation): round-off decides whether the Cholesky
    // meets a non-positive pivot or a tiny positive one, and then the
    // residual check catches it. Either way it is an error.
    let mut f = m.zero_load();
    m.add_traction(&mut f, "right", &|_, _| [0.0, 1.0]).unwrap();
    let err = match FactorizedStiffness::new(m.stiffness(), pin) {
        Err(e) => {
            let e = e.to_string();
            assert!(e.contains("not positive definite"), "{e}");
            e
        }
        Ok(fk) => {
            let e = fk
                .solve_checked(&f.f, &vec![0.0; m.ndof()])
                .unwrap_err()
                .to_string();
            assert!(e.contains("residual"), "{e}");
            e
        }
    };
    println!("{err}");
}

#[test]
fn rigid_mode_check_table() {
    let (d, s) = rect(9, 5, 0.2, 3);
    let m = model("t", d, s, PlaneMode::PlaneStress);
    let (o, r, tl) = ([0.0, 0.0], [2.0, 0.0], [0.0, 1.0]);
    let cases: &[(&str, Vec<bool>, Option<&str>)] = &[
        // pin + roller in y at another x: all three modes held
        (
            "pin+roller",
            mask(&m, &[(o, true, true), (r, false, true)], &[]),
            None,
        ),
        // pin + roller in x at another y: held
        (
            "pin+xroller",
            mask(&m, &[(o, true, true), (tl, true, false)], &[]),
            None,
        ),
        // roller in y at the same x as the pin's x-support (x-translation is held, rotation by the y rollers)
        (
            "two y rollers + x",
            mask(
                &m,
                &[(o, true, false), (tl, false, true), (r, false, true)],
                &[],
            ),
            None,
        ),
        // clamped edge
        ("clamped", mask(&m, &[], &[("left", true, true)]), None),
        // single pin: rotation about the pin
        ("pin", mask(&m, &[(o, true, true)], &[]), Some("rotate")),
        // pin + roller in x at the same y: rotation still free about the pin?
        // no: the x-roller at the same y holds nothing new
        (
            "pin+roller same line",
            mask(&m, &[(o, true, true), (r, true, false)], &[]),
            Some("rotate"),
        ),
        // rollers in y along the bottom: x translation free
        (
            "bottom rollers",
            mask(&m, &[], &[("bottom", false, true)]),
            Some("translate along [1.000, 0.000]"),
        ),
        // rollers in x along the left edge: y translation free
        (
            "left rollers",
            mask(&m, &[], &[("left", true, false)]),
            Some("translate along [0.000, 1.000]"),
        ),
        // nothing fixed
        ("free", vec![false; m.ndof()], Some("translate and rotate")),
    ];
    for (name, fixed, want) in cases {
        let got = lcrpim::mechanics::check_rigid_modes(&m.nodes, fixed);
        match (want, got) {
            (None, Ok(())) => {}
            (Some(w), Err(e)) => {
                let e = e.to_string().replace("-0.000", "0.000");
                assert!(e.contains(w), "{name}: {e}");
            }
            (w, g) => panic!("{name}: want {w:?}, got {g:?}"),
        }
    }
}

#[test]
fn pinned_plate_under_shear_is_an_error() {
    // The review's case: one node pinned, shear on the right edge; it used
    // to run with max |u| = 7.5e12 and residual 0.85 and write the results.
    let dir = fresh_dir("pin-scene");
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
    let out = fresh_path("pin");
    let e = run_scene(&p, &out).unwrap_err().to_string();
    assert!(
        e.contains("body 'plate'") && e.contains("free to rotate"),
        "{e}"
    );
    assert!(!out.join("nodes.csv").exists());
}

/// A body its supports move without straining it (the whole bottom edge
/// displaced by (0.1, 0.2), no load) is a rigid translation, not a near
/// singular stiffness: `f` and `K u` are round-off there, and over them
/// alone the residual read 0.71 and the run was refused. The residual's
/// scale now counts the forces the prescribed displacements put on the
/// free dofs (`FactorizedStiffness::residual`); an unsupported body and a
/// free rotation under load are still refused (the tests above).
#[test]
fn a_body_translated_by_its_supports_is_solved() {
    let (d, s) = rect(11, 6, 0.0, 0);
    let m = model("moved", d, s, PlaneMode::PlaneStress);
    let fixed = mask(&m, &[], &[("bottom", true, true)]);
    let k = m.factorize(fixed.clone()).unwrap();
    let up: Vec<f64> = (0..m.ndof())
        .map(|d| if d % 2 == 0 { 0.1 } else { 0.2 })
        .collect();
    let f = vec![0.0; m.ndof()];
    let (u, r) = k.solve_checked(&f, &up).unwrap();
    let off = (0..m.ndof()).fold(0.0_f64, |w, d| w.max((u[d] - up[d]).abs()));
    println!("translated by its supports: residual {r:.1e}, u off the translation by {off:.1e}");
    assert!(r <= 1e-12, "{r}");
    assert!(off <= 1e-12, "{off}");
}
