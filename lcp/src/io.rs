//! The Siconos LCP file format (dense and sparse-block storage).
//!
//! Whitespace-separated tokens:
//!
//! ```text
//! n
//! storage              0 = dense, 1 = sparse block
//! size0                rows of M
//! size1                columns of M
//! -- dense:   size0 size1 again, then n*n values COLUMN-MAJOR
//! -- sparse block:
//!    nbblocks
//!    blockrows blockcols
//!    cumulative row ends of the block rows       (blockrows values)
//!    cumulative column ends of the block columns (blockcols values)
//!    filled1 filled2                             (blockrows+1, nbblocks)
//!    block-row pointers                          (filled1 values, CSR)
//!    block-column index                          (filled2 values)
//!    for each block: its number, then its values column-major
//! q                    n values
//! anything else        ignored (comments), on the lines after q
//! ```
//!
//! The reader is strict where a slip would shift values silently: a record
//! (a column of a dense M, a block's values, q) that starts on a line of its
//! own must end at the end of a line, so an extra or missing token is an
//! error naming its line (free-form text, e.g. everything on one line, is
//! still read); nothing may follow q on its line; a block given twice is
//! an error. [`read_siconos`] reads only regular files (a FIFO would block,
//! `/dev/zero` never ends), streams them line by line, and checks the
//! declared sizes against the bytes left before allocating M, so a tiny
//! file cannot declare a huge n.

use std::collections::VecDeque;
use std::io::{BufRead, BufReader};
use std::path::Path;

use crate::dense::Dense;
use crate::memory::{dense_bytes, gigabytes, memory_limit, DENSE_COPIES};
use crate::{Lcp, LcpError};

/// The largest n a file may declare (a dense M of this size is 3.2 GB).
pub(crate) const MAX_FILE_DIM: usize = 20_000;

/// A streaming tokenizer: whitespace-separated tokens with their 1-based
/// line numbers, read one line at a time (memory: one line), and the
/// number of bytes not yet read, for size checks before any allocation.
pub(crate) struct Tokens<'a> {
    reader: Box<dyn BufRead + 'a>,
    /// The unread tokens of the current line.
    line_tokens: VecDeque<String>,
    /// The current line's number (1-based; 0 before the first).
    pub(crate) line: usize,
    /// Bytes of the input not yet read into `line_tokens`.
    unread_bytes: u64,
    /// A read error, kept for the caller (it has the `io::Error`).
    pub(crate) io_error: Option<std::io::Error>,
    path: &'a str,
}

impl<'a> Tokens<'a> {
    pub(crate) fn new(reader: Box<dyn BufRead + 'a>, len: u64, path: &'a str) -> Self {
        Self {
            reader,
            line_tokens: VecDeque::new(),
            line: 0,
            unread_bytes: len,
            io_error: None,
            path,
        }
    }

    pub(crate) fn err(&self, reason: String) -> LcpError {
        LcpError::Parse {
            path: self.path.to_string(),
            reason,
        }
    }

    /// Reads lines until one has a token; false at the end of the input.
    pub(crate) fn fill(&mut self) -> Result<bool, LcpError> {
        let mut buf = Vec::new();
        while self.line_tokens.is_empty() {
            buf.clear();
            let got = match self.reader.read_until(b'\n', &mut buf) {
                Ok(k) => k,
                Err(e) => {
                    let reason = format!("cannot read after line {}: {e}", self.line);
                    self.io_error = Some(e);
                    return Err(self.err(reason));
                }
            };
            if got == 0 {
                return Ok(false);
            }
            self.line += 1;
            self.unread_bytes = self.unread_bytes.saturating_sub(got as u64);
            let text = std::str::from_utf8(&buf)
                .map_err(|_| self.err(format!("line {}: not UTF-8 text", self.line)))?;
            // A byte-order mark (files saved by some Windows editors) is
            // not a token: it read as an invisible character before the
            // first number.
            let text = if self.line == 1 {
                text.strip_prefix('\u{feff}').unwrap_or(text)
            } else {
                text
            };
            self.line_tokens = text.split_whitespace().map(str::to_string).collect();
        }
        Ok(true)
    }

