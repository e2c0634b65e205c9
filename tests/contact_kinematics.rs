//! Contact that follows the bodies: the pairs are found again on the
//! configuration a step reaches (`max_gap` is a search radius, a rigid
//! master may slide by many spacings), and a geometric check that does
//! not use the pairs fails a run in which a body passes through another.
//! Scenes in `tests/data/kinematics/` (README there).

mod common;
use common::*;

use lcrpim::contact::record::PairRecord;
use lcrpim::scene::parse_scene;
use lcrpim::simulation::{simulate, Results};

fn data(name: &str) -> String {
    std::fs::read_to_string(crate_path(&format!("tests/data/kinematics/{name}"))).unwrap()
}

fn run(text: &str) -> Results {
    let scene = parse_scene(text, std::path::Path::new("<test>")).unwrap();
    simulate(&scene, std::path::Path::new(".")).unwrap()
}

/// The error of a scene that must fail.
fn run_error(text: &str) -> String {
    let scene = parse_scene(text, std::path::Path::new("<test>")).unwrap();
    simulate(&scene, std::path::Path::new("."))
        .unwrap_err()
        .to_string()
}

/// The largest pressure of the last step and the closed pairs.
fn peak(r: &Results) -> (f64, usize) {
    let last = r.pairs.last().unwrap();
    let p = worst(last[0].iter().map(|p| p.pressure));
    (p, last[0].iter().filter(|p| !p.state.is_open()).count())
}

#[test]
fn a_contact_zone_that_grows_past_max_gap_takes_in_the_pairs_it_reaches() {
    // Issue 19 item 1: the coarse Hertz cylinder under 3.0 with
    // max_gap = 0.1 closed all 11 pairs in reach, the arc beyond sank 0.04
    // into the plane and the peak read 9.60 (6.17 without max_gap).
    let with = data("hertz-growing-zone.toml");
    let without: String = with
        .lines()
        .filter(|l| !l.starts_with("max_gap"))
        .collect::<Vec<_>>()
        .join("\n");
    assert_ne!(with, without);
    let (a, b) = (run(&with), run(&without));
    let ((pa, na), (pb, nb)) = (peak(&a), peak(&b));
    println!("max_gap = 0.1: peak {pa:.6} on {na} pairs; without: {pb:.6} on {nb} pairs");
    assert!((pa - pb).abs() <= 1e-8 * pb, "{pa} against {pb}");
    assert_eq!(na, nb);
    let step = &a.summary.steps[0];
    assert!(step.detection_passes >= 2, "the zone grew: {step:?}");
    assert!(
        step.pairs[0] > 11,
        "pairs beyond the first 11: {:?}",
        step.pairs
    );
    assert!(step.checks.overlap.value <= 1.0);
}

#[test]
fn a_rigid_punch_slid_by_many_spacings_ends_where_it_would_if_placed_there() {
    // Issue 19 item 2: moved by [3.0, -0.01] the punch pressed where it
    // had started (x = 0..1); it must press over x = 3..4. Started beside
    // the block (no pair at all) and moved onto it, it was refused.
    let placed = run(&data("punch-placed.toml"));
    for scene in ["punch-slid.toml", "punch-from-beside.toml"] {
        same_as_placed(&run(&data(scene)), &placed, scene);
    }
}

fn same_as_placed(slid: &Results, placed: &Results, scene: &str) {
    let (s, p) = (&slid.pairs[0][0], &placed.pairs[0][0]);
    println!(
        "{scene}: {} pairs, detection passes {}",
        s.len(),
        slid.summary.steps[0].detection_passes
    );
    assert_eq!(s.len(), p.len());
    let scale = worst(p.iter().map(|r| r.pressure));
    assert!(scale > 1.0);
    for (a, b) in s.iter().zip(p) {
        assert!(
            (a.x[0] - b.x[0]).abs() < 1e-12 && a.x[0] >= 2.9,
            "{:?} {:?}",
            a.x,
            b.x
        );
        assert!(
            (a.pressure - b.pressure).abs() <= 1e-8 * scale,
            "at x = {}: {} against {}",
            a.x[0],
            a.pressure,
            b.pressure
        );
    }
    let block = |r: &Results| r.u[0].clone();
    let (us, up) = (block(slid), block(placed));
    let d = us
        .iter()
        .zip(&up)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(d <= 1e-8 * 0.01, "{scene}: displacements differ by {d}");
    // The slave is paired where it moves (the block's surface slides
    // under the punch's corner), so even the placed punch repeats its step
    // until the pairs of the displacements it reaches stand; the slid one
    // needs one pass more, to find the punch where it went.
    assert_eq!(
        slid.summary.steps[0].detection_passes,
        placed.summary.steps[0].detection_passes + 1,
        "{scene}"
    );
}

