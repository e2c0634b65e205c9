//! Reading a Siconos LCP file into caller-owned arrays
//! ([`lcp_read_siconos`]).

use std::ffi::{c_char, c_int};

use crate::*;

/// Reads a Siconos LCP file (dense or sparse-block storage, the format of
/// the Rust crate's `read_siconos`, checked as strictly) in two calls:
///
/// 1. `lcp_read_siconos(path, &n, NULL, NULL, 0)` writes the dimension to
///    `*n`;
/// 2. with `m_row_major` (n * n doubles, M row by row) and `q` (n doubles)
///    allocated by the caller, `lcp_read_siconos(path, &n, m, q, n)` fills
///    them. `capacity` is the n the arrays were sized for; a file with a
///    larger n is `LCP_STATUS_BAD_INPUT` and nothing is written.
///
/// Returns `LCP_OK` (0), `LCP_STATUS_BAD_INPUT` (a NULL or misaligned
/// pointer, only one of `m_row_major` and `q` given, a file that cannot be
/// read or is malformed: `lcp_last_error` names the file and the place) or
/// `LCP_STATUS_INTERNAL_ERROR` (a caught panic).
///
/// # Safety
/// `path` is NULL or a NUL-terminated string; the non-NULL `n`,
/// `m_row_major` and `q` point to 1, `capacity * capacity` and `capacity`
/// writable elements.
#[no_mangle]
pub unsafe extern "C" fn lcp_read_siconos(
    path: *const c_char,
    n: *mut usize,
    m_row_major: *mut f64,
    q: *mut f64,
    capacity: usize,
) -> c_int {
    // SAFETY: the caller's promises are passed on.
    let result = catch_unwind(AssertUnwindSafe(|| unsafe {
        read_into(path, n, m_row_major, q, capacity)
    }));
    let (status, message) = match result {
        Ok(Ok(())) => (LCP_OK, String::new()),
        Ok(Err(BadInput(message))) => (LCP_STATUS_BAD_INPUT, message),
        Err(payload) => (LCP_STATUS_INTERNAL_ERROR, internal_error(&*payload)),
    };
    set_last_error(&message);
    status
}

/// The file name of a C path (bytes on Unix, UTF-8 elsewhere).
fn path_of(bytes: &[u8]) -> Result<std::path::PathBuf, BadInput> {
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStrExt;
        Ok(std::ffi::OsStr::from_bytes(bytes).into())
    }
    #[cfg(not(unix))]
    {
        std::str::from_utf8(bytes)
            .map(Into::into)
            .map_err(|_| bad("path is not UTF-8"))
    }
}

/// The body of [`lcp_read_siconos`].
///
/// # Safety
/// As [`lcp_read_siconos`].
unsafe fn read_into(
    path: *const c_char,
    n: *mut usize,
    m_row_major: *mut f64,
    q: *mut f64,
    capacity: usize,
) -> Result<(), BadInput> {
    if path.is_null() {
        return Err(bad("path is NULL"));
    }
    if n.is_null() || !(n as usize).is_multiple_of(align_of::<usize>()) {
        return Err(bad("n is NULL or not aligned for size_t"));
    }
    if m_row_major.is_null() != q.is_null() {
        return Err(bad(
            "give both m_row_major and q, or neither (to ask for n)",
        ));
    }
    for (name, p) in [("m_row_major", m_row_major), ("q", q)] {
        if !(p as usize).is_multiple_of(align_of::<f64>()) {
            return Err(bad(format!("{name} is not aligned for double")));
        }
    }
    // SAFETY: non-NULL and NUL-terminated by the caller's promise.
    let file = path_of(unsafe { CStr::from_ptr(path) }.to_bytes())?;
    let lcp = lcp::read_siconos(&file).map_err(|e| bad(format!("{}: {e}", file.display())))?;
    let dim = lcp.dim();
    if !m_row_major.is_null() && dim > capacity {
        return Err(bad(format!(
            "{}: n = {dim} exceeds capacity = {capacity}",
            file.display()
        )));
    }
    // SAFETY: checked non-NULL and aligned.
    unsafe { *n = dim };
    if m_row_major.is_null() {
        return Ok(());
    }
    let m = lcp.m();
    for i in 0..dim {
        for j in 0..dim {
            // SAFETY: i * dim + j < dim^2 <= capacity^2 elements.
            unsafe { *m_row_major.add(i * dim + j) = m[(i, j)] };
        }
    }
    for (i, v) in lcp.q().iter().enumerate() {
        // SAFETY: i < dim <= capacity elements.
        unsafe { *q.add(i) = *v };
    }
    Ok(())
}
