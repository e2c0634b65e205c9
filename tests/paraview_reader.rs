//! The ParaView files read by a real reader: meshio (Python), through
//! `tests/data/meshio_dump.py`, compared with the run's results in memory.
//!
//! The test skips, saying so, when `python3` or meshio is missing, unless
//! `LCRPIM_REQUIRE_MESHIO` is set (CI sets it and installs meshio, see
//! `.ci/run`), when a missing reader is a failure.

mod common;
use common::*;

use std::process::Command;

use lcrpim::output::vtu::state_code;
use lcrpim::scene::parse_scene;
use lcrpim::simulation::{run, simulate};

/// Whether meshio can be imported; `Err` says why not.
fn meshio_available() -> Result<(), String> {
    match Command::new("python3")
        .args(["-c", "import meshio"])
        .output()
    {
        Ok(o) if o.status.success() => Ok(()),
        Ok(o) => Err(format!(
            "python3 cannot import meshio: {}",
            String::from_utf8_lossy(&o.stderr).trim()
        )),
        Err(e) => Err(format!("no python3: {e}")),
    }
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    // The values cross JSON: Python prints the shortest round-trip form,
    // serde_json parses it to within an ulp or so.
    (a - b).abs() <= 4.0 * f64::EPSILON * scale.max(f64::MIN_POSITIVE)
}

#[test]
fn meshio_reads_every_piece_of_the_collection() {
    if let Err(why) = meshio_available() {
        if std::env::var_os("LCRPIM_REQUIRE_MESHIO").is_some() {
            panic!("LCRPIM_REQUIRE_MESHIO is set but {why}");
        }
        println!("skipped: {why} (python3 -m pip install meshio to run this test)");
        return;
    }
    // Two steps, the foundation raised by 0.001 in the second.
    let path = scene_path("block-frictionless");
    let text = std::fs::read_to_string(&path).unwrap()
        + "\n[[step]]\nfactor = 0.5\n[[step]]\nfactor = 1.0\n\
           [[step.move]]\nbody = \"foundation\"\ndisplacement = [0.0, 0.001]\n";
    let scene = parse_scene(&text, &path).unwrap();
    let base = path.parent().unwrap();
    let results = simulate(&scene, base).unwrap();
    let dir = fresh_path("meshio");
    run(&scene, base, &dir).unwrap();
    let out = Command::new("python3")
        .arg(crate_path("tests/data/meshio_dump.py"))
        .arg(dir.join("results.pvd"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "meshio_dump.py: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let sets: Vec<serde_json::Value> = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(sets.len(), 6, "3 pieces x 2 steps");
    let body = &results.bodies[0].model;
    let (np, nn) = (body.cells.points.len(), body.nodes.len());
    let rows = |v: &serde_json::Value| -> Vec<Vec<f64>> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|r| {
                r.as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect()
            })
            .collect()
    };
    let mut checked = [0usize; 3];
    for set in &sets {
        let step = set["timestep"].as_u64().unwrap() as usize;
        let k = step - 1;
        let factor = [0.5, 1.0][k];
        assert_eq!(set["field_data"]["load_factor"][0].as_f64(), Some(factor));
        assert_eq!(set["field_data"]["step"][0].as_f64(), Some(step as f64));
        let points = rows(&set["points"]);
        let pd = &set["point_data"];
        match set["name"].as_str().unwrap() {
            "block" => {
                assert_eq!(points.len(), np + nn);
                // meshio splits polygons by size; their total is the number
                // of cell loops, at least one per node.
                let polygons = set["cells"]["polygon"].as_u64().unwrap() as usize;
                assert!(polygons >= nn, "{polygons} polygons for {nn} cells");
                assert_eq!(set["cells"]["vertex"].as_u64(), Some(nn as u64));
                let u = &results.u_steps[k][0];
                let stress = body.stresses_of(u);
                let disp = rows(&pd["displacement"]);
                let sxx = rows(&pd["sxx"]);
                let vm = rows(&pd["von_mises"]);
                let umax = u.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                let smax = stress.iter().fold(0.0f64, |m, s| m.max(s[0].abs()));
                for i in 0..nn {
                    let p = np + i;
                    assert!(close(points[p][0], body.nodes[i][0], 5.0));
                    assert!(close(points[p][1], body.nodes[i][1], 5.0));
                    assert!(close(disp[p][0], u[2 * i], umax), "ux of node {i}");
                    assert!(close(disp[p][1], u[2 * i + 1], umax), "uy of node {i}");
                    assert!(close(sxx[p][0], stress[i][0], smax), "sxx of node {i}");
                    assert!(vm[p][0] >= 0.0);
                }
                for name in ["syy", "sxy", "szz", "exx", "eyy", "exy"] {
                    assert_eq!(rows(&pd[name]).len(), np + nn, "{name}");
                }
                checked[0] += 1;
            }
            "foundation" => {
                let dy = [0.0, 0.001][k];
                let want = [[0.0, dy], [5.0, dy], [5.0, 1.0 + dy], [0.0, 1.0 + dy]];
                assert_eq!(points.len(), 4);
                for (p, w) in points.iter().zip(want) {
                    assert!(
                        close(p[0], w[0], 5.0) && close(p[1], w[1], 5.0),
                        "{p:?} {w:?}"
                    );
                }
                assert_eq!(set["cells"]["line"].as_u64(), Some(4));
                assert_eq!(rows(&pd["translation"])[0], [0.0, dy, 0.0]);
                checked[1] += 1;
            }
            "contact_base" => {
                let recs = &results.pairs[k][0];
                assert_eq!(points.len(), recs.len());
                assert_eq!(set["cells"]["vertex"].as_u64(), Some(recs.len() as u64));
                let pmax = recs.iter().fold(0.0f64, |m, r| m.max(r.pressure.abs()));
                for (name, get) in [
                    (
                        "pressure",
                        (|r| r.pressure) as fn(&lcrpim::contact::record::PairRecord) -> f64,
                    ),
                    ("shear", |r| r.shear),
                ] {
                    let got = rows(&pd[name]);
                    for (g, r) in got.iter().zip(recs) {
                        assert!(close(g[0], get(r), pmax), "{name} of pair {}", r.pair);
                    }
                }
                let states = rows(&pd["state"]);
                for (s, r) in states.iter().zip(recs) {
                    assert_eq!(s[0], state_code(r.state) as f64);
                }
                for (p, r) in points.iter().zip(recs) {
                    assert!(close(p[0], r.x[0], 5.0) && close(p[1], r.x[1], 5.0));
                }
                checked[2] += 1;
            }
            other => panic!("unexpected piece {other}"),
        }
    }
    assert_eq!(checked, [2, 2, 2]);
    println!(
        "meshio {} read {} data sets: body {} points, pairs {}",
        String::from_utf8_lossy(
            &Command::new("python3")
                .args(["-c", "import meshio; print(meshio.__version__)"])
                .output()
                .unwrap()
                .stdout
        )
        .trim(),
        sets.len(),
        np + nn,
        results.pairs[0][0].len()
    );
    let _ = std::fs::remove_dir_all(&dir);
}
