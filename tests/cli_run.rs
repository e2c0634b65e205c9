//! `lcrpim run` from the command line: it refuses, before building anything, what cannot fit or
//! cannot be read (the resource guard, `simulation::resources`), and tells
//! what it does while it runs (stage lines, `-v`, `--quiet`).

mod common;

use std::path::Path;
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use common::{fresh_dir, fresh_path, scene_path};

fn run(scene: &Path, out: &Path, extra: &[&str]) -> (Output, Duration) {
    let t = Instant::now();
    let o = Command::new(env!("CARGO_BIN_EXE_lcrpim"))
        .arg("run")
        .arg(scene)
        .arg("--out")
        .arg(out)
        .args(extra)
        .output()
        .unwrap();
    (o, t.elapsed())
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A block on a rigid foundation with `geometry` and extra top-level text.
fn block_scene(geometry: &str, extra: &str) -> String {
    format!(
        r#"{extra}
[analysis]
plane = "plane_stress"
[[body]]
name = "block"
material = {{ E = 100.0, nu = 0.35 }}
geometry = {geometry}
[[body.bc]]
edge = "left"
ux = 0.0
uy = 0.0
"#
    )
}

/// Writes `text` as a scene in a fresh directory; returns its path.
fn scene_file(name: &str, text: &str) -> std::path::PathBuf {
    let dir = fresh_dir(name);
    let p = dir.join("scene.toml");
    std::fs::write(&p, text).unwrap();
    p
}

/// Runs `text` and expects a refusal with exit 2, quickly, naming `field`
/// and saying each of `words`, with nothing written.
fn refused(name: &str, text: &str, extra: &[&str], field: &str, words: &[&str]) {
    let scene = scene_file(name, text);
    let out = fresh_path(&format!("{name}-out"));
    let (o, took) = run(&scene, &out, extra);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{name}: {e}");
    assert!(e.contains(field), "{name}: {e}");
    for w in words {
        assert!(e.contains(w), "{name}: '{w}' missing in {e}");
    }
    assert!(took < Duration::from_secs(5), "{name}: took {took:?}");
    assert!(!out.exists(), "{name}: nothing is written");
}

#[test]
fn what_cannot_fit_is_refused_before_it_is_built() {
    // 2e6 nodes: today's guard let it through and it aborted after 161 s.
    // Conjugate gradients need about 28 GB there (a 10^6-node square peaks
    // at 12 GB), the Cholesky far more: refused under a limit of 16 GB on
    // any machine.
    refused(
        "huge-grid",
        &block_scene(
            r#"{ shape = "rectangle", origin = [0.0, 0.0], width = 4.0, height = 4.0, nx = 1414, ny = 1414 }"#,
            "",
        ),
        &["--max-memory", "16G"],
        "body[0].geometry",
        &[
            "needs about",
            "GB",
            "limit",
            "--max-memory",
            "1999396 nodes",
        ],
    );
    // A billion hole nodes were not counted by the old guard; they are
    // now refused before the guard, as far finer than the grid (at most
    // 100 times, the limit of cell shape).
    refused(
        "hole-nodes",
        &block_scene(
            r#"{ shape = "plate_with_hole", origin = [0.0, 0.0], width = 4.0, height = 4.0, nx = 11, ny = 11, hole_centre = [2.0, 2.0], hole_radius = 1.0, hole_nodes = 1000000000 }"#,
            "",
        ),
        &[],
        "body[0].geometry.hole_nodes",
        &["times finer than the grid", "at most 100"],
    );
    // 6e5 rings ran for minutes.
    refused(
        "rings",
        &block_scene(
            r#"{ shape = "sector", centre = [0.0, 0.0], radius = 1.0, rings = 600000, arc_nodes = 40 }"#,
            "",
        )
        .replace("edge = \"left\"", "edge = \"arc\""),
        &[],
        "body[0].geometry",
        &["needs about", "limit"],
    );
    // Supports of the whole body (29 s on 496 nodes before).
    refused(
        "alpha-s",
        &block_scene(
            r#"{ shape = "rectangle", origin = [0.0, 0.0], width = 4.0, height = 4.0, nx = 22, ny = 22 }"#,
            "[rpim]\nalpha_s = 100.0\n",
        ),
        &[],
        "rpim.alpha_s",
        &["supports of about 484 nodes", "at most 400"],
    );
    // A limit the user sets.
    refused(
        "max-memory",
        &block_scene(
            r#"{ shape = "rectangle", origin = [0.0, 0.0], width = 4.0, height = 4.0, nx = 41, ny = 41 }"#,
            "",
        ),
        &["--max-memory", "10M"],
        "body[0].geometry",
        &["limit is 10 MB (--max-memory)"],
    );
}

/// The memory report of a run's `summary.json`: (early estimate, refined
/// estimate, peak, limit).
fn memory_of(out: &Path) -> (f64, f64, f64, f64) {
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let m = &s["memory"];
    let f = |k: &str| m[k].as_f64().unwrap_or_else(|| panic!("memory.{k} in {m}"));
    (
        f("initial_estimate_bytes"),
        f("estimate_bytes"),
        f("peak_bytes"),
        f("limit_bytes"),
    )
}

#[test]
fn the_second_check_refuses_before_the_factor_is_allocated() {
    // The bundled Hertz cylinder: early estimate 150 MB, within the early
    // check's tolerance of a 130 MB limit (1.25 x); the refined estimate,
    // from the exact factor of its symbolic factorisation, is 157 MB (peak
    // 148 MB): refused there, before the numeric factorisation, naming the
    // limit, with nothing written.
    let text = std::fs::read_to_string(scene_path("hertz")).unwrap();
    refused(
        "second-check",
        &text,
        &["--max-memory", "130M"],
        "body[0].geometry",
        &[
            "needs about",
            "4656764 entries (from its symbolic factorisation)",
            "limit is 130 MB (--max-memory)",
        ],
    );
    // Where the early estimate is more than 1.25 x the limit, the early
    // check refuses before anything is built (no exact factor size).
    refused(
        "early-check",
        &text,
        &["--max-memory", "90M"],
        "body[0].geometry",
        &[
            "a Cholesky factor of about",
            "limit is 90 MB (--max-memory)",
        ],
    );
}

#[test]
fn what_fits_is_admitted_though_the_early_estimate_exceeds_the_limit() {
    // Cattaneo-Mindlin's two graded half-disks: the early estimate (647 MB)
    // overcounts their fill, the refined one is 523 MB, the peak 511 MB. A
    // 570 MB limit admits the run: the early check only refuses beyond
    // 1.25 x the limit, the second finds it fits.
    let out = fresh_path("admitted-out");
    let (o, _) = run(
        &scene_path("cattaneo-mindlin"),
        &out,
        &["-q", "--max-memory", "570M"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let (early, refined, peak, limit) = memory_of(&out);
    assert_eq!(limit, 570e6);
    assert!(early > limit, "early {early} would have refused it alone");
    assert!(refined <= limit && peak <= limit, "{refined} {peak}");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn the_refined_estimate_is_within_the_band_of_the_peak() {
    // Goal 5 of issue 22 (0.9 to 1.2 of the peak) on a contact run whose
    // early estimate used to be 0.72 of it (the polar grid's fill and
    // per-node memory): the bundled Hertz cylinder, and the frictionless
    // block at 41 x 41.
    let block = std::fs::read_to_string(scene_path("block-frictionless"))
        .unwrap()
        .replace("nx = 21, ny = 21", "nx = 41, ny = 41");
    for (name, scene) in [
        ("band-hertz", scene_path("hertz")),
        ("band-block", scene_file("band-block", &block)),
    ] {
        let out = fresh_path(&format!("{name}-out"));
        let (o, _) = run(&scene, &out, &["-q"]);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let (early, refined, peak, _) = memory_of(&out);
        for (what, e) in [("early", early), ("refined", refined)] {
            assert!(
                (0.9..=1.2).contains(&(e / peak)),
                "{name}: {what} estimate {e:.3e} against the peak {peak:.3e}"
            );
        }
        let _ = std::fs::remove_dir_all(&out);
    }
}

#[test]
fn a_bad_limit_is_a_usage_error() {
    let out = fresh_path("bad-limit-out");
    for bad in ["-1G", "lots", "0", "NaN"] {
        let arg = format!("--max-memory={bad}");
        let (o, _) = run(&scene_path("cantilever"), &out, &[&arg]);
        assert_eq!(o.status.code(), Some(2), "{bad}: {}", stderr(&o));
        assert!(stderr(&o).contains("--max-memory"), "{}", stderr(&o));
        assert!(!out.exists());
    }
}

#[cfg(unix)]
#[test]
fn files_that_are_not_regular_are_refused() {
    // A node file that is a device or a FIFO: refused by name, not read
    // until memory runs out or forever.
    let dir = fresh_dir("special-files");
    let fifo = dir.join("nodes.fifo");
    let made = Command::new("mkfifo").arg(&fifo).status();
    let mut specials = vec!["/dev/zero".to_string()];
    if made.map(|s| s.success()).unwrap_or(false) {
        specials.push(fifo.display().to_string());
    }
    for special in &specials {
        let text = format!(
            r#"[analysis]
plane = "plane_stress"
[[body]]
name = "l"
material = {{ E = 1.0, nu = 0.3 }}
[body.geometry]
shape = "polygon"
outer = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
outer_edges = ["bottom", "right", "top", "left"]
nodes_file = "{special}"
[[body.bc]]
edge = "left"
ux = 0.0
uy = 0.0
"#
        );
        let scene = dir.join("scene.toml");
        std::fs::write(&scene, text).unwrap();
        let out = dir.join("out");
        let (o, took) = run(&scene, &out, &[]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{special}: {e}");
        assert!(
            e.contains("body[0].geometry.nodes_file") && e.contains("not a regular file"),
            "{special}: {e}"
        );
        assert!(took < Duration::from_secs(5));
        assert!(!out.exists());
        // The scene file itself.
        let (o, _) = run(Path::new(special), &out, &[]);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(stderr(&o).contains("not a regular file"), "{}", stderr(&o));
    }
}

#[test]
fn a_run_tells_its_stages_steps_and_times() {
    let out = fresh_path("progress-out");
    let (o, _) = run(&scene_path("three-bodies"), &out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let e = stderr(&o);
    for stage in [
        "bodies:",
        "factorisation:",
        "pairs:",
        "condensation:",
        "steps:",
        "output:",
    ] {
        assert!(e.contains(stage), "{stage} missing in {e}");
    }
    let so = String::from_utf8_lossy(&o.stdout);
    for row in [
        "factorisation",
        "condensation",
        "of which LCP",
        "LCP:",
        "memory: peak",
    ] {
        assert!(so.contains(row), "{row} missing in {so}");
    }
    // No step lines without -v; one per step with it.
    assert!(!e.contains("  step 1/"), "{e}");
    let (o, _) = run(&scene_path("three-bodies"), &out, &["-v"]);
    let e = stderr(&o);
    assert!(o.status.success(), "{e}");
    assert!(e.contains("  step 1/") && e.contains("LCP"), "{e}");
    // --quiet: nothing on either stream.
    let (o, _) = run(&scene_path("three-bodies"), &out, &["--quiet"]);
    assert!(o.status.success());
    assert!(o.stdout.is_empty() && o.stderr.is_empty(), "{}", stderr(&o));
}

#[test]
fn the_summary_records_memory_units_and_profiles() {
    let text = std::fs::read_to_string(scene_path("block-frictionless")).unwrap();
    assert!(
        text.contains("[units]"),
        "the bundled scene declares its units"
    );
    let scene = scene_file("summary-fields", &text);
    let out = fresh_path("summary-fields-out");
    let (o, _) = run(&scene, &out, &["--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["schema_version"], 4);
    // How the run solved: the contact flexibility from the factor's
    // trailing block (the contact nodes ordered last), one sparse Cholesky
    // per body.
    assert_eq!(s["condensation_path"], "trailing_block", "{s}");
    let ls = &s["linear_solver"][0];
    assert_eq!(ls["body"], "block");
    assert_eq!(ls["method"], "sparse_cholesky");
    assert_eq!(ls["ordering"], "contact_last_amd");
    assert!(ls["factor_nnz"].as_u64().unwrap() > 0);
    assert_eq!(s["units"]["length"], "m");
    assert_eq!(s["units"]["stress"], "MPa");
    let m = &s["memory"];
    let (est, peak) = (
        m["estimate_bytes"].as_f64().unwrap(),
        m["peak_bytes"].as_f64().unwrap(),
    );
    assert!(est > 0.0 && peak > 0.0 && m["limit_bytes"].as_f64().unwrap() > est);
    // The early estimate (from the scene alone) beside the refined one.
    assert!(m["initial_estimate_bytes"].as_f64().unwrap() > 0.0, "{m}");
    // The frictionless block carries the uniform pressure 1.0 on its whole
    // 4 m base.
    let p = &s["steps"][0]["profiles"][0];
    assert_eq!(p["name"], "base");
    let peak_p = p["peak_pressure"].as_f64().unwrap();
    assert!((peak_p - 1.0).abs() < 1e-6, "{p}");
    assert!(
        (p["contact_length"].as_f64().unwrap() - 4.0).abs() < 1e-9,
        "{p}"
    );
    // A bad label names its field.
    let bad = scene_file("bad-units", &text.replace("\"MPa\"", "\"M\\nPa\""));
    let (o, _) = run(&bad, &out, &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("units.stress"), "{}", stderr(&o));
}

/// A disk between two rigid plates, lid pressed down by `0.01`.
fn disk_between_plates(mu: f64, max_gap: &str) -> String {
    let interface = |name: &str, plate: &str, edge: &str| {
        format!(
            "[[interface]]\nname = \"{name}\"\nbody1 = \"{plate}\"\nedge1 = \"{edge}\"\n\
             body2 = \"disk\"\nedge2 = \"arc\"\nmu = {mu}\n{max_gap}\n"
        )
    };
    format!(
        r#"[analysis]
plane = "plane_strain"
[[body]]
name = "disk"
material = {{ E = 200.0, nu = 0.3 }}
geometry = {{ shape = "sector", centre = [0.0, 1.0], radius = 1.0, rings = 8, arc_nodes = 48 }}
[[rigid]]
name = "floor"
origin = [-2.0, -1.0]
width = 4.0
height = 1.0
[[rigid]]
name = "lid"
origin = [-2.0, 2.0]
width = 4.0
height = 1.0
{}{}[[step]]
factor = 1.0
move = [{{ body = "lid", displacement = [0.0, -0.01] }}]
"#,
        interface("bottom", "floor", "top"),
        interface("top", "lid", "bottom")
    )
}

#[test]
fn failures_name_the_place_and_the_fix() {
    let out = fresh_path("fix-out");
    // Without max_gap every arc node pairs with both plates: S is singular,
    // and the message says why and what to set.
    let scene = scene_file("disk-no-max-gap", &disk_between_plates(0.3, ""));
    let (o, _) = run(&scene, &out, &[]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    for w in [
        "body 'disk' on edge 'arc'",
        "likely cause",
        "paired in interfaces 'bottom' and 'top'",
        "set max_gap on interface bottom and top",
    ] {
        assert!(e.contains(w), "'{w}' missing in {e}");
    }
    assert!(!out.exists());
    // With max_gap and friction it runs.
    let scene = scene_file("disk-max-gap", &disk_between_plates(0.3, "max_gap = 0.1"));
    let (o, _) = run(&scene, &out, &["--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // Frictionless, the contact normals hold y and the rotation but not x:
    // the message names x only.
    let scene = scene_file("disk-mu0", &disk_between_plates(0.0, "max_gap = 0.1"));
    let out0 = fresh_path("fix-out0");
    let (o, _) = run(&scene, &out0, &[]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains("neither a support nor a contact row holds translation x (the interfaces are frictionless"),
        "{e}"
    );
    assert!(!e.contains("holds translation x, translation y"), "{e}");
    assert!(!out0.exists());
    // A 1e6 x 1 strip clamped on its left edge is not "free to rotate": its
    // cells are too elongated for the supports. The grid is refused up front
    // (exit 2); the same nodes from a file reach the Cholesky, whose message
    // says why it fails.
    let strip = r#"[analysis]
plane = "plane_stress"
[[body]]
name = "strip"
material = { E = 100.0, nu = 0.3 }
geometry = { shape = "rectangle", origin = [0.0, 0.0], width = 1.0e6, height = 1.0, nx = 201, ny = 3 }
[[body.bc]]
edge = "left"
ux = 0.0
uy = 0.0
[[body.load]]
edge = "right"
traction = [1.0, 0.0]
"#;
    let scene = scene_file("strip", strip);
    let (o, _) = run(&scene, &out0, &[]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("body[0].geometry.nx") && e.contains("times longer in x"),
        "{e}"
    );
    assert!(!e.contains("free to"), "{e}");
    let dir = scene.parent().unwrap();
    let mut nodes = String::new();
    for i in 0..41 {
        for j in 0..3 {
            nodes.push_str(&format!("{} {}\n", 1.0e6 * i as f64 / 40.0, j as f64 / 2.0));
        }
    }
    std::fs::write(dir.join("strip.nodes"), nodes).unwrap();
    let from_file = strip.replace(
        r#"geometry = { shape = "rectangle", origin = [0.0, 0.0], width = 1.0e6, height = 1.0, nx = 201, ny = 3 }"#,
        r#"geometry = { shape = "polygon", outer = [[0.0, 0.0], [1.0e6, 0.0], [1.0e6, 1.0], [0.0, 1.0]], outer_edges = ["bottom", "right", "top", "left"], nodes_file = "strip.nodes" }"#,
    );
    std::fs::write(&scene, from_file).unwrap();
    let (o, _) = run(&scene, &out0, &[]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains("body 'strip'") && e.contains("times longer than wide"),
        "{e}"
    );
    assert!(!e.contains("free to"), "{e}");
}

#[test]
fn dump_lcp_writes_each_steps_problem_in_the_siconos_format() {
    let out = fresh_path("dump-out");
    let dump = fresh_path("dump-lcp");
    let arg = dump.display().to_string();
    let (o, _) = run(
        &scene_path("three-bodies"),
        &out,
        &["--quiet", "--dump-lcp", &arg],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let steps = s["steps"].as_array().unwrap();
    assert!(!steps.is_empty());
    for st in steps {
        let k = st["step"].as_u64().unwrap();
        let file = dump.join(format!("step{k}.dat"));
        let problem = lcp::read_siconos(&file).unwrap();
        assert_eq!(problem.dim() as u64, st["lcp"]["rows"].as_u64().unwrap());
        let report = lcp::solve_lcp_with(&problem, &Default::default()).unwrap();
        let status = report.solution.status;
        assert!(status.is_solved(), "{}: {status:?}", file.display());
    }
    // The CLI reads it; a reader that stops early is not a panic.
    let mut child = Command::new(env!("CARGO_BIN_EXE_lcrpim"))
        .arg("lcp")
        .arg(dump.join("step1.dat"))
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let status = child.wait().unwrap();
    assert_ne!(status.code(), Some(101), "panicked on a closed pipe");
}
