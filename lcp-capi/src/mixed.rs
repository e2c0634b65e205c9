//! The mixed and boxed LCP through the C ABI: [`lcp_solve_mlcp`] and
//! [`lcp_solve_boxed`], with the conventions of `lcp_solve` (the same
//! `LcpOptions`, `LcpResult`, status codes and last error).

use std::ffi::{c_char, c_int};
use std::mem::size_of;

use lcp::{
    solve_boxed, solve_mlcp, BoxedLcp, BoxedMethod, BoxedOptions, Mlcp, MlcpMethod, MlcpOptions,
    PgsSettings,
};

use crate::{
    bad, check_output, guarded, input_slice, solve_options, status_code, BadInput, LcpOptions,
    LcpResult, LCP_METHOD_NAME_LEN,
};

/// `auto` for `lcp_solve_mlcp`: `schur`, then `pivot`.
pub const LCP_MLCP_AUTO: c_int = 0;
/// `schur`: eliminate u through an LU of A (A invertible).
pub const LCP_MLCP_SCHUR: c_int = 1;
/// `pivot`: pivot on the free rows and a complementary set (A singular).
pub const LCP_MLCP_PIVOT: c_int = 2;

/// `auto` for `lcp_solve_boxed`: `bpp`, then `mlcp`.
pub const LCP_BOXED_AUTO: c_int = 0;
/// `bpp`: block principal pivoting with bounds.
pub const LCP_BOXED_BPP: c_int = 1;
/// `mlcp`: the problem rewritten as a mixed LCP.
pub const LCP_BOXED_MLCP: c_int = 2;
/// `pgs`: projected Gauss-Seidel (approximate; `max_pivots` is its sweep
/// limit).
pub const LCP_BOXED_PGS: c_int = 3;

/// A slice of `len` values, NULL allowed when `len` is 0.
///
/// # Safety
/// As [`input_slice`].
unsafe fn slice_or_empty<'a>(
    ptr: *const f64,
    len: usize,
    what: &str,
) -> Result<&'a [f64], BadInput> {
    if len == 0 && ptr.is_null() {
        return Ok(&[]);
    }
    // SAFETY: passed on.
    unsafe { input_slice(ptr, len, what) }
}

/// `rows * cols`, or bad input.
fn area(rows: usize, cols: usize, what: &str) -> Result<usize, BadInput> {
    rows.checked_mul(cols)
        .ok_or_else(|| bad(format!("{what}: {rows} x {cols} overflows")))
}

/// Copies `src` into the caller's `dst` (NULL: skipped).
///
/// # Safety
/// `dst` is NULL or an aligned array of `src.len()` writable doubles.
unsafe fn write_out(dst: *mut f64, src: &[f64]) {
    if !dst.is_null() {
        // SAFETY: as promised; the source is our own vector.
        unsafe { std::ptr::copy_nonoverlapping(src.as_ptr(), dst, src.len()) };
    }
}

/// Errors when two caller arrays of `la` and `lb` doubles overlap.
fn disjoint(a: *mut f64, la: usize, b: *mut f64, lb: usize, what: &str) -> Result<(), BadInput> {
    if a.is_null() || b.is_null() || la == 0 || lb == 0 {
        return Ok(());
    }
    let (x, y) = (a as usize, b as usize);
    if x < y + lb * size_of::<f64>() && y < x + la * size_of::<f64>() {
        return Err(bad(format!("{what} overlap")));
    }
    Ok(())
}

/// The method name as a C array.
fn name_of(s: &str) -> [c_char; LCP_METHOD_NAME_LEN] {
    let mut name = [0 as c_char; LCP_METHOD_NAME_LEN];
    for (dst, &b) in name
        .iter_mut()
        .zip(s.as_bytes().iter().take(LCP_METHOD_NAME_LEN - 1))
    {
        *dst = b as c_char;
    }
    name
}

/// Reads the caller's options (NULL: the defaults).
///
/// # Safety
/// `options` is NULL or points to a readable `LcpOptions`.
unsafe fn read_options(options: *const LcpOptions) -> Result<Option<LcpOptions>, BadInput> {
    if options.is_null() {
        Ok(None)
    } else if !(options as usize).is_multiple_of(std::mem::align_of::<LcpOptions>()) {
        Err(bad("options is not aligned for LcpOptions"))
    } else {
        // SAFETY: non-NULL and aligned; any bit pattern is valid.
        Ok(Some(unsafe { *options }))
    }
}

