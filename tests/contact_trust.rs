//! Contact answers that can be trusted (issue 8): supports on contact nodes,
//! one meaning of "solved", unloading to zero.
//!
//! Every test drives the `lcrpim` binary on a scene file and reads its
//! outputs, so it holds whatever the module layout behind the CLI.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Half-width of the sweep's block and foundation: the scene size.
const SIZE: f64 = 4.0;
/// A gap below `GAP_RTOL * SIZE` counts as closed.
const GAP_RTOL: f64 = 1e-8;
/// A traction below `TRACTION_RTOL` times the largest one (at least the
/// applied pressure 1) counts as zero.
const TRACTION_RTOL: f64 = 1e-8;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/contact-trust")
        .join(name)
}

/// A fresh scratch directory for one test.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "lcrpim-contact-trust-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `lcrpim run scene --out out`: `Ok(())` on exit 0, else the stderr.
fn run(scene: &Path, out: &Path) -> Result<(), String> {
    let o = Command::new(env!("CARGO_BIN_EXE_lcrpim"))
        .arg("run")
        .arg(scene)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    if o.status.success() {
        Ok(())
    } else {
        Err(String::from_utf8_lossy(&o.stderr).into_owned())
    }
}

/// One row of `contact_<iface>_step<k>.csv`.
#[derive(Debug)]
struct Pair {
    x: [f64; 2],
    pressure: f64,
    shear: f64,
    gap: f64,
    state: String,
}

fn read_pairs(path: &Path) -> Vec<Pair> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    text.lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let v = |i: usize| f[i].parse::<f64>().unwrap();
            Pair {
                x: [v(1), v(2)],
                pressure: v(3),
                shear: v(4),
                gap: v(5),
                state: f[7].to_string(),
            }
        })
        .collect()
}

/// Every pair of every `contact_*_step*.csv` in `out` obeys the contact law
/// of an interface with friction `mu` and no adhesion; returns the pairs of
/// the last step.
fn check_law(out: &Path, mu: f64, what: &str) -> Vec<Pair> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(out)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            let n = p.file_name().unwrap().to_string_lossy().into_owned();
            n.starts_with("contact_") && n.ends_with(".csv")
        })
        .collect();
    files.sort();
    assert!(!files.is_empty(), "{what}: no contact CSV in {out:?}");
    let mut last = Vec::new();
    for f in &files {
        let pairs = read_pairs(f);
        let t_tol = TRACTION_RTOL
            * pairs
                .iter()
                .map(|p| p.pressure.abs().max(p.shear.abs()))
                .fold(1.0, f64::max);
        let g_tol = GAP_RTOL * SIZE;
        for (k, p) in pairs.iter().enumerate() {
            let at = format!("{what}: {f:?} pair {k} at {:?}: {p:?}", p.x);
            assert!(p.pressure >= -t_tol, "tension without adhesion: {at}");
            assert!(
                p.state != "bonded" && p.state != "debonded",
                "adhesion state without adhesion: {at}"
            );
            match p.state.as_str() {
                "open" => {
                    assert!(
                        p.pressure.abs() <= t_tol && p.shear.abs() <= t_tol,
                        "open with traction: {at}"
                    );
                    assert!(p.gap >= -g_tol, "open and penetrating: {at}");
                }
                // Held by a support: no traction, gap fixed by the support
                // (zero in these scenes: nothing prescribes a motion).
                "supported" => {
                    assert!(
                        p.pressure == 0.0 && p.shear == 0.0,
                        "supported with traction: {at}"
                    );
                    assert!(p.gap.abs() <= g_tol, "supported pair not closed: {at}");
                }
                "stick" | "slip" | "closed" => {
                    assert!(p.gap.abs() <= g_tol, "closed across a gap: {at}");
                    assert!(
                        p.shear.abs() <= mu * p.pressure + t_tol,
                        "shear beyond the Coulomb bound: {at}"
                    );
                }
                s => panic!("unknown state {s}: {at}"),
            }
        }
        last = pairs;
    }
    last
}

/// An error about a pair must say where: the interface, the body, the node
/// (index and coordinates) and the edge.
fn check_error_names_the_pair(msg: &str, what: &str) {
    for part in ["interface 'base'", "'block'", "node ", "edge 'bottom'", "("] {
        assert!(
            msg.contains(part),
            "{what}: the error does not name {part:?}: {msg}"
        );
    }
    assert!(
        !msg.contains("component"),
        "{what}: the error names an internal component: {msg}"
    );
}

