//! The Siconos numerics LCP test problems (Apache-2.0, copied byte for byte
//! into `tests/data/siconos/`; see `tests/data/README.md`).

use std::path::PathBuf;

use lcpsolve::{read_siconos, solve_lcp_with, Lcp, LcpSolver, LcpStatus, Method, SolveOptions};

fn load(name: &str) -> Lcp {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/siconos")
        .join(name);
    read_siconos(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// A solver with default settings, through the registry of names.
fn solver_by_name(name: &str) -> Box<dyn LcpSolver> {
    name.parse::<Method>().unwrap().solver()
}

const FILES: [&str; 12] = [
    "lcp_trivial.dat",
    "lcp_deudeu.dat",
    "lcp_deudeu_block.dat",
    "lcp_ortiz.dat",
    "lcp_exp_murty.dat",
    "lcp_enum_fails.dat",
    "lcp_CPS_1.dat",
    "lcp_CPS_2.dat",
    "lcp_CPS_4.dat",
    "lcp_CPS_5.dat",
    "lcp_Pang_isolated_sol.dat",
    "lcp_inf_sol_perturbed.dat",
];

#[test]
fn solve_lcp_solves_every_file_to_the_shared_bar() {
    for name in FILES {
        let lcp = load(name);
        let report = solve_lcp_with(&lcp, &SolveOptions::default()).unwrap();
        let s = &report.solution;
        assert_eq!(s.status, LcpStatus::Solved, "{name}: {:?}", report.attempts);
        assert!(
            s.residual.natural <= 1e-12,
            "{name}: r = {}",
            s.residual.natural
        );
        assert!(
            s.residual.min_z >= 0.0 && s.residual.min_w >= -1e-12,
            "{name}"
        );
    }
}

#[test]
fn every_solver_gives_its_expected_outcome_on_every_file() {
    use LcpStatus::*;
    // (file, lemke, dantzig, qp, bpp alone)
    let table = [
        ("lcp_trivial.dat", Solved, Solved, Solved, Solved),
        ("lcp_deudeu.dat", Solved, Solved, Solved, Solved),
        ("lcp_deudeu_block.dat", Solved, Solved, Solved, Solved),
        ("lcp_ortiz.dat", Solved, Solved, Solved, Solved),
        ("lcp_exp_murty.dat", Solved, Solved, Solved, Solved),
        // P0 with a zero diagonal: Dantzig's ray shows it is outside its
        // class; M + M^T is indefinite, so the QP does not apply.
        ("lcp_enum_fails.dat", Solved, Solved, OutsideClass, Solved),
        ("lcp_CPS_1.dat", Solved, Solved, Solved, Solved),
        // Block pivoting is proven for P-matrices only: on these singular
        // M_FF its least-squares step misses (an honest `inaccurate`) or
        // it cycles to its limit; solve_lcp then hands over to Lemke.
        (
            "lcp_CPS_2.dat",
            Solved,
            OutsideClass,
            OutsideClass,
            MaxPivots,
        ),
        ("lcp_CPS_4.dat", Solved, Solved, Solved, Inaccurate),
        ("lcp_CPS_5.dat", Solved, Solved, Solved, Solved),
        (
            "lcp_Pang_isolated_sol.dat",
            Solved,
            Solved,
            OutsideClass,
            Inaccurate,
        ),
        // PSD (skew-symmetric): the most-negative rule stalls at once.
        (
            "lcp_inf_sol_perturbed.dat",
            Solved,
            RayTermination,
            Solved,
            MaxPivots,
        ),
    ];
    for (name, lemke, dantzig, qp, bpp) in table {
        let lcp = load(name);
        for (solver, want) in [
            ("lemke", lemke),
            ("dantzig", dantzig),
            ("qp", qp),
            ("bpp alone", bpp),
            // By name, bpp has Lemke after it.
            ("bpp", Solved),
        ] {
            let s = if solver == "bpp alone" {
                lcpsolve::BlockPivoting::default().solve(&lcp).unwrap()
            } else {
                solver_by_name(solver).solve(&lcp).unwrap()
            };
            assert_eq!(
                s.status, want,
                "{name} with {solver}: r = {:e}",
                s.residual.natural
            );
            if want == Solved {
                assert!(s.residual.natural <= 1e-12);
            }
        }
    }
}

#[test]
fn the_known_solutions_are_found() {
    let cases: [(&str, &[f64]); 4] = [
        ("lcp_CPS_2.dat", &[0.0, 1.0, 3.0]),
        ("lcp_CPS_4.dat", &[2.0, 2.0, 2.0, 92.0]),
        ("lcp_Pang_isolated_sol.dat", &[1.0, 0.0, 0.0]),
        ("lcp_inf_sol_perturbed.dat", &[1.0, 0.0, 1e-4]),
    ];
    for (name, want) in cases {
        let s = solver_by_name("lemke").solve(&load(name)).unwrap();
        for (i, &v) in want.iter().enumerate() {
            assert!(
                (s.z[i] - v).abs() <= 1e-12 * v.abs().max(1.0),
                "{name}: z = {:?}",
                s.z
            );
        }
    }
    // lcp_CPS_5 is a continuum z2 = z1 + 1 (the data README lists (0, 1)):
    // the artificial variable must leave on the first-step tie to reach it.
    let s = solver_by_name("lemke")
        .solve(&load("lcp_CPS_5.dat"))
        .unwrap();
    assert!(
        (s.z[0] - 0.0).abs() < 1e-14 && (s.z[1] - 1.0).abs() < 1e-14,
        "{:?}",
        s.z
    );
    // lcp_CPS_1: the set z1 + z2 = 1.
    for solver in ["lemke", "dantzig", "qp"] {
        let s = solver_by_name(solver)
            .solve(&load("lcp_CPS_1.dat"))
            .unwrap();
        assert!((s.z[0] + s.z[1] - 1.0).abs() < 1e-12, "{solver}: {:?}", s.z);
    }
}

#[test]
fn the_block_file_reads_as_the_dense_one() {
    assert_eq!(load("lcp_deudeu.dat"), load("lcp_deudeu_block.dat"));
}

#[test]
fn the_murty_problem_ends_at_the_unique_solution() {
    let lcp = load("lcp_exp_murty.dat");
    let sols = lcpsolve::all_solutions(&lcp).unwrap();
    assert_eq!(sols.len(), 1);
    for solver in ["lemke", "dantzig", "qp", "bpp"] {
        let s = solver_by_name(solver).solve(&lcp).unwrap();
        assert!(dist(s.z.as_slice(), sols[0].as_slice()) < 1e-12, "{solver}");
    }
}

/// `max_i |a_i - b_i|`.
fn dist(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
}
