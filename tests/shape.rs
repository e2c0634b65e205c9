//! RPIM shape function properties, on their own and through a body model
//! (points on an edge).
#![allow(clippy::needless_range_loop)]
mod common;
use common::*;
use lcrpim::geometry::{nodes, BoundaryMap};
use lcrpim::mechanics::PlaneMode;
use lcrpim::rpim::{RpimParams, ShapeFunctions};

fn shapes(alpha_ir: f64) -> ShapeFunctions {
    shapes_grid(11, 6, alpha_ir)
}

fn shapes_grid(nx: usize, ny: usize, alpha_ir: f64) -> ShapeFunctions {
    let (d, mut s) = nodes::rectangle(0.0, 0.0, 2.0, 1.0, nx, ny).unwrap();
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
            // Reach 5.6e-16 (PU) and 2.2e-16 (linear).
            assert!((s - 1.0).abs() < 5e-14, "PU at {x:?}: {s}");
            assert!(
                (sx - x[0]).abs() < 5e-14 && (sy - x[1]).abs() < 5e-14,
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
            // Reaches 2.1e-15.
            assert!((n - want).abs() < 1e-13, "N_{j}(x_{k}) = {n}");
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
        // Reaches 2.3e-15.
        assert!((gx - 1.0).abs() < 2e-13 && (gy - 1.0).abs() < 2e-13);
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
    // The sub-cell weight is the stiffness's setting, checked there.
    assert!(lcrpim::mechanics::smoothing::validate_subcell_weight(1.5).is_err());
    assert!(lcrpim::mechanics::smoothing::validate_subcell_weight(0.1).is_ok());
}

// Elongated grids (41 x 5, 5 x 41, 81 x 3 nodes on 2 x 1), regular and
// irregular: the d_c support held one row of nodes (singular moment matrix)
// before supports grew until they span the plane.
const ELONGATED: [(usize, usize, f64); 6] = [
    (41, 5, 0.0),
    (5, 41, 0.0),
    (81, 3, 0.0),
    (41, 5, 0.3),
    (5, 41, 0.3),
    (81, 3, 0.4),
];

#[test]
fn elongated_grids_shape_functions() {
    for (nx, ny, alpha) in ELONGATED {
        let sf = shapes_grid(nx, ny, alpha);
        // The review's failing point, points between rows, near edges.
        for x in [
            [0.025, 0.25],
            [0.37, 0.41],
            [1.03, 0.77],
            [1.91, 0.05],
            [0.02, 0.98],
            [0.55, 0.0],
            [2.0, 0.33],
            [0.011, 0.5],
        ] {
            let v = sf
                .eval(x)
                .unwrap_or_else(|e| panic!("{nx}x{ny} alpha_ir={alpha} at {x:?}: {e}"));
            let (mut s, mut sx, mut sy) = (0.0, 0.0, 0.0);
            for (k, n) in v.nodes.iter().zip(&v.n) {
                let p = sf.nodes()[*k as usize];
                s += n;
                sx += n * p[0];
                sy += n * p[1];
            }
            // Reaches 8.9e-16.
            assert!(
                (s - 1.0).abs() < 5e-14 && (sx - x[0]).abs() < 5e-14 && (sy - x[1]).abs() < 5e-14,
                "{nx}x{ny} alpha_ir={alpha} at {x:?}: {s} {sx} {sy}"
            );
        }
        // Kronecker delta at every node.
        for k in 0..sf.nodes().len() {
            let v = sf.eval(sf.nodes()[k]).unwrap();
            for (j, n) in v.nodes.iter().zip(&v.n) {
                let want = if *j as usize == k { 1.0 } else { 0.0 };
                // Reaches 1.1e-12.
                assert!((n - want).abs() < 1e-10, "{nx}x{ny}: N_{j}(x_{k}) = {n}");
            }
        }
        // Gradient against finite differences at an interior point.
        let x = [1.03, 0.57];
        let g = sf.eval_interior_with_gradient(x).unwrap();
        let h = 1e-6;
        for (dir, grad) in [(0usize, &g.dx), (1, &g.dy)] {
            let (mut xp, mut xm) = (x, x);
            xp[dir] += h;
            xm[dir] -= h;
            let (p, m) = (sf.eval_interior(xp).unwrap(), sf.eval_interior(xm).unwrap());
            assert_eq!((&p.nodes, &m.nodes), (&g.nodes, &g.nodes));
            let lin: f64 = g
                .nodes
                .iter()
                .zip(grad.iter())
                .map(|(k, d)| d * sf.nodes()[*k as usize][dir])
                .sum();
            // Reaches 4.4e-15.
            assert!(
                (lin - 1.0).abs() < 2e-13,
                "{nx}x{ny}: gradient of x_{dir}: {lin}"
            );
            for i in 0..g.nodes.len() {
                let fd = (p.n[i] - m.n[i]) / (2.0 * h);
                assert!(
                    (fd - grad[i]).abs() < 1e-6 * (1.0 + grad[i].abs()),
                    "{nx}x{ny}: dN/dx{dir} {fd} vs {}",
                    grad[i]
                );
            }
        }
    }
}

#[test]
fn spans_plane_cases() {
    use lcrpim::rpim::spans_plane;
    let row: Vec<[f64; 2]> = (0..7).map(|i| [0.05 * i as f64, 0.25]).collect();
    let mut off = row.clone();
    off.push([0.1, 0.0]);
    let mut tiny = row.clone();
    tiny.push([0.1, 0.25 + 1e-12]);
    let tilted: Vec<[f64; 2]> = (0..7)
        .map(|i| [0.3 * i as f64, 1.0 + 0.7 * i as f64])
        .collect();
    for (name, pts, want) in [
        ("one row", row, false),               // all on y = 0.25
        ("row + a node below", off, true),     // rank 3
        ("row + round-off bump", tiny, false), // below the tolerance
        ("tilted line", tilted, false),        // collinear, not axis-aligned
        ("two points", vec![[0.0, 0.0], [1.0, 1.0]], false),
        ("triangle", vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], true),
    ] {
        assert_eq!(spans_plane(&pts, 0.19), want, "{name}");
    }
}

#[test]
fn shape_functions_at_contact_points() {
    // A point on the top edge: only top-edge nodes, partition of unity.
    let (d, s) = rect(9, 5, 0.2, 1);
    let m = model("c", d, s, PlaneMode::PlaneStress);
    let top = m.nodes_on_edge("top").unwrap();
    let v = m.shape_at([0.77, 1.0]).unwrap();
    assert!(v.nodes.iter().all(|k| top.contains(k)));
    // Reaches 0 (a few terms).
    assert!((v.n.iter().sum::<f64>() - 1.0).abs() < 1e-14);
    assert!(m.edge("nope").is_err());
    // Along the top edge the loop runs right to left.
    let along = m.nodes_along_edge("top").unwrap();
    assert_eq!(along.len(), top.len());
    assert!(along
        .windows(2)
        .all(|w| m.nodes[w[0] as usize][0] > m.nodes[w[1] as usize][0]));
    assert_eq!(m.edge_segments("top").unwrap().len(), 1);
}