#[test]
fn a_body_pushed_through_another_without_an_interface_fails_the_geometric_check() {
    // No pairs at all: only the geometric check can see the block pass
    // into the foundation.
    let text = r#"
[analysis]
plane = "plane_stress"
[[body]]
name = "block"
material = { E = 100.0, nu = 0.3 }
geometry = { shape = "rectangle", origin = [0.0, 1.01], width = 4.0, height = 4.0, nx = 11, ny = 11 }
[[body.bc]]
edge = "top"
ux = 0.0
uy = -0.05
[[rigid]]
name = "foundation"
origin = [-0.5, 0.0]
width = 5.0
height = 1.0
"#;
    let scene = parse_scene(text, std::path::Path::new("<test>")).unwrap();
    let err = simulate(&scene, std::path::Path::new("."))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("a body inside another") && err.contains("inside body 'foundation'"),
        "{err}"
    );
    // Stopped short of it: the same block 0.02 above passes.
    let short = text.replace("uy = -0.05", "uy = -0.008");
    let scene = parse_scene(&short, std::path::Path::new("<test>")).unwrap();
    let r = simulate(&scene, std::path::Path::new(".")).unwrap();
    assert_eq!(r.summary.steps[0].checks.overlap.value, 0.0);
}

#[test]
fn a_slide_between_deformable_bodies_beyond_small_sliding_is_refused() {
    // Pairs between two deformable bodies are built in the reference
    // geometry by default (`sliding = "small"`). The block slid by three
    // spacings along its foundation was refused by the geometric check
    // alone (the foundation beyond the pairs passed into the block), with
    // no word of the cause.
    let text = data("block-slid-on-block.toml");
    for ux in ["0.3", "0.05"] {
        let err = run_error(&text.replace("ux = 0.3", &format!("ux = {ux}")));
        assert!(
            err.contains("beyond small sliding")
                && err.contains("interface 'slide'")
                && err.contains("`sliding = \"finite\"`"),
            "ux = {ux}: {err}"
        );
    }
    let small = run(&text.replace("ux = 0.3", "ux = 0.001"));
    let slide = &small.summary.steps[0].checks.small_sliding;
    assert!(slide.value > 0.0 && slide.value < 1.0, "{slide:?}");
}

