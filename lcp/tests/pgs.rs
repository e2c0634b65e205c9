//! Projected Gauss-Seidel / SOR: it reaches its tolerance on SPD problems,
//! and says `max_pivots`, `numerical_failure` or `outside_class` otherwise,
//! never `solved` for an answer that misses the bar.

mod common;

use common::{planted, spd_with_condition, Rng};
use lcpsolve::{Lcp, LcpError, LcpSolver, LcpStatus, Lemke, PgsSettings, ProjectedGaussSeidel};

fn pgs(tolerance: f64, relaxation: f64, max_sweeps: Option<usize>) -> ProjectedGaussSeidel {
    ProjectedGaussSeidel::new(PgsSettings {
        tolerance: Some(tolerance),
        max_sweeps,
        relaxation,
        ..Default::default()
    })
}

#[test]
fn spd_problems_reach_each_tolerance_and_the_answer_is_right() {
    let rng = &mut Rng::new(31);
    let (lcp, z_star) = planted(spd_with_condition(40, 10.0, rng), rng);
    let mut sweeps = Vec::new();
    for tol in [1e-4, 1e-8, 1e-12] {
        for omega in [1.0, 1.3] {
            let sol = pgs(tol, omega, Some(100_000)).solve(&lcp).unwrap();
            assert_eq!(sol.status, LcpStatus::Solved, "tol {tol:e} omega {omega}");
            assert!(sol.residual.natural <= tol);
            // Forward error within cond x tolerance (cond 10, with margin).
            let err = dist(sol.z.as_slice(), z_star.as_slice()) / z_star.amax();
            assert!(err <= 1e3 * tol, "tol {tol:e} omega {omega}: {err:e}");
            if omega == 1.0 {
                sweeps.push(sol.pivots);
            }
        }
    }
    // A tighter tolerance costs more sweeps.
    assert!(sweeps[0] < sweeps[1] && sweeps[1] < sweeps[2], "{sweeps:?}");
}

#[test]
fn the_sweep_limit_is_reported_not_hidden() {
    let rng = &mut Rng::new(32);
    // cond 1e6: Gauss-Seidel converges slowly.
    let (lcp, _) = planted(spd_with_condition(40, 1e6, rng), rng);
    let sol = pgs(1e-12, 1.0, Some(50)).solve(&lcp).unwrap();
    assert_eq!(sol.status, LcpStatus::MaxPivots);
    assert_eq!(sol.pivots, 50);
    assert!(sol.residual.natural > 1e-12);
}

#[test]
fn outside_its_class_it_fails_honestly() {
    // A zero diagonal: no update is defined.
    let skew = Lcp::from_rows(2, &[0.0, 1.0, -1.0, 0.0], &[-1.0, 1.0]).unwrap();
    let sol = pgs(1e-12, 1.0, None).solve(&skew).unwrap();
    assert_eq!(sol.status, LcpStatus::OutsideClass);
    // A P-matrix far from symmetric (Lemke solves it): Gauss-Seidel
    // oscillates or diverges; whatever it reports, it is not `solved`
    // unless the answer meets the bar.
    let p = Lcp::from_rows(2, &[1.0, 4.0, -4.0, 1.0], &[-1.0, -1.0]).unwrap();
    assert!(Lemke::default().solve(&p).unwrap().status.is_solved());
    let sol = pgs(1e-12, 1.0, Some(2000)).solve(&p).unwrap();
    if sol.status.is_solved() {
        assert!(sol.residual.natural <= 1e-12);
    } else {
        assert!(
            matches!(
                sol.status,
                LcpStatus::MaxPivots | LcpStatus::NumericalFailure
            ),
            "{}",
            sol.status
        );
    }
}

#[test]
fn bad_settings_are_errors() {
    let p = Lcp::from_rows(1, &[1.0], &[-1.0]).unwrap();
    for omega in [0.0, 2.0, -1.0, f64::NAN] {
        let e = pgs(1e-12, omega, None).solve(&p).unwrap_err();
        assert!(matches!(
            e,
            LcpError::InvalidSetting {
                field: "relaxation",
                ..
            }
        ));
    }
    for tol in [0.0, 1.0, f64::NAN] {
        assert!(pgs(tol, 1.0, None).solve(&p).is_err());
    }
    assert!(pgs(1e-12, 1.0, Some(0)).solve(&p).is_err());
}

/// `max_i |a_i - b_i|`.
fn dist(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
}

/// `auto`'s last resort: a frictional contact LCP (63 rows, a suspended
/// block held by friction, dumped by `lcrpim run --dump-lcp` from
/// `tests/data/amplitude/hold-and-pull.toml` with `[rpim]
/// contact_subcell_weight = 0.5`) on which every pivoting method fails:
/// block pivoting is inaccurate, Lemke ends on a ray, Dantzig and the QP
/// find it outside their class. Projected Gauss-Seidel solves it, and its
/// answer is certified like the others'. Block pivoting's failure is
/// faer's round-off: the crate's own factorisations (no `faer` feature)
/// solve it, so the fallback is not reached there.
#[test]
#[cfg_attr(
    not(feature = "faer"),
    ignore = "block pivoting with the crate's own factorisations solves it"
)]
fn auto_falls_back_on_projected_gauss_seidel_last() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/contact/hold-and-pull-step3.dat");
    let lcp = lcpsolve::read_siconos(&path).unwrap();
    let report = lcpsolve::solve_lcp_with(&lcp, &lcpsolve::SolveOptions::default()).unwrap();
    let methods: Vec<String> = report
        .attempts
        .iter()
        .map(|a| format!("{} {:?}", a.solver, a.status))
        .collect();
    println!(
        "{methods:?}, residual {:e}",
        report.solution.residual.natural
    );
    assert_eq!(report.solution.status, LcpStatus::Solved, "{methods:?}");
    assert!(report.solution.residual.natural <= 1e-12);
    let (last, before) = report.attempts.split_last().unwrap();
    assert_eq!(last.solver, "pgs", "{methods:?}");
    assert!(before.len() >= 2 && before.iter().all(|a| a.status != LcpStatus::Solved));
    // Checked here on the original data, independently of the method.
    let z = &report.solution.z;
    let w: Vec<f64> = (0..lcp.dim())
        .map(|i| {
            lcp.q()[i]
                + (0..lcp.dim())
                    .map(|j| lcp.m_entry(i, j) * z[j])
                    .sum::<f64>()
        })
        .collect();
    let scale = lcp.q().iter().fold(0.0_f64, |a, b| a.max(b.abs()));
    assert!(z.iter().all(|&x| x >= 0.0));
    assert!(w.iter().all(|&x| x >= -1e-10 * scale));
    assert!(z
        .iter()
        .zip(&w)
        .all(|(a, b)| (a * b).abs() <= 1e-10 * scale * a.max(1.0)));
}
