//! Scale invariance: the same problem scaled by positive diagonal matrices
//! (`LCP(D1 q, D1 M D2)` has the solution `D2^-1 z`) and by 1e+-150 gives
//! the same z to 1e-10 relative through `solve_lcp_with`, for every method,
//! or an honest non-solved status. Lemke (proven for every P-matrix),
//! `bpp` (Lemke its fallback) and `auto` must solve every case, so the test
//! cannot pass by giving up.

mod common;

use common::{build_matrix, planted, spd_with_condition, Family, Rng};
use lcpsolve::{solve_lcp_with, Lcp, LcpStatus, Method, SolveOptions};
use nalgebra::{DMatrix, DVector};

/// Agreement of z with the known solution, relative to `||z*||_inf`.
const SAME_Z: f64 = 1e-10;

fn random_p_problem(family: Family, n: usize, rng: &mut Rng) -> (Lcp, DVector<f64>) {
    let raw: Vec<f64> = (0..2 * n * n + n).map(|_| rng.uniform()).collect();
    let m = build_matrix(family, n, &raw, rng.next_u64());
    planted(m, rng)
}

/// A positive diagonal with entries 10^u, u uniform in [-spread, spread].
fn diagonal(n: usize, spread: f64, rng: &mut Rng) -> DVector<f64> {
    DVector::from_fn(n, |_, _| 10f64.powf(spread * rng.uniform()))
}

/// Solves `lcp` by `method`; a `Solved` answer, mapped back to the base
/// problem by `back`, must equal `z_star` to [`SAME_Z`]. Returns the status.
fn check(
    what: &str,
    lcp: &Lcp,
    method: Method,
    z_star: &DVector<f64>,
    back: impl Fn(&DVector<f64>) -> DVector<f64>,
) -> LcpStatus {
    let options = SolveOptions {
        solver: method,
        ..Default::default()
    };
    let report = solve_lcp_with(lcp, &options).unwrap();
    let s = &report.solution;
    if s.status.is_solved() {
        let z = back(&DVector::from_column_slice(&s.z));
        let err = dist(z.as_slice(), z_star.as_slice()) / z_star.amax();
        assert!(
            err <= SAME_Z,
            "{what} {method} ({}): solved with r = {:e} but z is off by {err:e}",
            s.solver,
            s.residual.natural
        );
        assert!(s.residual.natural <= 1e-12);
        if let Some(r) = report.residual_equilibrated {
            assert!(r <= 1e-12, "{what} {method}: equilibrated r = {r:e}");
        }
    }
    s.status
}

fn must_solve(what: &str, method: Method, status: LcpStatus) {
    // Bpp has Lemke as its fallback in solve_lcp_with.
    if matches!(method, Method::Auto | Method::Lemke | Method::Bpp) {
        assert_eq!(status, LcpStatus::Solved, "{what} {method}");
    }
}

#[test]
fn diagonal_and_extreme_scalings_give_the_same_z_for_every_method() {
    let rng = &mut Rng::new(20_261_216);
    let families = [
        Family::Spd,
        Family::NonsymmetricPd,
        Family::TriangularP,
        Family::DominantP,
    ];
    for family in families {
        for n in [5, 12, 30] {
            let (base, z_star) = random_p_problem(family, n, rng);
            let d1 = diagonal(n, 6.0, rng);
            let d2 = diagonal(n, 6.0, rng);
            let m = &base.m_nalgebra().clone_owned();
            let q = &base.q_nalgebra().clone_owned();
            let cases: Vec<(String, Lcp, DVector<f64>, f64)> = vec![
                // (what, problem, D2 (z = D2 z'), z scale)
                (
                    "as given".into(),
                    base.clone(),
                    DVector::from_element(n, 1.0),
                    1.0,
                ),
                (
                    "M, q x 1e-150".into(),
                    Lcp::new(m * 1e-150, q * 1e-150).unwrap(),
                    DVector::from_element(n, 1.0),
                    1.0,
                ),
                (
                    "M, q x 1e+150".into(),
                    Lcp::new(m * 1e150, q * 1e150).unwrap(),
                    DVector::from_element(n, 1.0),
                    1.0,
                ),
                (
                    "q x 1e-150".into(),
                    Lcp::new(m.clone(), q * 1e-150).unwrap(),
                    DVector::from_element(n, 1.0),
                    1e-150,
                ),
                (
                    "D1 M D2, D1 q".into(),
                    Lcp::new(
                        DMatrix::from_diagonal(&d1) * m * DMatrix::from_diagonal(&d2),
                        q.component_mul(&d1),
                    )
                    .unwrap(),
                    d2.clone(),
                    1.0,
                ),
                (
                    "D1 M D2 x 1e-150, D1 q x 1e-150".into(),
                    Lcp::new(
                        DMatrix::from_diagonal(&d1) * m * DMatrix::from_diagonal(&d2) * 1e-150,
                        q.component_mul(&d1) * 1e-150,
                    )
                    .unwrap(),
                    d2.clone(),
                    1.0,
                ),
            ];
            let mut methods = vec![
                Method::Auto,
                Method::Lemke,
                Method::Dantzig,
                Method::Qp,
                Method::Bpp,
            ];
            if n <= 12 {
                methods.push(Method::Enumerate);
            }
            for (what, lcp, d2, z_scale) in &cases {
                let what = format!("{family:?} n = {n}, {what}:");
                for &method in &methods {
                    // z of the base problem = D2 z' / z_scale.
                    let back = |z: &DVector<f64>| z.component_mul(d2) / *z_scale;
                    let status = check(&what, lcp, method, &z_star, back);
                    must_solve(&what, method, status);
                }
            }
        }
    }
}

