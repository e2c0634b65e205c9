//! The C ABI called directly from Rust: solutions, every kind of bad input,
//! the status names, and the Siconos files against `lcp::solve_lcp_with`.

use std::ffi::{c_char, c_int, CStr};
use std::path::PathBuf;
use std::ptr::{null, null_mut};

use lcp::{read_siconos, solve_lcp_with, Lcp, LcpStatus, Method, SolveOptions};
use lcp_capi::*;

const SENTINEL: f64 = -12345.0;

fn result(z: &mut [f64], w: &mut [f64]) -> LcpResult {
    LcpResult {
        status: 99,
        residual: 0.0,
        pivots: 99,
        seconds: -1.0,
        z: if z.is_empty() {
            null_mut()
        } else {
            z.as_mut_ptr()
        },
        w: if w.is_empty() {
            null_mut()
        } else {
            w.as_mut_ptr()
        },
        method: [b'x' as c_char; LCP_METHOD_NAME_LEN],
    }
}

fn text(p: *const c_char) -> String {
    assert!(!p.is_null());
    // SAFETY: the library returns NUL-terminated strings.
    unsafe { CStr::from_ptr(p) }.to_str().unwrap().to_string()
}

fn method_name(r: &LcpResult) -> String {
    let bytes: Vec<u8> = r
        .method
        .iter()
        .take_while(|&&c| c != 0)
        .map(|&c| c as u8)
        .collect();
    assert!(bytes.len() < LCP_METHOD_NAME_LEN, "NUL-terminated");
    String::from_utf8(bytes).unwrap()
}

fn last_error() -> String {
    text(lcp_last_error())
}

const M2: [f64; 4] = [2.0, 1.0, 1.0, 2.0];
const Q2: [f64; 2] = [-5.0, -6.0];

/// Calls `lcp_solve` on safe Rust data.
fn solve(
    n: usize,
    m: &[f64],
    q: &[f64],
    options: Option<&LcpOptions>,
    out: &mut LcpResult,
) -> c_int {
    let options = options.map_or(null(), |o| o as *const LcpOptions);
    // SAFETY: the slices are as long as the tests say (n * n and n), or the
    // call is expected to reject n before reading.
    unsafe { lcp_solve(n, m.as_ptr(), q.as_ptr(), options, out) }
}

/// Asserts a bad-input outcome: the status, the failure fields, z and w
/// untouched, and a message containing `needle`.
fn assert_bad(status: c_int, out: &LcpResult, z: &[f64], w: &[f64], needle: &str) {
    assert_eq!(status, LCP_STATUS_BAD_INPUT, "{}", last_error());
    assert_eq!(out.status, LCP_STATUS_BAD_INPUT);
    assert!(out.residual.is_nan());
    assert_eq!(out.pivots, 0);
    assert_eq!(method_name(out), "");
    assert!(z.iter().chain(w).all(|&v| v == SENTINEL), "z, w untouched");
    let e = last_error();
    assert!(e.contains(needle), "`{e}` should contain `{needle}`");
}

#[test]
fn solves_the_two_by_two_example_with_null_options() {
    let (mut z, mut w) = ([SENTINEL; 2], [SENTINEL; 2]);
    let mut out = result(&mut z, &mut w);
    let status = solve(2, &M2, &Q2, None, &mut out);
    assert_eq!(status, LCP_STATUS_SOLVED, "{}", last_error());
    assert_eq!(out.status, status);
    assert!((z[0] - 4.0 / 3.0).abs() < 1e-14 && (z[1] - 7.0 / 3.0).abs() < 1e-14);
    assert!(w.iter().all(|v| v.abs() < 1e-14), "{w:?}");
    assert!(out.residual <= 1e-12);
    assert!(out.seconds >= 0.0 && out.seconds < 10.0);
    assert_eq!(method_name(&out), "bpp");
    assert_eq!(last_error(), "");
    // Zeroed options are the defaults.
    let (mut z0, mut w0) = ([SENTINEL; 2], [SENTINEL; 2]);
    let mut out0 = result(&mut z0, &mut w0);
    let status = solve(2, &M2, &Q2, Some(&LcpOptions::default()), &mut out0);
    assert_eq!(status, LCP_STATUS_SOLVED);
    assert_eq!((z0, w0), (z, w));
    assert_eq!(method_name(&out0), "bpp");
}

