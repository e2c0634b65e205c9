//! The Siconos MLCP file format (`mixedLinearComplementarity_newFromFile`
//! and `..._printInFile` in Siconos' MixedLinearComplementarityProblem.c).
//!
//! Whitespace-separated tokens:
//!
//! ```text
//! st1 st2        0 or 1 each, not both 0: the (M, q) form, the ABCD form
//! n m            free and complementary sizes, n + m > 0
//! -- if st1:
//!    block starts, strictly increasing from 0, the last one n + m
//!    one 0/1 per block: 1 = complementarity rows, 0 = equality rows
//!    storage 0 (dense), size0, size1, size0 size1 again (= n + m each),
//!    then M COLUMN-MAJOR (Siconos breaks the line every size1 values)
//!    q (n + m values)
//! -- if st2 (each row of a block on its own line):
//!    A (n x n), B (m x m), C (n x m), D (m x n) ROW BY ROW, a (n), b (m)
//! anything after the last vector is ignored (Siconos' suite appends a
//! reference answer there)
//! ```
//!
//! The equality blocks of the (M, q) form must hold n rows; their indices
//! become `u` in order, the others `v`. When both forms are given they
//! must agree entry for entry (an error names the first that does not).
//! Only dense M is read (the sparse storages are an error naming them).
//! Every size is checked before anything is allocated: against
//! [`ReadLimits`] and against the bytes left in the file.

use std::io::BufReader;
use std::path::Path;

use crate::dense::Dense;
use crate::io::Tokens;
use crate::{LcpError, Mlcp};

/// Size limits of the MLCP and relay readers, checked before allocating.
///
/// ```
/// use lcpsolve::{parse_mlcp_with, ReadLimits};
/// let text = "0 1\n1 1\n2\n1\n1\n1\n-1\n1\n";
/// let tight = ReadLimits { max_entries: 3, ..Default::default() };
/// let err = parse_mlcp_with(text, "<tiny>", &tight).unwrap_err().to_string();
/// assert!(err.contains("max_entries"), "{err}");
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ReadLimits {
    /// The largest dimension (n + m, or the relay n). Default: 20 000.
    pub max_dim: usize,
    /// The largest number of matrix entries a file may declare
    /// (`(n + m)^2`). Default: 100 000 000 (800 MB of f64).
    pub max_entries: u64,
}

impl Default for ReadLimits {
    fn default() -> Self {
        Self {
            max_dim: crate::io::MAX_FILE_DIM,
            max_entries: 100_000_000,
        }
    }
}

impl ReadLimits {
    /// Errors when a square matrix of dimension `dim` is beyond the limits.
    pub(crate) fn check(&self, t: &Tokens<'_>, dim: usize, what: &str) -> Result<(), LcpError> {
        if dim > self.max_dim {
            return Err(t.err(format!(
                "{what}: dimension {dim} exceeds the limit max_dim = {}",
                self.max_dim
            )));
        }
        let entries = (dim as u64).saturating_mul(dim as u64);
        if entries > self.max_entries {
            return Err(t.err(format!(
                "{what}: {entries} matrix entries exceed the limit max_entries = {}",
                self.max_entries
            )));
        }
        Ok(())
    }
}

/// Parses an MLCP in the Siconos format with the default [`ReadLimits`];
/// `path` names the source in errors.
///
/// ```
/// // ABCD form only: n = 1, m = 1; A = 1, B = 1, C = -1, D = 1, a = 0, b = -1.
/// let text = "0\n1\n1\n1\n1\n1\n-1\n1\n0\n-1\n";
/// let p = lcpsolve::parse_mlcp(text, "<example>").unwrap();
/// assert_eq!((p.n(), p.m()), (1, 1));
/// let again = lcpsolve::parse_mlcp(&lcpsolve::to_siconos_mlcp(&p), "<again>").unwrap();
/// assert_eq!(again, p);
/// assert!(lcpsolve::parse_mlcp("0\n1\n1\n", "<short>").is_err());
/// ```
pub fn parse_mlcp(text: &str, path: &str) -> Result<Mlcp, LcpError> {
    parse_mlcp_with(text, path, &ReadLimits::default())
}

/// [`parse_mlcp`] with the given limits.
pub fn parse_mlcp_with(text: &str, path: &str, limits: &ReadLimits) -> Result<Mlcp, LcpError> {
    let len = text.len() as u64;
    parse_stream(
        &mut Tokens::new(Box::new(text.as_bytes()), len, path),
        limits,
    )
}

/// Reads an MLCP file in the Siconos format (regular files only, streamed).
pub fn read_mlcp(path: &Path) -> Result<Mlcp, LcpError> {
    read_mlcp_with(path, &ReadLimits::default())
}

/// [`read_mlcp`] with the given limits.
pub fn read_mlcp_with(path: &Path, limits: &ReadLimits) -> Result<Mlcp, LcpError> {
    with_file(path, |t| parse_stream(t, limits))
}