#[test]
fn a_block_slid_along_a_deformable_foundation_ends_where_it_would_if_placed_there() {
    // With `sliding = "finite"` the pairs are found where both bodies move:
    // each point of the block faces the foundation's material point under
    // it. Slid by three spacings it gives the pressures of the block
    // placed there (measured: 2.7e-8 of the peak; the rows are linear in
    // the displacements, the foundation's point under each slave point a
    // fixed point).
    let finite =
        data("block-slid-on-block.toml").replace("mu = 0.0\n", "mu = 0.0\nsliding = \"finite\"\n");
    let placed = finite
        .replace("origin = [0.0, 1.0]", "origin = [0.3, 1.0]")
        .replace("ux = 0.3\n", "ux = 0.0\n");
    assert_ne!(finite, placed);
    let (slid, placed) = (run(&finite), run(&placed));
    let (s, p) = (&slid.pairs[0][0], &placed.pairs[0][0]);
    assert_eq!(s.len(), p.len());
    let scale = worst(p.iter().map(|r| r.pressure));
    let d = pressure_difference(s, p);
    println!(
        "block slid by 0.3: pressures {:.2e} of the peak off the placed block's, {} detection passes",
        d / scale,
        slid.summary.steps[0].detection_passes
    );
    assert!(d <= 1e-6 * scale, "{d} against {scale}");
    assert!(slid.summary.steps[0].detection_passes > 1);
    // Slid in three steps, each re-paired where the block has gone (the
    // pairs found again carry the step's out-of-balance force): the same
    // end, each step in equilibrium (measured: 2.7e-8, 8e-14).
    let stepped = run(&format!(
        "{finite}\n[[step]]\nfactor = {}\n[[step]]\nfactor = {}\n[[step]]\nfactor = 1.0\n",
        1.0 / 3.0,
        2.0 / 3.0
    ));
    let d = pressure_difference(&stepped.pairs.last().unwrap()[0], p);
    println!(
        "block slid by 0.3 in three steps: pressures {:.2e} of the peak off",
        d / scale
    );
    assert!(d <= 1e-6 * scale, "three steps: {d} against {scale}");
    for s in &stepped.summary.steps {
        assert!(s.equilibrium_residual <= 1e-12, "{s:?}");
        assert!(s.detection_passes > 1, "{s:?}");
    }
}

#[test]
fn a_coarse_block_slid_along_a_finer_foundation_ends_where_it_would_if_placed_there() {
    // The foundation twice as fine (81 x 21 nodes) is the slave, and the
    // block the master whose ends move over it. Before, with finite
    // sliding, the run failed its checks: the slave nodes beyond the
    // block's reference end were never paired (the search for the master
    // point under them stopped off the master's reference edge), and the
    // dual pair nearest the block's corner was blended with the corner of
    // the reference geometry, 0.3 away (the block's corner 4.5e-3 inside
    // the foundation, a pair pressing 0.15 from the block). Measured now:
    // the pressures of the block placed there to 2.3e-8 of the peak slid
    // by 0.3 (on a foundation node), 3.1e-6 by 0.37 (between two), 1.9e-7
    // by -0.3; with tributary pairs 1e-10 to 3e-10.
    let finite = data("block-slid-on-block.toml")
        .replace("nx = 41, ny = 11", "nx = 81, ny = 21")
        .replace("mu = 0.0\n", "mu = 0.0\nsliding = \"finite\"\n");
    let cases = [("0.3", 1e-6), ("0.37", 1e-5), ("-0.3", 1e-6)];
    for ((slide, bar), scheme) in cases.iter().flat_map(|c| [(*c, "auto"), (*c, "tributary")]) {
        let slid = finite
            .replace("ux = 0.3\n", &format!("ux = {slide}\n"))
            .replace("sliding = ", &format!("pairs = \"{scheme}\"\nsliding = "));
        let placed = finite
            .replace("origin = [0.0, 1.0]", &format!("origin = [{slide}, 1.0]"))
            .replace("ux = 0.3\n", "ux = 0.0\n")
            .replace("sliding = ", &format!("pairs = \"{scheme}\"\nsliding = "));
        assert_ne!(slid, placed);
        let (slid, placed) = (run(&slid), run(&placed));
        let (s, p) = (&slid.pairs[0][0], &placed.pairs[0][0]);
        assert_eq!(s.len(), p.len());
        for (a, b) in s.iter().zip(p) {
            assert!(
                (a.x[0] - b.x[0]).abs() < 1e-6,
                "{:?} against {:?}",
                a.x,
                b.x
            );
        }
        let scale = worst(p.iter().map(|r| r.pressure));
        let d = pressure_difference(s, p);
        println!(
            "coarse block slid by {slide} on a finer foundation, {scheme} pairs: {} pairs, \
             pressures {:.2e} of the peak off the placed block's, {} detection passes",
            s.len(),
            d / scale,
            slid.summary.steps[0].detection_passes
        );
        assert!(d <= bar * scale, "{slide} {scheme}: {d} against {scale}");
    }
}

