//! `lcp_solve_mlcp` and `lcp_solve_boxed` called directly from Rust:
//! answers, bad input, and the Siconos files against the Rust crate.

use std::ffi::{c_char, CStr};
use std::path::PathBuf;
use std::ptr::{null, null_mut};

use lcp::{read_mlcp, read_relay, solve_boxed, solve_mlcp, BoxedOptions, MlcpOptions};
use lcp_capi::*;

fn result(z: &mut [f64], w: &mut [f64]) -> LcpResult {
    LcpResult {
        status: 99,
        residual: 0.0,
        pivots: 99,
        seconds: -1.0,
        z: z.as_mut_ptr(),
        w: w.as_mut_ptr(),
        method: [b'x' as c_char; LCP_METHOD_NAME_LEN],
    }
}

fn method(r: &LcpResult) -> String {
    let bytes: Vec<u8> = r
        .method
        .iter()
        .take_while(|&&c| c != 0)
        .map(|&c| c as u8)
        .collect();
    String::from_utf8(bytes).unwrap()
}

fn last_error() -> String {
    // SAFETY: never NULL, NUL-terminated.
    unsafe { CStr::from_ptr(lcp_last_error()) }
        .to_str()
        .unwrap()
        .to_string()
}

#[test]
fn the_rigid_body_mlcp_with_a_zero() {
    // A = 0, C = [1 1], D = [1; 1], B = I, a = -2, b = (0, 1).
    let (mut u, mut v, mut w) = ([0.0], [0.0; 2], [0.0; 2]);
    let mut out = result(&mut v, &mut w);
    let status = unsafe {
        lcp_solve_mlcp(
            1,
            2,
            [0.0].as_ptr(),
            [1.0, 1.0].as_ptr(),
            [1.0, 1.0].as_ptr(),
            [1.0, 0.0, 0.0, 1.0].as_ptr(),
            [-2.0].as_ptr(),
            [0.0, 1.0].as_ptr(),
            LCP_MLCP_AUTO,
            null(),
            u.as_mut_ptr(),
            &mut out,
        )
    };
    assert_eq!(status, LCP_STATUS_SOLVED, "{}", last_error());
    assert_eq!(out.status, status);
    assert_eq!(method(&out), "pivot");
    assert!(out.residual <= 1e-12);
    assert!((v[0] - 1.5).abs() < 1e-14 && (v[1] - 0.5).abs() < 1e-14 && (u[0] + 1.5).abs() < 1e-14);
    assert!(w[0].abs() < 1e-14 && w[1].abs() < 1e-14);
    // Schur cannot: A = 0.
    let status = unsafe {
        lcp_solve_mlcp(
            1,
            2,
            [0.0].as_ptr(),
            [1.0, 1.0].as_ptr(),
            [1.0, 1.0].as_ptr(),
            [1.0, 0.0, 0.0, 1.0].as_ptr(),
            [-2.0].as_ptr(),
            [0.0, 1.0].as_ptr(),
            LCP_MLCP_SCHUR,
            null(),
            null_mut(),
            &mut out,
        )
    };
    assert_eq!(status, LCP_STATUS_NUMERICAL_FAILURE);
}

#[test]
fn mlcp_bad_input() {
    let (mut v, mut w) = ([0.0; 1], [0.0; 1]);
    let mut out = result(&mut v, &mut w);
    let one = [1.0];
    let call = |out: &mut LcpResult, a: *const f64, method: i32, n: usize, m: usize| unsafe {
        lcp_solve_mlcp(
            n,
            m,
            a,
            one.as_ptr(),
            one.as_ptr(),
            one.as_ptr(),
            one.as_ptr(),
            one.as_ptr(),
            method,
            null(),
            null_mut(),
            out,
        )
    };
    assert_eq!(
        call(&mut out, null(), LCP_MLCP_AUTO, 1, 1),
        LCP_STATUS_BAD_INPUT
    );
    assert!(last_error().contains("a_block is NULL"), "{}", last_error());
    assert_eq!(call(&mut out, one.as_ptr(), 7, 1, 1), LCP_STATUS_BAD_INPUT);
    assert!(last_error().contains("mlcp_method 7"));
    assert_eq!(
        call(&mut out, one.as_ptr(), LCP_MLCP_AUTO, 0, 0),
        LCP_STATUS_BAD_INPUT
    );
    let nan = [f64::NAN];
    assert_eq!(
        call(&mut out, nan.as_ptr(), LCP_MLCP_AUTO, 1, 1),
        LCP_STATUS_BAD_INPUT
    );
    assert!(out.residual.is_nan());
    // n = 0 with NULL free blocks is an LCP: 1 v - 1 >= 0 ... v = 1.
    let status = unsafe {
        lcp_solve_mlcp(
            0,
            1,
            null(),
            null(),
            null(),
            one.as_ptr(),
            null(),
            [-1.0].as_ptr(),
            LCP_MLCP_AUTO,
            null(),
            null_mut(),
            &mut out,
        )
    };
    assert_eq!(status, LCP_STATUS_SOLVED, "{}", last_error());
    assert_eq!(v[0], 1.0);
}

