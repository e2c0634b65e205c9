//! Paper Sec. 5 through `scenes/paper/studies.toml` (issue 11): the cheap
//! cases of the studies that `lcrpim reproduce` runs, checked against the
//! CalculiX 2.20 references (`scenes/paper/reference/`, copied from
//! `shared/reference/ccx`), through the study code itself (the manifest,
//! the metrics, the reference curves: unit tests of the binary, which holds
//! them). Each figure docs/results.md and docs/reproduce.md quote is
//! printed under `--nocapture` (`cargo test --release --bin lcrpim --
//! --nocapture`). The command end to end: `tests/reproduce.rs`.

use std::path::{Path, PathBuf};

use lcrpim::contact::law::PairState;
use lcrpim::scene::Scene;
use lcrpim::simulation::{simulate, Results};

use super::manifest::{load_manifest, Manifest, PreparedCase};
use super::metrics::case_metrics;
use super::reference::{pressure_error, read_reference, ReferenceCurve};

fn crate_path(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// A new empty directory under the system's temporary one.
fn fresh_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lcrpim-unit-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn manifest_path() -> PathBuf {
    crate_path("scenes/paper/studies.toml")
}

/// The manifest and its prepared cases (every case's scene validated).
fn manifest() -> (Manifest, Vec<PreparedCase>) {
    load_manifest(&manifest_path()).unwrap()
}

/// Runs case `case` of study `study`.
fn run(m: &(Manifest, Vec<PreparedCase>), study: &str, case: &str) -> (Scene, Results) {
    let si = m.0.study.iter().position(|s| s.name == study).unwrap();
    let ci = m.0.study[si]
        .case
        .iter()
        .position(|c| c.name == case)
        .unwrap_or_else(|| panic!("no case {case} in {study}"));
    let p = m.1.iter().find(|p| p.study == si && p.case == ci).unwrap();
    let r = simulate(&p.scene, &crate_path("scenes/paper")).unwrap();
    (p.scene.clone(), r)
}

fn reference(file: &str) -> ReferenceCurve {
    read_reference(&crate_path(&format!("scenes/paper/reference/{file}")), -1.0).unwrap()
}

#[test]
fn hertz_three_loads_against_calculix_at_the_bundled_density() {
    let m = manifest();
    for (case, file) in [
        ("F = 1", "hertz_fine_F1p0.csv"),
        ("F = 1.5", "hertz_fine_F1p5.csv"),
        ("F = 2", "hertz_fine_F2p0.csv"),
    ] {
        let (scene, r) = run(&m, "hertz", case);
        let json = reference(file).json.unwrap();
        let p0_ref = json["p0"].as_f64().unwrap();
        let a_ref = json["a"].as_f64().unwrap();
        let (p0, a) = case_metrics(&scene, &r)[0].hertz.unwrap();
        println!(
            "{case}: p0 {p0:.4} ({:+.3} % vs CalculiX {p0_ref:.4}), a {a:.4} ({:+.3} % vs CalculiX {a_ref:.4})",
            100.0 * (p0 / p0_ref - 1.0),
            100.0 * (a / a_ref - 1.0)
        );
        // Issue 11's bars.
        assert!(
            (p0 / p0_ref - 1.0).abs() < 0.002,
            "{case}: p0 {p0} vs {p0_ref}"
        );
        assert!((a / a_ref - 1.0).abs() < 0.005, "{case}: a {a} vs {a_ref}");
    }
}

#[test]
fn block_frictionless_and_mu07_against_calculix_at_each_density() {
    // The two ends of the slip-zone comparison: mu = 0, where CalculiX has
    // every node sliding with slip 0.0035 x, and mu = 0.7, where every
    // node sticks (partial slip, mu = 0.2: the test below).
    let m = manifest();
    for (n, f0, f7) in [
        ("21x21", "block_n20_mu0.csv", "block_n20_mu07.csv"),
        ("41x41", "block_n40_mu0.csv", "block_n40_mu07.csv"),
    ] {
        let (_, r) = run(&m, "block-density", n);
        let ref0 = reference(f0);
        let mut worst_slip: f64 = 0.0;
        for p in &r.pairs[0][0] {
            // Our pairs sit on the block's nodes (and the tributary
            // centroid next to x = 0): compare at CalculiX's nodes.
            if let Some(k) = ref0.x.iter().position(|x| (x - p.x[0]).abs() < 1e-9) {
                worst_slip = worst_slip.max((p.slip - ref0.slip[k]).abs());
                assert_eq!(ref0.status.as_ref().unwrap()[k], "slip");
            }
            assert_eq!(
                p.state,
                PairState::Closed,
                "frictionless: closed, no tangential rows"
            );
            assert!((p.pressure - 1.0).abs() < 1e-12);
        }
        let (_, r) = run(&m, "block-mu07", n);
        let ref7 = reference(f7);
        assert!(ref7.status.as_ref().unwrap().iter().all(|s| s == "stick"));
        assert_eq!(ref7.slip_start(), None);
        let recs = &r.pairs[0][0];
        assert!(
            recs.iter().all(|p| p.state == PairState::Stick),
            "mu = 0.7 at {n}: every pair sticks, as in CalculiX"
        );
        let worst_p = recs
            .iter()
            .filter(|p| p.x[0] <= 3.5)
            .map(|p| (p.pressure / ref7.pressure_at(p.x[0]).unwrap() - 1.0).abs())
            .fold(0.0, f64::max);
        println!(
            "{n}: mu = 0 slip vs CalculiX {worst_slip:.1e}; mu = 0.7 all {} pairs stick, \
             pressure (x <= 3.5) within {:.2} % of CalculiX",
            recs.len(),
            100.0 * worst_p
        );
        assert!(worst_slip < 1e-6, "slip {worst_slip}");
        // Regression bar: measured 2.01 % (21x21) and 1.23 % (41x41), the
        // largest next to the corner singularity.
        assert!(worst_p < 0.025, "pressure {worst_p}");
    }
}

#[test]
fn table1_spread_over_c0_to_c8_is_bounded() {
    let m = manifest();
    let cases = ["C0", "C1", "C2", "C3", "C4", "C5", "C6", "C7", "C8"];
    let runs: Vec<(Scene, Results)> = cases.iter().map(|c| run(&m, "block-table1", c)).collect();
    let metric = |k: usize| case_metrics(&runs[k].0, &runs[k].1)[0].clone();
    let c0 = metric(0);
    // C4 as printed equals C0: the same answer.
    for (p, q) in runs[0].1.pairs[0][0].iter().zip(&runs[4].1.pairs[0][0]) {
        assert_eq!(p.pressure, q.pressure);
        assert_eq!(p.slip, q.slip);
    }
    let (mut regular_p, mut irregular_p, mut slip): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for (k, name) in cases.iter().enumerate() {
        let mk = metric(k);
        let dp = (mk.peak_pressure / c0.peak_pressure - 1.0).abs();
        let ds = (mk.max_slip / c0.max_slip - 1.0).abs();
        println!(
            "{name}: peak pressure {:.4} ({:+.2} % vs C0), max |slip| {:.4e} ({:+.2} %), slip from x = {:?}",
            mk.peak_pressure,
            100.0 * (mk.peak_pressure / c0.peak_pressure - 1.0),
            mk.max_slip,
            100.0 * (mk.max_slip / c0.max_slip - 1.0),
            mk.slip_start
        );
        if k <= 6 {
            regular_p = regular_p.max(dp);
        } else {
            irregular_p = irregular_p.max(dp);
        }
        slip = slip.max(ds);
    }
    println!(
        "spread of the peak pressure: regular nodes (C0 .. C6) {:.2} %, irregular (C7, C8) {:.2} %; of the largest slip {:.2} %",
        100.0 * regular_p,
        100.0 * irregular_p,
        100.0 * slip
    );
    // Measured: 0.32 %, 4.13 %, 2.16 %.
    assert!(regular_p < 0.005, "{regular_p}");
    assert!(irregular_p < 0.05, "{irregular_p}");
    assert!(slip < 0.03, "{slip}");
}

/// The worst force or moment imbalance of any body in the last step, and
/// the law checks' worst value.
fn checks(r: &Results) -> (f64, f64) {
    let c = &r.summary.steps.last().unwrap().checks;
    let law = [
        &c.tension,
        &c.friction,
        &c.open_traction,
        &c.penetration,
        &c.closed_gap,
        &c.stick_slip,
        &c.gap_consistency,
    ]
    .iter()
    .map(|w| w.value)
    .fold(0.0, f64::max);
    (c.force_balance.value.max(c.moment_balance.value), law)
}

fn totals_change(study: &str, coarse: &str, fine: &str) -> f64 {
    let m = manifest();
    let (sc, rc) = run(&m, study, coarse);
    let (sf, rf) = run(&m, study, fine);
    let mut worst: f64 = 0.0;
    for (r, name) in [(&rc, coarse), (&rf, fine)] {
        let (balance, law) = checks(r);
        println!("{study} {name}: worst balance {balance:.1e}, worst law check {law:.1e}");
        assert!(balance < 1e-8, "{study} {name}: balance {balance}");
        assert!(law < 1e-6, "{study} {name}: law {law}");
        assert!(r.summary.steps.last().unwrap().checks.failures().is_empty());
    }
    for (a, b) in case_metrics(&sc, &rc).iter().zip(&case_metrics(&sf, &rf)) {
        let dn = (b.normal_force / a.normal_force - 1.0).abs();
        let dt = (b.tangential_force - a.tangential_force).abs() / a.normal_force.abs();
        let dp = (b.peak_pressure / a.peak_pressure - 1.0).abs();
        println!(
            "{study} '{}': normal {:.5} -> {:.5} ({:.3} %), tangential {:.5} -> {:.5} ({:.3} % of the normal), peak pressure {:.3} %",
            a.interface,
            a.normal_force,
            b.normal_force,
            100.0 * dn,
            a.tangential_force,
            b.tangential_force,
            100.0 * dt,
            100.0 * dp
        );
        worst = worst.max(dn).max(dt);
    }
    worst
}

#[test]
fn sandwich_bodies_balance_and_refinement_changes_totals_under_one_percent() {
    // M2 -> M3. The normal totals of this symmetric sandwich are fixed by
    // statics (9.0 on both interfaces) and the tangential ones are zero by
    // symmetry, so the peak pressure is printed too.
    let worst = totals_change("sandwich", "M2", "M3");
    assert!(worst < 0.01, "{worst}");
}

/// Sec. 5.3.2: with a_s = 10, mu = 0, the normal adhesion turns partly
/// open interfaces into bonded ones step by step (a_n = 0, 0.3, 0.5): at
/// 0 both interfaces open over their middle, at 0.3 the upper one is
/// bonded and the lower one still partly open, at 0.5 both are bonded.
#[test]
fn sandwich_normal_adhesion_bonds_the_interfaces_step_by_step() {
    let m = manifest();
    let count = |r: &Results, interface: usize, state: PairState| {
        r.pairs.last().unwrap()[interface]
            .iter()
            .filter(|p| p.state == state)
            .count()
    };
    let mut debonded = Vec::new();
    for case in ["a_n = 0", "a_n = 0.3", "a_n = 0.5"] {
        let (_, r) = run(&m, "sandwich-adhesion", case);
        let (balance, law) = checks(&r);
        assert!(balance < 1e-8 && law < 1e-6, "{case}: {balance} {law}");
        let row = [0, 1].map(|i| {
            (
                count(&r, i, PairState::Debonded) + count(&r, i, PairState::Open),
                count(&r, i, PairState::Bonded),
            )
        });
        println!(
            "{case}: lower {} open, {} bonded; upper {} open, {} bonded (of {} / {} pairs)",
            row[0].0,
            row[0].1,
            row[1].0,
            row[1].1,
            r.pairs.last().unwrap()[0].len(),
            r.pairs.last().unwrap()[1].len()
        );
        debonded.push([row[0].0, row[1].0]);
        if case == "a_n = 0" {
            assert!(
                row[0].1 == 0 && row[1].1 == 0,
                "no adhesion, no bonded pair"
            );
        }
    }
    assert!(debonded[0][0] > 0 && debonded[0][1] > 0, "{debonded:?}");
    assert!(debonded[1][0] > 0 && debonded[1][1] == 0, "{debonded:?}");
    assert!(debonded[2] == [0, 0], "{debonded:?}");
}

#[test]
fn three_bodies_balance_and_refinement_changes_totals_under_one_percent() {
    // The split of the load between A_base and B_base, and the force
    // across the closed part of the gap (A_B), are statically
    // indeterminate. Measured: 0.08 %, 0.25 %, tangential 0.85 % of the
    // normal on A_B (tributary pairs there: scenes/paper/three-bodies.toml).
    let worst = totals_change("three-bodies", "coarse", "fine");
    assert!(worst < 0.01, "{worst}");
}

#[test]
fn a_bad_override_names_the_study_case_and_key() {
    let dir = fresh_dir("reproduce-bad-manifest");
    std::fs::copy(
        crate_path("scenes/paper/block.toml"),
        dir.join("block.toml"),
    )
    .unwrap();
    let manifest = |set: &str| {
        format!(
            "[[study]]\nname = \"s\"\nsection = \"5.1\"\ntitle = \"t\"\nscene = \"block.toml\"\n\
             analysis = \"profiles\"\nplots = [\"pressure\"]\n[[study.case]]\nname = \"c\"\nset = {{ {set} }}\n"
        )
    };
    for (set, want) in [
        (
            "\"body.3.geometry.nx\" = 5",
            "index 3 past the array's 1 elements",
        ),
        ("\"body.0.geometry.nx.y\" = 5", "is a value"),
        ("\"body.0.geometry.nx\" = -5", "integer `-5`"),
        ("\"interface.0.mu\" = -0.5", "mu"),
    ] {
        std::fs::write(dir.join("studies.toml"), manifest(set)).unwrap();
        let e = load_manifest(&dir.join("studies.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains(want), "{set}: {e}");
        if want.starts_with("index") || want == "is a value" {
            assert!(e.contains("study[0].case[0].set"), "{e}");
        } else {
            // The scene's own error, with the study and case in its name.
            assert!(e.contains("[s / c]"), "{e}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn block_mu02_slip_zone_and_pressure_against_calculix_at_each_density() {
    // CalculiX runs with mu = 0.2 at the same nodes as ours
    // (scripts/ccx/block.py; n10 .. n40 = 11x11 .. 41x41 body nodes):
    // the slip zone starts within one nodal spacing of CalculiX's at each
    // density, and at 41x41 the interior pressure (x <= 3.5) is within 1 %.
    let m = manifest();
    for (n, file) in [
        ("11x11", "block_n10_mu02.csv"),
        ("21x21", "block_n20_mu02.csv"),
        ("31x31", "block_n30_mu02.csv"),
        ("41x41", "block_n40_mu02.csv"),
    ] {
        let (s, r) = run(&m, "block-mu02-convergence", n);
        let mk = case_metrics(&s, &r)[0].clone();
        let ours = mk.slip_start.expect("pairs slip");
        let ccx = reference(file);
        let theirs = ccx.slip_start().expect("CalculiX pairs slip");
        let worst_p = r.pairs[0][0]
            .iter()
            .filter(|p| p.x[0] <= 3.5)
            .map(|p| (p.pressure / ccx.pressure_at(p.x[0]).unwrap() - 1.0).abs())
            .fold(0.0, f64::max);
        println!(
            "mu = 0.2, {n}: slip zone from x = {ours:.4} ({} pairs slip), CalculiX {theirs:.4}, \
             spacing {:.3}; pressure (x <= 3.5) within {:.2} % of CalculiX",
            mk.states.get("slip").copied().unwrap_or(0),
            mk.spacing,
            100.0 * worst_p
        );
        assert!(
            (ours - theirs).abs() <= mk.spacing + 1e-12,
            "{n}: {ours} vs {theirs}"
        );
        if n == "41x41" {
            assert!(worst_p < 0.01, "{n}: pressure {worst_p}");
        }
    }
}

#[test]
fn a_punch_graded_towards_its_edge_is_within_half_a_percent_with_fewer_nodes() {
    // The punch study's graded case: the 41 x 21 grid graded towards the
    // punch edge (1, 2) against the uniform 41 x 21 and 81 x 41, all over
    // x <= 0.5 against CalculiX n160 (the edge itself is singular).
    let m = manifest();
    let n160 = reference("punch_n160_mu0.csv");
    let error = |case: &str| {
        let (_, r) = run(&m, "punch", case);
        let e = pressure_error(&r.pairs[0][0], &n160, [0.0, 0.5]);
        let nodes = r.summary.bodies[0].nodes;
        println!("punch {case}: {nodes} nodes, error {:.3} %", 100.0 * e);
        (nodes, e)
    };
    let (n_graded, graded) = error("tributary 41x21 graded, h 0.0125 at the punch edge");
    let (n_coarse, coarse) = error("tributary 41x21");
    let (n_fine, fine) = error("tributary 81x41");
    assert!(n_coarse < n_graded && n_graded < n_fine / 2);
    assert!(graded < coarse / 5.0, "{graded} vs {coarse}");
    assert!(graded < 0.005 && fine < 0.005, "{graded}, {fine}");
}
