//! Hand-made problems with known answers, API misuse, problems without a
//! solution, degenerate problems and the file format.

mod common;

use lcpsolve::{
    parse_siconos, solve_lcp, solve_lcp_with, to_siconos_dense, to_siconos_sparse_block, Dantzig,
    DantzigSettings, Lcp, LcpError, LcpSolver, LcpStatus, Lemke, LemkeSettings, QpSettings,
    QpSolver, SolveOptions,
};
use nalgebra::{DMatrix, DVector};

fn lcp(n: usize, m: &[f64], q: &[f64]) -> Lcp {
    Lcp::from_rows(n, m, q).unwrap()
}

fn solvers() -> Vec<Box<dyn LcpSolver>> {
    vec![
        Box::new(Lemke::default()),
        Box::new(Dantzig::default()),
        Box::new(QpSolver::default()),
    ]
}

#[test]
#[allow(clippy::type_complexity)] // a table of cases
fn known_answers_for_every_solver() {
    // (what it exercises, n, M row-major, q, z)
    let cases: [(&str, usize, &[f64], &[f64], &[f64]); 5] = [
        (
            "q >= 0: z = 0 without a pivot",
            2,
            &[2.0, 1.0, 1.0, 2.0],
            &[1.0, 0.0],
            &[0.0, 0.0],
        ),
        (
            "all active",
            2,
            &[2.0, 1.0, 1.0, 2.0],
            &[-5.0, -6.0],
            &[4.0 / 3.0, 7.0 / 3.0],
        ),
        (
            "one active",
            2,
            &[2.0, 1.0, 1.0, 2.0],
            &[-2.0, 3.0],
            &[1.0, 0.0],
        ),
        (
            "diagonal",
            3,
            &[1.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 4.0],
            &[-1.0, 1.0, -2.0],
            &[1.0, 0.0, 0.5],
        ),
        (
            "nonsymmetric PD",
            2,
            &[1.0, 1.0, -1.0, 1.0],
            &[-1.0, -1.0],
            &[0.0, 1.0],
        ),
    ];
    for (what, n, m, q, z) in cases {
        let p = lcp(n, m, q);
        for s in solvers() {
            let sol = s.solve(&p).unwrap();
            assert_eq!(sol.status, LcpStatus::Solved, "{what}: {}", s.name());
            let want = DVector::from_column_slice(z);
            assert!(
                dist(sol.z.as_slice(), want.as_slice()) < 1e-12,
                "{what}: {} gave {:?}",
                s.name(),
                sol.z
            );
            assert!(
                dist(sol.w.as_slice(), p.w_of(&sol.z).as_slice())
                    <= 1e-14 * dist(&sol.w, &vec![0.0; sol.w.len()]).max(1.0)
            );
        }
    }
}

#[test]
fn the_doc_example_of_solve_lcp() {
    let r = solve_lcp(2, &[2.0, 1.0, 1.0, 2.0], &[-5.0, -6.0]).unwrap();
    assert_eq!(r.solution.status, LcpStatus::Solved);
    assert_eq!(r.solution.solver, "bpp");
    // Block pivoting went first and was certified: no Cholesky was needed.
    assert!(r.class.is_none());
    assert_eq!(r.attempts.len(), 1);
    let p = lcpsolve::Lcp::from_rows(2, &[2.0, 1.0, 1.0, 2.0], &[-5.0, -6.0]).unwrap();
    let class = lcpsolve::MatrixClass::of(&p);
    assert!(class.p_matrix && class.symmetric);
}

#[test]
fn bad_problems_are_errors_not_panics() {
    let nan = f64::NAN;
    let bad: [(&str, Result<Lcp, LcpError>); 6] = [
        ("empty", Lcp::new(DMatrix::zeros(0, 0), DVector::zeros(0))),
        (
            "not square",
            Lcp::new(DMatrix::zeros(2, 3), DVector::zeros(2)),
        ),
        (
            "q too short",
            Lcp::new(DMatrix::zeros(3, 3), DVector::zeros(2)),
        ),
        (
            "NaN in M",
            Lcp::from_rows(2, &[1.0, nan, 0.0, 1.0], &[0.0, 0.0]),
        ),
        ("inf in q", Lcp::from_rows(1, &[1.0], &[f64::INFINITY])),
        (
            "row-major slice of the wrong length",
            Lcp::from_rows(2, &[1.0, 2.0, 3.0], &[0.0, 0.0]),
        ),
    ];
    for (what, r) in bad {
        let e = r.expect_err(what);
        assert!(matches!(e, LcpError::InvalidProblem(_)), "{what}: {e}");
    }
    assert!(solve_lcp(2, &[1.0; 3], &[0.0; 2]).is_err());
}

