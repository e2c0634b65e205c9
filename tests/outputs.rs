//! What a run writes: the per-step and final CSV, the SVG plots, the
//! ParaView files (`.vtu` pieces and the `.pvd` collection) and JSON, stale
//! per-step files removed, no staging directory left, nothing written by a
//! failing run; the `.vtu` structure and point data, read back by a parser
//! of our own (`tests/common`; `tests/paraview_reader.rs` reads them with
//! meshio).

mod common;
use common::*;

use lcrpim::mechanics::PlaneMode;
use lcrpim::output::vtu;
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
        "block.vtk",
        "notes.txt",
    ] {
        std::fs::write(dir.join(f), "stale").unwrap();
    }
    std::fs::write(
        dir.join(lcrpim::simulation::write::MANIFEST),
        r#"["contact_base_step7.csv", "nodes_step7.csv", "block_step7.vtk", "block.vtk", "../escape"]"#,
    )
    .unwrap();
    let s = run_scene(&scene, &dir).unwrap();
    for f in [
        "contact_base_step1.csv",
        "contact_base.svg",
        "summary.json",
        "nodes.csv",
        "nodes_step1.csv",
        "block_step1.vtu",
        "foundation_step1.vtu",
        "contact_base_step1.pairs.vtu",
        "results.pvd",
        "notes.txt",
    ] {
        assert!(dir.join(f).exists(), "missing {f}");
    }
    // (block.vtk: the legacy file of an earlier version of lcrpim)
    for f in [
        "contact_base_step7.csv",
        "nodes_step7.csv",
        "block_step7.vtk",
        "block.vtk",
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
    // The collection: body, rigid body and pairs of step 1.
    let pvd = read_pvd(&dir.join("results.pvd"));
    let expect = [
        (1, 0, "block", "block_step1.vtu"),
        (1, 1, "foundation", "foundation_step1.vtu"),
        (1, 2, "contact_base", "contact_base_step1.pairs.vtu"),
    ];
    assert_eq!(pvd.len(), expect.len());
    for (got, want) in pvd.iter().zip(expect) {
        assert_eq!((got.0, got.1, got.2.as_str(), got.3.as_str()), want);
    }
    // The rigid foundation: its outline, four segments.
    let f = read_vtu(&dir.join("foundation_step1.vtu"));
    assert_eq!(
        f.points,
        [
            [0.0, 0.0, 0.0],
            [5.0, 0.0, 0.0],
            [5.0, 1.0, 0.0],
            [0.0, 1.0, 0.0]
        ]
    );
    assert_eq!(f.types, [3, 3, 3, 3]);
    assert_eq!(f.connectivity, [0, 1, 1, 2, 2, 3, 3, 0]);
    assert_eq!(f.point_data["translation"].values, vec![0.0; 12]);
    // The pairs: one vertex each, the CSV's values, state 5 (closed).
    let p = read_vtu(&dir.join("contact_base_step1.pairs.vtu"));
    assert_eq!((p.n_points, p.n_cells), (21, 21));
    assert!(p.types.iter().all(|&t| t == 1));
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(p.points[k][0], num(row, 1));
        assert_eq!(p.points[k][1], num(row, 2));
        for (col, name) in [(3, "pressure"), (4, "shear"), (5, "gap"), (6, "slip")] {
            assert_eq!(p.point_data[name].values[k], num(row, col), "{name}");
        }
        assert_eq!(row[7], "closed");
        assert_eq!(p.point_data["state"].values[k], 5.0);
    }
    assert_eq!(p.field_data["step"].values, [1.0]);
    assert_eq!(p.field_data["load_factor"].values, [1.0]);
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
    // Two load steps, the foundation raised by 0.001 in the second:
    // nodes_step1.csv (half the load) differs from nodes_step2.csv, which
    // nodes.csv repeats; one .vtu per piece and step, the collection over
    // both steps, the foundation's outline moved.
    let path = scene_path("block-frictionless");
    let text = std::fs::read_to_string(&path).unwrap()
        + "\n[[step]]\nfactor = 0.5\n[[step]]\nfactor = 1.0\n\
           [[step.move]]\nbody = \"foundation\"\ndisplacement = [0.0, 0.001]\n";
    let scene = parse_scene(&text, &path).unwrap();
    let dir = fresh_path("contact-steps");
    let r = lcrpim::simulation::run(&scene, path.parent().unwrap(), &dir).unwrap();
    let read = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap();
    assert_ne!(read("nodes_step1.csv"), read("nodes_step2.csv"));
    assert_eq!(read("nodes_step2.csv"), read("nodes.csv"));
    assert!(dir.join("contact_base_step2.csv").exists());
    let pvd = read_pvd(&dir.join("results.pvd"));
    assert_eq!(pvd.len(), 6);
    for (k, e) in pvd.iter().enumerate() {
        assert_eq!((e.0, e.1), (k / 3 + 1, k % 3), "{e:?}");
        assert!(dir.join(&e.3).exists(), "{e:?}");
        assert!(
            r.files.iter().any(|f| f.ends_with(&e.3)),
            "{e:?} not reported"
        );
    }
    let b1 = read_vtu(&dir.join("block_step1.vtu"));
    let b2 = read_vtu(&dir.join("block_step2.vtu"));
    assert_eq!(b1.field_data["load_factor"].values, [0.5]);
    assert_eq!(b2.field_data["load_factor"].values, [1.0]);
    assert_eq!(b2.field_data["step"].values, [2.0]);
    assert_ne!(
        b1.point_data["displacement"].values,
        b2.point_data["displacement"].values
    );
    // The response is linear in the load, and the block rides up with the
    // foundation in step 2: uy(step 2) = 2 uy(step 1) + 0.001 at every node.
    let uy = |v: &Vtu, p: usize| v.point_data["displacement"].values[3 * p + 1];
    let worst_uy = (0..b1.n_points)
        .map(|p| (uy(&b2, p) - (2.0 * uy(&b1, p) + 0.001)).abs())
        .fold(0.0, f64::max);
    println!("two steps with a rigid move: |uy(2) - 2 uy(1) - 0.001| <= {worst_uy:.1e}");
    // Reaches 3.1e-17.
    assert!(worst_uy < 1e-12, "{worst_uy:e}");
    let f1 = read_vtu(&dir.join("foundation_step1.vtu"));
    let f2 = read_vtu(&dir.join("foundation_step2.vtu"));
    for (a, b) in f1.points.iter().zip(&f2.points) {
        assert_eq!((b[0], b[1]), (a[0], a[1] + 0.001));
    }
    assert_eq!(f2.point_data["translation"].values[..3], [0.0, 0.001, 0.0]);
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
fn vtu_point_data_on_every_point() {
    // Point data on every point: at the nodes (the last points) their own
    // displacement, stress and strain; szz and von Mises from them; the
    // cell points interpolate a linear field exactly (RPIM) or average it.
    for mode in [PlaneMode::PlaneStress, PlaneMode::PlaneStrain] {
        let (d, s) = rect(7, 4, 0.3, 2);
        let m = model("v", d, s, mode);
        let u: Vec<f64> = m.nodes.iter().flat_map(|p| linear(*p)).collect();
        let st = m.stresses_of(&u);
        let strain = m.strains_of(&u);
        let np = m.cells.points.len();
        let nn = m.nodes.len();
        for interpolate in [true, false] {
            let fields = vtu::BodyFields {
                cells: &m.cells,
                nodes: &m.nodes,
                u: &u,
                stress: &st,
                strain: &strain,
                point_values: interpolate.then_some(m.strains.point_values.as_slice()),
                material: &m.material,
                mode,
            };
            let dir = fresh_dir("vtu-point-data");
            let path = dir.join("v.vtu");
            std::fs::write(&path, vtu::vtu(&vtu::body_piece(&fields, 3, 0.25))).unwrap();
            let v = read_vtu(&path);
            assert_eq!(v.n_points, np + nn);
            // Polygons, then one vertex per node.
            assert_eq!(v.types.iter().filter(|&&t| t == 1).count(), nn);
            assert!(v.types[..v.n_cells - nn].iter().all(|&t| t == 7));
            assert_eq!(
                v.cell_data["kind"]
                    .values
                    .iter()
                    .filter(|&&k| k == 1.0)
                    .count(),
                nn
            );
            let names: Vec<&str> = v.point_data.keys().map(String::as_str).collect();
            assert_eq!(
                names,
                [
                    "S",
                    "S_Mises",
                    "S_Principal",
                    "displacement",
                    "exx",
                    "exy",
                    "eyy",
                    "sxx",
                    "sxy",
                    "syy",
                    "szz",
                    "von_mises"
                ]
            );
            // As ccx2paraview writes CalculiX's stress: S in the order
            // SXX SYY SZZ SXY SYZ SZX, S_Mises, S_Principal Min Mid Max Worst.
            assert_eq!(v.point_data["S"].components, 6);
            assert_eq!(v.point_data["S_Principal"].components, 4);
            let text = std::fs::read_to_string(&path).unwrap();
            assert!(text.contains(
                r#"Name="S" NumberOfComponents="6" ComponentName0="SXX" ComponentName1="SYY" ComponentName2="SZZ" ComponentName3="SXY" ComponentName4="SYZ" ComponentName5="SZX""#
            ));
            assert_eq!(v.field_data["step"].values, [3.0]);
            assert_eq!(v.field_data["load_factor"].values, [0.25]);
            let pd = |n: &str| &v.point_data[n].values;
            let nu = m.material.nu;
            for k in 0..nn {
                let p = np + k;
                let dsp = &pd("displacement")[3 * p..3 * p + 3];
                assert_eq!(dsp, [u[2 * k], u[2 * k + 1], 0.0]);
                assert_eq!([pd("sxx")[p], pd("syy")[p], pd("sxy")[p]], st[k]);
                assert_eq!(
                    [pd("exx")[p], pd("eyy")[p], pd("exy")[p]],
                    [strain[k][0], strain[k][1], 0.5 * strain[k][2]]
                );
                let szz = match mode {
                    PlaneMode::PlaneStrain => nu * (st[k][0] + st[k][1]),
                    PlaneMode::PlaneStress => 0.0,
                };
                assert_eq!(pd("szz")[p], szz);
                let (a, b, c) = (st[k][0] - st[k][1], st[k][1] - szz, szz - st[k][0]);
                let vm = (0.5 * (a * a + b * b + c * c) + 3.0 * st[k][2] * st[k][2]).sqrt();
                assert!((pd("von_mises")[p] - vm).abs() <= 1e-15 * vm.max(1.0));
                let tensor = &pd("S")[6 * p..6 * p + 6];
                assert_eq!(tensor, [st[k][0], st[k][1], szz, st[k][2], 0.0, 0.0]);
                assert_eq!(pd("S_Mises")[p], pd("von_mises")[p]);
                // The principal stresses: the eigenvalues of S, ascending.
                let pr = &pd("S_Principal")[4 * p..4 * p + 4];
                let centre = 0.5 * (st[k][0] + st[k][1]);
                let radius = (0.5 * (st[k][0] - st[k][1])).hypot(st[k][2]);
                let mut want = [centre - radius, centre + radius, szz];
                want.sort_by(f64::total_cmp);
                assert_eq!(&pr[..3], want);
                assert!(pr[0] <= pr[1] && pr[1] <= pr[2]);
                let worst = if want[0].abs() > want[2].abs() {
                    want[0]
                } else {
                    want[2]
                };
                assert_eq!(pr[3], worst);
                assert_eq!(
                    (v.points[p][0], v.points[p][1]),
                    (m.nodes[k][0], m.nodes[k][1])
                );
            }
            // The field is linear: interpolated at cell points it is exact;
            // averaged over the cells sharing a point it is not.
            let err = (0..np)
                .map(|p| {
                    let f = linear([v.points[p][0], v.points[p][1]]);
                    (pd("displacement")[3 * p] - f[0])
                        .abs()
                        .max((pd("displacement")[3 * p + 1] - f[1]).abs())
                })
                .fold(0.0, f64::max);
            println!(
                "{mode:?}, interpolated {interpolate}: cell-point displacement error {err:.1e}"
            );
            if interpolate {
                // Reaches 3.5e-18 (the field is ~1e-3).
                assert!(err < 1e-15, "{mode:?} interpolation error {err:e}");
            } else {
                assert!(err > 1e-6, "{mode:?} mean of the cells {err:e}");
            }
            let _ = std::fs::remove_dir_all(&dir);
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
            "beam_step1.vtu",
            "nodes.csv",
            "results.pvd",
            "summary.json"
        ]
    );
    // The same scene with the body renamed and the ParaView files off: the
    // old ones go.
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
    assert!(dir.join("thesis.tex").exists() && dir.join("beam_step1.vtu").exists());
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
            "beam_step1.vtu",
            "nodes.csv",
            "results.pvd",
            "summary.json"
        ]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_hertz_plot_draws_hertz_pressure() {
    // The bundled Hertz scene, coarser: its interface declares a `hertz`
    // table, so its plot carries Hertz's curve with the values of the
    // scene's header (a = 0.2407, p0 = 2.645); the block scene has none.
    let text = std::fs::read_to_string(scene_path("hertz"))
        .unwrap()
        .replace("rings = 64, arc_nodes = 101", "rings = 16, arc_nodes = 25");
    let path = scene_path("hertz");
    let scene = parse_scene(&text, &path).unwrap();
    let dir = fresh_path("hertz-plot");
    lcrpim::simulation::run(&scene, path.parent().unwrap(), &dir).unwrap();
    let svg = std::fs::read_to_string(dir.join("contact_contact.svg")).unwrap();
    assert!(
        svg.contains("Hertz, step 1: a = 0.2407, p0 = 2.6450"),
        "no Hertz curve"
    );
    assert!(
        svg.contains("interface &apos;contact&apos;, step 1 (load factor 1)")
            || svg.contains("interface 'contact', step 1 (load factor 1)")
    );
    // Frictionless: no panel of zero shear, and the legend lists the
    // states that occur (closed, open), not all six.
    assert!(!svg.contains("shear on body 2"), "a panel of zero shear");
    assert!(svg.contains("closed (no tangential row)"));
    for absent in [">stick<", ">slip<", ">bonded<", ">supported<"] {
        assert!(!svg.contains(absent), "legend lists {absent}");
    }
    let _ = std::fs::remove_dir_all(&dir);
    let dir = fresh_path("block-plot");
    run_scene(&scene_path("block-frictionless"), &dir).unwrap();
    let svg = std::fs::read_to_string(dir.join("contact_base.svg")).unwrap();
    assert!(!svg.contains("Hertz"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn summary_names_the_hertz_fit_and_the_formula_apart() {
    // The Hertz scene, coarser: its interface declares `hertz`, so its
    // profile has the fitted ellipse and the formula (a = 0.2407,
    // p0 = 2.6450, the scene's header); the flat block has neither (its fit
    // was reported as a half-width of 13382611).
    let text = std::fs::read_to_string(scene_path("hertz"))
        .unwrap()
        .replace("rings = 64, arc_nodes = 101", "rings = 16, arc_nodes = 25");
    let path = scene_path("hertz");
    let scene = parse_scene(&text, &path).unwrap();
    let dir = fresh_path("hertz-summary");
    lcrpim::simulation::run(&scene, path.parent().unwrap(), &dir).unwrap();
    let summary = |dir: &std::path::Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
    };
    let s = summary(&dir);
    assert_eq!(s["schema_version"], 4);
    let profile = &s["steps"][0]["profiles"][0];
    assert!(profile.get("hertz_peak").is_none() && profile.get("hertz_half_width").is_none());
    let formula = &profile["hertz_formula"];
    assert_eq!(
        format!("{:.4}", formula["half_width"].as_f64().unwrap()),
        "0.2407"
    );
    assert_eq!(
        format!("{:.4}", formula["peak"].as_f64().unwrap()),
        "2.6450"
    );
    let fit = &profile["hertz_fit"];
    assert!(
        (fit["peak"].as_f64().unwrap() / 2.645 - 1.0).abs() < 0.1,
        "{fit}"
    );
    let _ = std::fs::remove_dir_all(&dir);
    let dir = fresh_path("block-summary");
    run_scene(&scene_path("block-frictionless"), &dir).unwrap();
    let profile = &summary(&dir)["steps"][0]["profiles"][0];
    assert!(profile["hertz_fit"].is_null(), "{profile}");
    assert!(profile["hertz_formula"].is_null(), "{profile}");
    let _ = std::fs::remove_dir_all(&dir);
}