/// Opens a regular file and runs `parse` on its tokens, keeping a read
/// error's `io::Error` as the source.
pub(crate) fn with_file<T>(
    path: &Path,
    parse: impl FnOnce(&mut Tokens<'_>) -> Result<T, LcpError>,
) -> Result<T, LcpError> {
    let label = path.display().to_string();
    let io = |source| LcpError::Io {
        path: label.clone(),
        source,
    };
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(LcpError::Parse {
            path: label.clone(),
            reason: "not a regular file (a directory, device, FIFO or socket)".into(),
        });
    }
    let file = std::fs::File::open(path).map_err(io)?;
    let len = file.metadata().map_err(io)?.len();
    let mut t = Tokens::new(Box::new(BufReader::new(file)), len, &label);
    let result = parse(&mut t);
    match (result, t.io_error.take()) {
        (Err(_), Some(source)) => Err(io(source)),
        (result, _) => result,
    }
}

/// A 0/1 flag.
fn flag(t: &mut Tokens<'_>, what: &str) -> Result<bool, LcpError> {
    match t.usize(what)? {
        0 => Ok(false),
        1 => Ok(true),
        other => Err(t.err(format!(
            "line {}: {what} is {other}, expected 0 or 1",
            t.line
        ))),
    }
}

/// Reads a dense NumericsMatrix of `dim x dim` (storage, sizes, values
/// column-major with Siconos' line breaks every `dim` values).
pub(crate) fn dense_matrix(t: &mut Tokens<'_>, dim: usize, name: &str) -> Result<Dense, LcpError> {
    let storage = t.usize(&format!("the storage type of {name} (0 dense)"))?;
    if storage != 0 {
        return Err(t.err(format!(
            "line {}: storage type {storage} of {name} is not supported (only 0, dense; \
             1 is sparse block, 2 sparse)",
            t.line
        )));
    }
    t.expect_eq(&format!("the number of rows of {name}"), dim)?;
    t.expect_eq(&format!("the number of columns of {name}"), dim)?;
    t.expect_eq(&format!("the number of rows of {name} (repeated)"), dim)?;
    t.expect_eq(&format!("the number of columns of {name} (repeated)"), dim)?;
    t.expect_room((dim * dim) as u64, &format!("{name} ({dim} x {dim})"))?;
    let mut mat = Dense::zeros(dim, dim);
    for j in 0..dim {
        t.record(
            dim,
            &format!("column {j} of {name}"),
            |i, v| mat[(i, j)] = v,
            |i| format!("{name}[{i}][{j}]"),
        )?;
    }
    Ok(mat)
}

/// Reads `rows x cols` values row by row, each row a record.
fn row_block(t: &mut Tokens<'_>, rows: usize, cols: usize, name: &str) -> Result<Dense, LcpError> {
    let mut mat = Dense::zeros(rows, cols);
    for i in 0..rows {
        t.record(
            cols,
            &format!("row {i} of {name}"),
            |j, v| mat[(i, j)] = v,
            |j| format!("{name}[{i}][{j}]"),
        )?;
    }
    Ok(mat)
}

/// The (M, q) form: the block layout, M and q, permuted to (u, v) order.
fn parse_mq(t: &mut Tokens<'_>, n: usize, m: usize) -> Result<(Dense, Vec<f64>), LcpError> {
    let size = n + m;
    let mut starts = vec![t.usize("the first block start")?];
    if starts[0] != 0 {
        return Err(t.err(format!(
            "line {}: the first block start is {}, expected 0",
            t.line, starts[0]
        )));
    }
    while *starts.last().expect("not empty") < size {
        let s = t.usize("a block start")?;
        if s <= *starts.last().expect("not empty") || s > size {
            return Err(t.err(format!(
                "line {}: block start {s} after {} (they must increase up to n + m = {size})",
                t.line,
                starts.last().expect("not empty")
            )));
        }
        starts.push(s);
    }
    let mut is_comp = vec![false; size];
    for b in 0..starts.len() - 1 {
        let c = flag(
            t,
            &format!("the type of block {b} (1 complementarity, 0 equality)"),
        )?;
        is_comp[starts[b]..starts[b + 1]].fill(c);
    }
    let free = is_comp.iter().filter(|c| !**c).count();
    if free != n {
        return Err(t.err(format!(
            "line {}: the equality blocks hold {free} rows, but n = {n}",
            t.line
        )));
    }
    let mat = dense_matrix(t, size, "M")?;
    let mut q = vec![0.0; size];
    t.record(size, "q", |i, v| q[i] = v, |i| format!("q[{i}]"))?;
    // (u, v) order: the equality indices first, each group in file order.
    let order: Vec<usize> = (0..size)
        .filter(|&i| !is_comp[i])
        .chain((0..size).filter(|&i| is_comp[i]))
        .collect();
    let mat = Dense::from_fn(size, size, |i, j| mat[(order[i], order[j])]);
    let q = order.iter().map(|&i| q[i]).collect();
    Ok((mat, q))
}