#[test]
fn bad_settings_are_errors() {
    let p = lcp(2, &[1.0, 0.0, 0.0, 1.0], &[-1.0, -1.0]);
    let bad_lemke = [
        LemkeSettings {
            cover: Some(vec![1.0]),
            ..Default::default()
        },
        LemkeSettings {
            cover: Some(vec![1.0, 0.0]),
            ..Default::default()
        },
        LemkeSettings {
            cover: Some(vec![1.0, f64::NAN]),
            ..Default::default()
        },
        LemkeSettings {
            max_pivots: Some(0),
            ..Default::default()
        },
        LemkeSettings {
            refactor_every: Some(0),
            ..Default::default()
        },
    ];
    for s in bad_lemke {
        assert!(
            matches!(
                Lemke::new(s.clone()).solve(&p),
                Err(LcpError::InvalidSetting { .. })
            ),
            "{s:?}"
        );
    }
    let d = DantzigSettings {
        max_pivots: Some(0),
        ..Default::default()
    };
    assert!(Dantzig::new(d).solve(&p).is_err());
    for tol in [0.0, -1.0, 2.0, f64::NAN] {
        let s = QpSettings {
            tolerance: tol,
            ..Default::default()
        };
        assert!(QpSolver::new(s).solve(&p).is_err(), "tolerance {tol}");
    }
    assert!("simplex".parse::<lcpsolve::Method>().is_err());
    assert!("newton".parse::<lcpsolve::Method>().is_err());
    // The "solved" tolerance of each method and of solve_lcp: in (0, 1).
    for tol in [0.0, -1e-12, 1.0, f64::NAN, f64::INFINITY] {
        let l = LemkeSettings {
            tolerance: Some(tol),
            ..Default::default()
        };
        assert!(Lemke::new(l).solve(&p).is_err(), "lemke tolerance {tol}");
        let d = DantzigSettings {
            tolerance: Some(tol),
            ..Default::default()
        };
        assert!(
            Dantzig::new(d).solve(&p).is_err(),
            "dantzig tolerance {tol}"
        );
        let o = lcpsolve::SolveOptions {
            tolerance: tol,
            ..Default::default()
        };
        assert!(
            matches!(
                lcpsolve::solve_lcp_with(&p, &o),
                Err(LcpError::InvalidSetting {
                    field: "tolerance",
                    ..
                })
            ),
            "solve_lcp tolerance {tol}"
        );
    }
    let o = lcpsolve::SolveOptions {
        max_pivots: Some(0),
        ..Default::default()
    };
    assert!(matches!(
        lcpsolve::solve_lcp_with(&p, &o),
        Err(LcpError::InvalidSetting {
            field: "max_pivots",
            ..
        })
    ));
}

#[test]
fn the_tolerance_setting_moves_the_bar_both_ways() {
    // The large-z problem below reaches r = 4e-10 at best: inaccurate at
    // the default 1e-12, solved at 1e-9 by every method that finishes.
    let p = lcp(
        3,
        &[1e-6, 3., 0., -3., 1e-6, 5., 0., -5., 1e-6],
        &[-3., 0., 0.],
    );
    for method in [
        lcpsolve::Method::Lemke,
        lcpsolve::Method::Dantzig,
        lcpsolve::Method::Auto,
    ] {
        let strict = lcpsolve::solve_lcp_with(
            &p,
            &lcpsolve::SolveOptions {
                solver: method,
                ..Default::default()
            },
        )
        .unwrap();
        assert_eq!(strict.solution.status, LcpStatus::Inaccurate, "{method}");
        let loose = lcpsolve::solve_lcp_with(
            &p,
            &lcpsolve::SolveOptions {
                solver: method,
                tolerance: 1e-9,
                ..Default::default()
            },
        )
        .unwrap();
        assert_eq!(loose.solution.status, LcpStatus::Solved, "{method}");
        assert!(loose.solution.residual.natural <= 1e-9);
        assert!(loose.solution.residual.natural > 1e-12);
    }
    // A solved problem is not solved at a bar below its residual.
    let q = lcp(2, &[2.0, 1.0, 1.0, 2.0], &[-5.0, -6.0]);
    let sol = Lemke::new(LemkeSettings {
        tolerance: Some(1e-300),
        ..Default::default()
    })
    .solve(&q)
    .unwrap();
    if sol.residual.natural > 1e-300 {
        assert_eq!(sol.status, LcpStatus::Inaccurate);
    } else {
        assert_eq!(sol.status, LcpStatus::Solved);
    }
}

#[test]
fn a_custom_covering_vector_reaches_the_same_answer() {
    let p = lcp(2, &[2.0, 1.0, 1.0, 2.0], &[-5.0, -6.0]);
    let s = Lemke::new(LemkeSettings {
        cover: Some(vec![3.0, 0.5]),
        ..Default::default()
    })
    .solve(&p)
    .unwrap();
    assert_eq!(s.status, LcpStatus::Solved);
    assert!((s.z[0] - 4.0 / 3.0).abs() < 1e-12);
}

