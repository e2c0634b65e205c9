//! Linear patch tests: the defining property of LC-RPIM.
#![allow(clippy::needless_range_loop)]
mod common;
use common::*;
use lcrpim::mechanics::PlaneMode;

fn displacement_patch(m: &lcrpim::BodyModel) -> f64 {
    let n = m.nodes.len();
    let (fixed, up) = common::boundary_field(m, linear);
    let fk = m.factorize(fixed.clone()).unwrap();
    let u = fk.solve(&vec![0.0; 2 * n], &up);
    let mut err: f64 = 0.0;
    let mut scale: f64 = 0.0;
    for i in 0..n {
        let ue = linear(m.nodes[i]);
        err = err
            .max((u[2 * i] - ue[0]).abs())
            .max((u[2 * i + 1] - ue[1]).abs());
        scale = scale.max(ue[0].abs()).max(ue[1].abs());
    }
    err / scale
}

#[test]
fn displacement_patch_rectangle_and_plate() {
    for mode in [PlaneMode::PlaneStress, PlaneMode::PlaneStrain] {
        for alpha in [0.0, 0.2, 0.4] {
            let (d, s) = rect(11, 6, alpha, 7);
            let e = displacement_patch(&model("rect", d, s, mode));
            println!("rectangle {mode:?} alpha_ir={alpha}: {e:e}");
            // Worst of all cases here 2.4e-15.
            assert!(e < 1e-13, "rectangle {mode:?} alpha_ir={alpha}: {e:e}");
            let (d, mut s) =
                lcrpim::geometry::nodes::quarter_plate_with_hole(5.0, 1.0, 13, 9, 1.2).unwrap();
            lcrpim::geometry::nodes::irregularize(&d, &mut s, alpha, 8).unwrap();
            let e = displacement_patch(&model("quarter", d, s, mode));
            println!("quarter plate {mode:?} alpha_ir={alpha}: {e:e}");
            assert!(e < 1e-13, "quarter plate {mode:?} alpha_ir={alpha}: {e:e}");
            let (d, s) = plate(alpha, 3);
            let e = displacement_patch(&model("plate", d, s, mode));
            println!("plate {mode:?} alpha_ir={alpha}: {e:e}");
            assert!(e < 1e-13, "plate {mode:?} alpha_ir={alpha}: {e:e}");
        }
    }
}

/// Uniform stress state loaded by tractions on every edge, with the minimal
/// supports (pin one node, roller a second): the linear field (up to a
/// rigid motion fixed by the supports) must come back exactly, and so must
/// the smoothed stresses.
fn traction_patch(m: &lcrpim::BodyModel, mode: PlaneMode) -> (f64, f64) {
    let n = m.nodes.len();
    // Strain of `linear`: exx = 2e-3, eyy = -0.5e-3, gxy = 3e-3 + 1.5e-3.
    let eps = [2e-3, -0.5e-3, 4.5e-3];
    let d = m.material.d_matrix(mode);
    let mut sig = [0.0; 3];
    for r in 0..3 {
        sig[r] = d[r][0] * eps[0] + d[r][1] * eps[1] + d[r][2] * eps[2];
    }
    let mut f = m.zero_load();
    for name in m.domain.edge_names.clone() {
        m.add_traction(&mut f, &name, &|_, nv| {
            [
                sig[0] * nv[0] + sig[2] * nv[1],
                sig[2] * nv[0] + sig[1] * nv[1],
            ]
        })
        .unwrap();
    }
    // Supports: the node nearest the lower-left corner fully, the node
    // nearest the lower-right corner in y (the exact field's values there).
    let (lo, hi) = m.domain.bbox();
    let a = m.shapes.index().nearest(lo).unwrap() as usize;
    let b = m.shapes.index().nearest([hi[0], lo[1]]).unwrap() as usize;
    let mut fixed = vec![false; 2 * n];
    let mut up = vec![0.0; 2 * n];
    let (ua, ub) = (linear(m.nodes[a]), linear(m.nodes[b]));
    fixed[2 * a] = true;
    fixed[2 * a + 1] = true;
    up[2 * a] = ua[0];
    up[2 * a + 1] = ua[1];
    fixed[2 * b + 1] = true;
    up[2 * b + 1] = ub[1];
    let fk = m.factorize(fixed).unwrap();
    let u = fk.solve(&f.f, &up);
    let mut err: f64 = 0.0;
    let mut scale: f64 = 0.0;
    for i in 0..n {
        let ue = linear(m.nodes[i]);
        err = err
            .max((u[2 * i] - ue[0]).abs())
            .max((u[2 * i + 1] - ue[1]).abs());
        scale = scale.max(ue[0].abs()).max(ue[1].abs());
    }
    let s = m.stresses_of(&u);
    let smax = sig.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let serr = s
        .iter()
        .flat_map(|x| (0..3).map(move |k| (x[k] - sig[k]).abs()))
        .fold(0.0, f64::max)
        / smax;
    (err / scale, serr)
}

