//! Property tests on random P-matrix problems (unique solution): every
//! method meant for the family solves it to the shared bar, all agree, and
//! for n <= 8 they agree with the enumeration oracle.
//!
//! `PROPTEST_CASES=100000 cargo test --release -p lcp --test properties`
//! runs a long campaign.

mod common;

use common::{cases, p_problem, Family};
use lcpsolve::{
    all_solutions, solve_lcp_with, AutoSolver, BlockPivoting, BlockPivotingSettings, Dantzig, Lcp,
    LcpSolver, LcpStatus, Lemke, Method, QpSolver, SolveOptions,
};
use proptest::prelude::*;

/// Solutions of a P-matrix LCP agree to this, relative to `max(1, ||z||)`.
const AGREEMENT: f64 = 1e-9;

/// `bpp` as `solve_lcp` runs it: Lemke takes over when it stalls.
fn bpp_then_lemke() -> AutoSolver {
    AutoSolver {
        options: SolveOptions {
            solver: Method::Bpp,
            ..Default::default()
        },
    }
}

fn check(lcp: &Lcp, solvers: &[&dyn LcpSolver]) -> Result<(), TestCaseError> {
    // The documented envelope of the bar r <= 1e-12.
    prop_assume!(common::condition(&lcp.m_nalgebra().clone_owned()) <= 1e8);
    let mut answers = Vec::new();
    for s in solvers {
        let sol = s.solve(lcp).unwrap();
        prop_assert_eq!(
            sol.status,
            LcpStatus::Solved,
            "{} r = {:e}",
            s.name(),
            sol.residual.natural
        );
        prop_assert!(sol.residual.natural <= 1e-12);
        answers.push((s.name().to_string(), sol.z));
    }
    let scale = dist(&answers[0].1, &vec![0.0; answers[0].1.len()]).max(1.0);
    for (name, z) in &answers[1..] {
        let d = dist(z.as_slice(), answers[0].1.as_slice()) / scale;
        prop_assert!(d <= AGREEMENT, "{} vs {}: {:e}", name, answers[0].0, d);
    }
    // Block pivoting alone may stop at its iteration limit (Murty's rule is
    // finite on P-matrices but not fast); when it says solved, it is right.
    let alone = BlockPivoting::default().solve(lcp).unwrap();
    if alone.status.is_solved() {
        let d = dist(alone.z.as_slice(), answers[0].1.as_slice()) / scale;
        prop_assert!(d <= AGREEMENT, "bpp alone vs {}: {:e}", answers[0].0, d);
    } else {
        prop_assert!(
            matches!(alone.status, LcpStatus::MaxPivots | LcpStatus::Inaccurate),
            "bpp alone: {}",
            alone.status
        );
    }
    if lcp.dim() <= 8 {
        let oracle = all_solutions(lcp).unwrap();
        prop_assert_eq!(oracle.len(), 1, "a P-matrix LCP has exactly one solution");
        let d = dist(answers[0].1.as_slice(), oracle[0].as_slice()) / scale;
        prop_assert!(d <= AGREEMENT, "oracle: {:e}", d);
    }
    Ok(())
}

/// Warm starts (issue 10): whatever the starting active set (a random
/// guess, its complement, everything, the true one), `bpp` and `auto`
/// give Lemke's answer, certified; the true active set takes block
/// pivoting one factorisation.
fn check_warm_starts(lcp: &Lcp, guess: &[bool]) -> Result<(), TestCaseError> {
    prop_assume!(common::condition(&lcp.m_nalgebra().clone_owned()) <= 1e8);
    let n = lcp.dim();
    let cold = Lemke::default().solve(lcp).unwrap();
    prop_assert!(cold.status.is_solved());
    let scale = dist(&cold.z, &vec![0.0; n]).max(1.0);
    let truth: Vec<bool> = cold.z.iter().map(|&v| v > 0.0).collect();
    let complement: Vec<bool> = guess.iter().map(|b| !b).collect();
    for (what, start) in [
        ("random", guess.to_vec()),
        ("complement", complement),
        ("all", vec![true; n]),
        ("true", truth.clone()),
    ] {
        for method in [Method::Bpp, Method::Auto] {
            let options = SolveOptions {
                solver: method,
                warm_start: Some(start.clone()),
                ..Default::default()
            };
            let sol = solve_lcp_with(lcp, &options).unwrap().solution;
            prop_assert_eq!(sol.status, LcpStatus::Solved, "{} {}", what, method);
            let d = dist(&sol.z, &cold.z) / scale;
            prop_assert!(d <= AGREEMENT, "{} {}: {:e}", what, method, d);
        }
    }
    // Started on the true active set (nondegenerate answers), block
    // pivoting certifies it with its first factorisation.
    let margin = 1e-6 * scale;
    let w = lcp.w_of(&cold.z);
    if (0..n).all(|i| cold.z[i] > margin || w[i] > margin) {
        let warm = BlockPivoting::new(BlockPivotingSettings {
            warm_start: Some(truth),
            ..Default::default()
        })
        .solve(lcp)
        .unwrap();
        prop_assert_eq!(warm.status, LcpStatus::Solved);
        prop_assert_eq!(warm.pivots, 1);
    }
    Ok(())
}