#[test]
fn problems_without_a_solution_are_never_reported_solved() {
    // (what, n, M, q): each LCP is infeasible.
    let cases: [(&str, usize, &[f64], &[f64]); 3] = [
        ("w = -z - 1 < 0", 1, &[-1.0], &[-1.0]),
        (
            "PSD (zero) M with q < 0",
            2,
            &[0.0, 0.0, 0.0, 0.0],
            &[-1.0, 1.0],
        ),
        // Siconos 4.4's Lemke reports success here with residual 0.5.
        (
            "skew with negative q",
            2,
            &[0.0, 1.0, -1.0, 0.0],
            &[-1.0, -1.0],
        ),
    ];
    for (what, n, m, q) in cases {
        let p = lcp(n, m, q);
        assert!(
            lcpsolve::all_solutions(&p).unwrap().is_empty(),
            "{what}: the oracle found one"
        );
        let l = Lemke::default().solve(&p).unwrap();
        assert_eq!(l.status, LcpStatus::RayTermination, "{what}");
        for s in solvers() {
            assert!(
                !s.solve(&p).unwrap().status.is_solved(),
                "{what}: {}",
                s.name()
            );
        }
        let r = solve_lcp(n, m, q).unwrap();
        assert!(!r.solution.status.is_solved(), "{what}");
    }
    // The QP proves infeasibility where M is PSD.
    let p = lcp(2, &[0.0, 0.0, 0.0, 0.0], &[-1.0, 1.0]);
    assert_eq!(
        QpSolver::default().solve(&p).unwrap().status,
        LcpStatus::Infeasible
    );
}

#[test]
fn the_pivot_limit_is_reported() {
    let rng = &mut common::Rng::new(7);
    let (p, _) = common::planted(common::spd_with_condition(20, 10.0, rng), rng);
    let s = Lemke::new(LemkeSettings {
        max_pivots: Some(3),
        ..Default::default()
    })
    .solve(&p)
    .unwrap();
    assert_eq!(s.status, LcpStatus::MaxPivots);
    let s = Dantzig::new(DantzigSettings {
        max_pivots: Some(3),
        ..Default::default()
    })
    .solve(&p)
    .unwrap();
    assert_eq!(s.status, LcpStatus::MaxPivots);
}

#[test]
fn dantzig_rejects_a_negative_diagonal() {
    let p = lcp(2, &[-1.0, 0.0, 0.0, 1.0], &[-1.0, -1.0]);
    assert_eq!(
        Dantzig::default().solve(&p).unwrap().status,
        LcpStatus::OutsideClass
    );
}

#[test]
fn degenerate_p_matrix_problems_with_zeros_in_q() {
    // Repeated ratios: q has zeros and equal entries, M has equal rows
    // up to the diagonal.
    let n = 6;
    let m = DMatrix::from_fn(n, n, |i, j| if i == j { 4.0 } else { 1.0 });
    let q = DVector::from_column_slice(&[0.0, -1.0, 0.0, -1.0, 0.0, -1.0]);
    let p = Lcp::new(m, q).unwrap();
    let oracle = lcpsolve::all_solutions(&p).unwrap();
    assert_eq!(oracle.len(), 1);
    for s in solvers() {
        let sol = s.solve(&p).unwrap();
        assert_eq!(sol.status, LcpStatus::Solved, "{}", s.name());
        assert!(
            dist(sol.z.as_slice(), oracle[0].as_slice()) < 1e-12,
            "{}",
            s.name()
        );
    }
}

#[test]
fn files_round_trip_exactly() {
    let rng = &mut common::Rng::new(3);
    let m = DMatrix::from_fn(6, 6, |i, j| {
        if (i / 2) == (j / 2) || i == j + 2 {
            rng.uniform()
        } else {
            0.0
        }
    });
    let p = Lcp::new(m, DVector::from_fn(6, |_, _| rng.uniform())).unwrap();
    assert_eq!(parse_siconos(&to_siconos_dense(&p), "dense").unwrap(), p);
    let block = to_siconos_sparse_block(&p, 2).unwrap();
    assert_eq!(parse_siconos(&block, "block").unwrap(), p);
    assert!(to_siconos_sparse_block(&p, 4).is_err());
}

#[test]
fn malformed_files_name_the_problem() {
    // (what, text, words the message must contain)
    let cases = [
        ("empty", "", "dimension"),
        ("n = 0", "0 0 0 0", "dimension"),
        ("storage 2", "1 2 1 1 1 1 1.0 1.0", "storage"),
        ("sizes disagree", "2 0 2 3 2 2", "columns"),
        ("truncated M", "2 0 2 2 2 2 1 0 0", "needs 6 numbers"),
        ("a word for a number", "1 0 1 1 1 1 x 1.0", "line 1"),
        ("NaN", "1 0 1 1 1 1 NaN 1.0", "not finite"),
        ("q missing", "2 0 2 2 2 2\n1 0\n0 1\n1", "needs 6"),
        (
            "bad block pointer",
            "2 1 2 2 1 1 1 2 2 2 1 0 5 0 0 1 0 0 1 1 1",
            "pointer",
        ),
    ];
    for (what, text, words) in cases {
        let e = parse_siconos(text, "case.dat").expect_err(what).to_string();
        assert!(e.contains("case.dat") && e.contains(words), "{what}: {e}");
    }
}

