//! The Siconos numerics relay (boxed LCP) test problems (Apache-2.0,
//! copied byte for byte into `tests/data/relay/`; see the README there).

use std::path::PathBuf;

use lcpsolve::{
    parse_relay, read_relay, solve_boxed, to_siconos_relay, BoxedLcp, BoxedMethod, BoxedOptions,
    LcpStatus,
};

fn load(name: &str) -> BoxedLcp {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/relay")
        .join(name);
    read_relay(&path).unwrap_or_else(|e| panic!("{e}"))
}

const FILES: [(&str, usize); 4] = [
    ("relay1.dat", 15),
    ("relay_2x2.dat", 2),
    ("step_1x1.dat", 1),
    ("step_2x2.dat", 2),
];

fn solve(p: &BoxedLcp, method: BoxedMethod) -> lcpsolve::BoxedReport {
    solve_boxed(
        p,
        &BoxedOptions {
            method,
            ..Default::default()
        },
    )
    .unwrap()
}

/// `eps ||M||_inf ||z||_inf / ||q||_inf`: the normwise residual that the
/// rounding of the best double z leaves in w (see the crate docs).
fn rounding_floor(p: &BoxedLcp, z: &[f64]) -> f64 {
    let n = p.dim();
    let amax = |v: &mut dyn Iterator<Item = f64>| v.fold(0.0_f64, |a, b| a.max(b.abs()));
    let m_inf = (0..n)
        .map(|i| (0..n).map(|j| p.m_entry(i, j).abs()).sum::<f64>())
        .fold(0.0, f64::max);
    f64::EPSILON * m_inf * amax(&mut z.iter().copied()) / amax(&mut p.q().iter().copied())
}

#[test]
fn every_exact_method_certifies_every_file_to_1e_12_but_relay1() {
    for (name, n) in FILES {
        let p = load(name);
        assert_eq!(p.dim(), n, "{name}");
        for method in [BoxedMethod::Auto, BoxedMethod::Bpp, BoxedMethod::Mlcp] {
            let r = solve(&p, method);
            let res = &r.residual;
            assert!(res.row_relative <= 1e-12, "{name} {method}: {res:?}");
            assert_eq!(res.bound_violation, 0.0, "{name} {method}");
            if name == "relay1.dat" {
                // ||M|| = 2.7e7, ||z|| = 0.1, ||q|| = 13.3: the rounding of
                // z alone leaves about 4.5e-11 in the normwise residual, so
                // 1e-12 is out of reach in double precision. Said so: the
                // answer is exact row by row (row-relative <= 1e-12) and
                // `inaccurate` normwise, below that floor.
                let floor = rounding_floor(&p, &r.z);
                assert!((4.4e-11..4.6e-11).contains(&floor), "{floor:e}");
                assert_eq!(r.status, LcpStatus::Inaccurate, "{name} {method}");
                assert!(
                    res.natural > 1e-12 && res.natural < floor,
                    "{name} {method}: {res:?}"
                );
            } else {
                assert_eq!(
                    r.status,
                    LcpStatus::Solved,
                    "{name} {method}: {:?}",
                    r.attempts
                );
                assert!(res.natural <= 1e-12, "{name} {method}: {res:?}");
                assert!(res.siconos <= 1e-12, "{name} {method}");
            }
        }
    }
}

#[test]
fn bpp_and_mlcp_agree_on_every_file() {
    for (name, _) in FILES {
        let p = load(name);
        let a = solve(&p, BoxedMethod::Bpp);
        let b = solve(&p, BoxedMethod::Mlcp);
        for (x, y) in a.z.iter().zip(&b.z) {
            assert!(
                (x - y).abs() <= 1e-9 * (1.0 + x.abs()),
                "{name}: {x} vs {y}"
            );
        }
    }
}

#[test]
fn pgs_is_solved_only_when_certified() {
    for (name, _) in FILES {
        let p = load(name);
        let r = solve(&p, BoxedMethod::Pgs);
        assert_eq!(
            r.status.is_solved(),
            r.residual.is_solved(),
            "{name}: {:?}",
            r.residual
        );
    }
}

#[test]
fn every_file_round_trips_through_the_writer() {
    for (name, _) in FILES {
        let p = load(name);
        let again = parse_relay(&to_siconos_relay(&p), name).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(again, p, "{name}");
    }
}