/// The ABCD form, assembled into `[A C; D B]` and `[a; b]`.
fn parse_abcd(t: &mut Tokens<'_>, n: usize, m: usize) -> Result<(Dense, Vec<f64>), LcpError> {
    t.expect_room(
        ((n + m) * (n + m) + n + m) as u64,
        "the blocks A, B, C, D, a, b",
    )?;
    let a = row_block(t, n, n, "A")?;
    let b = row_block(t, m, m, "B")?;
    let c = row_block(t, n, m, "C")?;
    let d = row_block(t, m, n, "D")?;
    let mut q = vec![0.0; n + m];
    t.record(n, "a", |i, v| q[i] = v, |i| format!("a[{i}]"))?;
    // b is the last record: a reference answer may follow on its line.
    for i in 0..m {
        q[n + i] = t.f64(&format!("b[{i}]"))?;
    }
    let mat = Dense::from_fn(n + m, n + m, |i, j| match (i < n, j < n) {
        (true, true) => a[(i, j)],
        (true, false) => c[(i, j - n)],
        (false, true) => d[(i - n, j)],
        (false, false) => b[(i - n, j - n)],
    });
    Ok((mat, q))
}

/// The parser behind [`parse_mlcp_with`] and [`read_mlcp_with`].
fn parse_stream(t: &mut Tokens<'_>, limits: &ReadLimits) -> Result<Mlcp, LcpError> {
    let st1 = flag(t, "the (M, q) storage flag")?;
    let st2 = flag(t, "the ABCD storage flag")?;
    if !st1 && !st2 {
        return Err(t.err("both storage flags are 0: the file holds no problem".into()));
    }
    let n = t.usize("n, the number of free unknowns")?;
    let m = t.usize("m, the number of complementary unknowns")?;
    let size = n
        .checked_add(m)
        .filter(|&s| s > 0)
        .ok_or_else(|| t.err(format!("n + m must be positive (n = {n}, m = {m})")))?;
    limits.check(t, size, "the MLCP")?;
    let mq = if st1 { Some(parse_mq(t, n, m)?) } else { None };
    let abcd = if st2 {
        Some(parse_abcd(t, n, m)?)
    } else {
        None
    };
    let (mat, q) = match (mq, abcd) {
        (Some((m1, q1)), Some((m2, q2))) => {
            for j in 0..size {
                for i in 0..size {
                    if m1[(i, j)] != m2[(i, j)] {
                        return Err(t.err(format!(
                            "the (M, q) and ABCD forms disagree: M[{i}][{j}] = {:e} but the \
                             ABCD blocks give {:e}",
                            m1[(i, j)],
                            m2[(i, j)]
                        )));
                    }
                }
            }
            if let Some(i) = (0..size).find(|&i| q1[i] != q2[i]) {
                return Err(t.err(format!(
                    "the (M, q) and ABCD forms disagree: q[{i}] = {:e} but [a; b] gives {:e}",
                    q1[i], q2[i]
                )));
            }
            (m2, q2)
        }
        (Some(x), None) | (None, Some(x)) => x,
        (None, None) => unreachable!("checked above"),
    };
    Mlcp::from_dense(n, m, mat, q).map_err(|e| t.err(e.to_string()))
}

/// Writes an MLCP in the Siconos format with both storages (as the files
/// of Siconos' suite), values printed to round-trip exactly.
pub fn to_siconos_mlcp(p: &Mlcp) -> String {
    let (n, m) = (p.n(), p.m());
    let size = n + m;
    let num = |v: f64| format!("{v:e}");
    let line = |vals: Vec<String>| vals.join(" ") + "\n";
    let mut s = format!("1\n1\n{n}\n{m}\n");
    let (starts, kinds) = match (n, m) {
        (0, _) => (format!("0 {m}"), "1".to_string()),
        (_, 0) => (format!("0 {n}"), "0".to_string()),
        _ => (format!("0 {n} {size}"), "0 1".to_string()),
    };
    s.push_str(&format!(
        "{starts}\n{kinds}\n0\n{size}\n{size}\n{size}\t{size}\n"
    ));
    for j in 0..size {
        s.push_str(&line((0..size).map(|i| num(p.entry(i, j))).collect()));
    }
    s.push_str(&line(p.q().iter().map(|&v| num(v)).collect()));
    let block = |s: &mut String, r0: usize, r1: usize, c0: usize, c1: usize| {
        for i in r0..r1 {
            s.push_str(&line((c0..c1).map(|j| num(p.entry(i, j))).collect()));
        }
    };
    block(&mut s, 0, n, 0, n); // A
    block(&mut s, n, size, n, size); // B
    block(&mut s, 0, n, n, size); // C
    block(&mut s, n, size, 0, n); // D
    s.push_str(&line(p.q()[..n].iter().map(|&v| num(v)).collect()));
    s.push_str(&line(p.q()[n..].iter().map(|&v| num(v)).collect()));
    s
}
