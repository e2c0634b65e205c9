//! The Siconos relay file format (`relay_newFromFile` and
//! `relay_printInFile` in Siconos' RelayProblem.c):
//!
//! ```text
//! n
//! M        a dense NumericsMatrix: storage 0, n, n, "n n" again, then
//!          the n * n values COLUMN-MAJOR (each line a column)
//! q        n values
//! lb       n values (`-inf` allowed)
//! ub       n values (`inf` allowed)
//! ```
//!
//! Strict like the MLCP reader: every record that starts on its own line
//! ends its line, sizes are checked against [`crate::ReadLimits`] and the
//! bytes left before allocating, and anything after `ub` (on later lines
//! or on its own) is ignored.

use std::path::Path;

use crate::io::Tokens;
use crate::mlcp::{dense_matrix, with_file};
use crate::{BoxedLcp, LcpError, ReadLimits};

/// Parses a relay (boxed LCP) problem in the Siconos format with the
/// default [`ReadLimits`]; `path` names the source in errors.
///
/// ```
/// // n = 1, M = [1], q = 0.5, lb = 0, ub = 1 (Siconos' step_1x1.dat).
/// let text = "1\n0\n1\n1\n1\t1\n1.0\n0.5\n0\n1\n";
/// let p = lcpsolve::parse_relay(text, "<step>").unwrap();
/// assert_eq!(p.hi(), &[1.0]);
/// let again = lcpsolve::parse_relay(&lcpsolve::to_siconos_relay(&p), "<again>").unwrap();
/// assert_eq!(again, p);
/// assert!(lcpsolve::parse_relay("1\n0\n1\n1\n1 1\n1\n0.5\n2\n1\n", "<lo > hi>").is_err());
/// ```
pub fn parse_relay(text: &str, path: &str) -> Result<BoxedLcp, LcpError> {
    parse_relay_with(text, path, &ReadLimits::default())
}

/// [`parse_relay`] with the given limits.
pub fn parse_relay_with(text: &str, path: &str, limits: &ReadLimits) -> Result<BoxedLcp, LcpError> {
    let len = text.len() as u64;
    parse_stream(
        &mut Tokens::new(Box::new(text.as_bytes()), len, path),
        limits,
    )
}

/// Reads a relay file (regular files only, streamed).
pub fn read_relay(path: &Path) -> Result<BoxedLcp, LcpError> {
    read_relay_with(path, &ReadLimits::default())
}

/// [`read_relay`] with the given limits.
pub fn read_relay_with(path: &Path, limits: &ReadLimits) -> Result<BoxedLcp, LcpError> {
    with_file(path, |t| parse_stream(t, limits))
}

/// A bound: a number or `inf`/`-inf` (never NaN).
fn bound(t: &mut Tokens<'_>, what: &str) -> Result<f64, LcpError> {
    let (line, tok) = t.raw(what)?;
    match tok.parse::<f64>() {
        Ok(v) if !v.is_nan() => Ok(v),
        _ => Err(t.err(format!(
            "line {line}: expected {what} (a number or inf), found `{tok}`"
        ))),
    }
}

fn parse_stream(t: &mut Tokens<'_>, limits: &ReadLimits) -> Result<BoxedLcp, LcpError> {
    let n = t.usize("the dimension n")?;
    if n == 0 {
        return Err(t.err("the dimension n is 0".into()));
    }
    limits.check(t, n, "the relay problem")?;
    let m = dense_matrix(t, n, "M")?;
    let mut q = vec![0.0; n];
    t.record(n, "q", |i, v| q[i] = v, |i| format!("q[{i}]"))?;
    let mut lo = vec![0.0; n];
    let own = t.at_line_start();
    for (i, l) in lo.iter_mut().enumerate() {
        *l = bound(t, &format!("lb[{i}]"))?;
    }
    if own {
        t.expect_line_end("lb")?;
    }
    let mut hi = vec![0.0; n];
    for (i, h) in hi.iter_mut().enumerate() {
        *h = bound(t, &format!("ub[{i}]"))?;
    }
    BoxedLcp::from_dense(m, q, lo, hi).map_err(|e| t.err(e.to_string()))
}

/// Writes a relay problem in the Siconos format, values printed to
/// round-trip exactly (infinite bounds as `inf`, `-inf`).
pub fn to_siconos_relay(p: &BoxedLcp) -> String {
    let n = p.dim();
    let line = |vals: &mut dyn Iterator<Item = f64>| {
        vals.map(|v| format!("{v:e}")).collect::<Vec<_>>().join(" ") + "\n"
    };
    let mut s = format!("{n}\n0\n{n}\n{n}\n{n}\t{n}\n");
    for j in 0..n {
        s.push_str(&line(&mut (0..n).map(|i| p.m_entry(i, j))));
    }
    s.push_str(&line(&mut p.q().iter().copied()));
    s.push_str(&line(&mut p.lo().iter().copied()));
    s.push_str(&line(&mut p.hi().iter().copied()));
    s
}