    /// An upper bound on the tokens left: each takes at least one byte and
    /// one separator.
    fn max_tokens_left(&self) -> u64 {
        self.line_tokens.len() as u64 + self.unread_bytes.div_ceil(2)
    }

    /// Whether the next token starts a new line (nothing left on this one).
    pub(crate) fn at_line_start(&self) -> bool {
        self.line_tokens.is_empty()
    }

    /// Errors when the current line holds more tokens: `what` just ended.
    pub(crate) fn expect_line_end(&self, what: &str) -> Result<(), LcpError> {
        match self.line_tokens.front() {
            None => Ok(()),
            Some(extra) => Err(self.err(format!(
                "line {}: `{extra}` after the end of {what}: this line holds {} value(s) \
                 too many (or a value is missing on this or an earlier line of it)",
                self.line,
                self.line_tokens.len()
            ))),
        }
    }

    pub(crate) fn raw(&mut self, what: &str) -> Result<(usize, String), LcpError> {
        if !self.fill()? {
            return Err(self.err(format!("unexpected end of file: expected {what}")));
        }
        let t = self.line_tokens.pop_front().expect("fill found a token");
        Ok((self.line, t))
    }

    pub(crate) fn usize(&mut self, what: &str) -> Result<usize, LcpError> {
        let (line, tok) = self.raw(what)?;
        tok.parse::<usize>().map_err(|_| {
            self.err(format!(
                "line {line}: expected {what} (a nonnegative integer), found `{tok}`"
            ))
        })
    }

    pub(crate) fn f64(&mut self, what: &str) -> Result<f64, LcpError> {
        let (line, tok) = self.raw(what)?;
        let v = tok.parse::<f64>().map_err(|_| {
            self.err(format!(
                "line {line}: expected {what} (a number), found `{tok}`"
            ))
        })?;
        if !v.is_finite() {
            return Err(self.err(format!(
                "line {line}: {what} is `{tok}`, which is not finite"
            )));
        }
        Ok(v)
    }

    pub(crate) fn expect_eq(&mut self, what: &str, want: usize) -> Result<(), LcpError> {
        let got = self.usize(what)?;
        if got != want {
            return Err(self.err(format!(
                "line {}: {what} is {got}, expected {want}",
                self.line
            )));
        }
        Ok(())
    }

    /// Errors unless `count` more numbers can fit in what is left.
    pub(crate) fn expect_room(&self, count: u64, what: &str) -> Result<(), LcpError> {
        let left = self.max_tokens_left();
        if left < count {
            return Err(self.err(format!(
                "{what} needs {count} numbers, the rest of the file has room for at most {left}"
            )));
        }
        Ok(())
    }

    /// Reads `count` values of one record (a column of M, a block, q); when
    /// the record starts on a new line it must also end its last line, so
    /// that an extra or missing token is caught on the line where it is.
    pub(crate) fn record(
        &mut self,
        count: usize,
        what: &str,
        mut store: impl FnMut(usize, f64),
        name: impl Fn(usize) -> String,
    ) -> Result<(), LcpError> {
        let own_lines = self.at_line_start();
        for k in 0..count {
            let v = self.f64(&name(k))?;
            store(k, v);
        }
        if own_lines {
            self.expect_line_end(what)?;
        }
        Ok(())
    }
}

/// Parses a problem in the Siconos format (dense or sparse-block, n at most
/// 20 000, and [`dense_bytes`] of n within [`memory_limit`]); `path` names
/// the source in errors.
///
/// ```
/// // n, dense storage, the sizes, M column by column, q.
/// let text = "2\n0\n2\n2\n2 2\n2 1\n1 2\n-5 -6\n";
/// let p = lcpsolve::parse_siconos(text, "<example>").unwrap();
/// assert_eq!(p.dim(), 2);
/// assert_eq!(lcpsolve::parse_siconos(&lcpsolve::to_siconos_dense(&p), "<again>").unwrap(), p);
/// assert!(lcpsolve::parse_siconos("2\n0\n", "<short>").is_err());
/// ```
pub fn parse_siconos(text: &str, path: &str) -> Result<Lcp, LcpError> {
    parse_siconos_within(text, path, memory_limit())
}

