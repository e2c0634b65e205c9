//! Suspended bodies (Eq. 4.20): bodies whose supports leave rigid-body
//! modes free are regularised by `alpha_sd E A_j / A`, and the shipped fixed
//! point (`simulation::suspension::spring_fixed_point`) removes the
//! `O(alpha_sd)` softening, so results do not depend on `alpha_sd`. A body
//! that nothing holds is an error naming it.

mod common;
use common::*;

use lcrpim::contact::Flexibility;
use lcrpim::mechanics::PlaneMode;
use lcrpim::scene::BuiltBody;
use lcrpim::simulation::suspension::{spring_fixed_point, FactorisedBodies, FixedPoint, SD_RTOL};
use lcrpim::simulation::{Results, MAX_SD_PASSES};
use nalgebra::{DMatrix, DVector};

#[test]
fn suspended_body_with_alpha_sd() {
    // A free body under self-equilibrated tractions; the result must not
    // depend on alpha_sd in 1e-5 .. 1e-10 (up to rigid motion, compared
    // through the strains). The body is factorised as the contact layer
    // does it (`FactorisedBodies`), and the fixed point is the shipped one.
    for (nx, ny) in [(9, 5), (41, 21)] {
        let (d, s) = rect(nx, ny, 0.2, 3);
        let m = model("free", d, s, PlaneMode::PlaneStress);
        let mut f = m.zero_load();
        m.add_traction(&mut f, "right", &|_, _| [1.0, 0.0]).unwrap();
        m.add_traction(&mut f, "left", &|_, _| [-1.0, 0.0]).unwrap();
        let n = m.ndof();
        let body = BuiltBody {
            model: m,
            fixed: vec![false; n],
            u_prescribed: vec![0.0; n],
            f: f.f,
            parts: Vec::new(),
        };
        let load = DVector::from_column_slice(&body.f);
        let mut strains = Vec::new();
        for alpha_sd in [1e-5, 1e-7, 1e-10] {
            let bodies = FactorisedBodies::new(std::slice::from_ref(&body), alpha_sd).unwrap();
            assert!(bodies.is_suspended(0));
            let solve = |extra: &DVector<f64>| {
                let mut rhs = DMatrix::from_column_slice(n, 1, (&load + extra).as_slice());
                bodies.flexibilities[0].solve_in_place(&mut rhs);
                let u = DVector::from_column_slice(rhs.as_slice());
                Ok((body.model.strains_of(u.as_slice()), u))
            };
            // One pass: the plain Eq. 4.20 solve. Then the fixed point.
            let raw = spring_fixed_point(true, 1, SD_RTOL, n, solve, |u| bodies.spring_forces(u))
                .unwrap();
            assert!(!raw.converged && raw.passes == 1);
            let fp = spring_fixed_point(true, MAX_SD_PASSES, SD_RTOL, n, solve, |u| {
                bodies.spring_forces(u)
            })
            .unwrap();
            println!(
                "{nx}x{ny} alpha_sd {alpha_sd:e}: fixed point in {} passes",
                fp.passes
            );
            assert!(fp.converged, "{nx}x{ny} alpha_sd {alpha_sd:e}");
            strains.push((raw.value, fp.value));
        }
        // Largest strain difference relative to exx = 1/E.
        let diff = |a: &[[f64; 3]], b: &[[f64; 3]]| {
            worst(
                a.iter()
                    .zip(b)
                    .flat_map(|(x, y)| (0..3).map(move |c| (x[c] - y[c]).abs())),
            ) * MAT.E
        };
        // The plain Eq. 4.20 solve softens by O(alpha_sd): 2.6e-6 measured
        // between 1e-5 and 1e-10, 2.6e-8 between 1e-7 and 1e-10.
        let raw_5 = diff(&strains[0].0, &strains[2].0);
        let raw_7 = diff(&strains[1].0, &strains[2].0);
        println!("{nx}x{ny}: raw 1e-5 vs 1e-10: {raw_5:.2e}, 1e-7 vs 1e-10: {raw_7:.2e}");
        assert!(raw_5 < 1e-5, "{nx}x{ny}: raw 1e-5 vs 1e-10: {raw_5:e}");
        assert!(raw_7 < 1e-6, "{nx}x{ny}: raw 1e-7 vs 1e-10: {raw_7:e}");
        // With the fixed point the alphas agree to round-off.
        for k in 0..2 {
            let d = diff(&strains[k].1, &strains[2].1);
            println!("{nx}x{ny}: fixed point, alpha {k} vs 1e-10: {d:.2e}");
            // Reaches 3.4e-14.
            assert!(
                d < 2e-12,
                "{nx}x{ny}: fixed point, alpha {k} vs 1e-10: {d:e}"
            );
        }
        // Uniaxial stress 1: exx = 1/E everywhere, up to the raw solve's
        // softening (5.3e-6).
        let e = worst(
            strains
                .iter()
                .flat_map(|s| s.0.iter().map(|x| (x[0] - 1.0 / MAT.E).abs())),
        ) * MAT.E;
        println!("{nx}x{ny}: max |exx E - 1| = {e:.2e}");
        assert!(e < 1e-4, "{nx}x{ny}: exx off by {e:e} / E");
    }
}

