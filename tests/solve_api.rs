//! The factorised stiffness as the contact layer will use it: many
//! right-hand sides, reuse of the symbolic factorisation, nested dissection.
#![allow(clippy::needless_range_loop)]
mod common;
use common::*;
use lcrpim::mechanics::ordering::nested_dissection;
use lcrpim::mechanics::{FactorizedStiffness, Material, PlaneMode, Stiffness};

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
            assert!((x1[(i, j)] - x2[(i, j)]).abs() <= 1e-9 * (1.0 + x1[(i, j)].abs()));
        }
        assert!(r < 1e-10 * sc, "residual {r}");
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
        assert!((2.0 * x3[(i, 0)] - x1[(i, 0)]).abs() <= 1e-9 * (1.0 + x1[(i, 0)].abs()));
    }
}

#[test]
fn unsupported_body_is_an_error() {
    let (d, s) = rect(5, 3, 0.0, 0);
    let m = model("free", d, s, PlaneMode::PlaneStress);
    assert!(m.factorize(vec![false; m.ndof()]).is_err());
}

#[test]
fn shape_functions_at_contact_points() {
    // A point on the top edge: only top-edge nodes, partition of unity.
    let (d, s) = rect(9, 5, 0.2, 1);
    let m = model("c", d, s, PlaneMode::PlaneStress);
    let top = m.nodes_on_edge("top").unwrap();
    let v = m.shape_at([0.77, 1.0]).unwrap();
    assert!(v.nodes.iter().all(|k| top.contains(k)));
    assert!((v.n.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    assert!(m.edge("nope").is_err());
    // Along the top edge the loop runs right to left.
    let along = m.nodes_along_edge("top").unwrap();
    assert_eq!(along.len(), top.len());
    assert!(along
        .windows(2)
        .all(|w| m.nodes[w[0] as usize][0] > m.nodes[w[1] as usize][0]));
    assert_eq!(m.edge_segments("top").unwrap().len(), 1);
}

#[test]
fn suspended_body_with_alpha_sd() {
    // Eq. 4.20: a free body under self-equilibrated tractions; the result
    // must not depend on alpha_sd in 1e-5 .. 1e-10 (up to rigid motion,
    // compared through the strains).
    for (nx, ny) in [(9, 5), (41, 21)] {
        let (d, s) = rect(nx, ny, 0.2, 3);
        let m = model("free", d, s, PlaneMode::PlaneStress);
        let mut f = m.zero_load();
        m.add_traction(&mut f, "right", &|_, _| [1.0, 0.0]).unwrap();
        m.add_traction(&mut f, "left", &|_, _| [-1.0, 0.0]).unwrap();
        let areas: Vec<f64> = m.cells.cells.iter().map(|c| c.area).collect();
        let mut strains = Vec::new();
        for alpha_sd in [1e-5, 1e-7, 1e-10] {
            let mut k = m.stiffness();
            k.add_suspension(alpha_sd, MAT.E, &areas);
            let fk = FactorizedStiffness::new(k, vec![false; m.ndof()]).unwrap();
            let u = fk.solve(&f.f, &vec![0.0; m.ndof()]);
            // The fixed point K_sd u = f + D u (D = alpha_sd E A_j per node)
            // removes the O(alpha_sd) softening: for a balanced f, R^T D u =
            // R^T f = 0, so D u is balanced too and each pass gains a
            // factor alpha_sd.
            let mut v = u.clone();
            for _ in 0..3 {
                let rhs: Vec<f64> = (0..m.ndof())
                    .map(|d| f.f[d] + alpha_sd * MAT.E * areas[d / 2] * v[d])
                    .collect();
                v = fk.solve(&rhs, &vec![0.0; m.ndof()]);
            }
            strains.push((m.strains_of(&u), m.strains_of(&v)));
        }
        // Largest strain difference relative to exx = 1/E.
        let diff = |a: &[[f64; 3]], b: &[[f64; 3]]| {
            a.iter()
                .zip(b)
                .flat_map(|(x, y)| (0..3).map(move |c| (x[c] - y[c]).abs()))
                .fold(0.0, f64::max)
                * MAT.E
        };
        // The plain Eq. 4.20 solve softens by O(alpha_sd): 5.2e-6 measured
        // between 1e-5 and 1e-10, about 5e-8 between 1e-7 and 1e-10.
        let raw_5 = diff(&strains[0].0, &strains[2].0);
        let raw_7 = diff(&strains[1].0, &strains[2].0);
        assert!(raw_5 < 1e-5, "{nx}x{ny}: raw 1e-5 vs 1e-10: {raw_5:e}");
        assert!(raw_7 < 1e-6, "{nx}x{ny}: raw 1e-7 vs 1e-10: {raw_7:e}");
        // With the fixed point the alphas agree to round-off.
        for k in 0..2 {
            let d = diff(&strains[k].1, &strains[2].1);
            assert!(
                d < 1e-8,
                "{nx}x{ny}: fixed point, alpha {k} vs 1e-10: {d:e}"
            );
        }
        let strains: Vec<_> = strains.into_iter().map(|s| s.0).collect();
        // Uniaxial stress 1: exx = 1/E everywhere.
        for e in &strains {
            for x in e {
                assert!(
                    (x[0] - 1.0 / MAT.E).abs() < 1e-4 / MAT.E,
                    "{nx}x{ny}: exx {}",
                    x[0]
                );
            }
        }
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
    assert!((total + 4.0).abs() < 1e-12, "total load {total}");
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
    // discretisation error of a quadratic field.
    assert!(
        worst < 5e-3 * exact(4.0).abs(),
        "max error {worst:e} vs tip {:e}",
        exact(4.0)
    );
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
    // Bypassing the rigid-mode check, the residual check catches it.
    let mut f = m.zero_load();
    m.add_traction(&mut f, "right", &|_, _| [0.0, 1.0]).unwrap();
    let fk = FactorizedStiffness::new(m.stiffness(), pin).unwrap();
    let err = fk
        .solve_checked(&f.f, &vec![0.0; m.ndof()])
        .unwrap_err()
        .to_string();
    println!("{err}");
    assert!(err.contains("residual"), "{err}");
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
fn vtk_point_data_on_every_point() {
    // Both writers put POINT_DATA (displacement, stress) on every point, the
    // nodes last with their own values; model_vtk interpolates cell points.
    let (d, s) = rect(7, 4, 0.3, 2);
    let m = model("v", d, s, PlaneMode::PlaneStress);
    let u: Vec<f64> = m.nodes.iter().flat_map(|p| linear(*p)).collect();
    let st = m.stresses_of(&u);
    let np = m.cells.points.len() + m.nodes.len();
    for text in [
        lcrpim::output::vtk::body_vtk("v", &m.cells, &m.nodes, &u, &st),
        lcrpim::output::vtk::model_vtk(&m, &u, &st),
    ] {
        let lines: Vec<&str> = text.lines().collect();
        let pd = lines
            .iter()
            .position(|l| *l == format!("POINT_DATA {np}"))
            .expect("POINT_DATA");
        assert_eq!(lines[pd + 1], "VECTORS displacement double");
        for k in 0..m.nodes.len() {
            let row = lines[pd + 2 + m.cells.points.len() + k];
            assert_eq!(row, format!("{:e} {:e} 0", u[2 * k], u[2 * k + 1]));
        }
        for name in ["sxx", "syy", "sxy"] {
            let h = format!("SCALARS {name} double 1");
            assert_eq!(lines.iter().filter(|l| l.starts_with(&h)).count(), 2);
        }
    }
}
