//! The Siconos reader is strict: line structure, duplicates, file kinds
//! and sizes (issue 10, "Reader").

use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

use lcpsolve::{parse_siconos, read_siconos, LcpError};

/// `lcp_deudeu.dat` as bundled: n = 2, one column of M per line, then q.
const DEUDEU: &str = "2\n0\n2\n2\n2 2\n2 1\n1 2\n-5 -6\n";

fn scratch_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn parse_err(text: &str) -> String {
    parse_siconos(text, "case.dat").expect_err(text).to_string()
}

#[test]
fn the_bundled_layout_parses_and_so_does_free_form_text() {
    let p = parse_siconos(DEUDEU, "deudeu").unwrap();
    assert_eq!(p.m_entry(0, 1), 1.0);
    // Everything on one line (no line structure to check), and comments on
    // later lines, are accepted.
    let one_line = parse_siconos("2 0 2 2 2 2 2 1 1 2 -5 -6", "one").unwrap();
    assert_eq!(one_line, p);
    let commented = format!("{DEUDEU}\n# a comment\n1 2 3\n");
    assert_eq!(parse_siconos(&commented, "c").unwrap(), p);
}

#[test]
fn an_extra_token_on_a_matrix_line_is_an_error_naming_the_line() {
    // Issue 10: the extra token shifted every later value, exit 0.
    let text = "2\n0\n2\n2\n2 2\n2 1 7\n1 2\n-5 -6\n";
    let e = parse_err(text);
    assert!(e.contains("line 6") && e.contains("column 0"), "{e}");
    // A missing token: column 0 ends on the next line, mid-line.
    let text = "2\n0\n2\n2\n2 2\n2\n1 1 2\n-5 -6\n";
    let e = parse_err(text);
    assert!(e.contains("line 7"), "{e}");
    // An extra token on q's line.
    let e = parse_err("2\n0\n2\n2\n2 2\n2 1\n1 2\n-5 -6 0\n");
    assert!(e.contains("line 8") && e.contains("q"), "{e}");
}

#[test]
fn an_extra_token_in_a_sparse_block_is_an_error_naming_the_line() {
    // lcp_deudeu_block.dat's layout: one value per line.
    let good = "2\n1\n2\n2\n1\n1 1\n2\n2\n2 1\n0 1\n0\n0\n2\n1\n1\n2\n-5 -6\n";
    let p = parse_siconos(good, "block").unwrap();
    assert_eq!(p, parse_siconos(DEUDEU, "dense").unwrap());
    let bad = "2\n1\n2\n2\n1\n1 1\n2\n2\n2 1\n0 1\n0\n0\n2\n1\n1\n2 9\n-5 -6\n";
    let e = parse_err(bad);
    assert!(e.contains("line 16") && e.contains("block 0"), "{e}");
}

#[test]
fn a_duplicated_sparse_block_is_rejected() {
    // One 2 x 2 block given twice (block column index 0, 0 in block row
    // 0): the second silently overwrote the first.
    let text = "2\n1\n2\n2\n2\n1 1\n2\n2\n2 2\n0 2\n0 0\n0\n2 1 1 2\n1\n1 0 0 1\n-5 -6\n";
    let e = parse_err(text);
    assert!(e.contains("repeats block (0, 0)"), "{e}");
}

#[test]
fn a_tiny_file_cannot_declare_a_huge_problem() {
    // n = 20000 dense needs 4 * 10^8 numbers; 30 bytes cannot hold them,
    // and the reader says so before allocating n x n.
    let e = parse_err("20000 0 20000 20000 20000 20000 1 2 3");
    assert!(e.contains("needs 400020000 numbers"), "{e}");
    let dir = scratch_dir("reader-size");
    let f = dir.join("huge.dat");
    std::fs::write(&f, "5000\n0\n5000\n5000\n5000 5000\n1 2 3\n").unwrap();
    let t0 = std::time::Instant::now();
    let e = read_siconos(&f).unwrap_err().to_string();
    assert!(e.contains("room for at most"), "{e}");
    assert!(t0.elapsed() < Duration::from_secs(2));
}

/// Runs `read_siconos` on `path` in a thread: a hang fails the test.
fn read_with_timeout(path: &Path) -> Result<lcpsolve::Lcp, LcpError> {
    let (tx, rx) = mpsc::channel();
    let p = path.to_path_buf();
    std::thread::spawn(move || {
        let _ = tx.send(read_siconos(&p));
    });
    rx.recv_timeout(Duration::from_secs(20))
        .unwrap_or_else(|_| panic!("{}: the reader hung", path.display()))
}

#[test]
fn non_regular_files_are_refused_without_reading_them() {
    for path in ["/dev/zero", "/dev/null", "/"] {
        let p = Path::new(path);
        if !p.exists() {
            continue;
        }
        let e = read_with_timeout(p).unwrap_err().to_string();
        assert!(e.contains("not a regular file"), "{path}: {e}");
    }
    let dir = scratch_dir("reader-fifo");
    let fifo = dir.join("pipe.dat");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success());
    assert!(made, "mkfifo is needed for this test");
    let e = read_with_timeout(&fifo).unwrap_err().to_string();
    assert!(e.contains("not a regular file"), "{e}");
}

/// A sparse-block file of 0 blocks (M = 0) with n = 20 000 and q = -1:
/// 60 KB that declare 3.2 GB per dense copy of M (issue 23, item 7).
fn zero_blocks(n: usize) -> String {
    format!("{n}\n1\n{n}\n{n}\n0\n{}\n", vec!["-1"; n].join(" "))
}

#[test]
fn a_file_whose_dense_copies_exceed_the_memory_limit_is_refused_before_allocating() {
    let text = zero_blocks(20_000);
    assert!(text.len() < 70_000);
    let limit = Some((6_000_000_000, "a 6 GB test limit"));
    let e = lcpsolve::parse_siconos_within(&text, "zero.dat", limit)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("zero.dat")
            && e.contains("12.8 GB")
            && e.contains("more than the 6.0 GB this process may use (a 6 GB test limit)"),
        "{e}"
    );
    // Within the limit it is read: 4 copies of n = 1000 are 32 MB.
    let small = lcpsolve::parse_siconos_within(&zero_blocks(1000), "small.dat", limit).unwrap();
    assert_eq!(small.dim(), 1000);
    assert_eq!(lcpsolve::dense_bytes(1000), 32_000_000);
}

#[test]
fn a_byte_order_mark_is_not_a_token() {
    // It was refused as "found `\u{feff}2`", an invisible character.
    let with_bom = format!("\u{feff}{DEUDEU}");
    let a = parse_siconos(DEUDEU, "case.dat").unwrap();
    let b = parse_siconos(&with_bom, "bom.dat").unwrap();
    assert_eq!(a.q(), b.q());
    assert_eq!(a.m_col_major(), b.m_col_major());
    // Only at the start of the file.
    let inside = DEUDEU.replacen("2 1\n", "\u{feff}2 1\n", 1);
    assert!(parse_siconos(&inside, "inside.dat").is_err());
}
