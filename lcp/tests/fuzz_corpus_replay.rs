//! Replays the fuzz corpora on stable Rust, with the fuzz targets' own
//! decoding and invariants (`fuzz/src/decode.rs`).
//!
//! Every file under `fuzz/corpus-seed/<target>/` (committed), and under
//! `fuzz/corpus/<target>/` and `fuzz/artifacts/<target>/` when present
//! (local, gitignored), is decoded and checked, where `<target>` is
//! `lemke`, `dantzig`, `parse` or `solve_lcp` (`fuzz/src/solve.rs`). A failing file is reported with a
//! pasteable reproduction; all failures are listed before the test fails.

#[path = "../../fuzz/src/decode.rs"]
mod decode;
#[path = "../../fuzz/src/solve.rs"]
mod solve;

use std::panic;
use std::path::{Path, PathBuf};

fn files_of(root: &Path) -> Vec<(String, PathBuf)> {
    let mut out = Vec::new();
    let Ok(dirs) = std::fs::read_dir(root) else {
        return out;
    };
    for dir in dirs.flatten() {
        let name = dir.file_name().to_string_lossy().into_owned();
        let Ok(files) = std::fs::read_dir(dir.path()) else {
            continue;
        };
        for f in files.flatten() {
            if f.path().is_file() {
                out.push((name.clone(), f.path()));
            }
        }
    }
    out.sort();
    out
}

#[test]
fn fuzz_corpora_keep_the_invariants() {
    let fuzz = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fuzz");
    let seed = files_of(&fuzz.join("corpus-seed"));
    assert!(
        !seed.is_empty(),
        "no seed corpus under {}",
        fuzz.join("corpus-seed").display()
    );
    let mut all = seed;
    all.extend(files_of(&fuzz.join("corpus")));
    all.extend(files_of(&fuzz.join("artifacts")));

    // Quiet the default hook: failures are collected and printed below.
    let hook = panic::take_hook();
    panic::set_hook(Box::new(|_| {}));
    let mut failures = Vec::new();
    let mut counts = std::collections::BTreeMap::<String, usize>::new();
    for (dir, path) in &all {
        let bytes = std::fs::read(path).expect("readable corpus file");
        let outcome = if dir == "solve_lcp" {
            panic::catch_unwind(|| solve::check_bytes(&bytes))
        } else {
            let Some(target) = decode::target_of_dir(dir) else {
                continue;
            };
            panic::catch_unwind(|| match target {
                Some(t) => {
                    let case = decode::decode(&bytes);
                    decode::check(t, &case);
                }
                None => decode::check_parse(&bytes),
            })
        };
        *counts.entry(dir.clone()).or_default() += 1;
        if let Err(e) = outcome {
            let msg = e
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "(non-string panic)".into());
            failures.push(format!("{}:\n{msg}", path.display()));
        }
    }
    panic::set_hook(hook);
    eprintln!("replayed {counts:?}");
    assert!(
        failures.is_empty(),
        "{} of {} corpus files break an invariant:\n\n{}",
        failures.len(),
        all.len(),
        failures.join("\n\n")
    );
}

/// The `solve_lcp` seeds cover every scaling mode and factor, and P, PSD
/// and arbitrary matrices (so the replay above exercises them all).
#[test]
fn solve_lcp_seeds_cover_the_scalings() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fuzz/corpus-seed/solve_lcp");
    let mut scalings = std::collections::BTreeSet::new();
    let mut families = std::collections::BTreeSet::new();
    let mut factors = std::collections::BTreeSet::new();
    for f in std::fs::read_dir(&dir).expect("solve_lcp seeds").flatten() {
        let case = solve::decode(&std::fs::read(f.path()).unwrap());
        scalings.insert(format!("{:?}", case.scaling));
        families.insert(format!("{:?}", case.base.family));
        factors.insert(format!("{:e}/{:e}", case.c_m, case.c_q));
    }
    assert_eq!(scalings.len(), 4, "{scalings:?}");
    assert_eq!(families.len(), 6, "{families:?}");
    assert!(factors.len() >= 5, "{factors:?}");
}