#[test]
fn boxed_answers_and_bad_input() {
    let inf = f64::INFINITY;
    let (mut z, mut w) = ([0.0; 2], [0.0; 2]);
    let mut out = result(&mut z, &mut w);
    let m = [2.0, 1.0, 1.0, 2.0];
    let q = [-5.0, 0.0];
    for code in [LCP_BOXED_AUTO, LCP_BOXED_BPP, LCP_BOXED_MLCP, LCP_BOXED_PGS] {
        let status = unsafe {
            lcp_solve_boxed(
                2,
                m.as_ptr(),
                q.as_ptr(),
                [0.0, -inf].as_ptr(),
                [1.0, inf].as_ptr(),
                code,
                null(),
                &mut out,
            )
        };
        assert_eq!(status, LCP_STATUS_SOLVED, "{code}: {}", last_error());
        assert_eq!(z[0], 1.0, "{code}");
        assert!((z[1] + 0.5).abs() < 1e-12, "{code}");
    }
    assert_eq!(method(&out), "pgs");
    let status = unsafe {
        lcp_solve_boxed(
            2,
            m.as_ptr(),
            q.as_ptr(),
            [2.0, 0.0].as_ptr(),
            [1.0, 1.0].as_ptr(),
            LCP_BOXED_AUTO,
            null(),
            &mut out,
        )
    };
    assert_eq!(status, LCP_STATUS_BAD_INPUT);
    assert!(last_error().contains("lo = 2 > hi = 1"), "{}", last_error());
    let status = unsafe {
        lcp_solve_boxed(
            2,
            m.as_ptr(),
            q.as_ptr(),
            [0.0; 2].as_ptr(),
            [1.0; 2].as_ptr(),
            9,
            null(),
            &mut out,
        )
    };
    assert_eq!(status, LCP_STATUS_BAD_INPUT);
    // PGS with one sweep on a coupled problem: max_pivots, said so.
    let opts = LcpOptions {
        max_pivots: 1,
        ..Default::default()
    };
    let status = unsafe {
        lcp_solve_boxed(
            2,
            [2.0, 1.9, 1.9, 2.0].as_ptr(),
            [-1.0, -1.0].as_ptr(),
            [0.0; 2].as_ptr(),
            [inf; 2].as_ptr(),
            LCP_BOXED_PGS,
            &opts,
            &mut out,
        )
    };
    assert_eq!(status, LCP_STATUS_MAX_PIVOTS);
    // Sizes before pointers (a review, 2026-12-25: n = 2^40 read "out->z
    // and out->w overlap"), and memory before any copy (n = 100,000 aborted
    // the process in the allocation).
    let mut out = result(&mut z, &mut w);
    for n in [1usize << 40, usize::MAX / 2, 100_000] {
        if n == 100_000 && lcp::memory_limit().is_none() {
            continue;
        }
        let status = unsafe {
            lcp_solve_boxed(
                n,
                m.as_ptr(),
                q.as_ptr(),
                [0.0; 2].as_ptr(),
                [1.0; 2].as_ptr(),
                LCP_BOXED_AUTO,
                null(),
                &mut out,
            )
        };
        assert_eq!(status, LCP_STATUS_BAD_INPUT);
        let e = last_error();
        assert!(
            !e.contains("overlap") && (e.contains("overflows") || e.contains("may use")),
            "{n}: {e}"
        );
    }
}

fn data(dir: &str) -> Vec<PathBuf> {
    let d = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../lcp/tests/data")
        .join(dir);
    let mut v: Vec<PathBuf> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "dat"))
        .collect();
    v.sort();
    v
}

#[test]
fn the_siconos_files_give_the_rust_answers() {
    for path in data("mlcp") {
        let Ok(p) = read_mlcp(&path) else { continue }; // Rectangular is refused
        let want = solve_mlcp(&p, &MlcpOptions::default()).unwrap();
        let (n, m) = (p.n(), p.m());
        let full = p.m_row_major();
        let s = n + m;
        let block = |r0: usize, r1: usize, c0: usize, c1: usize| -> Vec<f64> {
            (r0..r1)
                .flat_map(|i| full[i * s + c0..i * s + c1].to_vec())
                .collect()
        };
        let (a, c, d, b) = (
            block(0, n, 0, n),
            block(0, n, n, s),
            block(n, s, 0, n),
            block(n, s, n, s),
        );
        let (mut u, mut v, mut w) = (vec![0.0; n], vec![0.0; m], vec![0.0; m]);
        let mut out = result(&mut v, &mut w);
        let status = unsafe {
            lcp_solve_mlcp(
                n,
                m,
                a.as_ptr(),
                c.as_ptr(),
                d.as_ptr(),
                b.as_ptr(),
                p.q()[..n].as_ptr(),
                p.q()[n..].as_ptr(),
                LCP_MLCP_AUTO,
                null(),
                u.as_mut_ptr(),
                &mut out,
            )
        };
        assert_eq!(status, LCP_STATUS_SOLVED, "{}", path.display());
        assert_eq!((u, v), (want.u, want.v), "{}", path.display());
    }
    for path in data("relay") {
        let p = read_relay(&path).unwrap();
        let want = solve_boxed(&p, &BoxedOptions::default()).unwrap();
        let n = p.dim();
        let rows: Vec<f64> = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .map(|(i, j)| p.m_entry(i, j))
            .collect();
        let (mut z, mut w) = (vec![0.0; n], vec![0.0; n]);
        let mut out = result(&mut z, &mut w);
        let status = unsafe {
            lcp_solve_boxed(
                n,
                rows.as_ptr(),
                p.q().as_ptr(),
                p.lo().as_ptr(),
                p.hi().as_ptr(),
                LCP_BOXED_AUTO,
                null(),
                &mut out,
            )
        };
        assert_eq!(status, status_code(want.status), "{}", path.display());
        assert_eq!(z, want.z, "{}", path.display());
    }
}