#[test]
fn z_and_w_may_be_null_and_z_may_be_the_callers_q() {
    let mut out = result(&mut [], &mut []);
    assert_eq!(solve(2, &M2, &Q2, None, &mut out), LCP_STATUS_SOLVED);
    assert!(out.residual <= 1e-12);
    // z written over q: the inputs are copied first.
    let mut q = Q2;
    let mut out = result(&mut [], &mut []);
    out.z = q.as_mut_ptr();
    // SAFETY: q has 2 entries; z aliases it, which lcp_solve allows.
    let status = unsafe { lcp_solve(2, M2.as_ptr(), q.as_ptr(), null(), &mut out) };
    assert_eq!(status, LCP_STATUS_SOLVED);
    assert!((q[0] - 4.0 / 3.0).abs() < 1e-14 && (q[1] - 7.0 / 3.0).abs() < 1e-14);
}

#[test]
fn null_and_misaligned_pointers_are_bad_input() {
    // out NULL: only the return value and the last error.
    // SAFETY: NULL out is checked first.
    let status = unsafe { lcp_solve(2, M2.as_ptr(), Q2.as_ptr(), null(), null_mut()) };
    assert_eq!(status, LCP_STATUS_BAD_INPUT);
    assert_eq!(last_error(), "out is NULL");

    let (mut z, mut w) = ([SENTINEL; 2], [SENTINEL; 2]);
    let mut out = result(&mut z, &mut w);
    // SAFETY: NULL M / q are checked before any read.
    let status = unsafe { lcp_solve(2, null(), Q2.as_ptr(), null(), &mut out) };
    assert_bad(status, &out, &z, &w, "m_row_major is NULL");
    let status = unsafe { lcp_solve(2, M2.as_ptr(), null(), null(), &mut out) };
    assert_bad(status, &out, &z, &w, "q is NULL");

    // A misaligned M: one byte into a double buffer.
    let buffer = [0.0f64; 5];
    let misaligned = (buffer.as_ptr() as *const u8).wrapping_add(1) as *const f64;
    // SAFETY: alignment is checked before any read.
    let status = unsafe { lcp_solve(2, misaligned, Q2.as_ptr(), null(), &mut out) };
    assert_bad(status, &out, &z, &w, "m_row_major is not aligned");

    // A misaligned options pointer.
    let options = [LcpOptions::default(); 2];
    let bad_options = (options.as_ptr() as *const u8).wrapping_add(4) as *const LcpOptions;
    let status = unsafe { lcp_solve(2, M2.as_ptr(), Q2.as_ptr(), bad_options, &mut out) };
    assert_bad(status, &out, &z, &w, "options is not aligned");

    // A misaligned z.
    let mut zbuf = [SENTINEL; 3];
    let mut out2 = result(&mut [], &mut w);
    out2.z = (zbuf.as_mut_ptr() as *mut u8).wrapping_add(1) as *mut f64;
    let status = unsafe { lcp_solve(2, M2.as_ptr(), Q2.as_ptr(), null(), &mut out2) };
    assert_eq!(status, LCP_STATUS_BAD_INPUT);
    assert!(
        last_error().contains("out->z is not aligned"),
        "{}",
        last_error()
    );
    assert_eq!(zbuf, [SENTINEL; 3]);

    // A misaligned out: nothing can be written there, only the return value.
    let mut outs = [result(&mut [], &mut []), result(&mut [], &mut [])];
    let bad_out = (outs.as_mut_ptr() as *mut u8).wrapping_add(1) as *mut LcpResult;
    let status = unsafe { lcp_solve(2, M2.as_ptr(), Q2.as_ptr(), null(), bad_out) };
    assert_eq!(status, LCP_STATUS_BAD_INPUT);
    assert_eq!(last_error(), "out is not aligned for LcpResult");
    assert_eq!(outs[0].status, 99, "out untouched");
}

