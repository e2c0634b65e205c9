//! Clipped Voronoi cells on every kind of body the generators make.
#![allow(clippy::needless_range_loop)]
use lcrpim::geometry::voronoi::Cells;
use lcrpim::geometry::{nodes, Domain, NodeSet};
use std::f64::consts::PI;

fn check(name: &str, d: &Domain, s: &NodeSet) {
    let c = Cells::build(d, &s.points).unwrap_or_else(|e| panic!("{name}: {e}"));
    c.sanity_check(d).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(c.len(), s.points.len());
}

#[test]
fn sanity_on_all_generated_bodies() {
    let mut cases: Vec<(&str, (Domain, NodeSet))> = vec![
        (
            "rectangle",
            nodes::rectangle(0.0, 0.0, 3.0, 1.0, 13, 5).unwrap(),
        ),
        (
            "disk",
            nodes::sector([0.0, 0.0], 1.0, 0.0, 2.0 * PI, 6, 36).unwrap(),
        ),
        (
            "half-disk",
            nodes::sector([0.0, 1.0], 1.0, PI, 2.0 * PI, 6, 19).unwrap(),
        ),
        (
            "quarter-disk",
            nodes::sector([0.0, 0.0], 2.0, 0.0, 0.5 * PI, 8, 13).unwrap(),
        ),
        (
            "plate-hole",
            nodes::plate_with_hole(0.0, 0.0, 2.0, 2.0, 15, 15, [1.0, 1.0], 0.4, 24).unwrap(),
        ),
        (
            "quarter-plate-hole",
            nodes::quarter_plate_with_hole(5.0, 1.0, 17, 12, 1.4).unwrap(),
        ),
    ];
    for alpha in [0.2, 0.4] {
        for seed in 0..3 {
            let (d, mut s) =
                nodes::plate_with_hole(0.0, 0.0, 2.0, 1.0, 21, 11, [0.7, 0.5], 0.2, 16).unwrap();
            nodes::irregularize(&d, &mut s, alpha, seed).unwrap();
            cases.push(("irregular plate-hole", (d, s)));
            let (d, mut s) = nodes::sector([0.0, 0.0], 1.0, 0.0, PI, 5, 17).unwrap();
            nodes::irregularize(&d, &mut s, alpha, seed).unwrap();
            cases.push(("irregular half-disk", (d, s)));
            let (d, mut s) = nodes::quarter_plate_with_hole(5.0, 1.0, 13, 9, 1.0).unwrap();
            nodes::irregularize(&d, &mut s, alpha, seed).unwrap();
            cases.push(("irregular quarter-plate-hole", (d, s)));
        }
    }
    for (name, (d, s)) in &cases {
        check(name, d, s);
    }
}

#[test]
fn non_convex_l_shape() {
    use lcrpim::geometry::Loop;
    // L-shape: nodes on a grid, keep those inside.
    let outer = vec![
        [0.0, 0.0],
        [2.0, 0.0],
        [2.0, 1.0],
        [1.0, 1.0],
        [1.0, 2.0],
        [0.0, 2.0],
    ];
    let d = Domain::new(
        vec![Loop {
            points: outer,
            edge_of_segment: vec![0, 1, 2, 3, 4, 5],
        }],
        (0..6).map(|i| format!("e{i}")).collect(),
    )
    .unwrap();
    let mut pts = Vec::new();
    for j in 0..=10 {
        for i in 0..=10 {
            let p = [0.2 * i as f64, 0.2 * j as f64];
            if p[0] <= 1.0 + 1e-12 || p[1] <= 1.0 + 1e-12 {
                pts.push(p);
            }
        }
    }
    let s = NodeSet {
        points: pts,
        spacing: [0.2, 0.2],
    };
    check("L-shape", &d, &s);
    let mut s2 = s.clone();
    nodes::irregularize(&d, &mut s2, 0.4, 9).unwrap();
    check("irregular L-shape", &d, &s2);
}

#[test]
fn voronoi_vertex_exactly_on_the_boundary() {
    // The circumcentre of (0.2, 0), (0.8, 0), (0.5, 0.3) is (0.5, 0): a
    // Voronoi vertex on the bottom edge.
    let (d, _) = nodes::rectangle(0.0, 0.0, 1.0, 1.0, 2, 2).unwrap();
    let pts = vec![
        [0.0, 0.0],
        [1.0, 0.0],
        [1.0, 1.0],
        [0.0, 1.0],
        [0.2, 0.0],
        [0.8, 0.0],
        [0.5, 0.3],
        [0.5, 0.75],
        [0.0, 0.5],
        [1.0, 0.5],
        [0.5, 1.0],
        [0.15, 0.6],
        [0.85, 0.6],
    ];
    let s = NodeSet {
        points: pts,
        spacing: [0.3, 0.3],
    };
    check("vertex on boundary", &d, &s);
}

#[test]
fn voronoi_vertex_exactly_on_a_domain_corner() {
    // No node on the corner (0, 0); the circumcentre of (0.3, 0), (0, 0.3)
    // and (0.3 cos 45, 0.3 sin 45) is the corner itself.
    let (d, _) = nodes::rectangle(0.0, 0.0, 1.0, 1.0, 2, 2).unwrap();
    let c = 0.3 * std::f64::consts::FRAC_1_SQRT_2;
    let pts = vec![
        [0.3, 0.0],
        [0.0, 0.3],
        [c, c],
        [0.9, 0.0],
        [0.0, 0.9],
        [1.0, 0.1],
        [1.0, 1.0],
        [0.1, 1.0],
        [0.6, 0.6],
        [0.7, 0.25],
        [0.25, 0.7],
    ];
    let s = NodeSet {
        points: pts,
        spacing: [0.3, 0.3],
    };
    check("vertex on a corner", &d, &s);
}