fn warm_case(
    family: Family,
    dims: std::ops::RangeInclusive<usize>,
) -> impl Strategy<Value = (Lcp, Vec<bool>)> {
    p_problem(family, dims).prop_flat_map(|lcp| {
        let n = lcp.dim();
        (Just(lcp), prop::collection::vec(any::<bool>(), n))
    })
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: cases(256),
        max_global_rejects: cases(256).max(1024),
        ..ProptestConfig::default()
    })]

    #[test]
    fn warm_starts_spd((lcp, guess) in warm_case(Family::Spd, 1..=30)) {
        check_warm_starts(&lcp, &guess)?;
    }

    #[test]
    fn warm_starts_nonsymmetric_pd((lcp, guess) in warm_case(Family::NonsymmetricPd, 1..=30)) {
        check_warm_starts(&lcp, &guess)?;
    }

    #[test]
    fn warm_starts_triangular_p((lcp, guess) in warm_case(Family::TriangularP, 2..=20)) {
        check_warm_starts(&lcp, &guess)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: cases(256),
        // The not-PD family rejects its PSD draws (about one in ten).
        max_global_rejects: cases(256).max(1024),
        ..ProptestConfig::default()
    })]

    #[test]
    fn spd_small(lcp in p_problem(Family::Spd, 1..=8)) {
        check(&lcp, &[&Lemke::default(), &Dantzig::default(), &QpSolver::default(), &bpp_then_lemke()])?;
    }

    #[test]
    fn spd_medium(lcp in p_problem(Family::Spd, 9..=40)) {
        check(&lcp, &[&Lemke::default(), &Dantzig::default(), &QpSolver::default(), &bpp_then_lemke()])?;
    }

    #[test]
    fn nonsymmetric_pd_small(lcp in p_problem(Family::NonsymmetricPd, 1..=8)) {
        check(&lcp, &[&Lemke::default(), &Dantzig::default(), &QpSolver::default(), &bpp_then_lemke()])?;
    }

    #[test]
    fn nonsymmetric_pd_medium(lcp in p_problem(Family::NonsymmetricPd, 9..=40)) {
        check(&lcp, &[&Lemke::default(), &Dantzig::default(), &QpSolver::default(), &bpp_then_lemke()])?;
    }

    #[test]
    fn triangular_p_not_pd(lcp in p_problem(Family::TriangularP, 2..=8)) {
        // The family is meant to be outside PD: check that it is, mostly.
        let class = lcpsolve::MatrixClass::of(&lcp);
        prop_assume!(!class.positive_semidefinite);
        check(&lcp, &[&Lemke::default(), &Dantzig::default(), &bpp_then_lemke()])?;
    }

    #[test]
    fn triangular_p_medium(lcp in p_problem(Family::TriangularP, 9..=30)) {
        check(&lcp, &[&Lemke::default(), &Dantzig::default(), &bpp_then_lemke()])?;
    }

    #[test]
    fn dominant_p(lcp in p_problem(Family::DominantP, 1..=30)) {
        check(&lcp, &[&Lemke::default(), &Dantzig::default(), &bpp_then_lemke()])?;
    }
}

/// `max_i |a_i - b_i|`.
fn dist(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
}
