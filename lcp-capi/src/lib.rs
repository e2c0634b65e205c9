//! A C ABI for the [`lcp`] crate.
//!
//! One solve call, [`lcp_solve`], with plain C structs for the options
//! ([`LcpOptions`]) and the result ([`LcpResult`]), integer status codes
//! (one per [`lcp::LcpStatus`] variant plus [`LCP_STATUS_BAD_INPUT`] and
//! [`LCP_STATUS_INTERNAL_ERROR`]), their names ([`lcp_status_name`]), the
//! version ([`lcp_version`]) and the message of the last failed call on the
//! calling thread ([`lcp_last_error`]). The header `include/lcpsolve.h` is
//! generated from this file by cbindgen and committed.
//!
//! Nothing is allocated for the caller: `z` and `w` go into arrays the
//! caller owns, so there is nothing to free. No Rust panic crosses into C:
//! [`lcp_solve`] catches them and returns [`LCP_STATUS_INTERNAL_ERROR`].
//!
//! ```c
//! double m[4] = {2, 1, 1, 2}, q[2] = {-5, -6}, z[2], w[2];
//! LcpResult r = {0};
//! r.z = z; r.w = w;
//! int status = lcp_solve(2, m, q, NULL, &r); /* LCP_STATUS_SOLVED */
//! ```

use std::cell::RefCell;
use std::ffi::{c_char, c_int, CStr, CString};
use std::mem::{align_of, size_of};
use std::panic::{catch_unwind, AssertUnwindSafe};

use lcp::{solve_lcp_with, Lcp, LcpStatus, Method, SolveOptions};

mod mixed;
mod read;
pub use mixed::*;
pub use read::*;

/// `z` solves the problem to the tolerance (`lcp::LcpStatus::Solved`).
pub const LCP_STATUS_SOLVED: c_int = 0;
/// The method found no solution: Lemke's path ended on a secondary ray
/// (for copositive-plus M a proof that none exists), or Dantzig stalled on
/// a PSD matrix (`lcp::LcpStatus::RayTermination`).
pub const LCP_STATUS_RAY_TERMINATION: c_int = 1;
/// The problem was proven infeasible (`lcp::LcpStatus::Infeasible`).
pub const LCP_STATUS_INFEASIBLE: c_int = 2;
/// The pivot or iteration limit was reached (`lcp::LcpStatus::MaxPivots`).
pub const LCP_STATUS_MAX_PIVOTS: c_int = 3;
/// M is outside the class the method handles, e.g. Dantzig on a matrix
/// that is neither P nor PSD (`lcp::LcpStatus::OutsideClass`).
pub const LCP_STATUS_OUTSIDE_CLASS: c_int = 4;
/// The method ended but its answer misses the residual bar
/// (`lcp::LcpStatus::Inaccurate`).
pub const LCP_STATUS_INACCURATE: c_int = 5;
/// A pivot or factorisation broke down in floating point
/// (`lcp::LcpStatus::NumericalFailure`).
pub const LCP_STATUS_NUMERICAL_FAILURE: c_int = 6;
/// Invalid input: a NULL or misaligned pointer where one is required,
/// n = 0, n * n overflowing, a NaN or infinite entry, an unknown method
/// code, a tolerance outside [0, 1), overlapping z and w. Nothing was
/// solved; `lcp_last_error()` says what was wrong.
pub const LCP_STATUS_BAD_INPUT: c_int = -1;
/// A bug: the solver panicked. The panic was caught at the boundary;
/// `lcp_last_error()` has its message. Please report it.
pub const LCP_STATUS_INTERNAL_ERROR: c_int = -2;

/// What `lcp_read_siconos` returns when it read the file (the value of
/// `LCP_STATUS_SOLVED`: no error).
pub const LCP_OK: c_int = 0;