#[test]
fn traction_patch_rectangle_and_plate() {
    for mode in [PlaneMode::PlaneStress, PlaneMode::PlaneStrain] {
        for alpha in [0.0, 0.2, 0.4] {
            let (d, s) = rect(11, 6, alpha, 11);
            let (e, se) = traction_patch(&model("rect", d, s, mode), mode);
            println!("traction rectangle {mode:?} alpha_ir={alpha}: u {e:e}, stress {se:e}");
            // Worst of rectangle and plate: u reaches 8.8e-14, stress 4.3e-13.
            assert!(
                e < 5e-12 && se < 2e-11,
                "rectangle {mode:?} alpha_ir={alpha}: {e:e} {se:e}"
            );
            let (d, s) = plate(alpha, 5);
            let (e, se) = traction_patch(&model("plate", d, s, mode), mode);
            println!("traction plate {mode:?} alpha_ir={alpha}: u {e:e}, stress {se:e}");
            assert!(
                e < 5e-12 && se < 2e-11,
                "plate {mode:?} alpha_ir={alpha}: {e:e} {se:e}"
            );
        }
    }
}

#[test]
fn elongated_grids_pass_both_patch_tests() {
    // 41 x 5 and 5 x 41 nodes on a 2 x 1 rectangle: d_c follows the short
    // spacing and its support radius held a single row of nodes, so the
    // moment matrix was singular ("singular RPIM moment matrix at [0.025,
    // 0.25] (6 support nodes)") before supports grew to span the plane.
    for (nx, ny) in [(41, 5), (5, 41), (81, 3)] {
        for alpha in [0.0, 0.2, 0.4] {
            for mode in [PlaneMode::PlaneStress, PlaneMode::PlaneStrain] {
                let (d, s) = rect(nx, ny, alpha, 21);
                let m = lcrpim::BodyModel::new(
                    "long",
                    d,
                    s.points,
                    MAT,
                    mode,
                    lcrpim::rpim::RpimParams::default(),
                )
                .unwrap_or_else(|e| panic!("{nx}x{ny} alpha_ir={alpha}: {e}"));
                let e = displacement_patch(&m);
                let (et, se) = traction_patch(&m, mode);
                println!("{nx}x{ny} {mode:?} alpha_ir={alpha}: {e:e} {et:e} {se:e}");
                // Reach 5.1e-14 (displacement patch), 3.2e-13 (traction
                // patch u) and 1.2e-12 (its stress).
                assert!(
                    e < 2e-12 && et < 2e-11 && se < 1e-10,
                    "{nx}x{ny} {mode:?} alpha_ir={alpha}: {e:e} {et:e} {se:e}"
                );
            }
        }
    }
}

#[test]
fn graded_rectangles_pass_the_displacement_patch_test() {
    // Tensor grids graded towards a corner, an edge point and an interior
    // point (`refine` on the rectangle generator): their cells range from
    // 0.02 to the base 0.2, up to 10 times longer than wide.
    for point in [[4.0, 0.0], [2.0, 0.0], [1.3, 2.7]] {
        let refine = lcrpim::geometry::grading::Refinement {
            point,
            spacing: 0.02,
            growth: 0.25,
        };
        let (d, s) =
            lcrpim::geometry::grading::graded_rectangle([0.0, 0.0], 4.0, 4.0, [0.2, 0.2], &refine)
                .unwrap();
        let n = s.points.len();
        for mode in [PlaneMode::PlaneStress, PlaneMode::PlaneStrain] {
            let e = displacement_patch(&model("graded", d.clone(), s.clone(), mode));
            println!("graded rectangle towards {point:?} ({n} nodes) {mode:?}: {e:e}");
            assert!(e < 1e-13, "graded towards {point:?} {mode:?}: {e:e}");
        }
    }
}

/// The contact cells on their sub-cells (`[rpim] contact_subcell_weight`,
/// `mechanics::smoothing::Integration`): every edge a contact edge, so that
/// every boundary cell takes the triangles from its centroid. Each
/// triangle's smoothed gradient is exact for linear fields and its rays
/// cancel against the neighbours', so both patch tests still pass, on
/// irregular nodes and around a hole.
#[test]
fn contact_cells_pass_both_patch_tests() {
    for alpha in [0.0, 0.3] {
        for (label, (d, s)) in [
            ("rect", rect(11, 6, alpha, 31)),
            ("plate", plate(alpha, 32)),
        ] {
            for beta_c in [0.5, 1.0] {
                let integration = lcrpim::mechanics::smoothing::Integration {
                    subcell_weight: 0.1,
                    contact_subcell_weight: Some(beta_c),
                    contact_edges: (0..d.edge_names.len()).collect(),
                };
                let mode = PlaneMode::PlaneStrain;
                let m = lcrpim::BodyModel::with_integration(
                    label,
                    d.clone(),
                    s.points.clone(),
                    MAT,
                    mode,
                    lcrpim::rpim::RpimParams::default(),
                    &integration,
                )
                .unwrap();
                let with_subcells = m.strains.subcells.iter().filter(|c| !c.is_empty()).count();
                let e = displacement_patch(&m);
                let (et, se) = traction_patch(&m, mode);
                println!(
                    "{label} alpha_ir={alpha} beta_c={beta_c}: {with_subcells} of {} cells \
                     with sub-cells; {e:e} {et:e} {se:e}",
                    m.nodes.len()
                );
                // The boundary cells have sub-cells too (the interior ones
                // have them at any weight).
                let boundary = m
                    .cells
                    .cells
                    .iter()
                    .zip(&m.strains.subcells)
                    .filter(|(c, sub)| {
                        c.edges.iter().any(|e| e.segment.is_some()) && !sub.is_empty()
                    })
                    .count();
                assert!(boundary > 0, "{label}: no boundary cell has sub-cells");
                assert!(
                    e < 1e-12 && et < 2e-11 && se < 1e-10,
                    "{label} alpha_ir={alpha} beta_c={beta_c}: {e:e} {et:e} {se:e}"
                );
            }
        }
    }
}