/// The largest difference of the pressures of two pair lists, pair by pair.
fn pressure_difference(a: &[PairRecord], b: &[PairRecord]) -> f64 {
    worst(
        a.iter()
            .zip(b)
            .map(|(x, y)| (x.pressure - y.pressure).abs()),
    )
}

/// A slave corner between two master nodes (issue 19): the block of
/// `block-slid-on-block.toml` with `mu = 0.3` and its corner 0.25-0.75 of
/// the 0.1 spacing past a foundation node failed the geometric check
/// (1.01-1.14 times its bar; frictionless it passed at 0.78-0.89); slid
/// there with finite sliding, 1.41. The dual pair at a slave corner now
/// takes part of the master's displacement at the corner itself where no
/// master node is there (`pairs::dual`, `slave_end_blends`): at every offset
/// the corner stays out with margin (measured: 0.24-0.41 of the bar
/// placed, 0.48 slid). Frictionless and `mu = 0.3`, the block placed at
/// offsets across one spacing, and slid there.
#[test]
fn a_slave_corner_between_master_nodes_does_not_sink_into_the_master() {
    let base = data("block-slid-on-block.toml").replace("ux = 0.3\n", "ux = 0.0\n");
    let mut worst_ratio: f64 = 0.0;
    for mu in ["0.0", "0.3"] {
        let with_mu = base.replace("mu = 0.0\n", &format!("mu = {mu}\n"));
        for offset in [0.0, 0.01, 0.025, 0.04, 0.05, 0.06, 0.075, 0.09] {
            let placed =
                with_mu.replace("origin = [0.0, 1.0]", &format!("origin = [{offset}, 1.0]"));
            let r = run(&placed);
            let o = r.summary.steps[0].checks.overlap.value;
            println!("mu {mu}, corner {offset} past a foundation node: {o:.3} of the bar");
            worst_ratio = worst_ratio.max(o);
        }
    }
    // Slid by 0.15 (the corner from a node to halfway) with finite sliding.
    let slid = data("block-slid-on-block.toml")
        .replace("mu = 0.0\n", "mu = 0.3\nsliding = \"finite\"\n")
        .replace("ux = 0.3\n", "ux = 0.15\n");
    let r = run(&slid);
    let o = r.summary.steps[0].checks.overlap.value;
    println!("mu 0.3, slid by 0.15: {o:.3} of the bar");
    worst_ratio = worst_ratio.max(o);
    assert!(worst_ratio <= 0.6, "{worst_ratio}");
}

/// A block on a foundation as `scripts/two_body_sweep.py` writes it.
#[allow(clippy::too_many_arguments)]
fn block_on_foundation(
    (fnx, bnx): (usize, usize),
    (x0, w, h): (f64, f64, f64),
    mu: f64,
    e_block: f64,
    load: &str,
    sliding: &str,
) -> String {
    format!(
        r#"[analysis]
plane = "plane_strain"
[[body]]
name = "foundation"
material = {{ E = 100.0, nu = 0.3 }}
geometry = {{ shape = "rectangle", origin = [-1.0, 0.0], width = 4.0, height = 1.0, nx = {fnx}, ny = {fny} }}
[[body.bc]]
edge = "bottom"
ux = 0.0
uy = 0.0
[[body]]
name = "block"
material = {{ E = {e_block}, nu = 0.3 }}
geometry = {{ shape = "rectangle", origin = [{x0}, 1.0], width = {w}, height = {h}, nx = {bnx}, ny = {bny} }}
{load}
[[interface]]
name = "c"
body1 = "foundation"
edge1 = "top"
body2 = "block"
edge2 = "bottom"
mu = {mu}
sliding = "{sliding}"
"#,
        fny = (fnx - 1) / 4 + 1,
        bny = ((bnx as f64 * h / w) as usize + 1).max(3),
    )
}