#[test]
fn tiny_data_are_not_solved_by_z_near_zero() {
    // Issue 10: data scaled by 1e-150 were "solved" by z near 0 (forward
    // error 0.96), the bar being absolute for ||q|| < 1. z = 0 now has
    // r = 1 and every method finds the real solution.
    let rng = &mut Rng::new(7);
    let (base, z_star) = random_p_problem(Family::Spd, 20, rng);
    let tiny = Lcp::new(base.m_nalgebra() * 1e-150, base.q_nalgebra() * 1e-150).unwrap();
    let zero = lcpsolve::Residual::of(&tiny, &[0.0; 20]);
    assert!(zero.natural > 0.1, "{:e}", zero.natural);
    for method in [
        Method::Auto,
        Method::Lemke,
        Method::Dantzig,
        Method::Qp,
        Method::Bpp,
    ] {
        let status = check("tiny", &tiny, method, &z_star, |z| z.clone());
        assert_eq!(status, LcpStatus::Solved, "{method}");
    }
}

#[test]
fn a_row_scaled_p_matrix_with_cond_1e14_is_solved_accurately_or_not_at_all() {
    // Issue 10: M = D S, S SPD with cond 1e2 and D spanning 1e14; Dantzig
    // once reported `solved` with r = 1.5e-13 and forward error 0.94. The
    // equilibrated problem is well conditioned: every method that says
    // solved is right, and auto and Lemke say so. (Measured: without
    // equilibration, Lemke here says `solved`, r = 1.5e-15, with forward
    // error 4.8e-3; with it, r = 2.3e-16 and forward error 1.9e-15.)
    let n = 60;
    let rng = &mut Rng::new(1414);
    let s = spd_with_condition(n, 1e2, rng);
    let d = DVector::from_fn(n, |i, _| {
        10f64.powf(-7.0 + 14.0 * i as f64 / (n - 1) as f64)
    });
    let m = DMatrix::from_diagonal(&d) * s;
    assert!(common::condition(&m) > 1e13);
    let (lcp, z_star) = planted(m, rng);
    for method in [
        Method::Auto,
        Method::Lemke,
        Method::Dantzig,
        Method::Qp,
        Method::Bpp,
    ] {
        let status = check("row-scaled", &lcp, method, &z_star, |z| z.clone());
        must_solve("row-scaled", method, status);
    }
    let report = solve_lcp_with(&lcp, &SolveOptions::default()).unwrap();
    assert!(report.equilibrated);
}

#[test]
fn an_spd_matrix_with_one_huge_diagonal_entry_is_not_called_infeasible() {
    // Issue 10: SPD with M_00 = 1e12 and a unique solution; the QP said
    // `infeasible` (--cross-check showed a z difference of 1.0).
    let n = 30;
    let rng = &mut Rng::new(1212);
    let mut m = spd_with_condition(n, 10.0, rng);
    m[(0, 0)] = 1e12;
    let (lcp, z_star) = planted(m, rng);
    for method in [
        Method::Auto,
        Method::Lemke,
        Method::Dantzig,
        Method::Qp,
        Method::Bpp,
    ] {
        let status = check("huge diagonal", &lcp, method, &z_star, |z| z.clone());
        assert_ne!(status, LcpStatus::Infeasible, "{method}");
        assert_eq!(status, LcpStatus::Solved, "{method}");
    }
    let options = SolveOptions {
        cross_check: true,
        ..Default::default()
    };
    let c = solve_lcp_with(&lcp, &options).unwrap().cross_check.unwrap();
    assert_eq!(c.qp_status, LcpStatus::Solved);
    assert!(c.z_difference <= SAME_Z, "{:e}", c.z_difference);
}

/// `max_i |a_i - b_i|`.
fn dist(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
}

#[test]
fn a_scaling_that_would_overflow_leaves_the_problem_as_given() {
    // Equilibration raised the row of 1e-300 by 2^996 and its q = -1e10
    // past the largest double, and every method panicked ("scaling by
    // powers of 2 keeps the data finite"). The solution needs z_1 = 1e310,
    // which no double holds: an honest non-solved status, no panic.
    let m = DMatrix::from_row_slice(2, 2, &[1e-300, 0.0, 1.0, 0.0]);
    let lcp = Lcp::new(m, DVector::from_vec(vec![-1e10, -1.0])).unwrap();
    for method in [
        Method::Auto,
        Method::Lemke,
        Method::Dantzig,
        Method::Bpp,
        Method::Pgs,
    ] {
        let options = SolveOptions {
            solver: method,
            ..Default::default()
        };
        let report = solve_lcp_with(&lcp, &options).unwrap();
        assert!(
            !report.solution.status.is_solved(),
            "{method:?}: {:?}",
            report.solution
        );
    }
}