/// The `solve_lcp` decoder is total and its scaling is what it says.
#[test]
fn solve_decoder_is_total() {
    for len in [0usize, 1, 2, 30, 60, 200, 400] {
        for seed in 0..16u8 {
            let bytes: Vec<u8> = (0..len)
                .map(|i| {
                    (i as u8)
                        .wrapping_mul(53)
                        .wrapping_add(seed.wrapping_mul(29))
                })
                .collect();
            let case = solve::decode(&bytes);
            let n = case.base.n;
            assert_eq!(case.m.len(), n * n);
            assert!(case.m.iter().chain(&case.q).all(|v| v.is_finite()));
            for i in 0..n {
                for j in 0..n {
                    assert_eq!(
                        case.m[i * n + j],
                        case.c_m * (case.d1[i] * case.base.m[i * n + j] * case.d2[j])
                    );
                }
            }
            let _ = case.lcp();
        }
    }
}

/// The decoder is total and stays in range (n in 1..=12, finite entries).
#[test]
fn decoder_is_total() {
    for len in 0..64usize {
        for seed in 0..8u8 {
            let bytes: Vec<u8> = (0..len)
                .map(|i| {
                    (i as u8)
                        .wrapping_mul(37)
                        .wrapping_add(seed.wrapping_mul(91))
                })
                .collect();
            let case = decode::decode(&bytes);
            assert!((1..=decode::MAX_DIM).contains(&case.n));
            assert_eq!(case.m.len(), case.n * case.n);
            assert_eq!(case.q.len(), case.n);
            assert!(case.m.iter().chain(&case.q).all(|v| v.is_finite()));
            let _ = case.lcp();
        }
    }
}

/// Replays one `solve_lcp` crash kept in `fuzz/regressions/solve_lcp/`
/// (the target's invariants), prints what `solve_lcp` answered
/// (`--nocapture`) and returns the case and the report.
fn replay_solve_lcp_regression(name: &str) -> (solve::SolveCase, lcpsolve::LcpReport) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fuzz/regressions/solve_lcp");
    let bytes = std::fs::read(dir.join(name)).expect("the regression file");
    let case = solve::decode(&bytes);
    let report = solve::check(&case);
    let sol = &report.solution;
    println!(
        "{name}: {:?} by {}, r = {:e}, attempts {:?}",
        sol.status,
        sol.solver,
        sol.residual.natural,
        report
            .attempts
            .iter()
            .map(|a| (a.solver.clone(), a.status))
            .collect::<Vec<_>>()
    );
    (case, report)
}

/// Found by the first `solve_lcp` campaign: a triangular P-matrix (n = 12),
/// rows and columns scaled by 2^-40 .. 2^40, M by 1e-100, q by 1e100.
/// `solve_lcp` said `Solved` (bpp, r = 1.2e-17 on the data as given) but
/// component 11 mapped back was 0 where the unscaled answer's is 0.093:
/// block pivoting accepted `w_11 < 0` because its allowance was normwise
/// and that row is about 1e-22 of `||q||_inf`. Fixed: the allowance is now
/// row-relative (`|q_i| + sum_j |M_ij| |z_j|`, `src/bpp.rs`).
#[test]
fn solve_lcp_regression_triangular_rows_and_columns_scaled_keeps_every_component() {
    let _ = replay_solve_lcp_regression("triangular_n12_both_1e-100_1e100_row_scale_invariance");
}

/// Found by the first `solve_lcp` campaign: a triangular P-matrix (n = 9),
/// columns scaled by 2^-40 .. 2^40, q by 1e-100. Every method failed, the
/// best answer was Dantzig's `inaccurate` (r = 3.4e-5) on a problem with a
/// unique, well-conditioned solution. The same fix (row-relative
/// feasibility in block pivoting) solves it.
#[test]
fn solve_lcp_regression_triangular_columns_scaled_is_solved() {
    let _ = replay_solve_lcp_regression("triangular_n9_cols_1_1e-100_p_matrix_not_solved");
}