/// Blocks on a foundation that failed the geometric check, of the kind the
/// sweep of `scripts/two_body_sweep.py` found (6 of 60 before): a master
/// node beside the master's corner pressed through a slave of about its
/// own spacing (the longer foundation was the slave for being finer by
/// 2-33 %), and the slave node nearest a master corner, whose dual pair
/// measured at the corner alone, rose into the master (the fourth case,
/// the foundation finer by 1.9). Before: 8.7, 11.5, 7.1, 1.8 and 14.7
/// times the bar. Now the shorter edge is the slave where the spacings are
/// within a factor 1.5 (`pairs::slave_is_body2`), and a dual pair keeps at
/// least half of its measure on its own node (`MAX_CORNER_WEIGHT`):
/// measured 0.17-0.59.
#[test]
fn blocks_on_a_foundation_of_about_their_spacing_stay_out_of_it() {
    let pressure =
        "[[body.bc]]\nedge = \"top\"\nux = 0.0\n[[body.load]]\nedge = \"top\"\npressure = 0.5";
    let slid = "[[body.bc]]\nedge = \"top\"\nux = 0.05\nuy = -0.005";
    let cases = [
        ((41, 6), (0.01, 0.601, 0.4), 0.0, 100.0, pressure, "finite"),
        ((41, 15), (0.008, 1.465, 0.5), 0.0, 50.0, slid, "finite"),
        (
            (31, 11),
            (0.627, 1.373, 0.6),
            0.0,
            400.0,
            pressure,
            "finite",
        ),
        (
            (61, 11),
            (-0.042, 1.266, 0.5),
            0.0,
            400.0,
            pressure,
            "small",
        ),
        ((21, 6), (0.441, 1.142, 0.5), 0.0, 50.0, pressure, "finite"),
    ];
    for (nodes, shape, mu, e, load, sliding) in cases {
        let text = block_on_foundation(nodes, shape, mu, e, load, sliding);
        let scene = parse_scene(&text, std::path::Path::new("<test>")).unwrap();
        let r = simulate(&scene, std::path::Path::new("."));
        let o = r
            .as_ref()
            .map(|r| r.summary.steps[0].checks.overlap.value)
            .map_err(|e| e.to_string());
        println!("{nodes:?} {shape:?} {sliding}: {o:?}");
        assert!(matches!(o, Ok(v) if v < 1.0), "{nodes:?} {shape:?}: {o:?}");
    }
}

#[test]
fn a_rigid_body_turned_about_a_distant_point_presses_where_the_rotation_puts_it() {
    // A review (2026-12-25): detection placed a rotated rigid master by its
    // translation only, so the rotation's sweep at the contact (0.3 for a
    // disk turned by 0.003 about a point 100 above it; 0.02 for a punch
    // turned by 0.005 about a point 4.25 above its face) entered the gaps
    // linearly at the old foot points. The disk pressed 2.80 against its
    // placed twin's 0.416, its closed pairs 0.04 from it; the punch's peak
    // read 4.00 against 6.91, whatever the lever arm. The twins are the
    // bodies mapped by the small rotation's linear map; the rotated runs
    // keep the master's normals of before the rotation (small rotation),
    // so they agree to O(theta) of the answer, not to round-off.
    for (rotated, placed) in [
        ("disk-rotated-far.toml", "disk-placed-far.toml"),
        ("punch-rotated-far.toml", "punch-rotated-placed.toml"),
    ] {
        let (a, b) = (run(&data(rotated)), run(&data(placed)));
        let force = |r: &Results| r.summary.steps[0].normal_force[0];
        let (fa, fb) = (force(&a), force(&b));
        let ((pa, _), (pb, _)) = (peak(&a), peak(&b));
        println!("{rotated}: force {fa} (twin {fb}), peak {pa} (twin {pb})");
        assert!(
            (fa - fb).abs() < 5e-3 * fb,
            "{rotated}: force {fa}, twin {fb}"
        );
        assert!(
            (pa - pb).abs() < 1e-2 * pb,
            "{rotated}: peak {pa}, twin {pb}"
        );
        // Every loaded pair touches the body it presses, found without
        // the pairs' rows.
        let loaded = a.summary.steps[0].checks.loaded_gap.value;
        assert!(loaded < 1.0, "{rotated}: {loaded}");
    }
}