/// `auto`: choose the method from M and fall back when one fails. The
/// default.
pub const LCP_METHOD_AUTO: c_int = 0;
/// `lemke`: Lemke's complementary pivoting only.
pub const LCP_METHOD_LEMKE: c_int = 1;
/// `dantzig`: Cottle-Dantzig principal pivoting only.
pub const LCP_METHOD_DANTZIG: c_int = 2;
/// `bpp`: block principal pivoting, then Lemke when it fails.
pub const LCP_METHOD_BPP: c_int = 3;
/// `qp`: the LCP as a convex QP (Clarabel), for positive semidefinite M.
pub const LCP_METHOD_QP: c_int = 4;
/// `enumerate`: the exact enumeration oracle, for n <= 16 (bad input
/// beyond).
pub const LCP_METHOD_ENUMERATE: c_int = 5;
/// `pgs`: projected Gauss-Seidel, with `LcpOptions::max_pivots` as its
/// sweep limit (default 10 000); it proves nothing and is not one of
/// `auto`'s methods.
pub const LCP_METHOD_PGS: c_int = 6;

/// The length of `LcpResult::method`, NUL included.
pub const LCP_METHOD_NAME_LEN: usize = 32;

/// Options of `lcp_solve`. Zero-initialised (`LcpOptions o = {0};`) means
/// the defaults, as does passing NULL.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct LcpOptions {
    /// One of the `LCP_METHOD_*` codes; another value is bad input.
    pub method: c_int,
    /// The bar for `LCP_STATUS_SOLVED`: residual <= tolerance, in (0, 1);
    /// 0 means the default, 1e-12. Negative, >= 1 or NaN: bad input.
    pub tolerance: f64,
    /// The pivot limit of Lemke and Dantzig (0 means the default,
    /// 50 n + 1000), and with `LCP_METHOD_PGS` the sweep limit of projected
    /// Gauss-Seidel (0 means the default, 10 000).
    pub max_pivots: usize,
}

/// What `lcp_solve` found. The caller sets `z` and `w` (or leaves them
/// NULL) before the call; `lcp_solve` fills in everything else.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct LcpResult {
    /// The status code, the same as `lcp_solve`'s return value.
    pub status: c_int,
    /// The residual ||min(z, w)||_inf / ||q||_inf of the answer on the
    /// original data; NaN for bad input or an internal error.
    pub residual: f64,
    /// Pivots (or iterations) of the method that answered.
    pub pivots: usize,
    /// Wall-clock seconds of the whole solve.
    pub seconds: f64,
    /// Caller-allocated array of n doubles for z, or NULL (not written).
    /// Written whenever a method ran (also when not solved: the best
    /// candidate); not written for bad input or an internal error.
    pub z: *mut f64,
    /// Caller-allocated array of n doubles for w = M z + q, or NULL. Must
    /// not overlap `z`.
    pub w: *mut f64,
    /// The name of the method that produced z (`"bpp"`, `"lemke"`,
    /// `"dantzig"`, `"qp"`, `"enumerate"`, `"pgs"`), NUL-terminated; empty when
    /// nothing was solved.
    pub method: [c_char; LCP_METHOD_NAME_LEN],
}

thread_local! {
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

fn set_last_error(message: &str) {
    // An interior NUL cannot come from our messages; drop it if it does.
    let c = CString::new(message.replace('\0', " ")).unwrap_or_default();
    LAST_ERROR.with(|e| *e.borrow_mut() = c);
}

/// A failed call: bad input, with the message for `lcp_last_error`.
pub(crate) struct BadInput(pub(crate) String);

pub(crate) fn bad(message: impl Into<String>) -> BadInput {
    BadInput(message.into())
}

/// Checks a pointer to `len` values of `T` and returns it as a slice.
///
/// # Safety
/// When `ptr` is non-NULL and aligned, the caller of the C function
/// promises `len` readable values behind it.
pub(crate) unsafe fn input_slice<'a, T>(
    ptr: *const T,
    len: usize,
    what: &str,
) -> Result<&'a [T], BadInput> {
    if ptr.is_null() {
        return Err(bad(format!("{what} is NULL")));
    }
    if !(ptr as usize).is_multiple_of(align_of::<T>()) {
        return Err(bad(format!("{what} is not aligned for its type")));
    }
    if len
        .checked_mul(size_of::<T>())
        .is_none_or(|bytes| bytes > isize::MAX as usize)
    {
        return Err(bad(format!("{what}: {len} entries do not fit in memory")));
    }
    // SAFETY: non-NULL, aligned, the size fits in isize, and the caller
    // promises `len` readable values.
    Ok(unsafe { std::slice::from_raw_parts(ptr, len) })
}

