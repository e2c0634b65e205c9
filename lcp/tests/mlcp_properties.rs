//! Property tests of the mixed and boxed LCP on random problems with a
//! planted solution: MLCPs with A invertible (the whole matrix a P-matrix,
//! so the reduced LCP is P and the solution unique; or PSD with A positive
//! definite), MLCPs with A = 0 and C of full row rank (the force-controlled
//! rigid body: `[0 C; C^T B]`, B SPD), and boxed LCPs with finite,
//! infinite and equal bounds on P-matrices. Both exact methods of each
//! kind must certify the planted class to 1e-12; projected Gauss-Seidel
//! must never say solved when the residual misses the bar.
//!
//! `PROPTEST_CASES=10000 cargo test --release -p lcpsolve --test
//! mlcp_properties` runs a long campaign.

mod common;

use common::{build_matrix, cases, Family};
use lcpsolve::{
    solve_boxed, solve_mlcp, BoxedLcp, BoxedMethod, BoxedOptions, LcpStatus, Mlcp, MlcpMethod,
    MlcpOptions,
};
use nalgebra::DMatrix;
use proptest::prelude::*;

/// Planted solutions are recovered to this, relative to `max(1, ||x||)`.
const AGREEMENT: f64 = 1e-8;
/// The documented envelope of the bar (as in `properties.rs`).
const MAX_CONDITION: f64 = 1e8;

fn entries(len: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-1.0f64..1.0, len)
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
}