/// On both regressions every method, with and without equilibration, is
/// honest: `Solved` only with the unique solution (mapped back, to 1e-10
/// relative). Lemke on the equilibrated n = 12 case ends at z_11 = 0 with
/// the normwise r = 1.0e-17: only the row-relative part of the bar
/// (`Residual::row_relative` = 1 there) keeps that from `Solved`.
#[test]
fn every_method_is_honest_on_the_solve_lcp_regressions() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fuzz/regressions/solve_lcp");
    let methods: &[&str] = if lcpsolve::Method::Qp.is_available() {
        &["lemke", "dantzig", "bpp", "qp", "auto"]
    } else {
        &["lemke", "dantzig", "bpp", "auto"]
    };
    for name in [
        "triangular_n12_both_1e-100_1e100_row_scale_invariance",
        "triangular_n9_cols_1_1e-100_p_matrix_not_solved",
    ] {
        let case = solve::decode(&std::fs::read(dir.join(name)).expect("the regression file"));
        let base = lcpsolve::solve_lcp_with(&case.base.lcp(), &lcpsolve::SolveOptions::default())
            .expect("valid")
            .solution;
        assert!(base.status.is_solved(), "{name}: the unscaled case");
        let n = case.base.n;
        for &method in methods {
            for equilibrate in [true, false] {
                let options = lcpsolve::SolveOptions {
                    solver: method.parse().expect("a method"),
                    equilibrate,
                    ..Default::default()
                };
                let sol = lcpsolve::solve_lcp_with(&case.lcp(), &options)
                    .expect("valid")
                    .solution;
                let back: Vec<f64> = (0..n)
                    .map(|j| (sol.z[j] * case.c_m) / case.c_q * case.d2[j])
                    .collect();
                let size = base.z.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
                let diff = base
                    .z
                    .iter()
                    .zip(&back)
                    .fold(0.0_f64, |a, (x, y)| a.max((x - y).abs()));
                println!(
                    "{name} {method} equilibrate={equilibrate}: {:?}, r = {:.1e}, row-relative {:.1e}, |z - z0| = {diff:.1e}",
                    sol.status, sol.residual.natural, sol.residual.row_relative
                );
                assert!(
                    !sol.status.is_solved() || diff <= 1e-10 * size,
                    "{name} {method} equilibrate={equilibrate}: Solved with |z - z0| = {diff:e}"
                );
            }
        }
    }
}

/// Found by the second `solve_lcp` campaign: a triangular P-matrix (n = 7),
/// rows scaled by 2^-32 .. 2^17, M and q by 1e-100, q zero in five rows.
/// Every method ends at the unique solution (z equal to the unscaled
/// answer mapped back, to 1e-15; row-relative error 5e-17) with the
/// normwise r = 1.4e-6: `|q|_inf` is 1e-9 of `|M| |z|` in the big rows,
/// whose w is rounding there, so the bar relative to `|q|_inf` is below the
/// rounding floor of w (6.9e-5) and `Inaccurate` is the honest status.
/// The harness excused it wrongly: its rounding floor still divided by
/// `max(1, |q|_inf)`, the old absolute floor (fixed in `fuzz/src/decode.rs`).
#[test]
fn solve_lcp_regression_tiny_q_beside_big_rows_is_inaccurate_below_the_rounding_floor() {
    let (case, report) =
        replay_solve_lcp_regression("triangular_n7_rows_1e-100_1e-100_p_matrix_not_solved");
    let sol = report.solution;
    let base = lcpsolve::solve_lcp_with(&case.base.lcp(), &lcpsolve::SolveOptions::default())
        .expect("valid")
        .solution;
    let n = case.base.n;
    let size = base.z.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    for j in 0..n {
        let back = (sol.z[j] * case.c_m) / case.c_q * case.d2[j];
        assert!(
            (back - base.z[j]).abs() <= 1e-12 * size,
            "z_{j}: {back} vs {}",
            base.z[j]
        );
    }
    assert_eq!(sol.status, lcpsolve::LcpStatus::Inaccurate);
    assert!(
        sol.residual.row_relative <= 1e-15,
        "{:e}",
        sol.residual.row_relative
    );
}