/// As [`parse_siconos`] with the memory limit `limit` (bytes, and where the
/// figure comes from; `None`: no limit but n <= 20 000).
///
/// ```
/// // A sparse-block file of 0 blocks (M = 0) declares n = 20 000 in a few bytes.
/// let text = format!("20000\n1\n20000\n20000\n0\n{}\n", vec!["-1"; 20_000].join(" "));
/// let e = lcpsolve::parse_siconos_within(&text, "<zero>", Some((6_000_000_000, "a test"))).unwrap_err();
/// assert!(e.to_string().contains("12.8 GB"), "{e}");
/// ```
pub fn parse_siconos_within(
    text: &str,
    path: &str,
    limit: Option<(u64, &str)>,
) -> Result<Lcp, LcpError> {
    let len = text.len() as u64;
    parse_stream(
        &mut Tokens::new(Box::new(text.as_bytes()), len, path),
        limit,
    )
}

/// The parser behind [`parse_siconos`] and [`read_siconos`].
fn parse_stream(t: &mut Tokens<'_>, limit: Option<(u64, &str)>) -> Result<Lcp, LcpError> {
    let n = t.usize("the dimension n")?;
    if n == 0 || n > MAX_FILE_DIM {
        return Err(t.err(format!(
            "the dimension n = {n} is not in 1..={MAX_FILE_DIM}"
        )));
    }
    // Before anything of size n x n is allocated (the sparse-block format
    // declares a large zero M in a few bytes).
    if let Some((bytes, source)) = limit {
        let needed = dense_bytes(n);
        if needed > bytes {
            return Err(t.err(format!(
                "n = {n}: its dense M and the solvers' copies of it need about {} \
                 ({DENSE_COPIES} x 8 n^2 bytes), more than the {} this process may use \
                 ({source})",
                gigabytes(needed),
                gigabytes(bytes)
            )));
        }
    }
    let storage = t.usize("the storage type (0 dense, 1 sparse block)")?;
    t.expect_eq("the number of rows of M", n)?;
    t.expect_eq("the number of columns of M", n)?;
    let m = match storage {
        0 => {
            t.expect_eq("the number of rows of M (repeated)", n)?;
            t.expect_eq("the number of columns of M (repeated)", n)?;
            // Before allocating n x n: the file must be large enough.
            t.expect_room((n * n + n) as u64, &format!("a dense problem with n = {n}"))?;
            let mut m = Dense::zeros(n, n);
            for j in 0..n {
                t.record(
                    n,
                    &format!("column {j} of M"),
                    |i, v| m[(i, j)] = v,
                    |i| format!("M[{i}][{j}]"),
                )?;
            }
            m
        }
        1 => parse_sparse_block(t, n)?,
        other => {
            return Err(t.err(format!(
                "storage type {other} is neither 0 (dense) nor 1 (sparse block)"
            )))
        }
    };
    let mut q = vec![0.0; n];
    t.record(n, "q", |i, v| q[i] = v, |i| format!("q[{i}]"))?;
    // Comments may follow on later lines, never on q's own line: a token
    // there means that a value was added or lost somewhere above.
    t.expect_line_end("q")?;
    Lcp::from_dense(m, q).map_err(|e| t.err(e.to_string()))
}

