//! Timoshenko cantilever against its analytical solution (plane stress),
//! on four nodal densities; observed convergence rates are asserted.
#![allow(clippy::needless_range_loop)]
use lcrpim::geometry::nodes;
use lcrpim::mechanics::{Material, PlaneMode};
use lcrpim::rpim::RpimParams;
use lcrpim::BodyModel;

const L: f64 = 48.0;
const D: f64 = 12.0;
const P: f64 = 1000.0;
const MAT: Material = Material { E: 3e7, nu: 0.3 };

fn exact_u(x: [f64; 2]) -> [f64; 2] {
    let (e, nu) = (MAT.E, MAT.nu);
    let i = D.powi(3) / 12.0;
    let (xx, y) = (x[0], x[1] - D / 2.0);
    [
        -P * y / (6.0 * e * i) * ((6.0 * L - 3.0 * xx) * xx + (2.0 + nu) * (y * y - D * D / 4.0)),
        P / (6.0 * e * i)
            * (3.0 * nu * y * y * (L - xx)
                + (4.0 + 5.0 * nu) * D * D * xx / 4.0
                + (3.0 * L - xx) * xx * xx),
    ]
}

fn exact_strain(x: [f64; 2]) -> [f64; 3] {
    let (e, nu) = (MAT.E, MAT.nu);
    let i = D.powi(3) / 12.0;
    let (xx, y) = (x[0], x[1] - D / 2.0);
    let sxx = -P * (L - xx) * y / i;
    let txy = P / (2.0 * i) * (D * D / 4.0 - y * y);
    [sxx / e, -nu * sxx / e, 2.0 * (1.0 + nu) / e * txy]
}

/// (h, relative L2 displacement error, relative energy error)
fn run(nx: usize, ny: usize, alpha_ir: f64) -> (f64, f64, f64) {
    let (d, mut s) = nodes::rectangle(0.0, 0.0, L, D, nx, ny).unwrap();
    nodes::irregularize(&d, &mut s, alpha_ir, 2).unwrap();
    let m = BodyModel::new(
        "beam",
        d,
        s.points,
        MAT,
        PlaneMode::PlaneStress,
        RpimParams::default(),
    )
    .unwrap();
    let n = m.nodes.len();
    let mut fixed = vec![false; 2 * n];
    let mut up = vec![0.0; 2 * n];
    for k in m.nodes_on_edge("left").unwrap() {
        let k = k as usize;
        let u = exact_u(m.nodes[k]);
        fixed[2 * k] = true;
        fixed[2 * k + 1] = true;
        up[2 * k] = u[0];
        up[2 * k + 1] = u[1];
    }
    let mut f = m.zero_load();
    let i = D.powi(3) / 12.0;
    m.add_traction(&mut f, "right", &|x, _| {
        let y = x[1] - D / 2.0;
        [0.0, P / (2.0 * i) * (D * D / 4.0 - y * y)]
    })
    .unwrap();
    let fk = m.factorize(fixed).unwrap();
    let u = fk.solve(&f.f, &up);
    let eps = m.strains_of(&u);
    let dm = MAT.d_matrix(PlaneMode::PlaneStress);
    let (mut e2, mut u2, mut en2, mut ene2) = (0.0, 0.0, 0.0, 0.0);
    for k in 0..n {
        let a = m.cells.cells[k].area;
        let ue = exact_u(m.nodes[k]);
        e2 += a * ((u[2 * k] - ue[0]).powi(2) + (u[2 * k + 1] - ue[1]).powi(2));
        u2 += a * (ue[0].powi(2) + ue[1].powi(2));
        let ee = exact_strain(m.nodes[k]);
        let de = [eps[k][0] - ee[0], eps[k][1] - ee[1], eps[k][2] - ee[2]];
        let q = |v: [f64; 3]| {
            (0..3)
                .map(|r| v[r] * (0..3).map(|c| dm[r][c] * v[c]).sum::<f64>())
                .sum::<f64>()
        };
        en2 += a * q(de);
        ene2 += a * q(ee);
    }
    (L / (nx - 1) as f64, (e2 / u2).sqrt(), (en2 / ene2).sqrt())
}

fn rates(r: &[(f64, f64, f64)]) -> (f64, f64) {
    let (a, b) = (r[0], r[r.len() - 1]);
    let lh = (a.0 / b.0).ln();
    ((a.1 / b.1).ln() / lh, (a.2 / b.2).ln() / lh)
}

#[test]
fn timoshenko_cantilever_converges() {
    for alpha in [0.0, 0.2] {
        let r: Vec<_> = [(17, 5), (33, 9), (49, 13), (65, 17)]
            .iter()
            .map(|&(nx, ny)| run(nx, ny, alpha))
            .collect();
        for x in &r {
            println!(
                "alpha_ir={alpha} h={:.3}: L2 disp {:.3e}, energy {:.3e}",
                x.0, x.1, x.2
            );
        }
        let (rd, re) = rates(&r);
        println!("alpha_ir={alpha}: rates displacement {rd:.2}, energy {re:.2}");
        assert!(
            r.windows(2).all(|w| w[1].1 < w[0].1 && w[1].2 < w[0].2),
            "errors must decrease"
        );
        assert!(rd > 1.7, "displacement rate {rd}");
        assert!(re > 0.95, "energy rate {re}");
        assert!(r[r.len() - 1].1 < 1e-2, "finest displacement error");
    }
}
