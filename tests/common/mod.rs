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
