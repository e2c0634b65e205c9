//! `lcrpim reproduce` end to end, through the binary: the report of a cheap
//! study with its plots, the output directory's guard, `--only`, `--fine`
//! and bad input; every paper scene through `lcrpim run`. The studies'
//! numbers against CalculiX are unit tests of the binary, which holds the
//! study code (`src/cli/reproduce/tests.rs`).

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{crate_path, fresh_dir, fresh_path};

fn manifest_path() -> PathBuf {
    crate_path("scenes/paper/studies.toml")
}

#[test]
fn every_paper_scene_runs_with_lcrpim_run() {
    let dir = crate_path("scenes/paper");
    let mut scenes: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml") && !p.ends_with("studies.toml"))
        .collect();
    scenes.sort();
    assert!(scenes.len() >= 6, "{scenes:?}");
    for s in &scenes {
        let out = fresh_path(&format!(
            "paper-scene-{}",
            s.file_stem().unwrap().to_string_lossy()
        ));
        let o = Command::new(env!("CARGO_BIN_EXE_lcrpim"))
            .args(["run", "--quiet", "--out"])
            .arg(&out)
            .arg(s)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{}: {}",
            s.display(),
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(out.join("summary.json").is_file());
        let _ = std::fs::remove_dir_all(&out);
    }
}

fn reproduce(args: &[&str], out: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_lcrpim"))
        .arg("reproduce")
        .arg("--manifest")
        .arg(manifest_path())
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

#[test]
fn reproduce_only_a_cheap_study_writes_the_report_with_its_plots() {
    let out = fresh_path("reproduce-mu07");
    let o = reproduce(&["--only", "block-mu07"], &out);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    // Progress over the cases on stderr.
    assert!(stderr.contains("case 1/4: block-mu07 / 11x11"), "{stderr}");
    assert!(stderr.contains("case 4/4: block-mu07 / 41x41"), "{stderr}");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("## 5.1.1 Block on a rigid foundation, nodal density, mu = 0.7"));
    assert!(report.contains("![") && report.contains("(block-mu07-base.svg)"));
    assert!(report.contains("CalculiX n40"));
    assert!(!report.contains("failed**"), "{report}");
    let svg = std::fs::read_to_string(out.join("block-mu07-base.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("CalculiX n20") && svg.contains("41x41"));
    let csv = std::fs::read_to_string(out.join("block-mu07.csv")).unwrap();
    assert_eq!(csv.lines().count(), 5, "{csv}");
    // Other studies are not in it.
    assert!(!report.contains("Hertz"));
    // Running again into its own output directory replaces it.
    let o = reproduce(&["--only", "block-adhesion"], &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!out.join("block-mu07-base.svg").exists());
    assert!(out.join("block-adhesion-base.svg").exists());
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn reproduce_refuses_a_foreign_directory_and_an_unknown_study() {
    let out = fresh_dir("reproduce-foreign");
    std::fs::write(out.join("mine.txt"), "keep").unwrap();
    let o = reproduce(&["--only", "block-adhesion"], &out);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--force"), "{err}");
    assert!(!out.join("report.md").exists());
    let o = reproduce(&["--only", "block-adhesion", "--force"], &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.join("report.md").exists() && out.join("mine.txt").exists());
    let o = reproduce(&["--only", "no-such-study"], &fresh_path("reproduce-none"));
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("no study 'no-such-study'") && err.contains("hertz"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&out);
}

/// A study manifest beside a copy of `scenes/paper/block.toml`: one study
/// `s` with the given analysis and cases (TOML of `[[study.case]]`s).
fn block_manifest(name: &str, analysis: &str, cases: &str) -> PathBuf {
    let dir = fresh_dir(name);
    std::fs::copy(
        crate_path("scenes/paper/block.toml"),
        dir.join("block.toml"),
    )
    .unwrap();
    std::fs::write(
        dir.join("studies.toml"),
        format!(
            "[[study]]\nname = \"s\"\nsection = \"5.1\"\ntitle = \"t\"\nscene = \"block.toml\"\n\
             analysis = \"{analysis}\"\nplots = [\"pressure\"]\n{cases}"
        ),
    )
    .unwrap();
    dir
}

fn reproduce_with(manifest: &Path, args: &[&str], out: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_lcrpim"))
        .args(["reproduce", "--manifest"])
        .arg(manifest)
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

#[test]
fn a_fine_case_runs_only_with_fine() {
    let dir = block_manifest(
        "reproduce-fine",
        "profiles",
        "[[study.case]]\nname = \"coarse\"\n\
         [[study.case]]\nname = \"fine\"\nfine = true\n",
    );
    let manifest = dir.join("studies.toml");
    let o = reproduce_with(&manifest, &[], &dir.join("out"));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert!(stderr.contains("case 1/1: s / coarse"), "{stderr}");
    let report = std::fs::read_to_string(dir.join("out/report.md")).unwrap();
    assert!(report.contains("| coarse |") && !report.contains("| fine |"));
    let o = reproduce_with(&manifest, &["--fine"], &dir.join("out"));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert!(stderr.contains("case 2/2: s / fine"), "{stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn cattaneo_mindlin_on_a_block_is_refused_with_the_study_named() {
    // The analysis needs two cylinders: the block on its rigid foundation
    // is an error naming the study, not a panic or a table of NaN.
    let dir = block_manifest(
        "reproduce-cm-block",
        "cattaneo_mindlin",
        "[[study.case]]\nname = \"c\"\n",
    );
    let o = reproduce_with(&dir.join("studies.toml"), &[], &dir.join("out"));
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("study 's'") && err.contains("two elastic bodies"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
