//! A force-controlled rigid body's MLCP at growing sizes: `A = 0`, C (n x m)
//! random, `D = C^T`, B SPD (`G G^T / m + 0.1 I`), a and b random; prints
//! the status, method, residuals, wall-clock seconds and attempts of
//! `solve_mlcp` with default options.
//! `cargo run --release -p lcpsolve --example mlcp_rigid_scaling`
use lcpsolve::{solve_mlcp, Mlcp, MlcpOptions};

fn main() {
    for &(n, m) in &[(3usize, 100usize), (6, 400), (6, 1000)] {
        let mut s = 12345u64;
        let mut rnd = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s % 10000) as f64 / 5000.0 - 1.0
        };
        let c: Vec<f64> = (0..n * m).map(|_| rnd()).collect();
        let g: Vec<f64> = (0..m * m).map(|_| rnd()).collect();
        let mut b = vec![0.0; m * m];
        for i in 0..m {
            for j in 0..m {
                let acc: f64 = (0..m).map(|k| g[i * m + k] * g[j * m + k]).sum();
                b[i * m + j] = acc / m as f64 + if i == j { 0.1 } else { 0.0 };
            }
        }
        let d: Vec<f64> = (0..m * n).map(|k| c[(k % n) * m + k / n]).collect();
        let a = vec![0.0; n * n];
        let av: Vec<f64> = (0..n).map(|_| rnd()).collect();
        let bv: Vec<f64> = (0..m).map(|_| rnd()).collect();
        let p = Mlcp::from_blocks(n, m, &a, &c, &d, &b, &av, &bv).expect("finite data");
        let t = std::time::Instant::now();
        let r = solve_mlcp(&p, &MlcpOptions::default()).expect("valid options");
        let attempts: Vec<_> = r
            .attempts
            .iter()
            .map(|a| (a.method.as_str(), a.pivot_set, a.status.as_str()))
            .collect();
        println!(
            "n={n} m={m} {} by {} (LCP: {:?}) r={:.2e} row-relative={:.2e} {:.3} s {attempts:?}",
            r.status,
            r.method,
            r.lcp_solver,
            r.residual.natural,
            r.residual.row_relative,
            t.elapsed().as_secs_f64()
        );
    }
}