/// Checks an output array pointer (NULL allowed).
pub(crate) fn check_output(ptr: *mut f64, n: usize, what: &str) -> Result<(), BadInput> {
    if ptr.is_null() {
        return Ok(());
    }
    if !(ptr as usize).is_multiple_of(align_of::<f64>()) {
        return Err(bad(format!("{what} is not aligned for double")));
    }
    if n.checked_mul(size_of::<f64>())
        .is_none_or(|bytes| bytes > isize::MAX as usize)
    {
        return Err(bad(format!("{what}: {n} entries do not fit in memory")));
    }
    Ok(())
}

pub(crate) fn method_of(code: c_int) -> Result<Method, BadInput> {
    Ok(match code {
        LCP_METHOD_AUTO => Method::Auto,
        LCP_METHOD_LEMKE => Method::Lemke,
        LCP_METHOD_DANTZIG => Method::Dantzig,
        LCP_METHOD_BPP => Method::Bpp,
        LCP_METHOD_QP => Method::Qp,
        LCP_METHOD_ENUMERATE => Method::Enumerate,
        LCP_METHOD_PGS => Method::Pgs,
        other => {
            return Err(bad(format!(
                "method {other} is not one of LCP_METHOD_AUTO (0), _LEMKE (1), \
                 _DANTZIG (2), _BPP (3), _QP (4), _ENUMERATE (5), _PGS (6)"
            )))
        }
    })
}

/// The status code of an `lcp::LcpStatus`.
pub fn status_code(status: LcpStatus) -> c_int {
    match status {
        LcpStatus::Solved => LCP_STATUS_SOLVED,
        LcpStatus::RayTermination => LCP_STATUS_RAY_TERMINATION,
        LcpStatus::Infeasible => LCP_STATUS_INFEASIBLE,
        LcpStatus::MaxPivots => LCP_STATUS_MAX_PIVOTS,
        LcpStatus::OutsideClass => LCP_STATUS_OUTSIDE_CLASS,
        LcpStatus::Inaccurate => LCP_STATUS_INACCURATE,
        LcpStatus::NumericalFailure => LCP_STATUS_NUMERICAL_FAILURE,
    }
}

/// The `SolveOptions` of C options (NULL: the defaults).
pub(crate) fn solve_options(options: Option<&LcpOptions>) -> Result<SolveOptions, BadInput> {
    let o = options.copied().unwrap_or_default();
    let mut s = SolveOptions {
        solver: method_of(o.method)?,
        ..SolveOptions::default()
    };
    if o.tolerance != 0.0 {
        // NaN, negative and >= 1 are rejected by `validate` in the solve.
        s.tolerance = o.tolerance;
    }
    if o.max_pivots != 0 {
        s.max_pivots = Some(o.max_pivots);
        s.pgs.max_sweeps = Some(o.max_pivots);
    }
    Ok(s)
}

/// Writes the "nothing solved" fields of a result.
///
/// # Safety
/// `out` is non-NULL, aligned and points to a writable `LcpResult`.
unsafe fn write_failure(out: *mut LcpResult, status: c_int) {
    // SAFETY: as promised by the caller; place writes, no reference made.
    unsafe {
        (*out).status = status;
        (*out).residual = f64::NAN;
        (*out).pivots = 0;
        (*out).seconds = 0.0;
        (*out).method = [0; LCP_METHOD_NAME_LEN];
    }
}

