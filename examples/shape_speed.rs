//! Times the shape-function stage alone (RPIM at every cell point plus
//! Eq. 2.11) for an `m x m` grid: `cargo run --release --example shape_speed -- 100`.
use lcrpim::geometry::voronoi::Cells;
use lcrpim::geometry::{nodes, BoundaryMap};
use lcrpim::mechanics::SmoothedStrains;
use lcrpim::rpim::{RpimParams, ShapeFunctions};
use std::time::Instant;

fn main() {
    let m: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(100);
    let (d, s) = nodes::rectangle(0.0, 0.0, 1.0, 1.0, m, m).unwrap();
    let map = BoundaryMap::new(&d, &s.points);
    let cells = Cells::build(&d, &s.points).unwrap();
    let t = Instant::now();
    let sf = ShapeFunctions::new(&d, &s.points, &map, RpimParams::default()).unwrap();
    let st = SmoothedStrains::new(&cells, &sf, 0.0).unwrap();
    println!(
        "{} nodes, {} points: {:.3} s",
        s.points.len(),
        st.point_values.len(),
        t.elapsed().as_secs_f64()
    );
}