/// Solves the mixed LCP `A u + C v + a = 0`, `w = D u + B v + b >= 0`,
/// `v >= 0`, `v . w = 0` (Siconos' form; `lcpsolve::solve_mlcp`).
///
/// - `n`, `m`: the sizes of u and v (`n + m >= 1`; `n = 0` is an LCP,
///   `A = 0` is allowed, e.g. a force-controlled rigid body).
/// - `a_block` (n * n), `c_block` (n * m), `d_block` (m * n), `b_block`
///   (m * m): the blocks row by row; `a_vec` (n), `b_vec` (m). A pointer
///   may be NULL when its length is 0.
/// - `mlcp_method`: `LCP_MLCP_AUTO`, `_SCHUR` or `_PIVOT`.
/// - `options`: NULL or an `LcpOptions`: `tolerance` (the bar on the MLCP
///   residual), `method` and `max_pivots` (for the reduced LCP).
/// - `u_out`: NULL or n doubles for u.
/// - `out`: required; `out->z` (m doubles for v) and `out->w` (m doubles
///   for w) may be NULL; `out->method` gets `"schur"` or `"pivot"`,
///   `out->residual` the MLCP residual (`MlcpResidual::natural`).
///
/// Returns the status code as `lcp_solve` does.
///
/// # Safety
/// The non-NULL pointers point to as many readable or writable elements
/// as stated above.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn lcp_solve_mlcp(
    n: usize,
    m: usize,
    a_block: *const f64,
    c_block: *const f64,
    d_block: *const f64,
    b_block: *const f64,
    a_vec: *const f64,
    b_vec: *const f64,
    mlcp_method: c_int,
    options: *const LcpOptions,
    u_out: *mut f64,
    out: *mut LcpResult,
) -> c_int {
    let body = |out: *mut LcpResult| -> Result<c_int, BadInput> {
        let method = match mlcp_method {
            LCP_MLCP_AUTO => MlcpMethod::Auto,
            LCP_MLCP_SCHUR => MlcpMethod::Schur,
            LCP_MLCP_PIVOT => MlcpMethod::Pivot,
            other => {
                return Err(bad(format!(
                    "mlcp_method {other} is not LCP_MLCP_AUTO (0), _SCHUR (1) or _PIVOT (2)"
                )))
            }
        };
        let total = n
            .checked_add(m)
            .ok_or_else(|| bad(format!("n + m overflows for n = {n}, m = {m}")))?;
        area(total, total, "the MLCP's matrix")?;
        lcp::check_dense_memory(total).map_err(|e| bad(e.to_string()))?;
        // SAFETY: `out` is checked by `guarded`.
        let (v_out, w_out) = unsafe { ((*out).z, (*out).w) };
        check_output(u_out, n, "u_out")?;
        check_output(v_out, m, "out->z")?;
        check_output(w_out, m, "out->w")?;
        disjoint(v_out, m, w_out, m, "out->z and out->w")?;
        disjoint(u_out, n, v_out, m, "u_out and out->z")?;
        disjoint(u_out, n, w_out, m, "u_out and out->w")?;
        // SAFETY: the caller's promise.
        let o = unsafe { read_options(options) }?;
        let mut mo = MlcpOptions {
            method,
            lcp: solve_options(o.as_ref())?,
            ..Default::default()
        };
        mo.tolerance = mo.lcp.tolerance;
        let p = {
            // SAFETY: checked inside; the caller promises the lengths.
            let blocks = unsafe {
                [
                    slice_or_empty(a_block, area(n, n, "A")?, "a_block")?,
                    slice_or_empty(c_block, area(n, m, "C")?, "c_block")?,
                    slice_or_empty(d_block, area(m, n, "D")?, "d_block")?,
                    slice_or_empty(b_block, area(m, m, "B")?, "b_block")?,
                    slice_or_empty(a_vec, n, "a_vec")?,
                    slice_or_empty(b_vec, m, "b_vec")?,
                ]
            };
            let [a, c, d, b, av, bv] = blocks;
            // Copied before any output is written (outputs may alias inputs).
            Mlcp::from_blocks(n, m, a, c, d, b, av, bv).map_err(|e| bad(e.to_string()))?
        };
        let r = solve_mlcp(&p, &mo).map_err(|e| bad(e.to_string()))?;
        let status = status_code(r.status);
        // SAFETY: NULL or checked arrays of the right lengths.
        unsafe {
            write_out(u_out, &r.u);
            write_out(v_out, &r.v);
            write_out(w_out, &r.w);
            (*out).status = status;
            (*out).residual = r.residual.natural;
            (*out).pivots = r.pivots;
            (*out).seconds = r.seconds;
            (*out).method = name_of(&r.method);
        }
        Ok(status)
    };
    // SAFETY: `guarded` checks `out`; the rest is the caller's promise.
    unsafe { guarded(out, body) }
}