#[test]
fn residual_is_nan_safe_and_zero_at_a_solution() {
    let p = lcp(2, &[2.0, 1.0, 1.0, 2.0], &[-5.0, -6.0]);
    let r = lcpsolve::Residual::of(&p, &[f64::NAN, 1.0]);
    assert!(!r.is_solved());
    let r = lcpsolve::Residual::of(&p, &[4.0 / 3.0, 7.0 / 3.0]);
    assert!(r.is_solved() && r.natural < 1e-15);
}

#[test]
fn regression_near_singular_gram_matrix_needs_the_careful_pass() {
    // fuzz: a PSD Gram matrix with a zero row; the first pass pivoted on a
    // round-off entry and ended on a false ray (z ~ 1e12).
    let p = lcp(
        6,
        &[
            8.705078125,
            0.0,
            1.8125,
            -0.25,
            0.8115234375,
            -2.375, //
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0, //
            1.8125,
            0.0,
            0.41064453125,
            -0.056640625,
            0.0283203125,
            0.0, //
            -0.25,
            0.0,
            -0.056640625,
            0.0078125,
            -0.00390625,
            0.0, //
            0.8115234375,
            0.0,
            0.0283203125,
            -0.00390625,
            8.67041015625,
            -2.3125, //
            -2.375,
            0.0,
            0.0,
            0.0,
            -2.3125,
            8.00048828125,
        ],
        &[-0.000244140625, 0.062255859375, 0.0, 0.0, 0.0, 0.0],
    );
    let s = Lemke::default().solve(&p).unwrap();
    assert_eq!(s.status, LcpStatus::Solved, "r = {:e}", s.residual.natural);
}

#[test]
fn regression_tiny_blocking_value_is_not_a_tie_with_the_artificial() {
    // fuzz: a triangular P-matrix whose solution has z_6 = 2.2e-10; a tie
    // window scaled by the largest basic value (116) let z0 leave first.
    let p = lcp(
        7,
        &[
            34.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0, //
            1.2548828125,
            31.96075439453125,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0, //
            1.2548828125,
            1.2548828125,
            39.01953125,
            0.0,
            0.0,
            0.0,
            0.0, //
            1.2548828125,
            1.2548828125,
            1.2548828125,
            41.529296875,
            0.0,
            0.0,
            0.0, //
            1.2548828125,
            1.2548828125,
            1.2548828125,
            0.0791015625,
            41.6875,
            0.0,
            0.0, //
            10.2548828125,
            -0.248046875,
            -0.0009765625,
            -0.0009765625,
            1.2490234375,
            57.5078125,
            0.0, //
            0.2490234375,
            0.0,
            -0.150390625,
            -0.10546875,
            -0.0009765625,
            -0.0009765625,
            4.60186767578125,
        ],
        &[8.0234375, -0.0078125, 115.9921875, 1.984375, 0.0, 0.0, 0.0],
    );
    let oracle = lcpsolve::all_solutions(&p).unwrap();
    assert_eq!(oracle.len(), 1);
    for s in solvers().iter().take(2) {
        let sol = s.solve(&p).unwrap();
        assert_eq!(sol.status, LcpStatus::Solved, "{}", s.name());
        assert!(
            dist(sol.z.as_slice(), oracle[0].as_slice()) < 1e-15,
            "{}",
            s.name()
        );
    }
}

#[test]
fn solve_lcp_falls_back_and_reports_every_attempt() {
    let rng = &mut common::Rng::new(5);
    let (p, z_star) = common::planted(common::spd_with_condition(12, 100.0, rng), rng);
    // Block pivoting is tried first on a P-matrix; starve it of iterations,
    // from the empty set (a caller's warm start: no projected-sweep guess,
    // from which one iteration can be enough).
    let options = lcpsolve::SolveOptions {
        bpp: lcpsolve::BlockPivotingSettings {
            max_pivots: Some(1),
            ..Default::default()
        },
        warm_start: Some(vec![false; 12]),
        ..Default::default()
    };
    let r = lcpsolve::solve_lcp_with(&p, &options).unwrap();
    assert_eq!(r.attempts[0].solver, "bpp");
    assert_eq!(r.attempts[0].status, LcpStatus::MaxPivots);
    assert_eq!(r.attempts[1].solver, "lemke");
    assert_eq!(r.solution.solver, "lemke");
    assert_eq!(r.solution.status, LcpStatus::Solved);
    assert!(dist(r.solution.z.as_slice(), z_star.as_slice()) < 1e-12);
}

