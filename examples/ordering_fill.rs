//! Fill of the Cholesky factor for AMD and nested dissection on an `m x m`
//! grid (symbolic + numeric): `cargo run --release --example ordering_fill -- 100`.
use lcrpim::geometry::nodes;
use lcrpim::mechanics::ordering::nested_dissection;
use lcrpim::mechanics::{FactorizedStiffness, Material, PlaneMode};
use lcrpim::rpim::RpimParams;
use lcrpim::BodyModel;
use std::time::Instant;

fn main() {
    let m: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(100);
    let (d, s) = nodes::rectangle(0.0, 0.0, 1.0, 1.0, m, m).unwrap();
    let b = BodyModel::new(
        "b",
        d,
        s.points,
        Material { E: 1.0, nu: 0.3 },
        PlaneMode::PlaneStress,
        RpimParams::default(),
    )
    .unwrap();
    let k = b.stiffness();
    let mut fixed = vec![false; k.ndof];
    for i in b.nodes_on_edge("left").unwrap() {
        fixed[2 * i as usize] = true;
        fixed[2 * i as usize + 1] = true;
    }
    for nd in [false, true] {
        let t = Instant::now();
        let order = nd.then(|| nested_dissection(&k, &b.nodes));
        let f = FactorizedStiffness::with_ordering(k.clone(), fixed.clone(), order).unwrap();
        println!(
            "{} nd={nd}: nnz(L) = {}, {:.2} s",
            b.nodes.len(),
            f.factor_nnz(),
            t.elapsed().as_secs_f64()
        );
    }
}
