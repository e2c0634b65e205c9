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
//! anything else        ignored (comments)
//! ```

use std::path::Path;

use nalgebra::{DMatrix, DVector};

use crate::{Lcp, LcpError};

/// The largest n a file may declare (a dense M of this size is 3.2 GB).
pub(crate) const MAX_FILE_DIM: usize = 20_000;

/// A token with its 1-based line number, for error messages.
struct Tokens<'a> {
    items: Vec<(usize, &'a str)>,
    next: usize,
    path: &'a str,
}

impl<'a> Tokens<'a> {
    fn new(text: &'a str, path: &'a str) -> Self {
        let items = text
            .lines()
            .enumerate()
            .flat_map(|(l, line)| line.split_whitespace().map(move |t| (l + 1, t)))
            .collect();
        Self {
            items,
            next: 0,
            path,
        }
    }

    fn err(&self, reason: String) -> LcpError {
        LcpError::Parse {
            path: self.path.to_string(),
            reason,
        }
    }

    fn remaining(&self) -> usize {
        self.items.len() - self.next
    }

    fn raw(&mut self, what: &str) -> Result<(usize, &'a str), LcpError> {
        let t = self
            .items
            .get(self.next)
            .copied()
            .ok_or_else(|| self.err(format!("unexpected end of file: expected {what}")))?;
        self.next += 1;
        Ok(t)
    }

    fn usize(&mut self, what: &str) -> Result<usize, LcpError> {
        let (line, tok) = self.raw(what)?;
        tok.parse::<usize>().map_err(|_| {
            self.err(format!(
                "line {line}: expected {what} (a nonnegative integer), found `{tok}`"
            ))
        })
    }

    fn f64(&mut self, what: &str) -> Result<f64, LcpError> {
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

    fn expect_eq(&mut self, what: &str, want: usize) -> Result<(), LcpError> {
        let line = self.items.get(self.next).map(|t| t.0).unwrap_or(0);
        let got = self.usize(what)?;
        if got != want {
            return Err(self.err(format!("line {line}: {what} is {got}, expected {want}")));
        }
        Ok(())
    }
}

/// Parses a problem in the Siconos format (dense or sparse-block, n at most
/// 20 000); `path` names the source in errors.
///
/// ```
/// // n, dense storage, the sizes, M column by column, q.
/// let text = "2\n0\n2\n2\n2 2\n2 1\n1 2\n-5 -6\n";
/// let p = lcp::parse_siconos(text, "<example>").unwrap();
/// assert_eq!(p.dim(), 2);
/// assert_eq!(lcp::parse_siconos(&lcp::to_siconos_dense(&p), "<again>").unwrap(), p);
/// assert!(lcp::parse_siconos("2\n0\n", "<short>").is_err());
/// ```
pub fn parse_siconos(text: &str, path: &str) -> Result<Lcp, LcpError> {
    let mut t = Tokens::new(text, path);
    let n = t.usize("the dimension n")?;
    if n == 0 || n > MAX_FILE_DIM {
        return Err(t.err(format!(
            "the dimension n = {n} is not in 1..={MAX_FILE_DIM}"
        )));
    }
    let storage = t.usize("the storage type (0 dense, 1 sparse block)")?;
    t.expect_eq("the number of rows of M", n)?;
    t.expect_eq("the number of columns of M", n)?;
    let m = match storage {
        0 => {
            t.expect_eq("the number of rows of M (repeated)", n)?;
            t.expect_eq("the number of columns of M (repeated)", n)?;
            if t.remaining() < n * n + n {
                return Err(t.err(format!(
                    "a dense problem with n = {n} needs {} numbers for M and q, the file has {}",
                    n * n + n,
                    t.remaining()
                )));
            }
            let mut m = DMatrix::zeros(n, n);
            for k in 0..n * n {
                m[(k % n, k / n)] = t.f64(&format!("M[{}][{}]", k % n, k / n))?;
            }
            m
        }
        1 => parse_sparse_block(&mut t, n)?,
        other => {
            return Err(t.err(format!(
                "storage type {other} is neither 0 (dense) nor 1 (sparse block)"
            )))
        }
    };
    let mut q = DVector::zeros(n);
    for i in 0..n {
        q[i] = t.f64(&format!("q[{i}]"))?;
    }
    Lcp::new(m, q).map_err(|e| t.err(e.to_string()))
}

fn parse_sparse_block(t: &mut Tokens<'_>, n: usize) -> Result<DMatrix<f64>, LcpError> {
    let nbblocks = t.usize("the number of blocks")?;
    if nbblocks == 0 {
        // Siconos writes nothing more for an all-zero M: q follows.
        if t.remaining() < n {
            return Err(t.err(format!(
                "q needs {n} numbers, the file has {}",
                t.remaining()
            )));
        }
        return Ok(DMatrix::zeros(n, n));
    }
    // Every block takes at least two tokens (its number and a value).
    if nbblocks > t.remaining() / 2 {
        return Err(t.err(format!(
            "{nbblocks} blocks cannot fit in the {} numbers left in the file",
            t.remaining()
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
    // Check that the file holds every block and q before allocating n x n.
    let mut values_needed = n;
    for br in 0..blockrows {
        let rows = row_ends[br] - if br == 0 { 0 } else { row_ends[br - 1] };
        for &bc in &col_index[row_ptr[br]..row_ptr[br + 1]] {
            let cols = col_ends[bc] - if bc == 0 { 0 } else { col_ends[bc - 1] };
            values_needed += 1 + rows * cols;
        }
    }
    if t.remaining() < values_needed {
        return Err(t.err(format!(
            "the blocks and q need {values_needed} more numbers, the file has {}",
            t.remaining()
        )));
    }
    let mut m = DMatrix::zeros(n, n);
    for br in 0..blockrows {
        let r0 = if br == 0 { 0 } else { row_ends[br - 1] };
        let r1 = row_ends[br];
        let blocks = row_ptr[br]..row_ptr[br + 1];
        for (b, &bc) in blocks.clone().zip(&col_index[blocks]) {
            t.expect_eq("the block number", b)?;
            let c0 = if bc == 0 { 0 } else { col_ends[bc - 1] };
            let c1 = col_ends[bc];
            for c in c0..c1 {
                for r in r0..r1 {
                    m[(r, c)] = t.f64(&format!("block {b} entry M[{r}][{c}]"))?;
                }
            }
        }
    }
    Ok(m)
}

/// Reads a Siconos-format file ([`parse_siconos`]). A file that cannot be
/// read is an [`LcpError::Io`] whose source is the `io::Error`.
///
/// ```
/// use std::error::Error;
/// let e = lcp::read_siconos("no/such/problem.dat".as_ref()).unwrap_err();
/// assert!(matches!(e, lcp::LcpError::Io { .. }));
/// let source = e.source().unwrap().downcast_ref::<std::io::Error>().unwrap();
/// assert_eq!(source.kind(), std::io::ErrorKind::NotFound);
/// ```
pub fn read_siconos(path: &Path) -> Result<Lcp, LcpError> {
    let label = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| LcpError::Io {
        path: label.clone(),
        source,
    })?;
    parse_siconos(&text, &label)
}

/// Writes a problem in the dense Siconos format (each line a column of M),
/// with values printed to round-trip exactly.
pub fn to_siconos_dense(lcp: &Lcp) -> String {
    let n = lcp.dim();
    let mut s = format!("{n}\n0\n{n}\n{n}\n{n}\t{n}\n");
    for j in 0..n {
        let col: Vec<String> = (0..n).map(|i| format!("{:e}", lcp.m()[(i, j)])).collect();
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
    let m = lcp.m();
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