/// The body of `lcp_solve` behind the pointer checks of `out`.
///
/// # Safety
/// As `lcp_solve`; `out` is checked non-NULL and aligned.
unsafe fn solve_into(
    n: usize,
    m_row_major: *const f64,
    q: *const f64,
    options: *const LcpOptions,
    out: *mut LcpResult,
) -> Result<c_int, BadInput> {
    if n == 0 {
        return Err(bad("n = 0: the problem is empty"));
    }
    let Some(nn) = n.checked_mul(n) else {
        return Err(bad(format!("n * n overflows for n = {n}")));
    };
    lcp::check_dense_memory(n).map_err(|e| bad(e.to_string()))?;
    // SAFETY: `out` is checked; reading the caller's two pointers.
    let (z_out, w_out) = unsafe { ((*out).z, (*out).w) };
    check_output(z_out, n, "out->z")?;
    check_output(w_out, n, "out->w")?;
    if !z_out.is_null() && !w_out.is_null() {
        let (z0, w0) = (z_out as usize, w_out as usize);
        let bytes = n * size_of::<f64>();
        if z0 < w0 + bytes && w0 < z0 + bytes {
            return Err(bad("out->z and out->w overlap"));
        }
    }
    let options = if options.is_null() {
        None
    } else if !(options as usize).is_multiple_of(align_of::<LcpOptions>()) {
        return Err(bad("options is not aligned for LcpOptions"));
    } else {
        // SAFETY: non-NULL and aligned; every bit pattern of its fields
        // (int, double, size_t) is valid; copied at once.
        Some(unsafe { *options })
    };
    let solve = solve_options(options.as_ref())?;
    let lcp = {
        // SAFETY: checked inside; the caller promises n * n and n doubles.
        let m = unsafe { input_slice(m_row_major, nn, "m_row_major") }?;
        let q = unsafe { input_slice(q, n, "q") }?;
        // Copies the data (and rejects NaN and infinities): the slices end
        // here, before anything is written to z or w, which may alias them.
        Lcp::from_rows(n, m, q).map_err(|e| bad(e.to_string()))?
    };
    let report = solve_lcp_with(&lcp, &solve).map_err(|e| bad(e.to_string()))?;
    let s = &report.solution;
    let status = status_code(s.status);
    // SAFETY: z_out and w_out are NULL or aligned arrays of n doubles the
    // caller owns (checked above, not overlapping each other); the sources
    // are our own vectors of length n.
    unsafe {
        if !z_out.is_null() {
            std::ptr::copy_nonoverlapping(s.z.as_ptr(), z_out, n);
        }
        if !w_out.is_null() {
            std::ptr::copy_nonoverlapping(s.w.as_ptr(), w_out, n);
        }
    }
    let mut name = [0 as c_char; LCP_METHOD_NAME_LEN];
    for (dst, &b) in name
        .iter_mut()
        .zip(s.solver.as_bytes().iter().take(LCP_METHOD_NAME_LEN - 1))
    {
        *dst = b as c_char;
    }
    // SAFETY: `out` is checked; place writes.
    unsafe {
        (*out).status = status;
        (*out).residual = s.residual.natural;
        (*out).pivots = s.pivots;
        (*out).seconds = s.seconds;
        (*out).method = name;
    }
    Ok(status)
}

/// Runs `body` with a checked `out`, turning bad input and panics into
/// status codes, the last error and the failure fields of `*out`.
///
/// # Safety
/// `out` is NULL or points to a writable `LcpResult` (checked here for
/// NULL and alignment).
pub(crate) unsafe fn guarded(
    out: *mut LcpResult,
    body: impl FnOnce(*mut LcpResult) -> Result<c_int, BadInput>,
) -> c_int {
    if out.is_null() {
        set_last_error("out is NULL");
        return LCP_STATUS_BAD_INPUT;
    }
    if !(out as usize).is_multiple_of(align_of::<LcpResult>()) {
        set_last_error("out is not aligned for LcpResult");
        return LCP_STATUS_BAD_INPUT;
    }
    set_last_error("");
    let (status, message) = match catch_unwind(AssertUnwindSafe(|| body(out))) {
        Ok(Ok(status)) => return status,
        Ok(Err(BadInput(message))) => (LCP_STATUS_BAD_INPUT, message),
        Err(payload) => (LCP_STATUS_INTERNAL_ERROR, internal_error(&*payload)),
    };
    // A panicking payload's drop could panic again; it is dropped above,
    // inside the match, which is fine for the payloads of panic!().
    set_last_error(&message);
    // SAFETY: `out` is checked non-NULL and aligned.
    unsafe { write_failure(out, status) };
    status
}