#[test]
fn the_qp_cross_check_agrees_on_a_psd_problem() {
    let rng = &mut common::Rng::new(6);
    let (p, _) = common::planted(common::spd_with_condition(30, 1e3, rng), rng);
    let options = lcpsolve::SolveOptions {
        cross_check: true,
        ..Default::default()
    };
    let r = lcpsolve::solve_lcp_with(&p, &options).unwrap();
    let c = r.cross_check.expect("M is PSD, so the cross-check runs");
    assert_eq!(c.qp_status, LcpStatus::Solved);
    assert!(c.z_difference < 1e-10, "{}", c.z_difference);
    // Not applicable when M is not PSD.
    let p = lcp(2, &[1.0, 3.0, 0.0, 1.0], &[-1.0, -1.0]);
    let r = lcpsolve::solve_lcp_with(&p, &options).unwrap();
    assert!(r.cross_check.is_none());
    assert!(r.solution.status.is_solved());
}

#[test]
fn regression_a_tiny_sparse_block_file_cannot_allocate_gigabytes() {
    // fuzz (parse): 44 bytes declaring n = 20000 made the reader allocate a
    // 3.2 GB matrix before noticing that the blocks and q are missing.
    let text = "20000 1 20000 20000 0 1 1 20000 20000 2 0 0 0";
    let e = parse_siconos(text, "oom.dat").unwrap_err().to_string();
    assert!(e.contains("need"), "{e}");
}

#[test]
#[allow(clippy::type_complexity)] // a table of cases
fn classification_needs_a_margin_for_definiteness() {
    // (what, n, M, psd, pd, p)
    let cases: [(&str, usize, &[f64], bool, bool, bool); 4] = [
        ("singular PSD", 2, &[1.0, 1.0, 1.0, 1.0], true, false, false),
        ("SPD", 2, &[2.0, 1.0, 1.0, 2.0], true, true, true),
        (
            "triangular P, indefinite symmetric part",
            2,
            &[1.0, 0.0, 5.0, 1.0],
            false,
            false,
            true,
        ),
        (
            "skew: PSD, not P",
            2,
            &[0.0, 1.0, -1.0, 0.0],
            true,
            false,
            false,
        ),
    ];
    for (what, n, m, psd, pd, p) in cases {
        let c = lcpsolve::MatrixClass::of(&lcpsolve::Lcp::from_rows(n, m, &vec![1.0; n]).unwrap());
        assert_eq!(
            (c.positive_semidefinite, c.positive_definite, c.p_matrix),
            (psd, pd, p),
            "{what}"
        );
    }
    // A rank-deficient Gram matrix A^T A whose unshifted Cholesky succeeds
    // in floating point must not be called definite.
    let a = DMatrix::from_row_slice(2, 3, &[1.0, 0.1, 0.3, 0.7, 0.2, 0.9]);
    let c = lcpsolve::MatrixClass::of(
        &lcpsolve::Lcp::new(a.transpose() * &a, DVector::from_element(3, 1.0)).unwrap(),
    );
    assert!(
        c.positive_semidefinite && !c.positive_definite && !c.p_matrix,
        "{c:?}"
    );
}

/// Findings of a review of the crate, each a case that once went wrong.
mod review_regressions {
    use super::*;

    #[test]
    fn nan_anywhere_makes_the_residual_nan() {
        let p = lcp(2, &[1.0, 0.0, 0.0, 1.0], &[0.0, 0.0]);
        let z = [1.0, 0.0];
        let w = [f64::NAN, 0.0];
        let r = lcpsolve::Residual::of_pair(&p, &z, &w);
        assert!(r.natural.is_nan() && r.min_w.is_nan() && !r.is_solved());
        // inf - inf in w: the working-precision w is NaN.
        let p = lcp(
            3,
            &[1e308, -1e308, 0., 1., -1., 0., 0., 0., 1.],
            &[0., -1., 0.],
        );
        let r = lcpsolve::Residual::of(&p, &[10.0, 9.0, 0.0]);
        assert!(!r.is_solved());
    }

    #[test]
    fn an_infeasible_problem_with_tiny_q_is_not_a_lemke_solution_by_ray() {
        // w = -z - 1e-13 < 0 for all z >= 0. When the bar was absolute for
        // ||q|| < 1, z = 0 met it (r = 1e-13); it is relative now (r = 1),
        // and Lemke's path ends on a ray with z0 = 1e-13 > round-off.
        let p = lcp(1, &[-1.0], &[-1e-13]);
        assert_eq!(
            Lemke::default().solve(&p).unwrap().status,
            LcpStatus::RayTermination
        );
    }