fn amax(a: &[f64]) -> f64 {
    a.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

/// A planted MLCP: `M` ((n + m)^2), `u*`, and per complementary index a
/// state (`raw_state > 0`: v basic) with magnitudes from `raw_size`.
#[derive(Debug, Clone)]
struct Planted {
    mlcp: Mlcp,
    u: Vec<f64>,
    v: Vec<f64>,
}

fn plant(
    n: usize,
    m: usize,
    full: &DMatrix<f64>,
    u: &[f64],
    state: &[f64],
    size: &[f64],
) -> Planted {
    let v: Vec<f64> = (0..m)
        .map(|k| {
            if state[k] > 0.0 {
                0.1 + size[k].abs()
            } else {
                0.0
            }
        })
        .collect();
    let w: Vec<f64> = (0..m)
        .map(|k| {
            if state[k] > 0.0 {
                0.0
            } else {
                0.1 + size[k].abs()
            }
        })
        .collect();
    let z: Vec<f64> = u.iter().chain(&v).copied().collect();
    let mz = full * nalgebra::DVector::from_column_slice(&z);
    // A u + C v + a = 0, D u + B v + b = w.
    let q: Vec<f64> = (0..n)
        .map(|i| -mz[i])
        .chain((0..m).map(|k| w[k] - mz[n + k]))
        .collect();
    let rows: Vec<f64> = (0..n + m)
        .flat_map(|i| (0..n + m).map(move |j| (i, j)))
        .map(|(i, j)| full[(i, j)])
        .collect();
    let mlcp = Mlcp::from_rows(n, m, &rows, &q).expect("finite data");
    Planted {
        mlcp,
        u: u.to_vec(),
        v,
    }
}

/// `(n, m, matrix entries, u*, states, sizes, seed)`.
type Raw = (usize, usize, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, u64);

/// (n, m, raw entries) for a family of size n + m.
fn sizes(
    ns: std::ops::RangeInclusive<usize>,
    ms: std::ops::RangeInclusive<usize>,
) -> impl Strategy<Value = Raw> {
    (ns, ms).prop_flat_map(|(n, m)| {
        let s = n + m;
        (
            Just(n),
            Just(m),
            entries(2 * s * s + s),
            entries(n),
            entries(m),
            entries(m),
            any::<u64>(),
        )
    })
}

/// Solves by `method` and checks the certificate (and, when `unique`, the
/// planted answer).
fn check_mlcp(p: &Planted, method: MlcpMethod, unique_u: bool) -> Result<(), TestCaseError> {
    let options = MlcpOptions {
        method,
        ..Default::default()
    };
    let r = solve_mlcp(&p.mlcp, &options).unwrap();
    prop_assert_eq!(r.status, LcpStatus::Solved, "{} {:?}", method, r.attempts);
    prop_assert!(r.residual.is_solved(), "{:?}", r.residual);
    let scale = amax(&p.v).max(amax(&p.u)).max(1.0);
    prop_assert!(
        dist(&r.v, &p.v) / scale <= AGREEMENT,
        "{}: v {:?} vs {:?}",
        method,
        r.v,
        p.v
    );
    if unique_u {
        prop_assert!(
            dist(&r.u, &p.u) / scale <= AGREEMENT,
            "{}: u {:?} vs {:?}",
            method,
            r.u,
            p.u
        );
    }
    Ok(())
}

/// A P-matrix `[A C; D B]` (A and the Schur complement are then P too).
fn p_mlcp(family: Family) -> impl Strategy<Value = Planted> {
    sizes(1..=6, 1..=8).prop_map(move |(n, m, raw, u, st, sz, seed)| {
        let full = build_matrix(family, n + m, &raw, seed);
        plant(n, m, &full, &u, &st, &sz)
    })
}

/// A PSD `[A C; D B]` of low rank plus a positive definite A block.
fn psd_mlcp() -> impl Strategy<Value = Planted> {
    sizes(1..=6, 1..=8).prop_map(|(n, m, raw, u, st, sz, _)| {
        let s = n + m;
        let r = (s / 2).max(1);
        let g = DMatrix::from_row_slice(s, r, &raw[..s * r]);
        let mut full = &g * g.transpose();
        for i in 0..n {
            full[(i, i)] += 0.5;
        }
        plant(n, m, &full, &u, &st, &sz)
    })
}

/// `[0 C; C^T B]` with C (n x m, m >= n) of full row rank and B SPD, with
/// at least n complementary indices basic (so u is unique too).
fn rigid_mlcp(
    ns: std::ops::RangeInclusive<usize>,
    ms: std::ops::RangeInclusive<usize>,
) -> impl Strategy<Value = Planted> {
    sizes(ns, ms).prop_map(|(n, m, raw, u, mut st, sz, _)| {
        let c = DMatrix::from_row_slice(n, m, &raw[..n * m]);
        let g = DMatrix::from_row_slice(m, m, &raw[n * m..n * m + m * m]);
        let b = &g * g.transpose() / m as f64 + DMatrix::identity(m, m) * 0.1;
        let mut full = DMatrix::zeros(n + m, n + m);
        full.view_mut((0, n), (n, m)).copy_from(&c);
        full.view_mut((n, 0), (m, n)).copy_from(&c.transpose());
        full.view_mut((n, n), (m, m)).copy_from(&b);
        for s in st.iter_mut().take(n) {
            *s = s.abs() + 0.01; // the first n are basic
        }
        plant(n, m, &full, &u, &st, &sz)
    })
}

fn condition_ok(p: &Mlcp) -> bool {
    let s = p.n() + p.m();
    let rows = p.m_row_major();
    common::condition(&DMatrix::from_row_slice(s, s, &rows)) <= MAX_CONDITION
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: cases(128),
        max_global_rejects: cases(128).max(1024),
        ..ProptestConfig::default()
    })]

    #[test]
    fn mlcp_p_matrix_spd(p in p_mlcp(Family::Spd)) {
        prop_assume!(condition_ok(&p.mlcp));
        for method in [MlcpMethod::Auto, MlcpMethod::Schur, MlcpMethod::Pivot] {
            check_mlcp(&p, method, true)?;
        }
    }

    #[test]
    fn mlcp_p_matrix_nonsymmetric(p in p_mlcp(Family::NonsymmetricPd)) {
        prop_assume!(condition_ok(&p.mlcp));
        for method in [MlcpMethod::Auto, MlcpMethod::Schur, MlcpMethod::Pivot] {
            check_mlcp(&p, method, true)?;
        }
    }

    #[test]
    fn mlcp_psd_with_a_positive_definite(p in psd_mlcp()) {
        // A solution set, not one point: only the certificate is checked
        // (v and u are unique only when the PSD part is definite).
        for method in [MlcpMethod::Auto, MlcpMethod::Schur, MlcpMethod::Pivot] {
            let r = solve_mlcp(&p.mlcp, &MlcpOptions { method, ..Default::default() }).unwrap();
            prop_assert_eq!(r.status, LcpStatus::Solved, "{} {:?}", method, r.attempts);
            prop_assert!(r.residual.is_solved());
        }
    }

    #[test]
    fn mlcp_rigid_body_a_zero(p in rigid_mlcp(1..=4, 4..=10)) {
        prop_assume!(condition_ok(&p.mlcp));
        // Schur cannot apply (A = 0): it says so.
        let schur = solve_mlcp(&p.mlcp, &MlcpOptions { method: MlcpMethod::Schur, ..Default::default() }).unwrap();
        prop_assert_eq!(schur.status, LcpStatus::NumericalFailure);
        for method in [MlcpMethod::Auto, MlcpMethod::Pivot] {
            check_mlcp(&p, method, true)?;
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: cases(16),
        max_global_rejects: cases(16).max(1024),
        ..ProptestConfig::default()
    })]

    #[test]
    fn mlcp_rigid_body_a_zero_medium(p in rigid_mlcp(3..=6, 20..=60)) {
        prop_assume!(condition_ok(&p.mlcp));
        for method in [MlcpMethod::Auto, MlcpMethod::Pivot] {
            check_mlcp(&p, method, true)?;
        }
    }
}

