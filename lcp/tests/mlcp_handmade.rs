//! Hand-made mixed and boxed LCPs with known answers, API misuse, and the
//! readers' errors.

use lcpsolve::{
    parse_mlcp, parse_mlcp_with, parse_relay, solve_boxed, solve_lcp, solve_mlcp, BoxedLcp,
    BoxedMethod, BoxedOptions, LcpError, LcpStatus, Mlcp, MlcpMethod, MlcpOptions, ReadLimits,
};

const INF: f64 = f64::INFINITY;

fn solve(p: &Mlcp, method: MlcpMethod) -> lcpsolve::MlcpReport {
    solve_mlcp(
        p,
        &MlcpOptions {
            method,
            ..Default::default()
        },
    )
    .unwrap()
}

#[test]
fn known_answers_per_branch() {
    // m = 0: a linear system 2 u = 4 (no LCP at all).
    let lin = Mlcp::from_blocks(1, 0, &[2.0], &[], &[], &[], &[-4.0], &[]).unwrap();
    let r = solve(&lin, MlcpMethod::Auto);
    assert_eq!(
        (r.status, r.u[0], r.lcp_solver.clone()),
        (LcpStatus::Solved, 2.0, None)
    );
    // n = 0: the LCP of the crate docs, same answer as solve_lcp.
    let lcp = Mlcp::from_blocks(
        0,
        2,
        &[],
        &[],
        &[],
        &[2.0, 1.0, 1.0, 2.0],
        &[],
        &[-5.0, -6.0],
    )
    .unwrap();
    let r = solve(&lcp, MlcpMethod::Auto);
    let want = solve_lcp(2, &[2.0, 1.0, 1.0, 2.0], &[-5.0, -6.0]).unwrap();
    assert_eq!(r.status, LcpStatus::Solved);
    for (a, b) in r.v.iter().zip(&want.solution.z) {
        assert!((a - b).abs() < 1e-15);
    }
    // A = 0, C = [1 1], both contacts pressed: v = (1.5, 0.5), u = -1.5
    // (the example of `solve_mlcp`), by `pivot`; `schur` says it cannot.
    let rigid = Mlcp::from_blocks(
        1,
        2,
        &[0.0],
        &[1.0, 1.0],
        &[1.0, 1.0],
        &[1.0, 0.0, 0.0, 1.0],
        &[-2.0],
        &[0.0, 1.0],
    )
    .unwrap();
    assert_eq!(
        solve(&rigid, MlcpMethod::Schur).status,
        LcpStatus::NumericalFailure
    );
    let r = solve(&rigid, MlcpMethod::Pivot);
    assert_eq!(r.status, LcpStatus::Solved);
    assert_eq!(r.attempts[0].pivot_set, 1);
    // A = 0 and a force no contact can balance (C = [1 1], a = +2 needs
    // v0 + v1 = -2 < 0): no solution; honest, not solved.
    let pull = Mlcp::from_blocks(
        1,
        2,
        &[0.0],
        &[1.0, 1.0],
        &[1.0, 1.0],
        &[1.0, 0.0, 0.0, 1.0],
        &[2.0],
        &[0.0, 1.0],
    )
    .unwrap();
    let r = solve(&pull, MlcpMethod::Auto);
    assert!(!r.status.is_solved(), "{:?}", r.attempts);
    assert!(!r.residual.is_solved());
    // A = 0 and C = 0: no pivot set can make the free block nonsingular.
    let none = Mlcp::from_blocks(1, 1, &[0.0], &[0.0], &[0.0], &[1.0], &[1.0], &[-1.0]).unwrap();
    assert_eq!(
        solve(&none, MlcpMethod::Auto).status,
        LcpStatus::NumericalFailure
    );
}