#[test]
fn finite_sliding_whose_passes_settle_slowly_is_taken_when_settled() {
    // A review (2026-12-25): both ended "the contact pairs still change
    // after 12 detection passes": the block's passes converge by a tenth
    // a pass (5.4e-12 at the 12th), the suspended disk's stall at 4.4e-12
    // (the round-off of its alpha_sd passes). Both carry the applied load,
    // and the disk's pressure is Hertz's.
    for (name, load) in [
        ("block-overhang-finite.toml", 1.0),
        ("disk-pressed-finite.toml", 0.1),
    ] {
        let r = run(&data(name));
        let step = &r.summary.steps[0];
        assert!(
            (step.normal_force[0] - load).abs() < 1e-3 * load,
            "{name}: {}",
            step.normal_force[0]
        );
        assert!(step.checks.loaded_gap.value < 1.0 && step.checks.overlap.value < 1.0);
        if let Some(fit) = &step.profiles[0].hertz_fit {
            let formula = step.profiles[0].hertz_formula.as_ref().unwrap();
            assert!(
                (fit.peak - formula.peak).abs() < 0.02 * formula.peak,
                "{name}: {} against {}",
                fit.peak,
                formula.peak
            );
        }
    }
}

#[test]
fn strips_ending_together_slide_past_the_master_end_only_with_finite_sliding() {
    // Two elastic strips that end together, the upper (master) pushed
    // back along the lower (slave): its end slides about 2.7e-3 back past
    // the slave's end node. With small sliding that node's pair pressed on
    // no master and only the geometric check saw it; now the small-sliding
    // check names the slide past the master's end. With finite sliding the
    // run failed: the end nodes went out of the pairing and back from one
    // detection pass to the next ("its pairs' slave nodes change (199
    // pairs, then 200)"). A node past the master's end keeps its pair while
    // its tributary reaches over the master, its point where the master
    // ends over it.
    let text = data("strips-ending-together.toml");
    let err = run_error(&text);
    assert!(
        err.contains("beyond small sliding")
            && err.contains("past the end of its master edge")
            && err.contains("interface 'mid' pair 200"),
        "{err}"
    );
    for scheme in ["dual", "tributary"] {
        let finite = text.replace(
            "mu = 0.3\n",
            &format!("mu = 0.3\nsliding = \"finite\"\npairs = \"{scheme}\"\n"),
        );
        let r = run(&finite);
        let step = &r.summary.steps[0];
        let pairs = &r.pairs[0][0];
        // The master's right end where it has gone, and the slave's end.
        let node_at = |body: usize, x: [f64; 2]| {
            let nodes = &r.bodies[body].model.nodes;
            let k = nodes.iter().position(|n| *n == x).unwrap();
            [r.u[body][2 * k], r.u[body][2 * k + 1]]
        };
        let master_end = 2.0 + node_at(1, [2.0, 0.06])[0];
        let slave_end = 2.0 + node_at(0, [2.0, 0.06])[0];
        let last = pairs.last().unwrap();
        let moved = last.x[0] + node_at(0, [2.0, 0.06])[0];
        println!(
            "{scheme}: {} pairs, {} detection passes; master end at {master_end:.6}, slave end \
             at {slave_end:.6}, the last pair's point at {moved:.6} (pressure {:.4})",
            pairs.len(),
            step.detection_passes,
            last.pressure
        );
        assert!(slave_end - master_end > 2e-3, "{master_end} {slave_end}");
        assert_eq!(pairs.len(), 201, "{scheme}");
        assert!(
            last.pressure > 0.0 && !last.state.is_open(),
            "{scheme}: {last:?}"
        );
        if scheme == "dual" {
            assert!(
                (moved - master_end).abs() < 1e-4,
                "{moved} against {master_end}"
            );
        }
        assert!(step.checks.loaded_gap.value < 1.0 && step.checks.overlap.value < 1.0);
        assert!(
            step.detection_passes > 1 && step.detection_passes < 12,
            "{step:?}"
        );
    }
}