/// A planted boxed LCP on a P-matrix: per index a bound type (both finite,
/// lower only, upper only, none, equal) and a state (at lo, at hi, between).
fn boxed(family: Family) -> impl Strategy<Value = (BoxedLcp, Vec<f64>)> {
    (1usize..=12).prop_flat_map(move |n| {
        (
            entries(2 * n * n + n),
            prop::collection::vec(0u8..5, n),
            prop::collection::vec(0u8..3, n),
            entries(n),
            entries(n),
            any::<u64>(),
        )
            .prop_map(move |(raw, kinds, states, a, b, seed)| {
                let m = build_matrix(family, n, &raw, seed);
                let inf = f64::INFINITY;
                let mut lo = vec![0.0; n];
                let mut hi = vec![0.0; n];
                let mut z = vec![0.0; n];
                let mut w = vec![0.0; n];
                for i in 0..n {
                    let base = a[i];
                    let (l, h) = match kinds[i] {
                        0 => (base - 0.5, base + 0.5),
                        1 => (base, inf),
                        2 => (-inf, base),
                        3 => (-inf, inf),
                        _ => (base, base),
                    };
                    lo[i] = l;
                    hi[i] = h;
                    let mag = 0.1 + b[i].abs();
                    // The state, where the bound allows it.
                    match (states[i], l.is_finite(), h.is_finite()) {
                        _ if l == h => {
                            z[i] = l;
                            w[i] = b[i];
                        }
                        (0, true, _) => {
                            z[i] = l;
                            w[i] = mag;
                        }
                        (1, _, true) => {
                            z[i] = h;
                            w[i] = -mag;
                        }
                        _ => {
                            z[i] = if l.is_finite() && h.is_finite() {
                                0.5 * (l + h) + 0.4 * b[i] * (h - l) * 0.5
                            } else if l.is_finite() {
                                l + mag
                            } else if h.is_finite() {
                                h - mag
                            } else {
                                b[i]
                            };
                        }
                    }
                }
                let mz = &m * nalgebra::DVector::from_column_slice(&z);
                let q: Vec<f64> = (0..n).map(|i| w[i] - mz[i]).collect();
                let rows: Vec<f64> = (0..n)
                    .flat_map(|i| (0..n).map(move |j| (i, j)))
                    .map(|(i, j)| m[(i, j)])
                    .collect();
                (
                    BoxedLcp::from_rows(n, &rows, &q, &lo, &hi).expect("valid"),
                    z,
                )
            })
    })
}

fn check_boxed(p: &BoxedLcp, planted: &[f64]) -> Result<(), TestCaseError> {
    let n = p.dim();
    let rows: Vec<f64> = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .map(|(i, j)| p.m_entry(i, j))
        .collect();
    prop_assume!(common::condition(&DMatrix::from_row_slice(n, n, &rows)) <= MAX_CONDITION);
    let scale = amax(planted).max(1.0);
    for method in [BoxedMethod::Auto, BoxedMethod::Bpp, BoxedMethod::Mlcp] {
        let r = solve_boxed(
            p,
            &BoxedOptions {
                method,
                ..Default::default()
            },
        )
        .unwrap();
        prop_assert_eq!(r.status, LcpStatus::Solved, "{} {:?}", method, r.attempts);
        prop_assert!(r.residual.is_solved());
        prop_assert!(
            dist(&r.z, planted) / scale <= AGREEMENT,
            "{}: {:?} vs {:?}",
            method,
            r.z,
            planted
        );
    }
    // PGS, loose and strict: never solved unless certified.
    for tolerance in [1e-6, 1e-12] {
        let options = BoxedOptions {
            method: BoxedMethod::Pgs,
            tolerance,
            pgs: lcpsolve::PgsSettings {
                max_sweeps: Some(200),
                ..Default::default()
            },
            ..Default::default()
        };
        let r = solve_boxed(p, &options).unwrap();
        prop_assert_eq!(
            r.status.is_solved(),
            r.residual.is_solved_to(tolerance),
            "{:?}",
            r.residual
        );
        if !r.status.is_solved() {
            prop_assert!(matches!(
                r.status,
                LcpStatus::MaxPivots | LcpStatus::NumericalFailure | LcpStatus::OutsideClass
            ));
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: cases(128),
        max_global_rejects: cases(128).max(1024),
        ..ProptestConfig::default()
    })]

    #[test]
    fn boxed_spd(case in boxed(Family::Spd)) {
        check_boxed(&case.0, &case.1)?;
    }

    #[test]
    fn boxed_nonsymmetric_pd(case in boxed(Family::NonsymmetricPd)) {
        check_boxed(&case.0, &case.1)?;
    }

    #[test]
    fn boxed_dominant_p(case in boxed(Family::DominantP)) {
        check_boxed(&case.0, &case.1)?;
    }
}
