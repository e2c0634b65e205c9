//! RPIM shape function properties.
#![allow(clippy::needless_range_loop)]
mod common;
use lcrpim::geometry::{nodes, BoundaryMap};
use lcrpim::rpim::{RpimParams, ShapeFunctions};

fn shapes(alpha_ir: f64) -> ShapeFunctions {
    let (d, mut s) = nodes::rectangle(0.0, 0.0, 2.0, 1.0, 11, 6).unwrap();
    nodes::irregularize(&d, &mut s, alpha_ir, 1).unwrap();
    let map = BoundaryMap::new(&d, &s.points);
    ShapeFunctions::new(&d, &s.points, &map, RpimParams::default()).unwrap()
}

// Interior points, near-boundary points and points on edges (boundary trace).
const POINTS: [[f64; 2]; 6] = [
    [0.37, 0.41],
    [1.03, 0.77],
    [1.91, 0.05],
    [0.02, 0.98],
    [0.55, 0.0],
    [2.0, 0.33],
];

#[test]
fn partition_of_unity_and_linear_reproduction() {
    for alpha in [0.0, 0.3] {
        let sf = shapes(alpha);
        for x in POINTS {
            let v = sf.eval(x).unwrap();
            let (mut s, mut sx, mut sy) = (0.0, 0.0, 0.0);
            for (k, n) in v.nodes.iter().zip(&v.n) {
                let p = sf.nodes()[*k as usize];
                s += n;
                sx += n * p[0];
                sy += n * p[1];
            }
            assert!((s - 1.0).abs() < 1e-12, "PU at {x:?}: {s}");
            assert!(
                (sx - x[0]).abs() < 1e-12 && (sy - x[1]).abs() < 1e-12,
                "linear at {x:?}: {sx} {sy}"
            );
        }
    }
}

#[test]
fn kronecker_delta_at_nodes() {
    let sf = shapes(0.3);
    for k in [0usize, 5, 17, 30, 65] {
        let x = sf.nodes()[k];
        let v = sf.eval(x).unwrap();
        for (j, n) in v.nodes.iter().zip(&v.n) {
            let want = if *j as usize == k { 1.0 } else { 0.0 };
            assert!((n - want).abs() < 1e-10, "N_{j}(x_{k}) = {n}");
        }
    }
}

#[test]
fn gradient_matches_finite_differences() {
    let sf = shapes(0.2);
    for x in [[0.37, 0.41], [1.03, 0.57], [1.5, 0.5]] {
        let g = sf.eval_interior_with_gradient(x).unwrap();
        // Linear reproduction of the gradient.
        let gx: f64 = g
            .nodes
            .iter()
            .zip(&g.dx)
            .map(|(k, d)| d * sf.nodes()[*k as usize][0])
            .sum();
        let gy: f64 = g
            .nodes
            .iter()
            .zip(&g.dy)
            .map(|(k, d)| d * sf.nodes()[*k as usize][1])
            .sum();
        assert!((gx - 1.0).abs() < 1e-10 && (gy - 1.0).abs() < 1e-10);
        let h = 1e-6;
        for (dir, grad) in [(0usize, &g.dx), (1, &g.dy)] {
            let mut xp = x;
            let mut xm = x;
            xp[dir] += h;
            xm[dir] -= h;
            let (p, m) = (sf.eval_interior(xp).unwrap(), sf.eval_interior(xm).unwrap());
            // Same support for a tiny step.
            assert_eq!(p.nodes, g.nodes);
            assert_eq!(m.nodes, g.nodes);
            for i in 0..g.nodes.len() {
                let fd = (p.n[i] - m.n[i]) / (2.0 * h);
                assert!(
                    (fd - grad[i]).abs() < 1e-6 * (1.0 + grad[i].abs()),
                    "dN/dx{dir} {fd} vs {}",
                    grad[i]
                );
            }
        }
    }
}

#[test]
fn interior_nodes_vanish_on_the_boundary() {
    let sf = shapes(0.3);
    let v = sf.eval([0.55, 0.0]).unwrap();
    for k in &v.nodes {
        assert!(
            sf.nodes()[*k as usize][1] == 0.0,
            "only bottom-edge nodes support a bottom-edge point"
        );
    }
}

#[test]
fn bad_parameters_are_errors() {
    for p in [
        RpimParams {
            alpha_s: 0.0,
            ..Default::default()
        },
        RpimParams {
            alpha_c: f64::NAN,
            ..Default::default()
        },
        RpimParams {
            q: 1.0,
            ..Default::default()
        },
    ] {
        assert!(p.validate().is_err());
    }
}