/// Solves LCP(q, M): find z >= 0 with w = M z + q >= 0 and z . w = 0.
///
/// - `n`: the dimension, >= 1 (n = 0 is `LCP_STATUS_BAD_INPUT`).
/// - `m_row_major`: n * n doubles, M row by row (`M[i][j]` at `i * n + j`).
/// - `q`: n doubles.
/// - `options`: NULL for the defaults (auto, tolerance 1e-12, default pivot
///   limit), or an `LcpOptions`.
/// - `out`: required; set `out->z` and `out->w` to arrays of n doubles (or
///   NULL) before the call; every other field is written.
///
/// Returns the status code, also in `out->status`: `LCP_STATUS_SOLVED`,
/// another `LCP_STATUS_*` of the algorithm (z and w then hold the best
/// candidate), `LCP_STATUS_BAD_INPUT` (nothing solved, z and w untouched,
/// `out` untouched too when it is NULL or misaligned) or
/// `LCP_STATUS_INTERNAL_ERROR` (a caught panic). Every pointer is checked
/// for NULL and alignment; the sizes behind them are the caller's promise.
/// The inputs are copied before z and w are written, so `z` may be the
/// caller's `q`. Thread-safe: calls share no state (the last error is per
/// thread).
///
/// # Safety
/// The non-NULL pointers must point to as many readable (`m_row_major`,
/// `q`, `options`) or writable (`out`, `out->z`, `out->w`) elements as
/// stated above.
#[no_mangle]
pub unsafe extern "C" fn lcp_solve(
    n: usize,
    m_row_major: *const f64,
    q: *const f64,
    options: *const LcpOptions,
    out: *mut LcpResult,
) -> c_int {
    // SAFETY: the caller's promises are passed on; `guarded` checks `out`.
    unsafe { guarded(out, |out| solve_into(n, m_row_major, q, options, out)) }
}

/// The name of a status code, a static NUL-terminated string:
/// `"solved"`, `"ray_termination"`, `"infeasible"`, `"max_pivots"`,
/// `"outside_class"`, `"inaccurate"`, `"numerical_failure"` (the names of
/// the Rust crate and the `lcrpim lcp` command), `"bad_input"`,
/// `"internal_error"`, and `"unknown"` for any other value. Never NULL.
#[no_mangle]
pub extern "C" fn lcp_status_name(status: c_int) -> *const c_char {
    status_name(status).as_ptr()
}

/// The Rust side of [`lcp_status_name`].
pub fn status_name(status: c_int) -> &'static CStr {
    match status {
        LCP_STATUS_SOLVED => c"solved",
        LCP_STATUS_RAY_TERMINATION => c"ray_termination",
        LCP_STATUS_INFEASIBLE => c"infeasible",
        LCP_STATUS_MAX_PIVOTS => c"max_pivots",
        LCP_STATUS_OUTSIDE_CLASS => c"outside_class",
        LCP_STATUS_INACCURATE => c"inaccurate",
        LCP_STATUS_NUMERICAL_FAILURE => c"numerical_failure",
        LCP_STATUS_BAD_INPUT => c"bad_input",
        LCP_STATUS_INTERNAL_ERROR => c"internal_error",
        _ => c"unknown",
    }
}

/// The version of this library (`lcp-capi`, released with `lcp`), e.g.
/// `"0.1.0"`; a static NUL-terminated string.
#[no_mangle]
pub extern "C" fn lcp_version() -> *const c_char {
    VERSION.as_ptr()
}

const VERSION: &CStr =
    match CStr::from_bytes_with_nul(concat!(env!("CARGO_PKG_VERSION"), "\0").as_bytes()) {
        Ok(v) => v,
        Err(_) => panic!("the version has no interior NUL"),
    };