/// The sweep's supports: (name, `[[body.bc]]` tables) with `SIDE` standing
/// for the side edge(s) it goes on.
fn supports() -> Vec<(&'static str, Vec<(String, &'static str)>)> {
    let one = |bc: &'static str| vec![("SIDE".to_string(), bc)];
    vec![
        // Both directions fixed at the corner node: the pair's normal motion
        // is prescribed (issue 8 item 1).
        ("clamped", one("ux = 0.0\nuy = 0.0")),
        // Normal free, tangent fixed: the pair keeps its normal row only.
        ("roller-ux", one("ux = 0.0")),
        // Normal fixed, tangent free; the top edge's ux = 0 holds the block
        // in x (frictionless, nothing else would).
        (
            "roller-uy",
            vec![
                ("SIDE".to_string(), "uy = 0.0"),
                ("top".to_string(), "ux = 0.0"),
            ],
        ),
    ]
}

/// One sweep configuration as a scene file, with the interface's pair
/// scheme `pairs` (`tributary` or `dual`).
fn sweep_scene(sides: &[&str], bcs: &[(String, &str)], gap: f64, mu: f64, pairs: &str) -> String {
    let mut s = format!(
        "[analysis]\nplane = \"plane_stress\"\n[[body]]\nname = \"block\"\n\
         material = {{ E = 100.0, nu = 0.35 }}\n\
         geometry = {{ shape = \"rectangle\", origin = [0.0, {}], width = {SIZE}, height = {SIZE}, nx = 11, ny = 11 }}\n",
        1.0 + gap
    );
    for side in sides {
        for (edge, bc) in bcs {
            let edge = if edge == "SIDE" { side } else { edge.as_str() };
            s += &format!("[[body.bc]]\nedge = \"{edge}\"\n{bc}\n");
        }
    }
    s += "[[body.load]]\nedge = \"top\"\npressure = 1.0\n\
          [[rigid]]\nname = \"foundation\"\norigin = [-0.5, 0.0]\nwidth = 5.0\nheight = 1.0\n\
          [[interface]]\nname = \"base\"\nbody1 = \"foundation\"\nedge1 = \"top\"\n\
          body2 = \"block\"\nedge2 = \"bottom\"\n";
    s += &format!("mu = {mu}\npairs = \"{pairs}\"\n");
    s
}

/// Issue 8 item 1, the sweep: supports meeting a contact edge, on the left,
/// the right or both sides, touching the foundation from the start (gap 0)
/// or not (gap 0.05, which the sagging block may close), frictionless or
/// with friction: 32 configurations, with each pair scheme (tributary, the
/// default, and dual). Each either runs and obeys the contact law on every
/// pair, or fails with an error that says which pair.
#[test]
fn supports_on_contact_nodes_give_the_law_or_a_clear_error() {
    let dir = scratch("sweep");
    let mut configs = Vec::new();
    for (name, bcs) in supports() {
        for sides in [vec!["left"], vec!["right"]] {
            configs.push((name, sides, bcs.clone()));
        }
    }
    // Both side edges, clamped or on rollers ux = 0.
    configs.push(("clamped", vec!["left", "right"], supports()[0].1.clone()));
    configs.push(("roller-ux", vec!["left", "right"], supports()[1].1.clone()));
    let mut n = 0;
    let mut failed = Vec::new();
    for (name, sides, bcs) in &configs {
        for (gap, mu, pairs) in [0.0, 0.05]
            .into_iter()
            .flat_map(|g| [(g, 0.0), (g, 0.3)])
            .flat_map(|(g, m)| [(g, m, "tributary"), (g, m, "dual")])
        {
            let what = format!("{name} {sides:?} gap {gap} mu {mu} {pairs}");
            let tag = format!("{name}-{}-{gap}-{mu}-{pairs}", sides.join("+"));
            let scene = dir.join(format!("{tag}.toml"));
            std::fs::write(&scene, sweep_scene(sides, bcs, gap, mu, pairs)).unwrap();
            let out = dir.join(&tag);
            n += 1;
            let result = std::panic::catch_unwind(|| match run(&scene, &out) {
                Ok(()) => {
                    check_law(&out, mu, &what);
                }
                Err(msg) => check_error_names_the_pair(&msg, &what),
            });
            if let Err(e) = result {
                let msg = e
                    .downcast_ref::<String>()
                    .cloned()
                    .unwrap_or_else(|| "panic".into());
                failed.push(msg);
            }
        }
    }
    assert_eq!(n, 64);
    assert!(
        failed.is_empty(),
        "{} of {n} configurations wrong:\n{}",
        failed.len(),
        failed.join("\n")
    );
}

