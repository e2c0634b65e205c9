//! A contact interface of more than 1,000 traction components (issue 22
//! goal 3): `S^-1` from the Schur complement of `K` on the contact unknowns
//! (`condensation_path = "trailing_block_schur"`, the default) and from the
//! Cholesky factor of `S` by a QL factorisation of `L_tt^-1 G_c^T`
//! (`"trailing_block_ql"`, `LCRPIM_CONDENSATION=ql`), each against the
//! solves over every unknown (`LCRPIM_CONDENSATION=multi_rhs`, which forms
//! `S` and inverts it the general way): the same pairs, pressures, shears,
//! slips and states.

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

fn run(scene: &Path, out: &Path, condensation: Option<&str>) -> serde_json::Value {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_lcrpim"));
    cmd.arg("run")
        .arg(scene)
        .arg("--out")
        .arg(out)
        .arg("--quiet");
    match condensation {
        Some(knob) => cmd.env("LCRPIM_CONDENSATION", knob),
        None => cmd.env_remove("LCRPIM_CONDENSATION"),
    };
    let o = cmd.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

/// The largest difference of pressure and shear (over the peak pressure)
/// and slip (over the largest slip) between two runs' pairs, which must
/// have the same states.
fn worst_difference(a_dir: &Path, b_dir: &Path) -> f64 {
    let (header, a) = read_csv(&a_dir.join("contact_base_step1.csv"));
    let (_, b) = read_csv(&b_dir.join("contact_base_step1.csv"));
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
        "{} stick, {} slip; peak pressure {p_max:.4}",
        count("stick"),
        count("slip")
    );
    assert!(count("stick") > 0 && count("slip") > 0);
    worst
}

#[test]
fn the_schur_and_the_ql_condensations_equal_the_solves_on_seven_hundred_pairs() {
    let dir = fresh_dir("large-interface");
    let scene = dir.join("block.toml");
    std::fs::write(&scene, SCENE).unwrap();
    let schur = run(&scene, &dir.join("schur"), None);
    let ql = run(&scene, &dir.join("ql"), Some("ql"));
    let slow = run(&scene, &dir.join("solves"), Some("multi_rhs"));
    assert_eq!(
        schur["condensation_path"], "trailing_block_schur",
        "{schur}"
    );
    assert_eq!(ql["condensation_path"], "trailing_block_ql", "{ql}");
    assert_eq!(slow["condensation_path"], "multi_rhs", "{slow}");
    assert_eq!(schur["interfaces"][0]["pairs"], 701);
    assert_eq!(schur["lcp_rows"], slow["lcp_rows"]);
    assert_eq!(ql["lcp_rows"], slow["lcp_rows"]);
    let schur_worst = worst_difference(&dir.join("schur"), &dir.join("solves"));
    let ql_worst = worst_difference(&dir.join("ql"), &dir.join("solves"));
    println!("701 pairs against the solves: Schur {schur_worst:.1e}, QL {ql_worst:.1e}");
    assert!(schur_worst < 1e-9, "{schur_worst:e}");
    assert!(ql_worst < 1e-9, "{ql_worst:e}");
}

/// Frictionless (1,101 pairs, one component each), the pairs read only the
/// normal unknown of each node, so half the contact unknowns are a null
/// space of `G_c`: too large for the Schur route's correction (and `Y`'s
/// staircase too shallow for the QL), which leaves it to the general path,
/// `Y^T Y` and the pivoted elimination.
#[test]
fn a_frictionless_interface_leaves_the_fast_routes_for_the_general_path() {
    let dir = fresh_dir("large-interface-frictionless");
    let scene = dir.join("block.toml");
    let frictionless = SCENE
        .replace("mu = 0.3", "mu = 0.0")
        .replace(
            "width = 7.0, height = 0.05, nx = 701",
            "width = 11.0, height = 0.05, nx = 1101",
        )
        .replace("width = 8.0", "width = 12.0");
    std::fs::write(&scene, frictionless).unwrap();
    let fast = run(&scene, &dir.join("fast"), None);
    assert_eq!(fast["condensation_path"], "trailing_block", "{fast}");
}
