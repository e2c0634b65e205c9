//! What a run writes: the per-step and final CSV, SVG, VTK and JSON files,
//! stale per-step files removed, no staging directory left, nothing written
//! by a failing run; the VTK point data.

mod common;
use common::*;

use lcrpim::mechanics::PlaneMode;
use lcrpim::scene::parse_scene;
use lcrpim::simulation::run_scene;

#[test]
fn run_writes_the_contact_outputs() {
    let dir = fresh_dir("contact-outputs");
    let scene = scene_path("block-frictionless");
    // The files of an earlier run with more steps (its manifest lists
    // them) must not survive; other files are left alone.
    for f in [
        "contact_base_step7.csv",
        "nodes_step7.csv",
        "block_step7.vtk",
        "notes.txt",
    ] {
        std::fs::write(dir.join(f), "stale").unwrap();
    }
    std::fs::write(
        dir.join(lcrpim::simulation::write::MANIFEST),
        r#"["contact_base_step7.csv", "nodes_step7.csv", "block_step7.vtk", "../escape"]"#,
    )
    .unwrap();
    let s = run_scene(&scene, &dir).unwrap();
    for f in [
        "contact_base_step1.csv",
        "contact_base_step1.svg",
        "summary.json",
        "nodes.csv",
        "nodes_step1.csv",
        "block.vtk",
        "block_step1.vtk",
        "notes.txt",
    ] {
        assert!(dir.join(f).exists(), "missing {f}");
    }
    for f in [
        "contact_base_step7.csv",
        "nodes_step7.csv",
        "block_step7.vtk",
    ] {
        assert!(!dir.join(f).exists(), "stale {f} survived");
    }
    assert_eq!(
        std::fs::read(dir.join("nodes.csv")).unwrap(),
        std::fs::read(dir.join("nodes_step1.csv")).unwrap()
    );
    // No staging directory is left beside the output.
    let parent = dir.parent().unwrap();
    let name = dir.file_name().unwrap().to_string_lossy().into_owned();
    assert!(std::fs::read_dir(parent).unwrap().all(|e| !e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .starts_with(&format!(".{name}."))));
    let (header, rows) = read_csv(&dir.join("contact_base_step1.csv"));
    assert_eq!(header, "pair,x,y,pressure,shear,gap,slip,state");
    assert_eq!(rows.len(), 21);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(json["lcp_rows"], 21);
    assert_eq!(json["effects"]["friction"], false);
    println!("block-frictionless: residual {:.2e}", s.bodies[0].residual);
    // Reaches 3.5e-16.
    assert!(s.bodies[0].residual < 2e-14);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn each_step_writes_its_node_results() {
    // Two load steps: nodes_step1.csv (half the load) differs from
    // nodes_step2.csv, which nodes.csv repeats; the same for the VTK.
    let path = scene_path("block-frictionless");
    let text = std::fs::read_to_string(&path).unwrap()
        + "\n[[step]]\nfactor = 0.5\n[[step]]\nfactor = 1.0\n";
    let scene = parse_scene(&text, &path).unwrap();
    let dir = fresh_path("contact-steps");
    lcrpim::simulation::run(&scene, path.parent().unwrap(), &dir).unwrap();
    let read = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap();
    assert_ne!(read("nodes_step1.csv"), read("nodes_step2.csv"));
    assert_eq!(read("nodes_step2.csv"), read("nodes.csv"));
    assert_eq!(read("block_step2.vtk"), read("block.vtk"));
    assert!(dir.join("block_step1.vtk").exists());
    assert!(dir.join("contact_base_step2.csv").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn failing_scene_writes_nothing() {
    let out = fresh_path("bad");
    let dir = fresh_dir("bad-scene");
    let p = dir.join("bad.toml");
    std::fs::write(&p, "[analysis]\nplane = \"plane_stress\"\n").unwrap();
    assert!(run_scene(&p, &out).is_err());
    assert!(!out.join("nodes.csv").exists());
}

#[test]
fn vtk_point_data_on_every_point() {
    // Both writers put POINT_DATA (displacement, stress) on every point, the
    // nodes last with their own values; model_vtk interpolates cell points.
    let (d, s) = rect(7, 4, 0.3, 2);
    let m = model("v", d, s, PlaneMode::PlaneStress);
    let u: Vec<f64> = m.nodes.iter().flat_map(|p| linear(*p)).collect();
    let st = m.stresses_of(&u);
    let np = m.cells.points.len() + m.nodes.len();
    for text in [
        lcrpim::output::vtk::body_vtk("v", &m.cells, &m.nodes, &u, &st),
        lcrpim::output::vtk::model_vtk(&m, &u, &st),
    ] {
        let lines: Vec<&str> = text.lines().collect();
        let pd = lines
            .iter()
            .position(|l| *l == format!("POINT_DATA {np}"))
            .expect("POINT_DATA");
        assert_eq!(lines[pd + 1], "VECTORS displacement double");
        for k in 0..m.nodes.len() {
            let row = lines[pd + 2 + m.cells.points.len() + k];
            assert_eq!(row, format!("{:e} {:e} 0", u[2 * k], u[2 * k + 1]));
        }
        for name in ["sxx", "syy", "sxy"] {
            let h = format!("SCALARS {name} double 1");
            assert_eq!(lines.iter().filter(|l| l.starts_with(&h)).count(), 2);
        }
    }
}

/// The files directly in `dir`, sorted.
fn listing(dir: &std::path::Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn a_run_owns_its_directory_through_its_manifest() {
    let dir = fresh_path("manifest");
    // A contact run, then an elastic one into the same directory: nothing
    // of the contact run is left but what the elastic run wrote again.
    run_scene(&scene_path("block-frictionless"), &dir).unwrap();
    assert!(dir.join("contact_base_step1.csv").exists());
    run_scene(&scene_path("cantilever"), &dir).unwrap();
    assert_eq!(
        listing(&dir),
        [
            lcrpim::simulation::write::MANIFEST,
            "beam.vtk",
            "nodes.csv",
            "summary.json"
        ]
    );
    // The same scene with the body renamed and VTK off: the old VTK goes.
    let text = std::fs::read_to_string(scene_path("cantilever"))
        .unwrap()
        .replace("name = \"beam\"", "name = \"girder\"")
        + "\n[output]\nvtk = false\n";
    let renamed = dir.with_extension("toml");
    std::fs::write(&renamed, text).unwrap();
    run_scene(&renamed, &dir).unwrap();
    assert_eq!(
        listing(&dir),
        [
            lcrpim::simulation::write::MANIFEST,
            "nodes.csv",
            "summary.json"
        ]
    );
    let _ = std::fs::remove_file(&renamed);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_directory_of_other_files_is_refused_unless_forced() {
    let dir = fresh_dir("foreign");
    std::fs::write(dir.join("thesis.tex"), "mine").unwrap();
    let e = run_scene(&scene_path("cantilever"), &dir).unwrap_err();
    assert!(matches!(e, lcrpim::Error::Output { .. }), "{e}");
    assert!(e.to_string().contains("--force"), "{e}");
    assert_eq!(listing(&dir), ["thesis.tex"], "nothing written");
    let force = lcrpim::simulation::RunOptions {
        force: true,
        ..Default::default()
    };
    lcrpim::simulation::run_scene_with(&scene_path("cantilever"), &dir, &force).unwrap();
    assert!(dir.join("thesis.tex").exists() && dir.join("beam.vtk").exists());
    // A file as the output directory is refused, whatever the force.
    let file = dir.join("thesis.tex");
    let e =
        lcrpim::simulation::run_scene_with(&scene_path("cantilever"), &file, &force).unwrap_err();
    assert!(e.to_string().contains("is not a directory"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_killed_run_leaves_nothing_that_blocks_the_next() {
    // A run killed while staging leaves `.lcrpim-staging-<pid>` in a
    // directory it never committed to: the next run proceeds and removes it.
    let dir = fresh_dir("killed");
    // (pid 4194304 is above Linux's pid_max, so no live process has it)
    let stale = dir.join(".lcrpim-staging-4194304");
    std::fs::create_dir_all(&stale).unwrap();
    std::fs::write(stale.join("nodes.csv"), "half").unwrap();
    run_scene(&scene_path("cantilever"), &dir).unwrap();
    assert!(!stale.exists());
    assert_eq!(
        listing(&dir),
        [
            lcrpim::simulation::write::MANIFEST,
            "beam.vtk",
            "nodes.csv",
            "summary.json"
        ]
    );
    let _ = std::fs::remove_dir_all(&dir);
}
