//! The Siconos numerics MLCP test problems (Apache-2.0, copied byte for
//! byte into `tests/data/mlcp/`; see the README there): each solved to the
//! shared bar, by every method that applies, or refused for a stated reason.

use std::path::PathBuf;

use lcpsolve::{
    parse_mlcp, read_mlcp, solve_mlcp, to_siconos_mlcp, LcpStatus, Mlcp, MlcpMethod, MlcpOptions,
};

fn path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/mlcp")
        .join(name)
}

fn load(name: &str) -> Mlcp {
    read_mlcp(&path(name)).unwrap_or_else(|e| panic!("{e}"))
}

/// (file, n, m, whether A passes the Schur check).
const FILES: [(&str, usize, usize, bool); 9] = [
    ("PDSym_mlcp.dat", 3, 4, true),
    // A is singular in these two circuits: only `pivot` applies.
    ("PD_mlcp.dat", 3, 4, false),
    ("diodeBridge_mlcp.dat", 3, 4, false),
    ("RCD_mlcp.dat", 2, 1, true),
    ("RLCD_mlcp.dat", 6, 2, true),
    ("deudeu_mlcp.dat", 1, 1, true),
    ("m2n1_mlcp.dat", 1, 2, true),
    ("m3n2_mlcp.dat", 2, 3, true),
    ("relay2_mlcp.dat", 4, 2, true),
];

#[test]
fn auto_certifies_every_file_to_1e_12() {
    for (name, n, m, _) in FILES {
        let p = load(name);
        assert_eq!((p.n(), p.m()), (n, m), "{name}");
        let r = solve_mlcp(&p, &MlcpOptions::default()).unwrap();
        assert_eq!(r.status, LcpStatus::Solved, "{name}: {:?}", r.attempts);
        assert!(r.residual.natural <= 1e-12, "{name}: {:?}", r.residual);
        assert!(r.residual.row_relative <= 1e-12, "{name}: {:?}", r.residual);
        assert!(r.residual.min_v >= 0.0, "{name}");
        // Siconos' own measure, for comparison with its suite's 1e-6 or so.
        assert!(r.residual.siconos <= 1e-12, "{name}: {:?}", r.residual);
    }
}

#[test]
fn schur_and_pivot_give_their_expected_outcomes() {
    for (name, _, _, schur_applies) in FILES {
        let p = load(name);
        let run = |method| {
            solve_mlcp(
                &p,
                &MlcpOptions {
                    method,
                    ..Default::default()
                },
            )
            .unwrap()
        };
        let pivot = run(MlcpMethod::Pivot);
        assert_eq!(
            pivot.status,
            LcpStatus::Solved,
            "{name}: {:?}",
            pivot.attempts
        );
        let schur = run(MlcpMethod::Schur);
        if schur_applies {
            assert_eq!(schur.status, LcpStatus::Solved, "{name}");
            // The same answer by both routes.
            for (a, b) in schur.v.iter().zip(&pivot.v) {
                assert!((a - b).abs() <= 1e-10 * (1.0 + a.abs()), "{name}");
            }
        } else {
            // A singular: said so, not a wrong answer.
            assert_eq!(schur.status, LcpStatus::NumericalFailure, "{name}");
            assert!(schur.attempts[0].condition.is_none(), "{name}");
        }
    }
}

#[test]
fn the_rectangular_file_is_refused_naming_the_line() {
    // Its (M, q) block is 3 x 2 for n + m = 2 (see tests/data/mlcp/README.md).
    let e = read_mlcp(&path("Rectangular_mlcp.dat"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("line 8: the number of rows of M is 3, expected 2"),
        "{e}"
    );
}

#[test]
fn every_file_round_trips_through_the_writer() {
    for (name, ..) in FILES {
        let p = load(name);
        let text = to_siconos_mlcp(&p);
        let again = parse_mlcp(&text, name).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(again, p, "{name}");
    }
}
