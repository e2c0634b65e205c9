//! A file that declares a huge dense M in a few bytes is `bad_input`, not
//! an allocation failure (issue 23, item 7): the limit is the `lcpsolve`
//! reader's, the one the command line and Python use.

use std::ffi::{CStr, CString};
use std::process::Command;
use std::ptr::null_mut;

use lcp_capi::*;

/// Runs in a child process under a 6 GB address-space limit (`ulimit -v`):
/// this test binary again, with `LCP_CAPI_CHILD` set.
#[test]
fn a_huge_sparse_file_under_an_address_limit_is_bad_input() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("capi-huge");
    let file = dir.join("zero.dat");
    if std::env::var_os("LCP_CAPI_CHILD").is_some() {
        let path = CString::new(file.display().to_string()).unwrap();
        let mut n = 0usize;
        // SAFETY: a NUL-terminated path and a valid `n`; no arrays.
        let status = unsafe { lcp_read_siconos(path.as_ptr(), &mut n, null_mut(), null_mut(), 0) };
        // SAFETY: a static or thread-local NUL-terminated string.
        let message = unsafe { CStr::from_ptr(lcp_last_error()) }
            .to_string_lossy()
            .into_owned();
        assert_eq!(status, LCP_STATUS_BAD_INPUT, "{message}");
        assert!(
            message.contains("12.8 GB") && message.contains("address-space limit"),
            "{message}"
        );
        return;
    }
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let n = 20_000;
    std::fs::write(
        &file,
        format!("{n}\n1\n{n}\n{n}\n0\n{}\n", vec!["-1"; n].join(" ")),
    )
    .unwrap();
    let out = Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 6000000 && exec \"$0\" --exact a_huge_sparse_file_under_an_address_limit_is_bad_input --nocapture")
        .arg(std::env::current_exe().unwrap())
        .env("LCP_CAPI_CHILD", "1")
        .output()
        .unwrap();
    let log = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "{log}");
    assert!(log.contains("1 passed"), "{log}");
}