    #[test]
    fn badly_scaled_columns_keep_their_pivots() {
        // (what, n, M, q): positive definite or diagonal SPD, cond 1 or
        // tiny entries; a column-relative pivot test dropped real pivots.
        let cases: [(&str, usize, &[f64], &[f64]); 3] = [
            (
                "skew + 1e-14 I",
                2,
                &[1e-14, 1.0, -1.0, 1e-14],
                &[-1.0, -1.0],
            ),
            ("diag(1, 1e-14)", 2, &[1.0, 0.0, 0.0, 1e-14], &[-1.0, -1.0]),
            ("skew + 1e-9 I", 2, &[1e-9, 1.0, -1.0, 1e-9], &[-1.0, -1.0]),
        ];
        for (what, n, m, q) in cases {
            let p = lcp(n, m, q);
            for s in [&Lemke::default() as &dyn LcpSolver, &Dantzig::default()] {
                let sol = s.solve(&p).unwrap();
                // Solved, or at worst an honest failure: never a ray on a P-matrix.
                assert_ne!(
                    sol.status,
                    LcpStatus::RayTermination,
                    "{what}: {}",
                    s.name()
                );
                assert!(
                    sol.status.is_solved(),
                    "{what}: {} gave {}",
                    s.name(),
                    sol.status
                );
            }
        }
    }

    #[test]
    fn the_qp_never_calls_a_p_matrix_problem_infeasible() {
        let p = lcp(2, &[1e-8, 5.0, -5.0, 1e-8], &[-1.0, -1.0]);
        let s = QpSolver::default().solve(&p).unwrap();
        assert_ne!(s.status, LcpStatus::Infeasible);
        let r = solve_lcp(2, &[1e-8, 5.0, -5.0, 1e-8], &[-1.0, -1.0]).unwrap();
        assert!(r.solution.status.is_solved(), "{:?}", r.attempts);
    }

    #[test]
    fn a_zero_matrix_with_nonnegative_q_is_solved_by_every_method() {
        for q in [[1.0], [0.0]] {
            let p = lcp(1, &[0.0], &q);
            for s in solvers() {
                let sol = s.solve(&p).unwrap();
                assert_eq!(sol.status, LcpStatus::Solved, "{}", s.name());
                assert_eq!(sol.z[0], 0.0);
            }
        }
    }

    #[test]
    fn an_overflowing_size_is_an_error() {
        assert!(Lcp::from_rows(1usize << 32, &[], &[1.0]).is_err());
        assert!(solve_lcp(1usize << 33, &[], &[]).is_err());
    }

    #[test]
    fn a_huge_block_count_is_an_error_not_an_abort() {
        let text =
            "2 1 2 2 1000000000000000000 1 1 2 2 2 1000000000000000000 0 1000000000000000000";
        assert!(parse_siconos(text, "huge.dat").is_err());
    }

    #[test]
    fn an_uneven_nonsymmetric_block_file_is_read_column_major() {
        // M = [[1, 2, 3], [4, 5, 6], [7, 8, 9]] in blocks of sizes 1 and 2:
        // block (0,0) = [1]; (0,1) = [2 3]; (1,0) = [4; 7]; (1,1) = [[5,6],[8,9]].
        let text = "3\n1\n3\n3\n4\n2 2\n1 3\n1 3\n3 4\n0 2 4\n0 1 0 1\n\
                    0\n1\n1\n2 3\n2\n4 7\n3\n5 8 6 9\n\
                    -1 -2 -3\n";
        let p = parse_siconos(text, "uneven.dat").unwrap();
        let want = DMatrix::from_row_slice(3, 3, &[1., 2., 3., 4., 5., 6., 7., 8., 9.]);
        assert_eq!(p.m_nalgebra(), want);
        assert_eq!(p.q(), &[-1.0, -2.0, -3.0]);
    }

    #[test]
    fn an_all_zero_block_file_follows_siconos() {
        let p = Lcp::new(
            DMatrix::zeros(2, 2),
            DVector::from_column_slice(&[1.0, 2.0]),
        )
        .unwrap();
        let text = to_siconos_sparse_block(&p, 1).unwrap();
        assert_eq!(text, "2\n1\n2\n2\n0\n1e0 2e0\n");
        assert_eq!(parse_siconos(&text, "zero.dat").unwrap(), p);
    }

    #[test]
    fn settings_of_methods_that_do_not_run_are_still_checked() {
        let p = lcp(2, &[2.0, 1.0, 1.0, 2.0], &[-5.0, -6.0]);
        let options = lcpsolve::SolveOptions {
            lemke: LemkeSettings {
                cover: Some(vec![1.0]),
                ..Default::default()
            },
            ..Default::default()
        };
        assert!(lcpsolve::solve_lcp_with(&p, &options).is_err());
        let d = DantzigSettings {
            refactor_every: Some(0),
            ..Default::default()
        };
        assert!(Dantzig::new(d).solve(&p).is_err());
        let q = QpSettings {
            max_iterations: 0,
            ..Default::default()
        };
        assert!(QpSolver::new(q).solve(&p).is_err());
    }

