//! Murty's problem (Murty 1978; Cottle, Pang and Stone Sec. 6.10): Lemke
//! with the covering vector e walks through every one of the 2^n
//! complementary bases. M = I + 2 x (strict upper triangle), and
//! `q_i = -(2^n - 2^(i-1))`, i = 1..n (zero-based: `-(2^n - 2^i)`). Our
//! pivot count includes the first pivot (z0 enters), so Lemke takes
//! exactly 2^n pivots: 2^n - 1 complementary pivots after the first.
//!
//! The pivot count is the proof that the path was followed exactly: one
//! pivot lost to drift in `B^-1` (the periodic refactorisation is what keeps
//! it exact) would end the walk on another basis or at another count.

use lcpsolve::{
    solve_lcp_with, Lcp, LcpSolver, LcpStatus, Lemke, LemkeSettings, Method, SolveOptions,
};
use nalgebra::{DMatrix, DVector};

fn murty(n: usize) -> Lcp {
    let m = DMatrix::from_fn(n, n, |i, j| match j.cmp(&i) {
        std::cmp::Ordering::Greater => 2.0,
        std::cmp::Ordering::Equal => 1.0,
        std::cmp::Ordering::Less => 0.0,
    });
    let two_n = (1u64 << n) as f64;
    let q = DVector::from_fn(n, |i, _| -(two_n - (1u64 << i) as f64));
    Lcp::new(m, q).unwrap()
}

/// The unique solution by back substitution (M is upper triangular with a
/// unit diagonal, all values are integers below 2^n: exact in f64).
fn murty_solution(lcp: &Lcp) -> DVector<f64> {
    let n = lcp.dim();
    let mut z = DVector::zeros(n);
    for i in (0..n).rev() {
        let s: f64 = lcp.q()[i] + (i + 1..n).map(|j| lcp.m_entry(i, j) * z[j]).sum::<f64>();
        z[i] = (-s).max(0.0);
    }
    z
}

fn lemke_with_limit(max_pivots: usize) -> Lemke {
    Lemke::new(LemkeSettings {
        max_pivots: Some(max_pivots),
        ..Default::default()
    })
}

fn assert_exact_walk(n: usize) {
    let p = murty(n);
    let z_star = murty_solution(&p);
    // The solution is 2^(n-1) e_n.
    assert_eq!(z_star[n - 1], (1u64 << (n - 1)) as f64);
    let t0 = std::time::Instant::now();
    let sol = lemke_with_limit(1 << (n + 1)).solve(&p).unwrap();
    let seconds = t0.elapsed().as_secs_f64();
    assert_eq!(sol.status, LcpStatus::Solved, "n = {n}");
    assert_eq!(sol.pivots, 1 << n, "n = {n}: the path was not followed");
    assert!(sol.residual.natural <= 1e-12, "{:e}", sol.residual.natural);
    assert_eq!(sol.z.as_slice(), z_star.as_slice(), "n = {n}");
    println!(
        "murty n = {n}: {} pivots in {:.1} ms, {:.3} us per pivot",
        sol.pivots,
        seconds * 1e3,
        seconds * 1e6 / sol.pivots as f64
    );
}

#[test]
fn lemke_walks_all_small_murty_paths_exactly() {
    for n in 1..=12 {
        assert_exact_walk(n);
    }
}

#[test]
fn lemke_solves_murty_n16_in_two_to_the_n_pivots() {
    assert_exact_walk(16);
}

#[test]
fn lemke_solves_murty_n20_in_a_million_pivots_without_drift() {
    // 1 048 576 pivots, 10^4 refactorisations; under a second in release.
    assert_exact_walk(20);
}

#[test]
fn the_default_pivot_limit_stops_murty_at_n12_and_the_setting_lifts_it() {
    let p = murty(12);
    // 4096 pivots > 50 * 12 + 1000.
    let capped = Lemke::default().solve(&p).unwrap();
    assert_eq!(capped.status, LcpStatus::MaxPivots);
    assert_eq!(capped.pivots, 50 * 12 + 1000);
    // The same limit through SolveOptions, for Lemke by name.
    let options = SolveOptions {
        solver: Method::Lemke,
        max_pivots: Some(4096),
        ..Default::default()
    };
    let report = solve_lcp_with(&p, &options).unwrap();
    assert_eq!(report.solution.status, LcpStatus::Solved);
    assert_eq!(report.solution.pivots, 4096);
    // One pivot short: the limit is exact and honest.
    let options = SolveOptions {
        max_pivots: Some(4095),
        ..options
    };
    let report = solve_lcp_with(&p, &options).unwrap();
    assert_eq!(report.solution.status, LcpStatus::MaxPivots);
    assert_eq!(report.solution.pivots, 4095);
}
