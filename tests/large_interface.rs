//! A contact interface of more than 1,000 traction components (issue 22
//! goal 3): the condensation from the Cholesky factor of `S` by a QL
//! factorisation of `L_tt^-1 G_c^T` (`condensation_path =
//! "trailing_block_ql"`) against the solves over every unknown
//! (`LCRPIM_CONDENSATION=multi_rhs`, which forms `S` and inverts it the
//! general way): the same pairs, pressures, shears, slips and states.

mod common;

use std::path::Path;
use std::process::Command;

use common::{fresh_dir, num, read_csv};

/// A long thin frictional block on a rigid foundation, its top pressed
/// down and its right end pushed back: 701 pairs (1,401 components: the
/// pair on the symmetry line x = 0 has no tangential one), stick at the
/// left, slip towards the pushed end.
const SCENE: &str = r#"
[analysis]
plane = "plane_stress"
[output]
vtk = false
[[body]]
name = "block"
material = { E = 100.0, nu = 0.35 }
geometry = { shape = "rectangle", origin = [0.0, 1.0], width = 7.0, height = 0.05, nx = 701, ny = 6 }
[[body.bc]]
edge = "left"
ux = 0.0
[[body.bc]]
edge = "top"
uy = -1.0e-4
[[body.load]]
edge = "right"
traction = [-1.0, 0.0]
[[rigid]]
name = "foundation"
origin = [-0.5, 0.0]
width = 8.0
height = 1.0
[[interface]]
name = "base"
body1 = "foundation"
edge1 = "top"
body2 = "block"
edge2 = "bottom"
mu = 0.3
"#;

fn run(scene: &Path, out: &Path, multi_rhs: bool) -> serde_json::Value {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_lcrpim"));
    cmd.arg("run")
        .arg(scene)
        .arg("--out")
        .arg(out)
        .arg("--quiet");
    if multi_rhs {
        cmd.env("LCRPIM_CONDENSATION", "multi_rhs");
    } else {
        cmd.env_remove("LCRPIM_CONDENSATION");
    }
    let o = cmd.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn the_ql_condensation_equals_the_solves_on_seven_hundred_pairs() {
    let dir = fresh_dir("large-interface");
    let scene = dir.join("block.toml");
    std::fs::write(&scene, SCENE).unwrap();
    let fast = run(&scene, &dir.join("ql"), false);
    let slow = run(&scene, &dir.join("solves"), true);
    assert_eq!(fast["condensation_path"], "trailing_block_ql", "{fast}");
    assert_eq!(slow["condensation_path"], "multi_rhs", "{slow}");
    assert_eq!(fast["interfaces"][0]["pairs"], 701);
    assert_eq!(fast["lcp_rows"], slow["lcp_rows"]);
    let (header, a) = read_csv(&dir.join("ql/contact_base_step1.csv"));
    let (_, b) = read_csv(&dir.join("solves/contact_base_step1.csv"));
    assert_eq!(a.len(), b.len());
    let col = |name: &str| header.split(',').position(|h| h == name).unwrap();
    let (p, s, slip, state) = (col("pressure"), col("shear"), col("slip"), col("state"));
    let p_max = a.iter().map(|r| num(r, p)).fold(0.0, f64::max);
    let slip_max = a.iter().map(|r| num(r, slip).abs()).fold(0.0, f64::max);
    let mut worst: f64 = 0.0;
    for (ra, rb) in a.iter().zip(&b) {
        assert_eq!(ra[state], rb[state], "pair {}", ra[0]);
        worst = worst
            .max((num(ra, p) - num(rb, p)).abs() / p_max)
            .max((num(ra, s) - num(rb, s)).abs() / p_max)
            .max((num(ra, slip) - num(rb, slip)).abs() / slip_max);
    }
    let count = |st: &str| a.iter().filter(|r| r[state] == st).count();
    println!(
        "701 pairs: QL against the solves {worst:.1e}; {} stick, {} slip; peak pressure {p_max:.4}",
        count("stick"),
        count("slip")
    );
    assert!(count("stick") > 0 && count("slip") > 0);
    assert!(worst < 1e-9, "{worst:e}");
}