/// The scene: the clamped corner node is a slave node, the block
/// hangs 2.0 above the foundation and sags far less. Every pair is open with
/// zero traction, the corner pair's gap stays exactly 2.0 (its node cannot
/// move), and no pair closes.
#[test]
fn clamped_corner_above_a_gap_stays_open() {
    let out = scratch("clamped-corner-gap");
    run(&data("clamped-corner-gap.toml"), &out).unwrap();
    let pairs = check_law(&out, 0.0, "clamped-corner-gap");
    assert_eq!(pairs.len(), 11);
    for p in &pairs {
        assert_eq!(p.state, "open", "{p:?}");
        assert!(p.gap > 1.5, "{p:?}");
    }
    assert!((pairs[0].gap - 2.0).abs() <= 1e-14, "{:?}", pairs[0]);
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    let s: serde_json::Value = serde_json::from_str(&summary).unwrap();
    let f = s["steps"][0]["normal_force"][0].as_f64().unwrap();
    assert!(f.abs() <= 1e-12, "contact force {f} across an open gap");
}

/// Issue 8 item 4: unloading a suspended block to zero load passes the
/// equilibrium check (its residual is scaled by the largest load so far)
/// and leaves no contact force.
#[test]
fn unloading_a_suspended_block_to_zero() {
    let out = scratch("unload");
    run(&data("unload-suspended.toml"), &out).unwrap();
    let pairs = check_law(&out, 0.3, "unload-suspended");
    let step1 = read_pairs(&out.join("contact_base_step1.csv"));
    let p_max = step1.iter().map(|p| p.pressure).fold(0.0, f64::max);
    assert!(p_max > 0.5, "step 1 carries the load: {p_max}");
    for p in &pairs {
        assert!(p.pressure.abs() <= 1e-8 && p.shear.abs() <= 1e-8, "{p:?}");
    }
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    let s: serde_json::Value = serde_json::from_str(&summary).unwrap();
    assert_eq!(s["accept_residual"].as_f64(), Some(1e-12));
    // Step 2 once needed the opt-in (Lemke ended on a degenerate ray with
    // a z that met the bar). Since the lcp crate equilibrates the data and
    // judges on a relative bar (issue 10), its LCP is solved outright, on a
    // bar that is stricter for this small q than the old absolute one.
    assert_eq!(s["steps"][1]["lcp"]["status"].as_str(), Some("solved"));
    assert_eq!(
        s["steps"][1]["lcp"]["accepted_by_residual"].as_bool(),
        Some(false)
    );
    assert!(s["steps"][1]["lcp"]["residual"].as_f64().unwrap() <= 1e-12);
    let r = s["steps"][1]["equilibrium_residual"].as_f64().unwrap();
    assert!(r <= 1e-8, "step 2 equilibrium residual {r}");
    // So the same scene without the opt-in runs too, with the same answer.
    let text = std::fs::read_to_string(data("unload-suspended.toml")).unwrap();
    let strict = out.join("strict.toml");
    std::fs::write(&strict, text.replace("accept_residual = 1e-12", "")).unwrap();
    run(&strict, &out.join("strict")).unwrap();
    let strict_pairs = read_pairs(&out.join("strict").join("contact_base_step2.csv"));
    assert_eq!(strict_pairs.len(), pairs.len());
    for p in &strict_pairs {
        assert!(p.pressure.abs() <= 1e-8 && p.shear.abs() <= 1e-8, "{p:?}");
    }
}

/// A pair that makes `S` singular (here: two interfaces on one pair of
/// edges, so two pairs on every node's motion) fails the run with an error
/// that names the interface, body, node and edge.
#[test]
fn a_dependent_pair_is_named() {
    let out = scratch("twice");
    let msg = run(&data("twice-the-same-edge.toml"), &out).unwrap_err();
    for part in [
        "interface '",
        "'block'",
        "node ",
        "edge 'bottom'",
        "two pairs constrain",
        "join the same edges",
    ] {
        assert!(msg.contains(part), "no {part:?} in: {msg}");
    }
    assert!(!msg.contains("component"), "{msg}");
    assert!(
        !out.join("summary.json").exists(),
        "a failed run writes nothing"
    );
}
