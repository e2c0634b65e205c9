//! `lcrpim lcp`: output, JSON keys and exit status.

use std::path::PathBuf;
use std::process::Command;

mod common;
use common::fresh_dir;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("lcp/tests/data/siconos")
        .join(name)
}

fn lcrpim(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_lcrpim"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn json_output_is_one_object_with_the_promised_keys() {
    for solver in ["auto", "lemke", "dantzig", "bpp", "qp", "enumerate", "pgs"] {
        let path = data("lcp_CPS_4.dat");
        let out = lcrpim(&["lcp", path.to_str().unwrap(), "--solver", solver, "--json"]);
        // CPS_4 has a zero on M's diagonal: projected Gauss-Seidel cannot
        // run (`outside_class`, exit 1) and says so in the same object.
        let want = if solver == "pgs" { 1 } else { 0 };
        assert_eq!(out.status.code(), Some(want), "{solver}");
        let text = String::from_utf8(out.stdout).unwrap();
        assert_eq!(text.trim().lines().count(), 1);
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        for key in [
            "solver",
            "status",
            "z",
            "w",
            "pivots",
            "residual",
            "residual_row_relative",
            "seconds",
        ] {
            assert!(v.get(key).is_some(), "{solver}: missing {key}");
        }
        if solver == "pgs" {
            assert_eq!(v["status"], "outside_class");
            continue;
        }
        assert_eq!(v["status"], "solved");
        // Reaches 8.4e-17 and 0.
        assert!(v["residual"].as_f64().unwrap() <= 1e-14);
        // Solved means both bars (lcp::Residual::is_solved_to).
        assert!(v["residual_row_relative"].as_f64().unwrap() <= 1e-12);
        let z: Vec<f64> = serde_json::from_value(v["z"].clone()).unwrap();
        assert!((z[3] - 92.0).abs() < 1e-12, "{solver}: {z:?}");
    }
}

#[test]
fn exit_status_one_when_no_solution_is_found() {
    let dir = fresh_dir("cli");
    let f = dir.join("infeasible.dat");
    std::fs::write(&f, "1\n0\n1\n1\n1 1\n-1\n-1\n").unwrap();
    let out = lcrpim(&["lcp", f.to_str().unwrap(), "--json"]);
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_ne!(v["status"], "solved");
    // Dantzig is outside its class on a negative diagonal.
    let out = lcrpim(&["lcp", f.to_str().unwrap(), "--solver", "dantzig", "--json"]);
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "outside_class");
}

#[test]
fn exit_status_two_with_a_message_for_bad_input() {
    let dir = fresh_dir("cli-bad");
    let f = dir.join("bad.dat");
    std::fs::write(&f, "2\n0\n2\n2\n2 2\n1 0\n0 nan\n1 1\n").unwrap();
    for path in [f.to_str().unwrap(), "/no/such/file.dat"] {
        let out = lcrpim(&["lcp", path, "--json"]);
        assert_eq!(out.status.code(), Some(2), "{path}");
        assert!(out.stdout.is_empty());
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(err.contains(path), "{err}");
    }
}

