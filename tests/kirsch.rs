//! Kirsch's infinite plate with a circular hole under uniaxial tension T,
//! quarter model with the exact tractions on the outer edges (plane
//! stress), on four nodal densities; observed rates are asserted.
#![allow(clippy::needless_range_loop)]
use lcrpim::geometry::nodes;
use lcrpim::mechanics::{Material, PlaneMode};
use lcrpim::rpim::RpimParams;
use lcrpim::BodyModel;

const A: f64 = 1.0;
const SIDE: f64 = 5.0;
const T: f64 = 1.0;
const MAT: Material = Material { E: 1000.0, nu: 0.3 };

fn polar(x: [f64; 2]) -> (f64, f64) {
    (x[0].hypot(x[1]), x[1].atan2(x[0]))
}

fn exact_stress(x: [f64; 2]) -> [f64; 3] {
    let (r, th) = polar(x);
    let (a2, a4) = ((A / r).powi(2), (A / r).powi(4));
    [
        T * (1.0 - a2 * (1.5 * (2.0 * th).cos() + (4.0 * th).cos()) + 1.5 * a4 * (4.0 * th).cos()),
        T * (-a2 * (0.5 * (2.0 * th).cos() - (4.0 * th).cos()) - 1.5 * a4 * (4.0 * th).cos()),
        T * (-a2 * (0.5 * (2.0 * th).sin() + (4.0 * th).sin()) + 1.5 * a4 * (4.0 * th).sin()),
    ]
}

fn exact_u(x: [f64; 2]) -> [f64; 2] {
    let (r, th) = polar(x);
    let mu = MAT.E / (2.0 * (1.0 + MAT.nu));
    let k = (3.0 - MAT.nu) / (1.0 + MAT.nu);
    let f = T * A / (8.0 * mu);
    [
        f * (r / A * (k + 1.0) * th.cos()
            + 2.0 * A / r * ((1.0 + k) * th.cos() + (3.0 * th).cos())
            - 2.0 * (A / r).powi(3) * (3.0 * th).cos()),
        f * (r / A * (k - 3.0) * th.sin()
            + 2.0 * A / r * ((1.0 - k) * th.sin() + (3.0 * th).sin())
            - 2.0 * (A / r).powi(3) * (3.0 * th).sin()),
    ]
}

fn run(arc: usize, radial: usize) -> (f64, f64, f64) {
    let (d, s) = nodes::quarter_plate_with_hole(SIDE, A, arc, radial, 1.4).unwrap();
    let m = BodyModel::new(
        "kirsch",
        d,
        s.points,
        MAT,
        PlaneMode::PlaneStress,
        RpimParams::default(),
    )
    .unwrap();
    let n = m.nodes.len();
    let mut fixed = vec![false; 2 * n];
    for k in m.nodes_on_edge("bottom").unwrap() {
        fixed[2 * k as usize + 1] = true;
    }
    for k in m.nodes_on_edge("left").unwrap() {
        fixed[2 * k as usize] = true;
    }
    let mut f = m.zero_load();
    for e in ["right", "top"] {
        m.add_traction(&mut f, e, &|x, nv| {
            let s = exact_stress(x);
            [s[0] * nv[0] + s[2] * nv[1], s[2] * nv[0] + s[1] * nv[1]]
        })
        .unwrap();
    }
    let fk = m.factorize(fixed).unwrap();
    let u = fk.solve(&f.f, &vec![0.0; 2 * n]);
    let st = m.stresses_of(&u);
    let c = {
        let mut c = [[0.0; 3]; 3];
        // compliance of plane stress
        let (e, nu) = (MAT.E, MAT.nu);
        c[0][0] = 1.0 / e;
        c[1][1] = 1.0 / e;
        c[0][1] = -nu / e;
        c[1][0] = -nu / e;
        c[2][2] = 2.0 * (1.0 + nu) / e;
        c
    };
    let q = |v: [f64; 3]| {
        (0..3)
            .map(|r| v[r] * (0..3).map(|k| c[r][k] * v[k]).sum::<f64>())
            .sum::<f64>()
    };
    let (mut e2, mut u2, mut en2, mut ene2) = (0.0, 0.0, 0.0, 0.0);
    for k in 0..n {
        let a = m.cells.cells[k].area;
        let ue = exact_u(m.nodes[k]);
        e2 += a * ((u[2 * k] - ue[0]).powi(2) + (u[2 * k + 1] - ue[1]).powi(2));
        u2 += a * (ue[0].powi(2) + ue[1].powi(2));
        let se = exact_stress(m.nodes[k]);
        en2 += a * q([st[k][0] - se[0], st[k][1] - se[1], st[k][2] - se[2]]);
        ene2 += a * q(se);
    }
    (
        0.5 * std::f64::consts::PI * A / (arc - 1) as f64,
        (e2 / u2).sqrt(),
        (en2 / ene2).sqrt(),
    )
}

#[test]
fn kirsch_plate_converges() {
    let r: Vec<_> = [(9, 9), (17, 17), (25, 25), (33, 33)]
        .iter()
        .map(|&(a, b)| run(a, b))
        .collect();
    for x in &r {
        println!("h={:.4}: L2 disp {:.3e}, energy {:.3e}", x.0, x.1, x.2);
    }
    let lh = (r[0].0 / r[3].0).ln();
    let (rd, re) = ((r[0].1 / r[3].1).ln() / lh, (r[0].2 / r[3].2).ln() / lh);
    println!("rates: displacement {rd:.2}, energy {re:.2}");
    assert!(
        r.windows(2).all(|w| w[1].1 < w[0].1 && w[1].2 < w[0].2),
        "errors must decrease"
    );
    assert!(rd > 1.8, "displacement rate {rd}");
    assert!(re > 1.5, "energy rate {re}");
}