#[test]
fn boxed_known_answers_per_bound_type() {
    let m = [2.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 2.0];
    // Unbounded: the linear system 2 z = -q.
    let lin = BoxedLcp::from_rows(3, &m, &[-2.0, 4.0, 1.0], &[-INF; 3], &[INF; 3]).unwrap();
    // lo = hi: z fixed whatever w.
    let fixed = BoxedLcp::from_rows(3, &m, &[-2.0, 4.0, 1.0], &[0.5; 3], &[0.5; 3]).unwrap();
    // [-1, 1]: clamped at both ends and free inside.
    let boxed = BoxedLcp::from_rows(3, &m, &[-4.0, 4.0, 1.0], &[-1.0; 3], &[1.0; 3]).unwrap();
    let cases: [(&BoxedLcp, [f64; 3]); 3] = [
        (&lin, [1.0, -2.0, -0.5]),
        (&fixed, [0.5, 0.5, 0.5]),
        (&boxed, [1.0, -1.0, -0.5]),
    ];
    for (p, want) in cases {
        for method in BoxedMethod::ALL {
            let r = solve_boxed(
                p,
                &BoxedOptions {
                    method,
                    ..Default::default()
                },
            )
            .unwrap();
            assert_eq!(r.status, LcpStatus::Solved, "{method}: {:?}", r.attempts);
            for (a, b) in r.z.iter().zip(want) {
                assert!((a - b).abs() < 1e-12, "{method}: {:?} vs {want:?}", r.z);
            }
        }
    }
    // PGS out of sweeps says so.
    let short = BoxedOptions {
        method: BoxedMethod::Pgs,
        pgs: lcpsolve::PgsSettings {
            max_sweeps: Some(1),
            ..Default::default()
        },
        ..Default::default()
    };
    let coupled = BoxedLcp::from_rows(
        2,
        &[2.0, 1.9, 1.9, 2.0],
        &[-1.0, -1.0],
        &[0.0; 2],
        &[INF; 2],
    )
    .unwrap();
    assert_eq!(
        solve_boxed(&coupled, &short).unwrap().status,
        LcpStatus::MaxPivots
    );
}

#[test]
fn bad_problems_are_errors() {
    let e = |r: Result<Mlcp, LcpError>| r.unwrap_err().to_string();
    assert!(e(Mlcp::from_blocks(0, 0, &[], &[], &[], &[], &[], &[])).contains("positive"));
    assert!(e(Mlcp::from_blocks(
        1,
        1,
        &[1.0, 2.0],
        &[1.0],
        &[1.0],
        &[1.0],
        &[0.0],
        &[0.0]
    ))
    .contains("A has 2 entries"));
    assert!(e(Mlcp::from_blocks(
        1,
        1,
        &[1.0],
        &[f64::NAN],
        &[1.0],
        &[1.0],
        &[0.0],
        &[0.0]
    ))
    .contains("C[0]"));
    assert!(e(Mlcp::from_blocks(
        1,
        1,
        &[1.0],
        &[1.0],
        &[1.0],
        &[1.0],
        &[0.0],
        &[INF]
    ))
    .contains("b[0]"));
    assert!(e(Mlcp::from_rows(1, 1, &[1.0; 3], &[0.0; 2])).contains("M has 3"));
    let b = |lo: f64, hi: f64| BoxedLcp::from_rows(1, &[1.0], &[0.0], &[lo], &[hi]);
    assert!(b(1.0, 0.0)
        .unwrap_err()
        .to_string()
        .contains("lo = 1 > hi = 0"));
    assert!(b(INF, INF).is_err());
    assert!(b(-INF, -INF).is_err());
    assert!(b(f64::NAN, 1.0).is_err());
    assert!(b(1.0, 1.0).is_ok() && b(-INF, INF).is_ok());
    assert!(BoxedLcp::from_rows(1, &[INF], &[0.0], &[0.0], &[1.0]).is_err());
    assert!(BoxedLcp::from_rows(0, &[], &[], &[], &[]).is_err());
}

