//! Opt-in robustness campaign: many seeds and irregularities on every
//! generator, each followed by `sanity_check` and a displacement patch test.
//! `cargo run --release --example voronoi_campaign -- 200`
#![allow(clippy::needless_range_loop)]
use lcrpim::geometry::nodes;
use lcrpim::mechanics::{Material, PlaneMode};
use lcrpim::rpim::RpimParams;
use lcrpim::BodyModel;
use std::f64::consts::PI;

fn main() {
    let n: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(50);
    let mut worst: f64 = 0.0;
    let mut fails = 0;
    for seed in 0..n {
        for alpha in [0.1, 0.25, 0.4, 0.49] {
            let gens = [
                nodes::rectangle(0.0, 0.0, 1.0, 1.0, 9 + (seed % 5) as usize, 7).unwrap(),
                nodes::plate_with_hole(
                    0.0,
                    0.0,
                    2.0,
                    1.5,
                    17,
                    13,
                    [0.9, 0.7],
                    0.3 + 0.01 * (seed % 7) as f64,
                    12 + (seed % 9) as usize,
                )
                .unwrap(),
                nodes::sector([0.0, 0.0], 1.0, 0.0, 2.0 * PI, 5, 30).unwrap(),
                nodes::sector([0.0, 1.0], 1.0, PI, 2.0 * PI, 6, 21).unwrap(),
                nodes::sector([0.0, 0.0], 1.0, 0.0, 0.5 * PI, 5, 9).unwrap(),
            ];
            for (g, (d, mut s)) in gens.into_iter().enumerate() {
                nodes::irregularize(&d, &mut s, alpha, seed).unwrap();
                match BodyModel::new(
                    "c",
                    d,
                    s.points,
                    Material { E: 1.0, nu: 0.3 },
                    PlaneMode::PlaneStress,
                    RpimParams::default(),
                ) {
                    Err(e) => {
                        fails += 1;
                        println!("generator {g} seed {seed} alpha {alpha}: {e}");
                    }
                    Ok(m) => {
                        let nn = m.nodes.len();
                        let lin = |x: [f64; 2]| [0.1 + x[0] - 0.3 * x[1], 0.2 * x[0] + 0.5 * x[1]];
                        let mut fixed = vec![false; 2 * nn];
                        let mut up = vec![0.0; 2 * nn];
                        for (i, sg) in m.boundary.segments_of_node.iter().enumerate() {
                            if !sg.is_empty() {
                                let u = lin(m.nodes[i]);
                                fixed[2 * i] = true;
                                fixed[2 * i + 1] = true;
                                up[2 * i] = u[0];
                                up[2 * i + 1] = u[1];
                            }
                        }
                        let u = m.factorize(fixed).unwrap().solve(&vec![0.0; 2 * nn], &up);
                        for i in 0..nn {
                            let e = lin(m.nodes[i]);
                            worst = worst
                                .max((u[2 * i] - e[0]).abs())
                                .max((u[2 * i + 1] - e[1]).abs());
                        }
                    }
                }
            }
        }
    }
    println!(
        "{} bodies, {fails} failures, worst patch error {worst:e}",
        n * 4 * 5
    );
}