#[test]
fn alpha_sd_independence() {
    // The block is suspended vertically: held only by the contact.
    let text = block_scene(11, 0.2, "mu = 0.3", "solver = \"lemke\"");
    let a = simulate_text(&text, Some(1e-5));
    let b = simulate_text(&text, Some(1e-8));
    let c = simulate_text(&text, Some(1e-10));
    let rel = |x: &Results, y: &Results| {
        worst(x.pairs[0][0].iter().zip(&y.pairs[0][0]).map(|(p, q)| {
            (p.pressure - q.pressure)
                .abs()
                .max((p.shear - q.shear).abs())
        }))
    };
    let (ab, ac) = (rel(&a, &b), rel(&a, &c));
    println!("alpha_sd 1e-5 vs 1e-8: {ab:.2e}; 1e-5 vs 1e-10: {ac:.2e} (tractions ~1)");
    assert!(a.summary.effects.suspended_regularisation);
    // Reach 2.5e-14 and 2.6e-14.
    assert!(ab < 1e-12, "1e-5 vs 1e-8 changed tractions by {ab}");
    assert!(ac < 1e-12, "1e-5 vs 1e-10 changed tractions by {ac}");
    for r in [&a, &b, &c] {
        assert!(r.summary.steps.iter().all(|s| s.sd_converged));
    }
}

#[test]
fn alpha_sd_fixed_point_that_stops_early_is_an_error() {
    // The suspended block needs more than one pass at alpha_sd = 1e-5:
    // capped at one, the run must fail instead of returning the first pass.
    let text = block_scene(11, 0.2, "mu = 0.3", "solver = \"lemke\"");
    let ok = try_simulate(&text, Some(1e-5), 8).unwrap();
    assert!(ok.summary.steps[0].sd_passes > 1);
    let e = try_simulate(&text, Some(1e-5), 1)
        .expect_err("an unconverged fixed point must fail")
        .to_string();
    assert!(e.contains("alpha_sd fixed point did not converge"), "{e}");
}

#[test]
fn a_suspended_body_with_no_pairs_is_an_error() {
    // Only ux = 0 on the left edge, a rigid body but no interface: the
    // y translation is free and nothing holds it. This used to exit Ok with
    // an equilibrium residual of 0.418.
    let text = RIGID_BASE.replace("[[body.bc]]\nedge = \"bottom\"\nuy = 0.0\n", "");
    assert_ne!(text, RIGID_BASE);
    let e = try_simulate(&text, None, MAX_SD_PASSES)
        .expect_err("a suspended body held by nothing must fail")
        .to_string();
    assert!(e.contains("body[0] 'block'"), "{e}");
    assert!(e.contains("translation y"), "{e}");
    assert!(!e.contains("rotation"), "{e}");
}

