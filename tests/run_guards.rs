//! What a run guarantees about its output directories under concurrency,
//! interruption and hostile paths or files (issue 23): the lock on `--out`,
//! the clean-up on SIGINT and SIGTERM, the stale staging directory removed
//! and reported, `--dump-lcp` with the rules of `--out` and the failing
//! step's LCP, the output checked before the work starts, the output
//! volume guard, and the node-file guard counting what the parser reads.

mod common;

use std::path::Path;
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use common::{fresh_dir, fresh_path, scene_path};
use lcrpim::output::dir::{OutputDir, MANIFEST};

fn lcrpim(args: &[&str]) -> (Output, Duration) {
    let t = Instant::now();
    let o = Command::new(env!("CARGO_BIN_EXE_lcrpim"))
        .args(args)
        .output()
        .unwrap();
    (o, t.elapsed())
}

fn run(scene: &Path, out: &Path, extra: &[&str]) -> (Output, Duration) {
    let mut args = vec![
        "run".to_string(),
        scene.display().to_string(),
        "--out".into(),
        out.display().to_string(),
    ];
    args.extend(extra.iter().map(|s| s.to_string()));
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    lcrpim(&args)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The names in `dir`, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// The manifest of `dir`.
fn manifest(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> =
        serde_json::from_slice(&std::fs::read(dir.join(MANIFEST)).unwrap()).unwrap();
    v.sort();
    v
}

#[test]
fn a_second_run_into_a_locked_directory_is_refused_naming_the_holder() {
    // Before the lock, two runs into one directory both exited 0 and mixed
    // their files. This process holds the directory as a run does.
    let dir = fresh_path("locked");
    let held = OutputDir::open(&dir, false).unwrap();
    let (o, t) = run(&scene_path("cantilever"), &dir, &[]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    let holder = format!(
        "in use by another lcrpim run (process {})",
        std::process::id()
    );
    assert!(e.contains(&holder), "{e}");
    assert!(
        !e.contains("bodies:"),
        "refused after the work started: {e}"
    );
    assert!(t < Duration::from_secs(5));
    drop(held);
    // Released: the next run goes ahead; the directory holds only its files.
    let (o, _) = run(&scene_path("cantilever"), &dir, &["-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        listing(&dir),
        [
            MANIFEST,
            "beam_step1.vtu",
            "nodes.csv",
            "results.pvd",
            "summary.json"
        ]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn sigint_and_sigterm_remove_the_staging_directory() {
    for (signal, code) in [("INT", 130), ("TERM", 143)] {
        let dir = fresh_dir(&format!("signal-{signal}"));
        // An earlier run's files stay as they were.
        std::fs::write(dir.join(MANIFEST), "[\"kept.csv\"]").unwrap();
        std::fs::write(dir.join("kept.csv"), "earlier").unwrap();
        let mut child = Command::new(env!("CARGO_BIN_EXE_lcrpim"))
            .args(["run", "-q", "--out"])
            .arg(&dir)
            .arg(scene_path("hertz"))
            .spawn()
            .unwrap();
        // The staging directory exists from before the work starts.
        let t = Instant::now();
        while !listing(&dir)
            .iter()
            .any(|n| n.starts_with(".lcrpim-staging-"))
        {
            assert!(
                t.elapsed() < Duration::from_secs(20),
                "no staging directory"
            );
            std::thread::sleep(Duration::from_millis(5));
        }
        let kill = Command::new("kill")
            .arg(format!("-{signal}"))
            .arg(child.id().to_string())
            .status()
            .unwrap();
        assert!(kill.success());
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(code), "SIG{signal}");
        assert_eq!(listing(&dir), [MANIFEST, "kept.csv"], "SIG{signal}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn a_stale_staging_directory_is_removed_and_reported() {
    let dir = fresh_dir("stale-staging");
    // (pid 4194304 is above Linux's pid_max, so no live process has it)
    let stale = dir.join(".lcrpim-staging-4194304");
    std::fs::create_dir_all(&stale).unwrap();
    std::fs::write(stale.join("nodes.csv"), "half").unwrap();
    let (o, _) = run(&scene_path("cantilever"), &dir, &[]);
    let e = stderr(&o);
    assert!(o.status.success(), "{e}");
    assert!(!stale.exists());
    assert!(
        e.contains("note: removed") && e.contains(".lcrpim-staging-4194304"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn dump_lcp_has_the_rules_of_out() {
    let out = fresh_path("dump-rules-out");
    let dump = fresh_dir("dump-rules");
    let scene = scene_path("block-frictionless");
    let arg = dump.display().to_string();
    // A directory of other files is refused without --force, before the work.
    std::fs::write(dump.join("notes.txt"), "mine").unwrap();
    let (o, _) = run(&scene, &out, &["--dump-lcp", &arg]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("lcrpim did not write") && !e.contains("bodies:"),
        "{e}"
    );
    assert!(!out.exists(), "a refused run left {}", out.display());
    // With --force it is kept, and the dump has a manifest of its own.
    let (o, _) = run(&scene, &out, &["-q", "--force", "--dump-lcp", &arg]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(manifest(&dump), ["step1.dat"]);
    assert_eq!(listing(&dump), [MANIFEST, "notes.txt", "step1.dat"]);
    // Not into --out itself.
    let same = out.display().to_string();
    let (o, _) = run(&scene, &out, &["-q", "--dump-lcp", &same]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--dump-lcp names the --out directory"));
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_dir_all(&dump);
}

#[test]
fn a_failed_run_dumps_the_lcp_of_the_failing_step() {
    // Enumeration is limited to n <= 16: the block's 21 contact rows make
    // step 1's solve fail (exit 2: the scene's `contact.solver` is the
    // setting to change); its LCP is what one wants to debug.
    let dir = fresh_dir("dump-failed");
    let text = std::fs::read_to_string(scene_path("block-frictionless")).unwrap();
    let text = text.replace("solver = \"auto\"", "solver = \"enumerate\"");
    assert!(
        text.contains("solver = \"enumerate\""),
        "the scene names its solver"
    );
    let scene = dir.join("block.toml");
    std::fs::write(&scene, text).unwrap();
    let (out, dump) = (dir.join("out"), dir.join("lcp"));
    let (o, _) = run(
        &scene,
        &out,
        &["-q", "--dump-lcp", &dump.display().to_string()],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("contact.solver"), "{}", stderr(&o));
    assert!(!out.exists(), "a failed run wrote {}", out.display());
    assert_eq!(manifest(&dump), ["step1-failed.dat"]);
    let p = lcp::read_siconos(&dump.join("step1-failed.dat")).unwrap();
    assert_eq!(p.dim(), 21);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_output_that_cannot_be_written_is_refused_before_the_work() {
    let dir = fresh_dir("unwritable");
    let dangling = dir.join("dangling");
    std::os::unix::fs::symlink(dir.join("no-such-target"), &dangling).unwrap();
    let file = dir.join("a-file");
    std::fs::write(&file, "x").unwrap();
    let mut cases = vec![
        (dangling.clone(), "a symbolic link to"),
        (file.join("sub"), "Not a directory"),
    ];
    // Root writes into a read-only directory all the same.
    let read_only = dir.join("read-only");
    std::fs::create_dir(&read_only).unwrap();
    let mut perms = std::fs::metadata(&read_only).unwrap().permissions();
    std::os::unix::fs::PermissionsExt::set_mode(&mut perms, 0o555);
    std::fs::set_permissions(&read_only, perms).unwrap();
    if std::fs::write(read_only.join("probe"), "x").is_err() {
        cases.push((read_only.clone(), "cannot be written"));
    }
    for (out, words) in cases {
        let (o, t) = run(&scene_path("hertz"), &out, &[]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{}: {e}", out.display());
        assert!(e.contains(words), "{}: {e}", out.display());
        assert!(
            !e.contains("bodies:"),
            "refused after the work started: {e}"
        );
        assert!(t < Duration::from_secs(5), "{t:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_output_volume_guard_refuses_what_exceeds_its_limits() {
    let dir = fresh_dir("volume");
    // 100 000 load steps of the block: five files a step.
    let mut text = std::fs::read_to_string(scene_path("block-frictionless")).unwrap();
    for k in 1..=100_000 {
        text.push_str(&format!("\n[[step]]\nfactor = {}\n", k as f64 / 1e5));
    }
    let scene = dir.join("many-steps.toml");
    std::fs::write(&scene, text).unwrap();
    let out = dir.join("out");
    let (o, t) = run(&scene, &out, &[]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("500005 files, more than the limit of 100000"),
        "{e}"
    );
    assert!(t < Duration::from_secs(10), "{t:?}");
    assert!(!out.exists());
    // The limits are settable: bytes and files.
    let (o, _) = run(&scene_path("hertz"), &out, &["--max-output", "1M"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("more than the limit of 1 MB (--max-output)"),
        "{e}"
    );
    let (o, _) = run(&scene_path("cantilever"), &out, &["--max-files", "4"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("5 files, more than the limit of 4 (--max-files)"),
        "{e}"
    );
    // The estimate is not below what a run writes.
    let (o, _) = run(&scene_path("hertz"), &out, &["-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let scene = lcrpim::scene::load_scene(&scene_path("hertz")).unwrap();
    let scenes = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let problem = lcrpim::scene::Problem::from_scene(&scene, &scenes).unwrap();
    let est = lcrpim::simulation::resources::estimate(&problem, None).unwrap();
    let v = lcrpim::simulation::volume::volume(&problem, &est);
    let written: u64 = listing(&out)
        .iter()
        .map(|n| std::fs::metadata(out.join(n)).unwrap().len())
        .sum();
    assert_eq!(v.files, listing(&out).len() as u64);
    assert!(v.bytes >= written as f64, "{} < {written}", v.bytes);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A square body read from `nodes` (the file's text), in `dir`.
fn node_file_scene(dir: &Path, nodes: &[u8]) -> std::path::PathBuf {
    std::fs::write(dir.join("square.nodes"), nodes).unwrap();
    let scene = dir.join("square.toml");
    std::fs::write(
        &scene,
        r#"[analysis]
plane = "plane_stress"
[[body]]
name = "square"
material = { E = 100.0, nu = 0.3 }
geometry = { shape = "polygon", outer = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]], outer_edges = ["bottom", "right", "top", "left"], nodes_file = "square.nodes" }
[[body.bc]]
edge = "left"
ux = 0.0
uy = 0.0
"#,
    )
    .unwrap();
    scene
}

#[test]
fn the_memory_guard_counts_the_nodes_the_parser_reads() {
    let dir = fresh_dir("node-lines");
    // 19 x 19 = 361 nodes, 300 000 comment lines and blank lines between.
    let mut text = String::from("# a square of 19 x 19 nodes\n");
    for i in 0..19 {
        for j in 0..19 {
            text.push_str(&format!("{} {}\n", i as f64 / 18.0, j as f64 / 18.0));
        }
    }
    text.push_str(&"#\n".repeat(300_000));
    text.push_str("\n\n   \n");
    let scene_file = node_file_scene(&dir, text.as_bytes());
    let scene = lcrpim::scene::load_scene(&scene_file).unwrap();
    let problem = lcrpim::scene::Problem::from_scene(&scene, &dir).unwrap();
    let est = lcrpim::simulation::resources::estimate(&problem, None).unwrap();
    assert_eq!(est.bodies[0].nodes, 361);
    // It runs within a limit the comment lines would exceed.
    let (o, _) = run(
        &scene_file,
        &dir.join("out"),
        &["-q", "--max-memory", "300M"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_binary_node_file_is_refused_at_its_first_bytes() {
    let dir = fresh_dir("node-nul");
    // 64 MB of NUL bytes: refused where it starts, not after reading it.
    let scene = node_file_scene(&dir, &vec![0u8; 64 << 20]);
    let (o, t) = run(&scene, &dir.join("out"), &[]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("body[0].geometry.nodes_file") && e.contains("a NUL byte at byte 0"),
        "{e}"
    );
    assert!(t < Duration::from_secs(2), "{t:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
