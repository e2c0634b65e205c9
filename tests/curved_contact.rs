//! Contact between two deformable curved bodies: one contact frame for
//! both sides (no shear from a normal load between identical bodies) and
//! projections whose ties are decided by geometry (no pair lost where two
//! arcs first touch between nodes, no mirror-symmetric pin in a hole that
//! loses its symmetry). Scenes in `tests/data/curved/` (README there);
//! issue 19, items 3, 4 and 6.

mod common;
use common::*;

use lcrpim::contact::record::PairRecord;
use lcrpim::scene::parse_scene;
use lcrpim::simulation::{simulate, Results};

fn data(name: &str) -> String {
    std::fs::read_to_string(crate_path(&format!("tests/data/curved/{name}"))).unwrap()
}

fn run(text: &str) -> Results {
    let scene = parse_scene(text, std::path::Path::new("<test>")).unwrap();
    simulate(&scene, std::path::Path::new(".")).unwrap()
}

fn closed(r: &Results) -> Vec<PairRecord> {
    let last = r.pairs.last().unwrap();
    last[0]
        .iter()
        .filter(|p| !p.state.is_open())
        .cloned()
        .collect()
}

/// The largest shear of the closed pairs over `mu p0`, and `a / R`.
fn shear_over_mu_p0(name: &str) -> (f64, f64) {
    let r = run(&data(name));
    let pairs = closed(&r);
    let p0 = worst(pairs.iter().map(|p| p.pressure));
    let a = worst(pairs.iter().map(|p| p.x[0].abs()));
    let t = worst(pairs.iter().map(|p| p.shear.abs()));
    (t / (0.3 * p0), a)
}

#[test]
fn identical_cylinders_under_a_normal_load_carry_no_shear() {
    // Item 4: 0.35 and 0.12 mu p0 at a/R = 0.069 and 0.0245 with the
    // master's normal as the frame; 0.0015 with the shared one.
    for name in ["cylinders-normal-large.toml", "cylinders-normal-small.toml"] {
        let (ratio, a) = shear_over_mu_p0(name);
        println!("{name}: a/R = {a:.4}, max |shear| = {ratio:.2e} mu p0");
        assert!(a > 0.02, "{name}: the zone closed ({a})");
        assert!(ratio < 0.01, "{name}: shear {ratio} mu p0");
    }
}

/// Pressures of the closed pairs by position, left to right.
fn profile(text: &str) -> Vec<(f64, f64)> {
    let mut v: Vec<(f64, f64)> = closed(&run(text))
        .iter()
        .map(|p| (p.x[0], p.pressure))
        .collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    v
}

#[test]
fn arcs_touching_between_nodes_keep_every_pair_and_their_mirror_symmetry() {
    // Item 3: a slave node next to the first touching point projected onto
    // the master's vertex, where two segments tie; the one that won by
    // round-off missed the vertex by an ulp and read a free end, so the
    // node lost its pair (dual: the geometric check then failed the run) or
    // a share of its tributary (tributary: 0.460 against 0.295).
    let text = data("half-disks-midway.toml");
    for scheme in ["dual", "tributary"] {
        let scene = text.replace(
            "max_gap = 0.05",
            &format!("max_gap = 0.05\npairs = \"{scheme}\""),
        );
        assert_ne!(scene, text);
        let p = profile(&scene);
        println!("{scheme}: {p:?}");
        assert!(
            p.len() >= 6 && p.len().is_multiple_of(2),
            "{scheme}: {} pairs",
            p.len()
        );
        let peak = worst(p.iter().map(|q| q.1));
        for (l, r) in p.iter().zip(p.iter().rev()) {
            assert!((l.0 + r.0).abs() < 1e-12, "{scheme}: positions {l:?} {r:?}");
            assert!(
                (l.1 - r.1).abs() <= 1e-8 * peak,
                "{scheme}: mirror pressures {l:?} {r:?}"
            );
        }
        // The profile rises to the middle and falls: no node lost between.
        let half = &p[..p.len() / 2];
        assert!(half.windows(2).all(|w| w[1].1 > w[0].1), "{scheme}: {p:?}");
    }
}

/// The largest difference of a pair's pressure from its mirror image's
/// (about x = 3) over the peak, and the peak; every pair has a mirror image.
fn mirror_asymmetry(pairs: &[PairRecord]) -> (f64, f64) {
    let peak = worst(pairs.iter().map(|p| p.pressure.abs()));
    let mut worst_asym: f64 = 0.0;
    for p in pairs {
        let d = |q: &PairRecord| (q.x[0] - (6.0 - p.x[0])).hypot(q.x[1] - p.x[1]);
        let mirror = pairs.iter().min_by(|a, b| d(a).total_cmp(&d(b))).unwrap();
        assert!(d(mirror) < 1e-9, "no mirror image of {:?}", p.x);
        worst_asym = worst_asym.max((p.pressure - mirror.pressure).abs() / peak);
    }
    (worst_asym, peak)
}