#[test]
fn pairs_that_do_not_hold_a_suspended_body_name_it() {
    // No support at all and a frictionless interface: the pairs hold y and
    // the rotation but not the x translation. The error names the body.
    let text = RIGID_BASE
        .replace("[[body.bc]]\nedge = \"bottom\"\nuy = 0.0\n", "")
        .replace("[[body.bc]]\nedge = \"left\"\nux = 0.0\n", "")
        + RIGID_IFACE;
    let e = try_simulate(&text, None, MAX_SD_PASSES)
        .expect_err("nothing holds the x translation")
        .to_string();
    assert!(e.contains("body[0] 'block'"), "{e}");
    assert!(e.contains("translation x"), "{e}");
}

#[test]
fn the_trailing_block_condensation_matches_the_solves() {
    // G K^-1 G^T from the factor's trailing block (the contact nodes
    // ordered last) against one multi-right-hand-side solve, for a body
    // held on its left edge and for a free one (suspended: the projection
    // folded in as a low-rank part), with G on the bottom edge's nodes and
    // columns mixing two nodes; a small body (a simplicial factor) and a
    // larger one (supernodal), so that both layouts of the factor are read.
    use lcrpim::contact::flexibility::multi_rhs_flexibility;
    use lcrpim::contact::CondensationPath;
    let mut kinds = Vec::new();
    for (held, (nx, ny)) in [true, false]
        .into_iter()
        .flat_map(|h| [(h, (7, 4)), (h, (21, 11))])
    {
        let (d, s) = rect(nx, ny, 0.2, 5);
        let m = model("b", d, s, PlaneMode::PlaneStress);
        let n = m.ndof();
        let mut fixed = vec![false; n];
        if held {
            for k in m.nodes_on_edge("left").unwrap() {
                fixed[2 * k as usize] = true;
                fixed[2 * k as usize + 1] = true;
            }
        }
        let bottom = m.nodes_on_edge("bottom").unwrap();
        // The contact nodes in the order the rows first touch them.
        let mut contact: Vec<u32> = Vec::new();
        let mut gt = Vec::new();
        for w in bottom.windows(2) {
            let (a, b) = (w[0] as usize, w[1] as usize);
            for node in [a, b] {
                if !contact.contains(&(node as u32)) {
                    contact.push(node as u32);
                }
            }
            gt.push(vec![(2 * a + 1, 0.7), (2 * b + 1, 0.3)]);
            gt.push(vec![(2 * a, 1.0)]);
        }
        let body = BuiltBody {
            model: m,
            fixed,
            u_prescribed: vec![0.0; n],
            f: vec![0.0; n],
            parts: Vec::new(),
        };
        for alpha_sd in [1e-5, 1e-10] {
            let bodies = FactorisedBodies::with_contact_nodes(
                std::slice::from_ref(&body),
                alpha_sd,
                &[contact.clone()],
            )
            .unwrap();
            assert_eq!(bodies.is_suspended(0), !held);
            kinds.push(bodies.stiffness(0).is_supernodal());
            let flex = &bodies.flexibilities[0];
            let (fast, path) = flex.flexibility_of(&gt);
            assert_eq!(path, CondensationPath::TrailingBlock);
            let slow = multi_rhs_flexibility(flex, &gt);
            let scale = slow.amax();
            let diff = (&fast - &slow).amax() / scale;
            println!(
                "{nx}x{ny} held {held}, alpha_sd {alpha_sd:e}: |fast - solves| / |S| = {diff:.1e}"
            );
            assert!(diff < 1e-11, "held {held}, alpha_sd {alpha_sd:e}: {diff:e}");
        }
    }
    assert!(kinds.contains(&true) && kinds.contains(&false), "{kinds:?}");
}

#[test]
fn an_unconverged_fixed_point_says_what_to_change() {
    // Issue 20, item 4: the message said "a smaller alpha_sd converges
    // faster" also where the passes stalled at round-off, which a smaller
    // alpha_sd makes worse.
    let slow = FixedPoint {
        value: (),
        passes: 5,
        converged: false,
        changes: vec![1e-2, 8e-3, 6.4e-3, 5.1e-3],
    };
    let d = slow.diagnosis(1e-5);
    assert!(
        d.contains("slow contraction") && d.contains("smaller alpha_sd"),
        "{d}"
    );
    let stalled = FixedPoint {
        value: (),
        passes: 8,
        converged: false,
        changes: vec![1e-4, 2e-6, 3e-8, 2.9e-8, 3.1e-8, 3.0e-8, 3.0e-8],
    };
    let d = stalled.diagnosis(1e-7);
    assert!(
        d.contains("round-off") && d.contains("larger alpha_sd"),
        "{d}"
    );
}