#[test]
fn n_zero_and_overflowing_n_are_bad_input() {
    let (mut z, mut w) = ([SENTINEL; 2], [SENTINEL; 2]);
    let mut out = result(&mut z, &mut w);
    let status = solve(0, &M2, &Q2, None, &mut out);
    assert_bad(status, &out, &z, &w, "n = 0");
    // n * n overflows: rejected before any read (z and w NULL, so that the
    // output arrays' size is not the first thing checked).
    let mut out = result(&mut [], &mut []);
    let status = solve(usize::MAX, &M2, &Q2, None, &mut out);
    assert_eq!(status, LCP_STATUS_BAD_INPUT);
    assert!(last_error().contains("overflows"), "{}", last_error());
    // n * n fits but n * n doubles do not fit in memory; and n = 100,000
    // (80 GB of M), which the caller may hold (mapped lazily) but the
    // solver's copies would not fit: a failed allocation aborted the
    // process (a review, 2026-12-25). Refused before any read.
    for n in [1 << 31, 100_000] {
        if n == 100_000 && lcp::memory_limit().is_none() {
            continue; // nothing to refuse it with: it would read M
        }
        let status = solve(n, &M2, &Q2, None, &mut out);
        assert_eq!(status, LCP_STATUS_BAD_INPUT);
        let e = last_error();
        match lcp::memory_limit() {
            Some(_) => assert!(e.contains("this process may use"), "{n}: {e}"),
            None => assert!(e.contains("do not fit"), "{n}: {e}"),
        }
    }
}

#[test]
fn nan_and_infinite_entries_are_bad_input() {
    let (mut z, mut w) = ([SENTINEL; 2], [SENTINEL; 2]);
    for (m, q, needle) in [
        ([2.0, f64::NAN, 1.0, 2.0], Q2, "not finite"),
        ([2.0, 1.0, 1.0, f64::INFINITY], Q2, "not finite"),
        (M2, [f64::NEG_INFINITY, -6.0], "q[0]"),
        (M2, [-5.0, f64::NAN], "q[1]"),
    ] {
        let mut out = result(&mut z, &mut w);
        let status = solve(2, &m, &q, None, &mut out);
        assert_bad(status, &out, &z, &w, needle);
    }
}

#[test]
fn unknown_methods_and_bad_tolerances_are_bad_input() {
    let (mut z, mut w) = ([SENTINEL; 2], [SENTINEL; 2]);
    for method in [LCP_METHOD_PGS + 1, -1, 42, c_int::MAX] {
        let mut out = result(&mut z, &mut w);
        let options = LcpOptions {
            method,
            ..Default::default()
        };
        let status = solve(2, &M2, &Q2, Some(&options), &mut out);
        assert_bad(
            status,
            &out,
            &z,
            &w,
            &format!("method {method} is not one of"),
        );
    }
    for tolerance in [f64::NAN, -1e-12, 1.0, 1.5, f64::INFINITY] {
        let mut out = result(&mut z, &mut w);
        let options = LcpOptions {
            tolerance,
            ..Default::default()
        };
        let status = solve(2, &M2, &Q2, Some(&options), &mut out);
        assert_bad(status, &out, &z, &w, "tolerance");
    }
}

#[test]
fn overlapping_z_and_w_are_bad_input() {
    let mut buffer = [SENTINEL; 3];
    let mut out = result(&mut [], &mut []);
    out.z = buffer.as_mut_ptr();
    out.w = buffer.as_mut_ptr().wrapping_add(1);
    let status = solve(2, &M2, &Q2, None, &mut out);
    assert_eq!(status, LCP_STATUS_BAD_INPUT);
    assert_eq!(last_error(), "out->z and out->w overlap");
    assert_eq!(buffer, [SENTINEL; 3]);
    // Adjacent is fine.
    let mut buffer = [SENTINEL; 4];
    out.w = buffer.as_mut_ptr().wrapping_add(2);
    out.z = buffer.as_mut_ptr();
    assert_eq!(solve(2, &M2, &Q2, None, &mut out), LCP_STATUS_SOLVED);
    assert!((buffer[1] - 7.0 / 3.0).abs() < 1e-14 && buffer[3].abs() < 1e-14);
}

/// Murty's problem: Lemke needs 2^n pivots.
fn murty(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut m = vec![0.0; n * n];
    for i in 0..n {
        m[i * n + i] = 1.0;
        for j in i + 1..n {
            m[i * n + j] = 2.0;
        }
    }
    let q = (1..=n)
        .map(|i| -((1u64 << n) as f64 - (1u64 << (i - 1)) as f64))
        .collect();
    (m, q)
}

