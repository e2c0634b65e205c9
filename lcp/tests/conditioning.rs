//! Larger and ill-conditioned P-matrix problems: the shared bar r <= 1e-12
//! holds up to n = 500 with cond(M) = 1e8 (planted solutions of moderate
//! size, so that the attainable residual is not limited by ||z||).

mod common;

use common::{planted, spd_with_condition, Rng};
use lcpsolve::{BlockPivoting, Dantzig, LcpSolver, LcpStatus, Lemke};
use nalgebra::DMatrix;

fn assert_solved(name: &str, lcp: &lcpsolve::Lcp, z_star: &nalgebra::DVector<f64>, cond: f64) {
    for s in [
        &Lemke::default() as &dyn LcpSolver,
        &Dantzig::default(),
        &BlockPivoting::default(),
    ] {
        let sol = s.solve(lcp).unwrap();
        assert_eq!(
            sol.status,
            LcpStatus::Solved,
            "{name} {}: r = {:e}",
            s.name(),
            sol.residual.natural
        );
        // Forward error is bounded by cond * eps (with margin).
        let err = dist(sol.z.as_slice(), z_star.as_slice()) / z_star.amax().max(1.0);
        assert!(
            err <= cond * 1e-13,
            "{name} {}: forward error {err:e}",
            s.name()
        );
    }
}

#[test]
fn spd_n500_cond_1e8() {
    let rng = &mut Rng::new(11);
    let (lcp, z) = planted(spd_with_condition(500, 1e8, rng), rng);
    assert_solved("spd 500", &lcp, &z, 1e8);
}

#[test]
fn nonsymmetric_pd_n300_cond_1e6() {
    let rng = &mut Rng::new(12);
    let s = spd_with_condition(300, 1e6, rng);
    let b = DMatrix::from_fn(300, 300, |_, _| rng.uniform() * 1e-3);
    let m = &s + (&b - b.transpose());
    let (lcp, z) = planted(m, rng);
    assert_solved("nonsym 300", &lcp, &z, 1e7);
}

#[test]
fn spd_sizes_50_to_200() {
    for (seed, n) in [(1, 50), (2, 100), (3, 200)] {
        let rng = &mut Rng::new(seed);
        let (lcp, z) = planted(spd_with_condition(n, 1e4, rng), rng);
        assert_solved(&format!("spd {n}"), &lcp, &z, 1e4);
    }
}

#[test]
fn scaling_the_data_does_not_change_the_outcome() {
    // Tolerances are relative to the data: M and q scaled together by
    // 1e-8 .. 1e8 give the same z.
    let rng = &mut Rng::new(21);
    let (base, z_star) = planted(spd_with_condition(60, 1e3, rng), rng);
    for scale in [1e-8, 1e-3, 1.0, 1e3, 1e8] {
        let lcp = lcpsolve::Lcp::new(base.m_nalgebra() * scale, base.q_nalgebra() * scale).unwrap();
        for s in [
            &Lemke::default() as &dyn LcpSolver,
            &Dantzig::default(),
            &lcpsolve::QpSolver::default(),
        ] {
            let sol = s.solve(&lcp).unwrap();
            assert_eq!(
                sol.status,
                LcpStatus::Solved,
                "scale {scale:e} {}",
                s.name()
            );
            let err = dist(sol.z.as_slice(), z_star.as_slice());
            assert!(err <= 1e-10, "scale {scale:e} {}: {err:e}", s.name());
        }
    }
}

/// `max_i |a_i - b_i|`.
fn dist(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
}