#[test]
fn a_pin_in_a_hole_with_points_on_its_vertices_keeps_its_mirror_symmetry() {
    // Item 6: a slave point on a vertex of the master polygon projected to
    // t = 1 - 1e-16 on one segment (that segment's normal) or to the
    // vertex (the bisector), by round-off: 7.8e-2 of the peak between
    // mirror pairs, now 9e-13.
    let r = run(&data("pin-in-hole.toml"));
    let pairs = &r.pairs.last().unwrap()[0];
    let (worst_asym, peak) = mirror_asymmetry(pairs);
    println!(
        "{} pairs, peak {peak:.6}, mirror asymmetry {worst_asym:.2e}",
        pairs.len()
    );
    assert!(pairs.iter().filter(|p| !p.state.is_open()).count() > 10);
    assert!(worst_asym < 1e-10, "{worst_asym}");
}

#[test]
fn pins_in_holes_of_other_polygons_keep_their_mirror_symmetry() {
    // Item 6 with non-matching polygons. A slave point on the ray of a
    // master vertex, on the side where its two segments meet at less than
    // 180 degrees, is as close to both: round-off chose one, its normal,
    // foot and arc length (now each gets half the point). And the dual
    // pairs' master correction measured a master node half the loop away
    // as +p/2 or -p/2 along the edge by round-off (now 0). Before, mirror
    // pairs differed by (dual, tributary) 2.0e-2 and 3.5e-2 of the peak at
    // 64 / 96 pulled, 6.2e-3 and 3e-13 at 32 / 80 pushed, 4.0e-6 and 1e-12
    // at 96 / 64 (the hole the slave), 1.8e-2 with tributary pairs at
    // 96 / 64 pulled by 0.01 (dual pairs there fail the geometric check,
    // symmetric or not: the pin's polygon, the coarser master, sinks
    // between the hole's nodes); now all below 6e-12.
    let a = data("pin-in-hole-64-96.toml");
    let b = data("pin-in-hole-96-64.toml");
    let pushed = a
        .replace("hole_nodes = 64", "hole_nodes = 32")
        .replace("arc_nodes = 96", "arc_nodes = 80")
        .replace("uy = 0.01", "uy = -0.01");
    let pulled = b.replace("uy = 0.004", "uy = 0.01");
    let cases: [(&str, &String, &[&str]); 4] = [
        ("64 / 96 pulled", &a, &["auto", "dual", "tributary"]),
        ("32 / 80 pushed", &pushed, &["dual", "tributary"]),
        ("96 / 64", &b, &["dual", "tributary"]),
        ("96 / 64 pulled by 0.01", &pulled, &["tributary"]),
    ];
    for (name, text, schemes) in cases {
        for &scheme in schemes {
            let scene = match scheme {
                "auto" => text.to_string(),
                s => format!("{text}pairs = \"{s}\"\n"),
            };
            let r = run(&scene);
            let pairs = &r.pairs.last().unwrap()[0];
            let closed = pairs.iter().filter(|p| !p.state.is_open()).count();
            let (asym, peak) = mirror_asymmetry(pairs);
            println!(
                "{name}, {scheme}: {} pairs, {closed} closed, peak {peak:.5}, mirror asymmetry {asym:.2e}",
                pairs.len()
            );
            assert!(
                closed > 10 && closed < pairs.len(),
                "{name}, {scheme}: {closed} closed"
            );
            assert!(asym < 1e-10, "{name}, {scheme}: {asym:.3e}");
        }
    }
}

/// A pin in a hole of another count, the finer hole the slave (dual
/// pairs): closing the hole's nodes onto the pin's chords puts the pin's
/// vertices into the hole's chords by both chords' sags, which the
/// geometric check now adds (`simulation::overlap`). 96 hole / 64 pin
/// nodes pulled by 0.01 and 70 / 48 pushed by 0.01 failed it before (1.15
/// and 1.32 times the bar with one sag); measured now 0.84 and 0.94. The
/// same runs without the interface, the bodies passing through each
/// other, fail it (1.1e-2 deep against bars of 2.6e-3 and 4.7e-3; a
/// scene without any interface was not checked before, and this one was
/// refused as near singular: the plate is translated by its supports).
#[test]
fn a_pin_closed_in_a_hole_of_another_polygon_passes_and_one_without_contact_fails() {
    let base = data("pin-in-hole-96-64.toml");
    for (hole, pin, uy) in [(96, 64, "0.01"), (70, 48, "-0.01")] {
        let text = base
            .replace("uy = 0.004", &format!("uy = {uy}"))
            .replace("hole_nodes = 96", &format!("hole_nodes = {hole}"))
            .replace("arc_nodes = 64", &format!("arc_nodes = {pin}"));
        let r = run(&text);
        let o = r.summary.steps[0].checks.overlap.value;
        println!("hole {hole} / pin {pin}, plate moved {uy}: {o:.3} of the bar");
        assert!(o < 1.0, "{o}");
        let without = &text[..text.find("[[interface]]").unwrap()];
        let scene = parse_scene(without, std::path::Path::new("<test>")).unwrap();
        let err = simulate(&scene, std::path::Path::new("."))
            .err()
            .unwrap_or_else(|| panic!("hole {hole} / pin {pin} without contact passed"))
            .to_string();
        println!("  without the interface: {err}");
        assert!(err.contains("inside body"), "{err}");
    }
}