#[test]
fn bad_settings_are_errors_naming_the_field() {
    let p = Mlcp::from_blocks(1, 1, &[1.0], &[0.0], &[0.0], &[1.0], &[0.0], &[-1.0]).unwrap();
    let bad = [
        MlcpOptions {
            tolerance: 0.0,
            ..Default::default()
        },
        MlcpOptions {
            max_condition: f64::NAN,
            ..Default::default()
        },
        MlcpOptions {
            max_condition: 0.5,
            ..Default::default()
        },
    ];
    for (o, field) in bad
        .iter()
        .zip(["tolerance", "max_condition", "max_condition"])
    {
        let e = solve_mlcp(&p, o).unwrap_err().to_string();
        assert!(e.contains(field), "{e}");
    }
    let bp = BoxedLcp::from_rows(1, &[1.0], &[0.0], &[0.0], &[1.0]).unwrap();
    let o = BoxedOptions {
        max_iterations: Some(0),
        ..Default::default()
    };
    assert!(solve_boxed(&bp, &o)
        .unwrap_err()
        .to_string()
        .contains("max_iterations"));
    let o = BoxedOptions {
        tolerance: 2.0,
        ..Default::default()
    };
    assert!(solve_boxed(&bp, &o).is_err());
    assert!("lemke"
        .parse::<MlcpMethod>()
        .unwrap_err()
        .to_string()
        .contains("auto, schur, pivot"));
}

#[test]
fn reader_errors_name_the_line_or_the_field() {
    let err = |text: &str| parse_mlcp(text, "<t>").unwrap_err().to_string();
    // Storage flags.
    assert!(err("0\n0\n1\n1\n").contains("both storage flags are 0"));
    assert!(err("2\n0\n").contains("line 1"));
    // ABCD with a value missing from the first row of A (n = 2).
    let short_a = "0\n1\n2\n0\n1.0\n3.0 4.0\n1.0 2.0\n";
    assert!(err(short_a).contains("line 6"), "{}", err(short_a));
    // (M, q) blocks that do not add up.
    assert!(err("1\n0\n1\n1\n0 1 2\n1 1\n").contains("the equality blocks hold 0 rows"));
    assert!(err("1\n0\n1\n1\n0 3\n").contains("block start 3"));
    assert!(err("1\n0\n1\n1\n0 1 2\n0 1\n1\n").contains("storage type 1"));
    // Both forms given and disagreeing.
    let disagree = "1\n1\n1\n1\n0 1 2\n0 1\n0\n2\n2\n2 2\n1 0\n0 1\n0 0\n2\n1\n0\n0\n0\n0\n";
    assert!(err(disagree).contains("disagree"), "{}", err(disagree));
    // A huge declared size is refused before allocating.
    assert!(err("0\n1\n100000\n100000\n").contains("max_dim"));
    let tight = ReadLimits {
        max_dim: 10,
        ..Default::default()
    };
    let e = parse_mlcp_with("0\n1\n6\n6\n", "<t>", &tight)
        .unwrap_err()
        .to_string();
    assert!(e.contains("max_dim = 10"), "{e}");
    assert!(err("0\n1\n1000\n1000\n1\n").contains("room for at most"));
    // Relay: a NaN bound, a missing ub.
    let r = |text: &str| parse_relay(text, "<r>").unwrap_err().to_string();
    assert!(r("1\n0\n1\n1\n1 1\n1\n0.5\nnan\n1\n").contains("lb[0]"));
    assert!(r("1\n0\n1\n1\n1 1\n1\n0.5\n0\n").contains("ub[0]"));
    assert!(r("2\n0\n2\n2\n2 2\n1 0 0\n1\n").contains("line 6"));
    // Infinite bounds are read.
    let p = parse_relay("1\n0\n1\n1\n1 1\n1\n0.5\n-inf\ninf\n", "<r>").unwrap();
    assert_eq!((p.lo()[0], p.hi()[0]), (-INF, INF));
}

