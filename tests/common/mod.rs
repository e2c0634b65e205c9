//! Shared helpers for the integration tests.
#![allow(dead_code)]
use lcrpim::geometry::{nodes, Domain, NodeSet};
use lcrpim::mechanics::{Material, PlaneMode};
use lcrpim::rpim::RpimParams;
use lcrpim::BodyModel;

pub const MAT: Material = Material { E: 100.0, nu: 0.3 };

pub fn model(name: &str, domain: Domain, set: NodeSet, mode: PlaneMode) -> BodyModel {
    BodyModel::new(name, domain, set.points, MAT, mode, RpimParams::default())
        .expect("model builds")
}

pub fn rect(nx: usize, ny: usize, alpha_ir: f64, seed: u64) -> (Domain, NodeSet) {
    let (d, mut s) = nodes::rectangle(0.0, 0.0, 2.0, 1.0, nx, ny).unwrap();
    nodes::irregularize(&d, &mut s, alpha_ir, seed).unwrap();
    (d, s)
}

pub fn plate(alpha_ir: f64, seed: u64) -> (Domain, NodeSet) {
    let (d, mut s) =
        nodes::plate_with_hole(0.0, 0.0, 2.0, 2.0, 15, 15, [1.0, 1.0], 0.4, 24).unwrap();
    nodes::irregularize(&d, &mut s, alpha_ir, seed).unwrap();
    (d, s)
}

/// Linear field used by the patch tests.
pub fn linear(x: [f64; 2]) -> [f64; 2] {
    [
        1e-3 * (1.0 + 2.0 * x[0] + 3.0 * x[1]),
        1e-3 * (-1.0 + 1.5 * x[0] - 0.5 * x[1]),
    ]
}

/// Essential conditions imposing `field` on every boundary node: the
/// `fixed` flags and prescribed values `up`, interleaved per dof.
pub fn boundary_field(
    m: &BodyModel,
    field: impl Fn([f64; 2]) -> [f64; 2],
) -> (Vec<bool>, Vec<f64>) {
    let n = m.nodes.len();
    let mut fixed = vec![false; 2 * n];
    let mut up = vec![0.0; 2 * n];
    for (i, segs) in m.boundary.segments_of_node.iter().enumerate() {
        if !segs.is_empty() {
            let u = field(m.nodes[i]);
            fixed[2 * i] = true;
            fixed[2 * i + 1] = true;
            up[2 * i] = u[0];
            up[2 * i + 1] = u[1];
        }
    }
    (fixed, up)
}