fn parse_sparse_block(t: &mut Tokens<'_>, n: usize) -> Result<Dense, LcpError> {
    let nbblocks = t.usize("the number of blocks")?;
    if nbblocks == 0 {
        // Siconos writes nothing more for an all-zero M: q follows.
        t.expect_room(n as u64, "q")?;
        return Ok(Dense::zeros(n, n));
    }
    // Every block takes at least two tokens (its number and a value).
    if nbblocks as u64 > t.max_tokens_left() / 2 {
        return Err(t.err(format!(
            "{nbblocks} blocks cannot fit in the at most {} numbers left in the file",
            t.max_tokens_left()
        )));
    }
    let blockrows = t.usize("the number of block rows")?;
    let blockcols = t.usize("the number of block columns")?;
    if blockrows == 0 || blockrows > n || blockcols == 0 || blockcols > n {
        return Err(t.err(format!(
            "{blockrows} x {blockcols} block rows/columns do not fit n = {n}"
        )));
    }
    let ends = |t: &mut Tokens<'_>, count: usize, what: &str| -> Result<Vec<usize>, LcpError> {
        let mut v = Vec::with_capacity(count);
        for k in 0..count {
            let e = t.usize(&format!("{what} {k}"))?;
            let prev = v.last().copied().unwrap_or(0);
            if e <= prev || e > n {
                return Err(t.err(format!("{what} {k} = {e} must increase and be <= n = {n}")));
            }
            v.push(e);
        }
        if v.last() != Some(&n) {
            return Err(t.err(format!("the last {what} must be n = {n}")));
        }
        Ok(v)
    };
    let row_ends = ends(t, blockrows, "cumulative block-row end")?;
    let col_ends = ends(t, blockcols, "cumulative block-column end")?;
    t.expect_eq("filled1 (block rows + 1)", blockrows + 1)?;
    t.expect_eq("filled2 (number of blocks)", nbblocks)?;
    let mut row_ptr = Vec::with_capacity(blockrows + 1);
    for k in 0..=blockrows {
        let p = t.usize(&format!("block-row pointer {k}"))?;
        if p > nbblocks || row_ptr.last().is_some_and(|&prev| p < prev) {
            return Err(t.err(format!(
                "block-row pointer {k} = {p} must be nondecreasing and <= {nbblocks}"
            )));
        }
        row_ptr.push(p);
    }
    if row_ptr[0] != 0 || row_ptr[blockrows] != nbblocks {
        return Err(t.err(format!("block-row pointers must run from 0 to {nbblocks}")));
    }
    let mut col_index = Vec::with_capacity(nbblocks);
    for k in 0..nbblocks {
        let c = t.usize(&format!("block-column index {k}"))?;
        if c >= blockcols {
            return Err(t.err(format!(
                "block-column index {k} = {c} is not below {blockcols}"
            )));
        }
        col_index.push(c);
    }
    // A block given twice would silently overwrite the first.
    for br in 0..blockrows {
        let mut seen = vec![false; blockcols];
        for (k, &c) in col_index
            .iter()
            .enumerate()
            .take(row_ptr[br + 1])
            .skip(row_ptr[br])
        {
            if std::mem::replace(&mut seen[c], true) {
                return Err(t.err(format!(
                    "block {k} repeats block ({br}, {c}) (block row {br}, block column {c})"
                )));
            }
        }
    }
    // Check that the file holds every block and q before allocating n x n.
    let mut values_needed = n;
    for br in 0..blockrows {
        let rows = row_ends[br] - if br == 0 { 0 } else { row_ends[br - 1] };
        for &bc in &col_index[row_ptr[br]..row_ptr[br + 1]] {
            let cols = col_ends[bc] - if bc == 0 { 0 } else { col_ends[bc - 1] };
            values_needed += 1 + rows * cols;
        }
    }
    t.expect_room(values_needed as u64, "the blocks and q")?;
    let mut m = Dense::zeros(n, n);
    for br in 0..blockrows {
        let r0 = if br == 0 { 0 } else { row_ends[br - 1] };
        let r1 = row_ends[br];
        let blocks = row_ptr[br]..row_ptr[br + 1];
        for (b, &bc) in blocks.clone().zip(&col_index[blocks]) {
            t.expect_eq("the block number", b)?;
            let c0 = if bc == 0 { 0 } else { col_ends[bc - 1] };
            let c1 = col_ends[bc];
            let rows = r1 - r0;
            t.record(
                rows * (c1 - c0),
                &format!("block {b}"),
                |k, v| m[(r0 + k % rows, c0 + k / rows)] = v,
                |k| format!("block {b} entry M[{}][{}]", r0 + k % rows, c0 + k / rows),
            )?;
        }
    }
    Ok(m)
}

