//! `lcrpim mlcp` and `lcrpim boxed`: output, JSON keys and exit status.

use std::path::PathBuf;
use std::process::Command;

mod common;
use common::fresh_dir;

fn data(dir: &str, name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("lcp/tests/data")
        .join(dir)
        .join(name)
}

fn lcrpim(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_lcrpim"))
        .args(args)
        .output()
        .unwrap()
}

fn json(out: &std::process::Output) -> serde_json::Value {
    let text = String::from_utf8(out.stdout.clone()).unwrap();
    assert_eq!(text.trim().lines().count(), 1, "{text}");
    serde_json::from_str(&text).unwrap()
}

/// The keys that `lcrpim lcp --json` has and that apply here.
const SHARED_KEYS: [&str; 11] = [
    "file",
    "n",
    "solver",
    "status",
    "z",
    "w",
    "pivots",
    "residual",
    "residual_row_relative",
    "residual_siconos",
    "seconds",
];

#[test]
fn mlcp_json_has_the_lcp_keys_and_certifies_every_method() {
    // diodeBridge: A singular, so `schur` fails honestly (exit 1).
    for (file, method, code) in [
        ("m3n2_mlcp.dat", "auto", 0),
        ("m3n2_mlcp.dat", "schur", 0),
        ("m3n2_mlcp.dat", "pivot", 0),
        ("diodeBridge_mlcp.dat", "auto", 0),
        ("diodeBridge_mlcp.dat", "schur", 1),
    ] {
        let path = data("mlcp", file);
        let out = lcrpim(&["mlcp", path.to_str().unwrap(), "--method", method, "--json"]);
        assert_eq!(out.status.code(), Some(code), "{file} {method}");
        let v = json(&out);
        for key in SHARED_KEYS
            .iter()
            .chain(&["u", "equality", "m", "lcp_solver", "attempts"])
        {
            assert!(v.get(key).is_some(), "{file} {method}: missing {key}");
        }
        if code == 0 {
            assert_eq!(v["status"], "solved");
            assert!(v["residual"].as_f64().unwrap() <= 1e-12);
            assert!(v["residual_row_relative"].as_f64().unwrap() <= 1e-12);
        } else {
            assert_eq!(v["status"], "numerical_failure");
        }
    }
}

#[test]
fn mlcp_lcp_solver_is_passed_on() {
    let path = data("mlcp", "PDSym_mlcp.dat");
    let out = lcrpim(&[
        "mlcp",
        path.to_str().unwrap(),
        "--lcp-solver",
        "lemke",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(json(&out)["lcp_solver"], "lemke");
    // Text output names the method.
    let out = lcrpim(&["mlcp", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("status    solved"), "{text}");
}

#[test]
fn boxed_json_has_the_lcp_keys_and_exit_status() {
    for method in ["auto", "bpp", "mlcp", "pgs"] {
        let path = data("relay", "step_2x2.dat");
        let out = lcrpim(&[
            "boxed",
            path.to_str().unwrap(),
            "--method",
            method,
            "--json",
        ]);
        assert_eq!(out.status.code(), Some(0), "{method}");
        let v = json(&out);
        for key in SHARED_KEYS.iter().chain(&["bound_violation", "attempts"]) {
            assert!(v.get(key).is_some(), "{method}: missing {key}");
        }
        assert_eq!(v["status"], "solved");
    }
    // relay1: certified row by row, not normwise (its rounding floor is
    // 4.5e-11, see lcp/tests/relay_siconos.rs): exit 1, said so.
    let path = data("relay", "relay1.dat");
    let out = lcrpim(&["boxed", path.to_str().unwrap(), "--json"]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(json(&out)["status"], "inaccurate");
    // ... and solved at a looser bar.
    let out = lcrpim(&["boxed", path.to_str().unwrap(), "--tolerance", "1e-10"]);
    assert_eq!(out.status.code(), Some(0));
}

#[test]
fn bad_input_is_exit_status_two() {
    let dir = fresh_dir("cli_mlcp");
    let f = dir.join("bad.dat");
    std::fs::write(&f, "1\n1\n1\n").unwrap();
    let out = lcrpim(&["mlcp", f.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8(out.stderr).unwrap().contains("error:"));
    let out = lcrpim(&["boxed", f.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let rect = data("mlcp", "Rectangular_mlcp.dat");
    assert_eq!(
        lcrpim(&["mlcp", rect.to_str().unwrap()]).status.code(),
        Some(2)
    );
    let ok = data("mlcp", "m3n2_mlcp.dat");
    let out = lcrpim(&["mlcp", ok.to_str().unwrap(), "--tolerance", "2"]);
    assert_eq!(out.status.code(), Some(2));
    let out = lcrpim(&["mlcp", ok.to_str().unwrap(), "--method", "lemke"]);
    assert_eq!(out.status.code(), Some(2));
}