    #[test]
    fn the_second_pass_respects_the_pivot_budget() {
        let p = lcp(2, &[1e-14, 1.0, -1.0, 1e-14], &[-1.0, -1.0]);
        let s = Lemke::new(LemkeSettings {
            max_pivots: Some(2),
            ..Default::default()
        })
        .solve(&p)
        .unwrap();
        assert!(s.pivots <= 2, "{}", s.pivots);
    }
}

#[test]
fn regression_a_large_z_cannot_pass_the_bar_by_rounding() {
    // Review: PD, cond 5.8e6, z ~ 2e6. In exact arithmetic even the
    // correctly rounded solution has r = 4e-10, but a working-precision w
    // gave r = 0 and `Solved`. The bar is out of reach: say so.
    let p = lcp(
        3,
        &[1e-6, 3., 0., -3., 1e-6, 5., 0., -5., 1e-6],
        &[-3., 0., 0.],
    );
    for s in solvers() {
        let sol = s.solve(&p).unwrap();
        assert_eq!(
            sol.status,
            LcpStatus::Inaccurate,
            "{} r = {:e}",
            s.name(),
            sol.residual.natural
        );
        assert!(
            sol.residual.natural < 1e-8,
            "{}: {:e}",
            s.name(),
            sol.residual.natural
        );
    }
}

#[test]
fn every_registered_method_runs_through_solve_lcp_with() {
    // Each name of the registry selects exactly that method (auto: the first
    // method proven for a P-matrix, block pivoting).
    let p = lcp(2, &[2.0, 1.0, 1.0, 2.0], &[-5.0, -6.0]);
    for method in lcpsolve::Method::ALL {
        let options = lcpsolve::SolveOptions {
            solver: method,
            ..Default::default()
        };
        let r = lcpsolve::solve_lcp_with(&p, &options).unwrap();
        assert!(r.solution.status.is_solved(), "{method}");
        let want = if method == lcpsolve::Method::Auto {
            "bpp"
        } else {
            method.name()
        };
        assert_eq!(r.solution.solver, want);
        assert_eq!(
            method.solver().solve(&p).unwrap().z,
            r.solution.z,
            "{method}"
        );
    }
}

#[test]
fn enumerate_by_name_is_refused_beyond_its_dimension() {
    let n = lcpsolve::MAX_ENUMERATION_DIM + 1;
    let p = Lcp::new(DMatrix::identity(n, n), DVector::from_element(n, -1.0)).unwrap();
    let options = lcpsolve::SolveOptions {
        solver: lcpsolve::Method::Enumerate,
        ..Default::default()
    };
    let e = lcpsolve::solve_lcp_with(&p, &options).unwrap_err();
    assert!(
        matches!(e, LcpError::InvalidSetting { field: "n", .. }),
        "{e}"
    );
    // auto does not try enumeration there, and solves it.
    let options = lcpsolve::SolveOptions::default();
    assert!(lcpsolve::solve_lcp_with(&p, &options)
        .unwrap()
        .solution
        .status
        .is_solved());
}

/// `max_i |a_i - b_i|`.
fn dist(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
}