/// Solves the boxed LCP `lo <= z <= hi`, `w = M z + q`, with `w >= 0`
/// where `z = lo`, `w <= 0` where `z = hi`, `w = 0` between
/// (`lcpsolve::solve_boxed`). Bounds may be `-INFINITY` / `INFINITY` and
/// equal; `lo > hi` or NaN is bad input.
///
/// - `m_row_major` (n * n), `q`, `lo`, `hi` (n each).
/// - `boxed_method`: `LCP_BOXED_AUTO`, `_BPP`, `_MLCP` or `_PGS`.
/// - `options`: NULL or an `LcpOptions`: `tolerance`, `max_pivots` (the
///   iteration limit of `bpp` and the sweep limit of `pgs`), `method` (for
///   the LCP of the `mlcp` route).
/// - `out`: as for `lcp_solve` (`out->z`, `out->w`: n doubles or NULL).
///
/// # Safety
/// The non-NULL pointers point to as many readable or writable elements
/// as stated above.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn lcp_solve_boxed(
    n: usize,
    m_row_major: *const f64,
    q: *const f64,
    lo: *const f64,
    hi: *const f64,
    boxed_method: c_int,
    options: *const LcpOptions,
    out: *mut LcpResult,
) -> c_int {
    let body = |out: *mut LcpResult| -> Result<c_int, BadInput> {
        let method = match boxed_method {
            LCP_BOXED_AUTO => BoxedMethod::Auto,
            LCP_BOXED_BPP => BoxedMethod::Bpp,
            LCP_BOXED_MLCP => BoxedMethod::Mlcp,
            LCP_BOXED_PGS => BoxedMethod::Pgs,
            other => {
                return Err(bad(format!(
                "boxed_method {other} is not LCP_BOXED_AUTO (0), _BPP (1), _MLCP (2) or _PGS (3)"
            )))
            }
        };
        if n == 0 {
            return Err(bad("n = 0: the problem is empty"));
        }
        // The size before the pointers: `n * n` that overflows is the
        // cause, not the outputs' overlap it would imply.
        area(n, n, "M")?;
        lcp::check_dense_memory(n).map_err(|e| bad(e.to_string()))?;
        // SAFETY: `out` is checked by `guarded`.
        let (z_out, w_out) = unsafe { ((*out).z, (*out).w) };
        check_output(z_out, n, "out->z")?;
        check_output(w_out, n, "out->w")?;
        disjoint(z_out, n, w_out, n, "out->z and out->w")?;
        // SAFETY: the caller's promise.
        let o = unsafe { read_options(options) }?;
        let lcp_options = solve_options(o.as_ref())?;
        let limit = o.map(|o| o.max_pivots).filter(|&k| k > 0);
        let bo = BoxedOptions {
            method,
            tolerance: lcp_options.tolerance,
            max_iterations: limit,
            pgs: PgsSettings {
                max_sweeps: limit,
                ..Default::default()
            },
            mlcp: MlcpOptions {
                lcp: lcp_options,
                ..Default::default()
            },
        };
        let p = {
            // SAFETY: checked inside; the caller promises the lengths.
            let (mm, qq, l, h) = unsafe {
                (
                    input_slice(m_row_major, area(n, n, "M")?, "m_row_major")?,
                    input_slice(q, n, "q")?,
                    input_slice(lo, n, "lo")?,
                    input_slice(hi, n, "hi")?,
                )
            };
            BoxedLcp::from_rows(n, mm, qq, l, h).map_err(|e| bad(e.to_string()))?
        };
        let r = solve_boxed(&p, &bo).map_err(|e| bad(e.to_string()))?;
        let status = status_code(r.status);
        // SAFETY: NULL or checked arrays of n doubles.
        unsafe {
            write_out(z_out, &r.z);
            write_out(w_out, &r.w);
            (*out).status = status;
            (*out).residual = r.residual.natural;
            (*out).pivots = r.pivots;
            (*out).seconds = r.seconds;
            (*out).method = name_of(&r.method);
        }
        Ok(status)
    };
    // SAFETY: `guarded` checks `out`; the rest is the caller's promise.
    unsafe { guarded(out, body) }
}