#[test]
fn every_registered_method_is_accepted_and_others_are_refused_with_the_list() {
    let path = data("lcp_CPS_4.dat");
    for name in lcp::Method::names() {
        let out = lcrpim(&["lcp", path.to_str().unwrap(), "--solver", name, "--json"]);
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        if name == "pgs" {
            // A zero on CPS_4's diagonal: PGS is outside its class there.
            assert_eq!(out.status.code(), Some(1), "{name}");
            assert_eq!(v["status"], "outside_class");
        } else {
            assert_eq!(out.status.code(), Some(0), "{name}");
        }
        if name == "bpp" {
            // CPS_4 has a singular principal block: block pivoting misses
            // and Lemke, its fallback, solves it.
            assert_eq!(v["attempts"][0]["solver"], "bpp");
            assert_eq!(v["solver"], "lemke");
        } else if name != "auto" {
            assert_eq!(v["solver"], name);
        }
    }
    let out = lcrpim(&["lcp", path.to_str().unwrap(), "--solver", "simplex"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    for name in lcp::Method::names() {
        assert!(err.contains(name), "{err}");
    }
}

#[test]
fn enumerate_is_refused_beyond_sixteen_rows() {
    let dir = fresh_dir("cli-enum");
    let f = dir.join("n17.dat");
    // Dense Siconos format: M = I (column by column), q = -1.
    let n = lcp::MAX_ENUMERATION_DIM + 1;
    let mut text = format!("{n}\n0\n{n}\n{n}\n{n} {n}\n");
    for j in 0..n {
        let col: Vec<&str> = (0..n).map(|i| if i == j { "1" } else { "0" }).collect();
        text.push_str(&col.join(" "));
        text.push('\n');
    }
    text.push_str(&vec!["-1"; n].join(" "));
    text.push('\n');
    std::fs::write(&f, text).unwrap();
    let out = lcrpim(&["lcp", f.to_str().unwrap(), "--solver", "enumerate"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("n <= 16"), "{err}");
    // The same file is solved by the default method.
    let out = lcrpim(&["lcp", f.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
}

#[test]
fn max_pivots_and_tolerance_are_options_and_bad_values_exit_two() {
    let path = data("lcp_exp_murty.dat");
    let file = path.to_str().unwrap();
    // Siconos' Murty file (n = 6, q = -e) takes 2 Lemke pivots.
    let out = lcrpim(&[
        "lcp",
        file,
        "--solver",
        "lemke",
        "--max-pivots",
        "1",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "max_pivots");
    assert_eq!(v["pivots"], 1);
    let out = lcrpim(&[
        "lcp",
        file,
        "--solver",
        "lemke",
        "--max-pivots",
        "2",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let out = lcrpim(&["lcp", file, "--tolerance", "1e-6", "--json"]);
    assert_eq!(out.status.code(), Some(0));
    for bad in [
        ["--max-pivots", "0"],
        ["--max-pivots", "-3"],
        ["--max-pivots", "many"],
        ["--tolerance", "0"],
        ["--tolerance", "NaN"],
        ["--tolerance=-1e-9", ""],
        ["--tolerance", "2"],
    ] {
        let mut args = vec!["lcp", file];
        args.extend(bad.iter().filter(|a| !a.is_empty()));
        let out = lcrpim(&args);
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
        assert!(out.stdout.is_empty(), "{bad:?}");
        let err = String::from_utf8(out.stderr).unwrap();
        let flag = bad[0].trim_start_matches('-').split('=').next().unwrap();
        let field = flag.replace('-', "_");
        assert!(err.contains(flag) || err.contains(&field), "{bad:?}: {err}");
    }
}

#[test]
fn a_huge_sparse_file_under_an_address_limit_is_bad_input_not_a_panic() {
    // 0 blocks, n = 20 000, q = -1: 60 KB declaring 3.2 GB per dense copy.
    // Under a 6 GB address-space limit this panicked in faer (exit 101).
    let dir = fresh_dir("lcp-huge-sparse");
    let file = dir.join("zero.dat");
    let n = 20_000;
    std::fs::write(
        &file,
        format!("{n}\n1\n{n}\n{n}\n0\n{}\n", vec!["-1"; n].join(" ")),
    )
    .unwrap();
    let out = Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 6000000 && exec \"$0\" lcp \"$1\"")
        .arg(env!("CARGO_BIN_EXE_lcrpim"))
        .arg(&file)
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{e}");
    assert!(
        e.contains("zero.dat") && e.contains("12.8 GB") && e.contains("address-space limit"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn max_pivots_is_the_sweep_limit_of_pgs() {
    let path = data("lcp_deudeu.dat");
    let out = lcrpim(&[
        "lcp",
        path.to_str().unwrap(),
        "--solver",
        "pgs",
        "--max-pivots",
        "3",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        (v["solver"].as_str(), v["status"].as_str()),
        (Some("pgs"), Some("max_pivots"))
    );
    assert_eq!(v["pivots"], 3);
    // Unlimited, it converges on this SPD matrix.
    let out = lcrpim(&["lcp", path.to_str().unwrap(), "--solver", "pgs", "--json"]);
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "solved");
}
