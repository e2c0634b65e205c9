//! Property test with an oracle: for random node perturbations on every
//! generator, the cells pass `sanity_check` and the displacement patch test
//! is exact. (Long campaign: `cargo run --release --example voronoi_campaign -- 300`.)
#![allow(clippy::needless_range_loop)]
use lcrpim::geometry::nodes;
use lcrpim::mechanics::{Material, PlaneMode};
use lcrpim::rpim::RpimParams;
use lcrpim::BodyModel;
use proptest::prelude::*;

mod common;

fn patch_error(m: &BodyModel) -> f64 {
    let n = m.nodes.len();
    let lin = |x: [f64; 2]| {
        [
            0.3 - 0.2 * x[0] + 0.7 * x[1],
            -0.1 + 0.4 * x[0] + 0.2 * x[1],
        ]
    };
    let (fixed, up) = common::boundary_field(m, lin);
    let u = m.factorize(fixed).unwrap().solve(&vec![0.0; 2 * n], &up);
    (0..n)
        .map(|i| {
            let e = lin(m.nodes[i]);
            (u[2 * i] - e[0]).abs().max((u[2 * i + 1] - e[1]).abs())
        })
        .fold(0.0, f64::max)
}

/// Uniform stress from tractions on every edge, two supports (a pin at the
/// first node, the y dof of the node farthest from it).
fn traction_patch_error(m: &BodyModel) -> f64 {
    let n = m.nodes.len();
    let lin = |x: [f64; 2]| [1e-2 * (2.0 * x[0] + 0.5 * x[1]), 1e-2 * (0.5 * x[0] - x[1])];
    let eps = [2e-2, -1e-2, 1e-2];
    let d = m.material.d_matrix(m.mode);
    let sig: Vec<f64> = (0..3)
        .map(|r| (0..3).map(|c| d[r][c] * eps[c]).sum())
        .collect();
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
    let a = 0;
    let b = (0..n)
        .max_by(|&i, &j| {
            let di =
                (m.nodes[i][0] - m.nodes[a][0]).powi(2) + (m.nodes[i][1] - m.nodes[a][1]).powi(2);
            let dj =
                (m.nodes[j][0] - m.nodes[a][0]).powi(2) + (m.nodes[j][1] - m.nodes[a][1]).powi(2);
            di.total_cmp(&dj)
        })
        .unwrap();
    let mut fixed = vec![false; 2 * n];
    let mut up = vec![0.0; 2 * n];
    let (ua, ub) = (lin(m.nodes[a]), lin(m.nodes[b]));
    fixed[2 * a] = true;
    fixed[2 * a + 1] = true;
    up[2 * a] = ua[0];
    up[2 * a + 1] = ua[1];
    // Fix the component of b that stops the rotation about a.
    let dx = [m.nodes[b][0] - m.nodes[a][0], m.nodes[b][1] - m.nodes[a][1]];
    let c = if dx[0].abs() >= dx[1].abs() { 1 } else { 0 };
    fixed[2 * b + c] = true;
    up[2 * b + c] = ub[c];
    let u = m.factorize(fixed).unwrap().solve(&f.f, &up);
    let scale = (0..n)
        .map(|i| lin(m.nodes[i]))
        .fold(0.0f64, |s, e| s.max(e[0].abs()).max(e[1].abs()));
    (0..n)
        .map(|i| {
            let e = lin(m.nodes[i]);
            (u[2 * i] - e[0]).abs().max((u[2 * i + 1] - e[1]).abs())
        })
        .fold(0.0, f64::max)
        / scale
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]
    #[test]
    fn cells_and_patch_test_hold(generator in 0usize..4, alpha in 0.0f64..0.49, seed in any::<u64>(), nx in 5usize..12) {
        let (d, mut s) = match generator {
            0 => nodes::rectangle(0.0, 0.0, 1.5, 1.0, nx, 6).unwrap(),
            1 => nodes::plate_with_hole(0.0, 0.0, 2.0, 1.6, 2 * nx, 2 * nx, [1.1, 0.8], 0.35, 8 + nx).unwrap(),
            2 => nodes::sector([0.0, 0.0], 1.0, 0.0, std::f64::consts::PI * 0.75, nx / 2 + 2, 2 * nx).unwrap(),
            _ => nodes::quarter_plate_with_hole(3.0, 1.0, 2 * (nx / 2) + 1, nx, 1.2).unwrap(),
        };
        nodes::irregularize(&d, &mut s, alpha, seed).unwrap();
        let m = BodyModel::new("p", d, s.points, Material { E: 1.0, nu: 0.2 }, PlaneMode::PlaneStrain, RpimParams::default());
        prop_assert!(m.is_ok(), "{:?}", m.err());
        let m = m.unwrap();
        let e = patch_error(&m);
        // Worst of 400 random cases: 1.25e-14 and 9.8e-14 (traction).
        prop_assert!(e < 1e-12, "patch error {e:e}");
        let e = traction_patch_error(&m);
        prop_assert!(e < 1e-11, "relative traction patch error {e:e}");
    }
}
