//! The benches' random families with a planted solution, shared by
//! `accuracy_cost` and `overhead` (`#[path]`), so that both draw the same
//! problems from the same seeds.

use lcpsolve::Lcp;
use nalgebra::{DMatrix, DVector};

use crate::rng::Rng;

/// Each family's name and file stem.
pub const FAMILIES: [(&str, &str); 3] = [
    ("spd", "spd"),
    ("pd+skew", "pdskew"),
    ("p-not-pd", "pnotpd"),
];

/// A random problem of `family` and its planted solution.
pub fn problem(family: &str, n: usize, seed: u64) -> (Lcp, DVector<f64>) {
    let k = FAMILIES.iter().position(|f| f.0 == family).expect("family") as u64;
    let mut rng = Rng(seed ^ ((n as u64) << 32) ^ k);
    let a = rng.matrix(n);
    let mut m = a.transpose() * &a / n as f64 + DMatrix::identity(n, n);
    if family != "spd" {
        let b = rng.matrix(n);
        m += (&b - b.transpose()) / (2.0 * (n as f64).sqrt());
    }
    if family == "p-not-pd" {
        for i in 0..n {
            let s = 10f64.powf(rng.range(-1.5, 1.5));
            m.row_mut(i).scale_mut(s);
        }
    }
    let (z, w) = rng.planted_half(n);
    let q = &w - &m * &z;
    (Lcp::new(m, q).expect("finite data"), z)
}