#[test]
fn a_slender_suspended_strip_runs_at_every_alpha_sd() {
    // Issue 20, item 4: a 4 x 0.06 strip held only by its frictional
    // contact failed the checks at every alpha_sd (a closed pair's gap from
    // the displacements 1.1e-4 at the default, 3e-6 at 1e-3). The step's
    // defect correction makes the LCP's gaps agree with the displacements'.
    // Under a uniform pressure the floor pushes back with the same
    // pressure away from the ends (their effect decays over a few
    // thicknesses), whatever alpha_sd.
    let text =
        std::fs::read_to_string(crate_path("tests/data/scales/strip-on-floor.toml")).unwrap();
    let mut middle = Vec::new();
    for alpha_sd in [None, Some(1e-3), Some(1e-8), Some(1e-10)] {
        let r = try_simulate(&text, alpha_sd, MAX_SD_PASSES)
            .unwrap_or_else(|e| panic!("alpha_sd {alpha_sd:?}: {e}"));
        let pairs = &r.pairs[0][0];
        let p: Vec<f64> = pairs.iter().map(|q| q.pressure).collect();
        let inner = &p[75..126];
        let worst = inner.iter().map(|v| (v - 1.0).abs()).fold(0.0, f64::max);
        println!("alpha_sd {alpha_sd:?}: |p - 1| over the middle quarter {worst:.1e}");
        assert!(worst < 1e-8, "alpha_sd {alpha_sd:?}: {worst:e}");
        middle.push(p);
    }
    for p in &middle[1..] {
        let d = p
            .iter()
            .zip(&middle[0])
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(d < 1e-8, "pressures differ by {d:e} between alpha_sd");
    }
    // Slenderer still: 8 x 0.04 on 401 x 3 nodes (aspect ratio 200).
    let slender = text
        .replace(
            "width = 4.0, height = 0.06, nx = 201, ny = 4",
            "width = 8.0, height = 0.04, nx = 401, ny = 3",
        )
        .replace("width = 5.0", "width = 9.0");
    assert_ne!(slender, text);
    let r = try_simulate(&slender, None, MAX_SD_PASSES).unwrap_or_else(|e| panic!("8 x 0.04: {e}"));
    let p = &r.pairs[0][0];
    let worst = p[100..301]
        .iter()
        .map(|q| (q.pressure - 1.0).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-7, "8 x 0.04: {worst:e}");
}

#[test]
fn a_slender_suspended_strip_on_an_elastic_base_runs() {
    // The strip of the test above on a clamped elastic block: before the
    // defect correction a closed pair's gap from the displacements was 1.7
    // times its bar, with and without adhesion. The base carries the
    // whole load, 4.0, and the gaps agree far inside their bar.
    let text = std::fs::read_to_string(crate_path("tests/data/scales/strip-on-elastic-base.toml"))
        .unwrap();
    let adhesive = text.replace("mu = 0.3", "mu = 0.3\na_n = 0.5\na_s = 0.2");
    assert_ne!(adhesive, text);
    for (what, t) in [("frictional", text), ("adhesive", adhesive)] {
        let r = try_simulate(&t, None, MAX_SD_PASSES).unwrap_or_else(|e| panic!("{what}: {e}"));
        let step = &r.summary.steps[0];
        let force = step.normal_force[0];
        println!(
            "{what}: normal force {force}, closed gap {:.1e} of its bar",
            step.checks.closed_gap.value
        );
        assert!((force - 4.0).abs() < 1e-10, "{what}: {force}");
        assert!(
            step.checks.closed_gap.value < 1e-3,
            "{what}: {}",
            step.checks.closed_gap.value
        );
    }
}