/// The message of the last `lcp_solve` or `lcp_read_siconos` on the
/// calling thread that returned
/// `LCP_STATUS_BAD_INPUT` or `LCP_STATUS_INTERNAL_ERROR`; the empty string
/// after a call that ran a method (whatever its status) and before any
/// call. NUL-terminated, never NULL, valid until the next call of either
/// on this thread; do not free it.
#[no_mangle]
pub extern "C" fn lcp_last_error() -> *const c_char {
    // The CString lives in the thread-local until the next set_last_error
    // on this thread, which only lcp_solve and lcp_read_siconos call.
    LAST_ERROR.with(|e| e.borrow().as_ptr())
}

/// The message of a panic caught at the boundary.
pub(crate) fn internal_error(payload: &(dyn std::any::Any + Send)) -> String {
    let what = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".into());
    format!("internal error: {what}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_method_has_one_code_and_no_other_code_is_a_method() {
        let codes: Vec<Method> = (LCP_METHOD_AUTO..=LCP_METHOD_PGS)
            .map(|c| method_of(c).map_err(|_| c).unwrap())
            .collect();
        assert_eq!(codes, Method::ALL.to_vec());
        for bad in [-1, LCP_METHOD_PGS + 1, 100] {
            assert!(method_of(bad).is_err(), "{bad}");
        }
    }

    fn empty_result() -> LcpResult {
        LcpResult {
            status: 99,
            residual: 0.0,
            pivots: 7,
            seconds: 1.0,
            z: std::ptr::null_mut(),
            w: std::ptr::null_mut(),
            method: [b'x' as c_char; LCP_METHOD_NAME_LEN],
        }
    }

    fn last_error() -> String {
        // SAFETY: lcp_last_error never returns NULL and NUL-terminates.
        unsafe { CStr::from_ptr(lcp_last_error()) }
            .to_str()
            .unwrap()
            .to_string()
    }

    #[test]
    fn a_panic_in_the_body_becomes_an_internal_error_status() {
        let mut out = empty_result();
        let status = unsafe { guarded(&mut out, |_| panic!("boom {}", 42)) };
        assert_eq!(status, LCP_STATUS_INTERNAL_ERROR);
        assert_eq!(out.status, LCP_STATUS_INTERNAL_ERROR);
        assert!(out.residual.is_nan());
        assert_eq!(out.pivots, 0);
        assert_eq!(out.method[0], 0);
        assert_eq!(last_error(), "internal error: boom 42");
        // A &str payload too.
        let status = unsafe { guarded(&mut out, |_| panic!("plain")) };
        assert_eq!(status, LCP_STATUS_INTERNAL_ERROR);
        assert_eq!(last_error(), "internal error: plain");
    }

    #[test]
    fn a_successful_body_clears_the_last_error() {
        set_last_error("old");
        let mut out = empty_result();
        let status = unsafe { guarded(&mut out, |_| Ok(LCP_STATUS_SOLVED)) };
        assert_eq!(status, LCP_STATUS_SOLVED);
        assert_eq!(last_error(), "");
    }

    #[test]
    fn every_lcp_status_has_its_own_code_and_the_crate_name() {
        let all = [
            LcpStatus::Solved,
            LcpStatus::RayTermination,
            LcpStatus::Infeasible,
            LcpStatus::MaxPivots,
            LcpStatus::OutsideClass,
            LcpStatus::Inaccurate,
            LcpStatus::NumericalFailure,
        ];
        let mut codes: Vec<c_int> = all.iter().map(|&s| status_code(s)).collect();
        for (&s, &c) in all.iter().zip(&codes) {
            assert_eq!(status_name(c).to_str().unwrap(), s.as_str());
        }
        codes.push(LCP_STATUS_BAD_INPUT);
        codes.push(LCP_STATUS_INTERNAL_ERROR);
        let n = codes.len();
        codes.sort();
        codes.dedup();
        assert_eq!(codes.len(), n, "status codes are distinct");
    }
}