#[test]
fn a_boxed_answer_is_judged_even_where_the_bounds_dwarf_w() {
    // Found by a review (2026-12-25): `z - mid(lo, hi, z - w)` rounded
    // `z - w` to `z` where |z| is 2^53 times |w|, so z = lo = -1e17 with
    // w = -1 (which asks for z = hi) read a residual of 0 and `solved`;
    // and where `M z` overflowed, the NaN of w passed the clamps.
    let zero = [0.0; 1];
    let lo_wrong = BoxedLcp::from_rows(1, &zero, &[-1.0], &[-1e17], &[1e17]).unwrap();
    let r = lcpsolve::BoxedResidual::of(&lo_wrong, &[-1e17]);
    assert!(!r.is_solved(), "{r:?}");
    assert!(lcpsolve::BoxedResidual::of(&lo_wrong, &[1e17]).is_solved());
    let pd = [2.0, 1.0, 1.0, 2.0];
    let huge = BoxedLcp::from_rows(2, &pd, &[-5.0, -6.0], &[-1e308; 2], &[1e308; 2]).unwrap();
    let r = lcpsolve::BoxedResidual::of(&huge, &[-1e308, -1e308]);
    assert!(!r.is_solved(), "{r:?}");
    // Bounds of 1e308 written for "no bound" are no place to start block
    // pivoting: it starts that index free and finds the interior answer.
    let auto = solve_boxed(&huge, &BoxedOptions::default()).unwrap();
    assert!(auto.status.is_solved(), "{:?}", auto.attempts);
    // Every method either solves these (to the true answer) or says not.
    for (p, truth) in [(&lo_wrong, vec![1e17]), (&huge, vec![4.0 / 3.0, 7.0 / 3.0])] {
        for method in BoxedMethod::ALL {
            let report = solve_boxed(
                p,
                &BoxedOptions {
                    method,
                    ..Default::default()
                },
            )
            .unwrap();
            if report.status.is_solved() {
                for (z, t) in report.z.iter().zip(&truth) {
                    assert!(
                        (z - t).abs() <= 1e-10 * t.abs(),
                        "{method:?}: {:?}",
                        report.z
                    );
                }
            }
        }
    }
}

#[test]
fn zero_is_solved_where_its_certificate_says_so() {
    // A = 0 (every pivot set singular) with a = 0, b >= 0: u = 0, v = 0
    // solves it with residual 0, and it was reported numerical_failure
    // (found by a review, 2026-12-25).
    let text = "1\n1\n3\n1\n0 3 4 \n0 1 \n0\n4\n4\n4	4\n0 0 0 -2.0214990389759291 \n0 0 0 1.1011112794669269 \n0 0 0 -1.6833966376990939 \n2.0214990389759291 -1.1011112794669269 1.6833966376990939 6.6153772771814534 \n-0 -0 -0 2.1377117089690891 \n0 0 0 \n0 0 0 \n0 0 0 \n6.6153772771814534 \n2.0214990389759291 \n-1.1011112794669269 \n1.6833966376990939 \n-2.0214990389759291 1.1011112794669269 -1.6833966376990939 \n-0 -0 -0 \n2.1377117089690891 \n";
    let p = parse_mlcp(text, "<a-zero>").unwrap();
    let r = solve_mlcp(&p, &MlcpOptions::default()).unwrap();
    assert!(r.status.is_solved(), "{:?}", r.status);
    assert!(r.residual.natural <= 1e-12, "{:?}", r.residual);
}

#[test]
fn auto_sweeps_a_singular_boxed_problem_the_pivoting_routes_leave() {
    // A review (2026-12-25): a singular M with a bound of -1e6 ended
    // `inaccurate` at 1.6e-10 (block pivoting fails on the singular
    // blocks, the MLCP's shift z = lo + z' loses |lo| eps), and a
    // consistent singular system without bounds `numerical_failure`;
    // projected Gauss-Seidel solves both in a few sweeps.
    let m = [1.0, 1.0, 1.0, 1.0];
    let shifted = BoxedLcp::from_rows(
        2,
        &m,
        &[0.1422219058063769, 0.3127082215441593],
        &[-1e6, -0.5],
        &[0.5, 0.5],
    )
    .unwrap();
    let free = BoxedLcp::from_rows(2, &m, &[-1.0, -1.0], &[-INF; 2], &[INF; 2]).unwrap();
    for p in [&shifted, &free] {
        let r = solve_boxed(p, &BoxedOptions::default()).unwrap();
        assert_eq!(r.status, LcpStatus::Solved, "{:?}", r.attempts);
        assert_eq!(r.method, "pgs");
        assert!(r.residual.natural <= 1e-12, "{:?}", r.residual);
        assert_eq!(r.attempts.len(), 3);
    }
}