/// Reads a Siconos-format file ([`parse_siconos`]). A file that cannot be
/// read is an [`LcpError::Io`] whose source is the `io::Error`.
///
/// ```
/// use std::error::Error;
/// let e = lcpsolve::read_siconos("no/such/problem.dat".as_ref()).unwrap_err();
/// assert!(matches!(e, lcpsolve::LcpError::Io { .. }));
/// let source = e.source().unwrap().downcast_ref::<std::io::Error>().unwrap();
/// assert_eq!(source.kind(), std::io::ErrorKind::NotFound);
/// ```
pub fn read_siconos(path: &Path) -> Result<Lcp, LcpError> {
    let label = path.display().to_string();
    let io = |source| LcpError::Io {
        path: label.clone(),
        source,
    };
    // A FIFO would block and /dev/zero never ends: regular files only,
    // checked before opening (opening a FIFO blocks too).
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(LcpError::Parse {
            path: label.clone(),
            reason: "not a regular file (a directory, device, FIFO or socket)".into(),
        });
    }
    let file = std::fs::File::open(path).map_err(io)?;
    // The length from the open file, in case it changed since.
    let len = file.metadata().map_err(io)?.len();
    let mut t = Tokens::new(Box::new(BufReader::new(file)), len, &label);
    let result = parse_stream(&mut t, memory_limit());
    match (result, t.io_error.take()) {
        // A read error keeps its `io::Error` as the source.
        (Err(_), Some(source)) => Err(io(source)),
        (result, _) => result,
    }
}

/// Writes a problem in the dense Siconos format (each line a column of M),
/// with values printed to round-trip exactly.
pub fn to_siconos_dense(lcp: &Lcp) -> String {
    let n = lcp.dim();
    let mut s = format!("{n}\n0\n{n}\n{n}\n{n}\t{n}\n");
    for j in 0..n {
        let col: Vec<String> = (0..n).map(|i| format!("{:e}", lcp.m_entry(i, j))).collect();
        s.push_str(&col.join(" "));
        s.push('\n');
    }
    let q: Vec<String> = lcp.q().iter().map(|v| format!("{v:e}")).collect();
    s.push_str(&q.join(" "));
    s.push('\n');
    s
}

/// Writes a problem in the sparse-block Siconos format with a uniform block
/// size `block` (which must divide n); all-zero blocks are left out.
pub fn to_siconos_sparse_block(lcp: &Lcp, block: usize) -> Result<String, LcpError> {
    let n = lcp.dim();
    if block == 0 || !n.is_multiple_of(block) {
        return Err(LcpError::InvalidSetting {
            field: "block",
            reason: format!("block size {block} does not divide n = {n}"),
        });
    }
    let nb = n / block;
    let m = lcp.dense();
    let mut blocks = Vec::new();
    let mut row_ptr = vec![0];
    for br in 0..nb {
        for bc in 0..nb {
            let nonzero =
                (0..block).any(|r| (0..block).any(|c| m[(br * block + r, bc * block + c)] != 0.0));
            if nonzero {
                blocks.push((br, bc));
            }
        }
        row_ptr.push(blocks.len());
    }
    let ends: Vec<String> = (1..=nb).map(|k| (k * block).to_string()).collect();
    if blocks.is_empty() {
        // Siconos' layout for an all-zero M: no block structure at all.
        let q: Vec<String> = lcp.q().iter().map(|v| format!("{v:e}")).collect();
        return Ok(format!("{n}\n1\n{n}\n{n}\n0\n{}\n", q.join(" ")));
    }
    let mut s = format!("{n}\n1\n{n}\n{n}\n{}\n{nb} {nb}\n", blocks.len());
    s.push_str(&format!("{}\n{}\n", ends.join(" "), ends.join(" ")));
    s.push_str(&format!("{} {}\n", nb + 1, blocks.len()));
    let rp: Vec<String> = row_ptr.iter().map(|p| p.to_string()).collect();
    s.push_str(&format!("{}\n", rp.join(" ")));
    let ci: Vec<String> = blocks.iter().map(|b| b.1.to_string()).collect();
    s.push_str(&format!("{}\n", ci.join(" ")));
    for (k, &(br, bc)) in blocks.iter().enumerate() {
        let mut vals = Vec::new();
        for c in 0..block {
            for r in 0..block {
                vals.push(format!("{:e}", m[(br * block + r, bc * block + c)]));
            }
        }
        s.push_str(&format!("{k}\n{}\n", vals.join(" ")));
    }
    let q: Vec<String> = lcp.q().iter().map(|v| format!("{v:e}")).collect();
    s.push_str(&q.join(" "));
    s.push('\n');
    Ok(s)
}