#[test]
fn the_pivot_limit_gives_max_pivots_and_a_candidate() {
    let (m, q) = murty(6);
    let (mut z, mut w) = ([SENTINEL; 6], [SENTINEL; 6]);
    let mut out = result(&mut z, &mut w);
    let options = LcpOptions {
        method: LCP_METHOD_LEMKE,
        max_pivots: 10,
        ..Default::default()
    };
    let status = solve(6, &m, &q, Some(&options), &mut out);
    assert_eq!(status, LCP_STATUS_MAX_PIVOTS);
    assert_eq!(text(lcp_status_name(status)), "max_pivots");
    assert_eq!(method_name(&out), "lemke");
    assert!(out.pivots <= 10, "{}", out.pivots);
    assert!(z.iter().all(|&v| v != SENTINEL), "the candidate is written");
    assert_eq!(last_error(), "", "an algorithm's status is not an error");
    // Without the limit: solved, z = 2^(n-1) e_n, 2^n pivots.
    let options = LcpOptions {
        method: LCP_METHOD_LEMKE,
        ..Default::default()
    };
    let mut out = result(&mut z, &mut w);
    assert_eq!(
        solve(6, &m, &q, Some(&options), &mut out),
        LCP_STATUS_SOLVED
    );
    assert_eq!(z, [0.0, 0.0, 0.0, 0.0, 0.0, 32.0]);
    assert_eq!(out.pivots, 64);
}

#[test]
fn an_lcp_without_solution_reports_the_methods_status() {
    // w = -z - 1 < 0 for every z >= 0.
    let (m, q) = ([-1.0], [-1.0]);
    let lcp = Lcp::from_rows(1, &m, &q).unwrap();
    let expected = solve_lcp_with(&lcp, &SolveOptions::default()).unwrap();
    assert!(!expected.solution.status.is_solved());
    let (mut z, mut w) = ([SENTINEL], [SENTINEL]);
    let mut out = result(&mut z, &mut w);
    let status = solve(1, &m, &q, None, &mut out);
    assert_eq!(status, status_code(expected.solution.status));
    assert_ne!(status, LCP_STATUS_SOLVED);
    assert_eq!(method_name(&out), expected.solution.solver);
    assert_eq!(z[0], expected.solution.z[0]);
}

#[test]
fn every_status_has_its_name() {
    let names = [
        (LCP_STATUS_SOLVED, "solved"),
        (LCP_STATUS_RAY_TERMINATION, "ray_termination"),
        (LCP_STATUS_INFEASIBLE, "infeasible"),
        (LCP_STATUS_MAX_PIVOTS, "max_pivots"),
        (LCP_STATUS_OUTSIDE_CLASS, "outside_class"),
        (LCP_STATUS_INACCURATE, "inaccurate"),
        (LCP_STATUS_NUMERICAL_FAILURE, "numerical_failure"),
        (LCP_STATUS_BAD_INPUT, "bad_input"),
        (LCP_STATUS_INTERNAL_ERROR, "internal_error"),
    ];
    for (code, name) in names {
        assert_eq!(text(lcp_status_name(code)), name);
    }
    for other in [7, -3, 100, c_int::MIN, c_int::MAX] {
        assert_eq!(text(lcp_status_name(other)), "unknown");
    }
    // The names are the Rust crate's.
    for s in [
        LcpStatus::Solved,
        LcpStatus::RayTermination,
        LcpStatus::Infeasible,
        LcpStatus::MaxPivots,
        LcpStatus::OutsideClass,
        LcpStatus::Inaccurate,
        LcpStatus::NumericalFailure,
    ] {
        assert_eq!(text(lcp_status_name(status_code(s))), s.as_str());
    }
    // Static: the same pointer every time.
    assert_eq!(lcp_status_name(0), lcp_status_name(0));
}

#[test]
fn the_version_is_the_crates() {
    assert_eq!(text(lcp_version()), env!("CARGO_PKG_VERSION"));
}

fn row_major(lcp: &Lcp) -> Vec<f64> {
    lcp.m_row_major()
}

