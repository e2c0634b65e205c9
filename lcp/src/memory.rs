//! The memory a dense problem needs and the memory this process may use:
//! a problem whose dense copies would not fit is refused before they are
//! allocated (the file readers, the C API and Python call
//! [`check_dense_memory`]).

use crate::LcpError;

/// Dense `n x n` copies that reading and solving a problem may hold at
/// once: M, its equilibrated copy, and Lemke's tableau (`n x 2n`), the
/// largest of the methods' work arrays.
pub const DENSE_COPIES: u64 = 4;

/// Bytes that reading and solving a problem of dimension `n` may need:
/// [`DENSE_COPIES`] dense copies of `8 n^2` bytes.
///
/// ```
/// assert_eq!(lcpsolve::dense_bytes(20_000), 12_800_000_000);
/// ```
pub fn dense_bytes(n: usize) -> u64 {
    DENSE_COPIES.saturating_mul(8u64.saturating_mul((n as u64).saturating_mul(n as u64)))
}

/// The memory this process may use for a problem, in bytes, and where the
/// figure comes from: the smaller of the memory available on the machine
/// (`MemAvailable`) and the process's address-space limit (`ulimit -v`),
/// where Linux tells them (`/proc`); `None` elsewhere.
/// [`read_siconos`](crate::read_siconos) and
/// [`parse_siconos`](crate::parse_siconos) refuse a file whose [`dense_bytes`] exceed it
/// before allocating M.
pub fn memory_limit() -> Option<(u64, &'static str)> {
    let available = std::fs::read_to_string("/proc/meminfo").ok().and_then(|t| {
        let line = t.lines().find(|l| l.starts_with("MemAvailable:"))?;
        let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
        Some((
            kb.saturating_mul(1024),
            "the memory available on this machine",
        ))
    });
    let address_space = std::fs::read_to_string("/proc/self/limits")
        .ok()
        .and_then(|t| {
            let line = t.lines().find(|l| l.starts_with("Max address space"))?;
            let soft = line["Max address space".len()..]
                .split_whitespace()
                .next()?;
            Some((
                soft.parse::<u64>().ok()?,
                "this process's address-space limit",
            ))
        });
    match (available, address_space) {
        (Some(a), Some(b)) => Some(if b.0 < a.0 { b } else { a }),
        (a, b) => a.or(b),
    }
}

/// [`check_dense_memory`] does not read the memory limit for problems
/// whose [`dense_bytes`] are at most this (256 MiB: n up to about 2,900).
pub const UNCHECKED_DENSE_BYTES: u64 = 256 << 20;

/// Refuses a problem of dimension `n` whose [`dense_bytes`] exceed the
/// [`memory_limit`], before anything of size `n x n` is allocated: an
/// allocation that fails aborts the process (the C API's and Python's
/// callers with it), it is not an error they can catch. `Ok` where the
/// limit is unknown, and without asking it below [`UNCHECKED_DENSE_BYTES`]
/// (reading `/proc` costs more than solving a small problem, which engines
/// call in tight loops).
pub fn check_dense_memory(n: usize) -> Result<(), LcpError> {
    let needed = dense_bytes(n);
    if needed <= UNCHECKED_DENSE_BYTES {
        return Ok(());
    }
    if let Some((bytes, source)) = memory_limit() {
        if needed > bytes {
            return Err(LcpError::InvalidProblem(format!(
                "n = {n}: its dense M and the solvers' copies of it need about {} \
                 ({DENSE_COPIES} x 8 n^2 bytes), more than the {} this process may use \
                 ({source})",
                gigabytes(needed),
                gigabytes(bytes)
            )));
        }
    }
    Ok(())
}

/// `3.2 GB`.
pub(crate) fn gigabytes(b: u64) -> String {
    format!("{:.1} GB", b as f64 / 1e9)
}