/// `auto` tries block pivoting first on a P-matrix that it cannot prove P
/// without a factorisation (not PD, not dominant, not triangular), and
/// needs no classification when that answer is certified.
#[test]
fn auto_tries_block_pivoting_first_on_a_p_matrix_that_is_not_pd() {
    // det = 0.6, positive diagonal: P; (M + M^T)/2 has det 1 - 2.05^2 < 0.
    let p = lcp(2, &[1.0, 4.0, 0.1, 1.0], &[-1.0, -1.0]);
    let class = lcpsolve::MatrixClass::of(&p);
    assert!(!class.positive_semidefinite && !class.p_matrix);
    let r = solve_lcp_with(&p, &SolveOptions::default()).unwrap();
    assert_eq!(r.solution.status, LcpStatus::Solved);
    assert_eq!(r.solution.solver, "bpp");
    assert!(r.class.is_none());
    // Asked for, the class is there and the answer the same.
    let classified = solve_lcp_with(
        &p,
        &SolveOptions {
            classify: true,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(classified.class, Some(class));
    assert_eq!(classified.solution.z, r.solution.z);
}

/// Every 2 x 2 principal minor positive but det < 0: not P, not PSD, so
/// block pivoting goes first without Murty's pivots; where it does not
/// certify an answer, the classification runs and Lemke follows.
#[test]
fn a_stalled_first_attempt_is_followed_by_the_classified_order() {
    let m = [1.0, -2.0, 0.0, 0.0, 1.0, -2.0, -2.0, 0.0, 1.0];
    let mut stalled = 0;
    for (k, q) in [
        [-1.0, -1.0, -1.0],
        [1.0, -1.0, -1.0],
        [-1.0, 1.0, -1.0],
        [-1.0, -1.0, 1.0],
        [-1.0, 2.0, 3.0],
        [-3.0, -1.0, 2.0],
    ]
    .iter()
    .enumerate()
    {
        let p = lcp(3, &m, q);
        let r = solve_lcp_with(&p, &SolveOptions::default()).unwrap();
        // Block pivoting from the projected-sweep guess (when there is
        // one), then from the empty set when that fails.
        let bpp_attempts = r.attempts.iter().take_while(|a| a.solver == "bpp").count();
        assert!(
            (1..=2).contains(&bpp_attempts),
            "case {k}: {:?}",
            r.attempts
        );
        if r.attempts[bpp_attempts - 1].status.is_solved() {
            assert_eq!(r.attempts.len(), bpp_attempts, "case {k}");
            assert!(r.class.is_none(), "case {k}");
        } else {
            stalled += 1;
            let class = r.class.expect("classified after the failed attempt");
            assert!(!class.p_matrix && !class.positive_semidefinite, "case {k}");
            assert_eq!(
                r.attempts[bpp_attempts].solver, "lemke",
                "case {k}: {:?}",
                r.attempts
            );
        }
        println!(
            "case {k}: {:?}",
            r.attempts
                .iter()
                .map(|a| (&a.solver, a.status, a.pivots))
                .collect::<Vec<_>>()
        );
    }
    assert!(stalled > 0, "no case exercised the fallback");
}

#[test]
fn a_row_that_no_z_can_raise_is_infeasible_up_front() {
    // M = 0, q = -1 (issue 23, item 8): 3.4 s and `inaccurate` at n = 1000
    // before the O(n^2) screen.
    let n = 1000;
    let p = lcp(n, &vec![0.0; n * n], &vec![-1.0; n]);
    let t = std::time::Instant::now();
    let report = solve_lcp_with(&p, &SolveOptions::default()).unwrap();
    assert!(
        t.elapsed() < std::time::Duration::from_millis(500),
        "{:?}",
        t.elapsed()
    );
    assert_eq!(report.solution.status, LcpStatus::Infeasible);
    assert_eq!(report.solution.solver, lcpsolve::INFEASIBLE_SCREEN);
    // The rows the screen looks for, case by case (row 1 of a 3 x 3).
    // (what, row 1 of M, q_1, infeasible)
    let cases: [(&str, [f64; 3], f64, bool); 5] = [
        ("zero row, q < 0", [0.0, 0.0, 0.0], -1.0, true),
        ("nonpositive row, q < 0", [-1.0, 0.0, -3.0], -1.0, true),
        (
            "one positive entry can raise it",
            [-1.0, 1e-300, -3.0],
            -1.0,
            false,
        ),
        ("q = 0 is met by z = 0", [-1.0, 0.0, 0.0], 0.0, false),
        ("positive diagonal", [0.0, 2.0, 0.0], -1.0, false),
    ];
    for (what, row, q1, infeasible) in cases {
        let m = [1.0, 0.0, 0.0, row[0], row[1], row[2], 0.0, 0.0, 1.0];
        let p = lcp(3, &m, &[1.0, q1, 1.0]);
        let found = lcpsolve::infeasible_row(&p);
        assert_eq!(found, infeasible.then_some(1), "{what}");
        // The oracle: no complementary basis solves an infeasible one.
        if infeasible {
            assert!(lcpsolve::all_solutions(&p).unwrap().is_empty(), "{what}");
        }
    }
}

#[test]
fn the_strongest_status_an_attempt_proved_is_reported() {
    // M = [[1, -1], [-1, 1]] (PSD), q = (-1, -1): w_1 + w_2 = -2 for every
    // z, so infeasible; every row has a positive entry (the screen cannot
    // tell). Lemke ends on a ray, the QP proves infeasibility.
    let p = lcp(2, &[1.0, -1.0, -1.0, 1.0], &[-1.0, -1.0]);
    assert_eq!(lcpsolve::infeasible_row(&p), None);
    let report = solve_lcp_with(&p, &SolveOptions::default()).unwrap();
    assert!(report
        .attempts
        .iter()
        .any(|a| a.solver == "qp" && a.status == LcpStatus::Infeasible));
    assert_eq!(report.solution.status, LcpStatus::Infeasible);
}

#[test]
fn auto_enumerates_up_to_n_16_when_every_other_method_fails() {
    // Found by a review (2026-12-25): auto ended max_pivots here, enumeration
    // being its fallback only to n = 12.
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/review/nonnegative-n16.dat"
    );
    let lcp = lcpsolve::read_siconos(std::path::Path::new(path)).unwrap();
    assert_eq!(lcp.dim(), 16);
    let report = lcpsolve::solve_lcp_with(&lcp, &lcpsolve::SolveOptions::default()).unwrap();
    let s = &report.solution;
    assert!(s.status.is_solved(), "{:?}", report.attempts);
    assert_eq!(s.solver, "enumerate");
    assert!(s.residual.natural <= 1e-12);
}