#[test]
fn siconos_files_through_the_abi_match_solve_lcp_with() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../lcp/tests/data/siconos");
    let methods = [
        (LCP_METHOD_AUTO, Method::Auto),
        (LCP_METHOD_LEMKE, Method::Lemke),
        (LCP_METHOD_DANTZIG, Method::Dantzig),
        (LCP_METHOD_BPP, Method::Bpp),
        (LCP_METHOD_QP, Method::Qp),
        (LCP_METHOD_ENUMERATE, Method::Enumerate),
        (LCP_METHOD_PGS, Method::Pgs),
    ];
    let mut solved = 0;
    for name in [
        "lcp_deudeu.dat",
        "lcp_CPS_4.dat",
        "lcp_exp_murty.dat",
        "lcp_ortiz.dat",
    ] {
        let lcp = read_siconos(&dir.join(name)).unwrap_or_else(|e| panic!("{e}"));
        let n = lcp.dim();
        let m = row_major(&lcp);
        let q = lcp.q().to_vec();
        for (code, method) in methods {
            let expected = solve_lcp_with(
                &lcp,
                &SolveOptions {
                    solver: method,
                    ..Default::default()
                },
            )
            .unwrap()
            .solution;
            let (mut z, mut w) = (vec![SENTINEL; n], vec![SENTINEL; n]);
            let mut out = result(&mut z, &mut w);
            let options = LcpOptions {
                method: code,
                ..Default::default()
            };
            let status = solve(n, &m, &q, Some(&options), &mut out);
            let what = format!("{name} {method}");
            assert_eq!(status, status_code(expected.status), "{what}");
            assert_eq!(method_name(&out), expected.solver, "{what}");
            assert_eq!(out.pivots, expected.pivots, "{what}");
            assert_eq!(z.as_slice(), expected.z.as_slice(), "{what}");
            assert_eq!(w.as_slice(), expected.w.as_slice(), "{what}");
            assert_eq!(
                out.residual.to_bits(),
                expected.residual.natural.to_bits(),
                "{what}"
            );
            if status == LCP_STATUS_SOLVED {
                solved += 1;
            }
        }
        // Auto solves every one of these files.
        let mut out = result(&mut [], &mut []);
        assert_eq!(
            solve(n, &m, &q, None, &mut out),
            LCP_STATUS_SOLVED,
            "{name}"
        );
    }
    assert!(solved >= 12, "{solved} of 28 solved");
}

/// `lcp_read_siconos`: the size query, the data equal to the Rust reader's,
/// and each misuse a named bad-input error.
#[test]
fn read_siconos_in_two_calls_and_its_errors() {
    let file =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../lcp/tests/data/siconos/lcp_deudeu.dat");
    let path = std::ffi::CString::new(file.to_str().unwrap()).unwrap();
    let rust = read_siconos(&file).unwrap();
    let last_error = || {
        unsafe { CStr::from_ptr(lcp_last_error()) }
            .to_str()
            .unwrap()
            .to_owned()
    };
    let mut n = 0usize;
    let status = unsafe { lcp_read_siconos(path.as_ptr(), &mut n, null_mut(), null_mut(), 0) };
    assert_eq!((status, n), (LCP_OK, rust.dim()));
    let (mut m, mut q) = (vec![0.0; n * n], vec![0.0; n]);
    let status =
        unsafe { lcp_read_siconos(path.as_ptr(), &mut n, m.as_mut_ptr(), q.as_mut_ptr(), n) };
    assert_eq!(status, LCP_OK);
    assert_eq!(q, rust.q());
    for i in 0..n {
        for j in 0..n {
            assert_eq!(m[i * n + j], rust.m()[(i, j)]);
        }
    }
    // Too small, one array only, NULL path, a missing file.
    let status =
        unsafe { lcp_read_siconos(path.as_ptr(), &mut n, m.as_mut_ptr(), q.as_mut_ptr(), 1) };
    assert_eq!(status, LCP_STATUS_BAD_INPUT);
    assert!(
        last_error().contains("exceeds capacity = 1"),
        "{}",
        last_error()
    );
    let status = unsafe { lcp_read_siconos(path.as_ptr(), &mut n, m.as_mut_ptr(), null_mut(), n) };
    assert_eq!(status, LCP_STATUS_BAD_INPUT);
    assert!(
        last_error().contains("both m_row_major and q"),
        "{}",
        last_error()
    );
    let status = unsafe { lcp_read_siconos(null(), &mut n, null_mut(), null_mut(), 0) };
    assert_eq!(
        (status, last_error().as_str()),
        (LCP_STATUS_BAD_INPUT, "path is NULL")
    );
    let missing = std::ffi::CString::new("/nonexistent/lcp.dat").unwrap();
    let status = unsafe { lcp_read_siconos(missing.as_ptr(), &mut n, null_mut(), null_mut(), 0) };
    assert_eq!(status, LCP_STATUS_BAD_INPUT);
    assert!(
        last_error().starts_with("/nonexistent/lcp.dat: "),
        "{}",
        last_error()
    );
}
