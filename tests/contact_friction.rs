//! Coulomb friction: the paper's block (Sec. 5.1) as mu grows, against
//! CalculiX, in load steps; the three-bodies (Sec. 5.4) and sandwich
//! (Sec. 5.3) scenes held by friction only.

mod common;
use common::*;

use lcrpim::contact::PairState;

#[test]
fn friction_shrinks_the_slip_region() {
    let mut last = usize::MAX;
    for mu in [0.1, 0.3, 0.7] {
        let r = simulate_text(
            &block_scene(21, 0.0, &format!("mu = {mu}"), "solver = \"auto\""),
            None,
        );
        assert_eq!(
            r.summary.lcp_rows,
            3 * 21 - 2,
            "friction triples the LCP (less the symmetry pair's two tangential rows)"
        );
        let (slip, excess, stuck) = friction_stats(&r, mu, 0.0);
        let recs = &r.pairs[0][0];
        let (first, corner) = (&recs[0], recs.last().unwrap());
        let ef = (r.summary.steps[0].normal_force[0] - 4.0).abs();
        println!(
            "mu = {mu}: {slip} of 21 pairs slip; p(x={:.2}) = {:.4}, p(x={:.2}) = {:.4}, shear there {:.4}; \
             max(|shear| - mu p) = {excess:.2e}; max stuck |slip| = {stuck:.2e}; |sum - 4| = {ef:.2e}; solver {}",
            first.x[0],
            first.pressure,
            corner.x[0],
            corner.pressure,
            corner.shear,
            r.summary.steps[0].lcp.as_ref().unwrap().solver
        );
        // Reach 2.6e-16, 0 and 1.8e-15 (force).
        assert!(excess <= 2e-14, "shear above the Coulomb bound by {excess}");
        assert!(stuck <= 1e-15, "a stuck pair slipped by {stuck}");
        assert!(slip <= last, "slip region grew with mu");
        assert!(ef < 1e-13, "total contact force off by {ef:e}");
        last = slip;
    }
    assert_eq!(
        last, 0,
        "mu = 0.7: the whole interface sticks (CalculiX agrees)"
    );
}

#[test]
fn load_steps_carry_tractions_and_gaps() {
    // mu = 0.7: the whole interface sticks, so the problem is linear and two
    // half steps must end where one full step does (shear carried over).
    let one = simulate_text(
        &block_scene(11, 0.0, "mu = 0.7", "solver = \"lemke\""),
        None,
    );
    let two = simulate_text(
        &(block_scene(11, 0.0, "mu = 0.7", "solver = \"lemke\"")
            + "\n[[step]]\nfactor = 0.5\n[[step]]\nfactor = 1.0\n"),
        None,
    );
    let (a, b) = (&one.pairs[0][0], &two.pairs[1][0]);
    for (p, q) in a.iter().zip(b) {
        assert_eq!(p.state, q.state);
    }
    let d = worst(a.iter().zip(b).map(|(p, q)| {
        (p.pressure - q.pressure)
            .abs()
            .max((p.shear - q.shear).abs())
    }));
    // The first half step carries half the tractions.
    let h = worst(
        a.iter()
            .zip(&two.pairs[0][0])
            .map(|(p, h)| (0.5 * p.pressure - h.pressure).abs()),
    );
    println!("one step vs two: {d:.2e}; half step vs half the tractions: {h:.2e}");
    // Both reach 0.
    assert!(d < 1e-13, "one step vs two: {d:e}");
    assert!(h < 1e-13, "half step: {h:e}");
}

#[test]
fn friction_against_calculix() {
    // mu = 0.7 on 21 x 21 nodes against the CalculiX 20 x 20 run (the same
    // nodes on the interface). Away from the corner singularity (x <= 3).
    let (_, rows) = read_csv(&crate_path("tests/data/ccx/block_n20_mu07.csv"));
    let reference: Vec<(f64, f64, f64)> = rows
        .iter()
        .map(|c| (num(c, 0), num(c, 2), num(c, 3)))
        .collect();
    let r = simulate_text(&block_scene(21, 0.0, "mu = 0.7", "solver = \"auto\""), None);
    let mut worst_p: f64 = 0.0;
    let mut worst_s: f64 = 0.0;
    for p in r.pairs[0][0]
        .iter()
        .filter(|p| p.x[0] <= 3.0 && p.x[0] > 0.1)
    {
        let q = reference
            .iter()
            .min_by(|a, b| (a.0 - p.x[0]).abs().total_cmp(&(b.0 - p.x[0]).abs()))
            .unwrap();
        worst_p = worst_p.max((p.pressure / q.1 - 1.0).abs());
        worst_s = worst_s.max((p.shear + q.2).abs());
        assert!(
            (p.shear + q.2).abs() < 0.02,
            "x {}: shear {} vs CalculiX {}",
            p.x[0],
            p.shear,
            -q.2
        );
        assert_eq!(p.state, PairState::Stick);
    }
    println!(
        "mu = 0.7 vs CalculiX, x <= 3: worst pressure difference {:.2} %, worst shear difference {worst_s:.2e}",
        100.0 * worst_p
    );
    assert!(worst_p < 0.02);
}

#[test]
fn three_bodies_balance_their_loads() {
    // scenes/three-bodies.toml (paper Sec. 5.4, dimensions chosen): A and B
    // have no supports; contact and friction hold them. Per body the contact
    // forces must balance the loads: Py = 5 on both 2 m tops, Px = 2 on A's
    // 2 m left side; A pushes B across the 0.002 gap.
    let path = scene_path("three-bodies");
    let scene = lcrpim::scene::load_scene(&path).unwrap();
    let r = lcrpim::simulation::simulate(&scene, path.parent().unwrap()).unwrap();
    let s = &r.summary.steps[0];
    let (na, nb, nab) = (s.normal_force[0], s.normal_force[1], s.normal_force[2]);
    let (ta, tb) = (s.tangential_force[0].abs(), s.tangential_force[1].abs());
    let excess = worst(
        scene
            .interfaces
            .iter()
            .zip(&r.pairs[0])
            .flat_map(|(it, recs)| recs.iter().map(move |p| p.shear.abs() - it.mu * p.pressure)),
    );
    println!(
        "three bodies: N_A = {na:.6}, N_B = {nb:.6}, N_AB = {nab:.6}, T_A = {ta:.6}, T_B = {tb:.6}, states {:?}; \
         |N_A + N_B - 20| = {:.2e}, |T_A + N_AB - 4| = {:.2e}, |T_B - N_AB| = {:.2e}, residual {:.2e}, \
         max(|shear| - mu p) = {excess:.2e}",
        s.states,
        (na + nb - 20.0).abs(),
        (ta + nab - 4.0).abs(),
        (tb - nab).abs(),
        s.equilibrium_residual
    );
    assert!(r.summary.effects.friction && r.summary.effects.suspended_regularisation);
    // Reach 7.1e-15, 2.7e-15, 2.4e-15, 4.8e-16 (residual), 1.9e-15 (bound).
    assert!((na + nb - 20.0).abs() < 5e-13, "vertical balance");
    assert!(
        (ta + nab - 4.0).abs() < 2e-13,
        "A: Px = friction on the base + push on B"
    );
    assert!((tb - nab).abs() < 2e-13, "B: held by friction on the base");
    assert!(nab > 0.0, "the gap closed");
    assert!(s.equilibrium_residual < 5e-14);
    assert!(excess <= 1e-13, "Coulomb bound exceeded by {excess:e}");
}

#[test]
fn sandwich_carries_the_load_through_both_interfaces() {
    // scenes/plate-hole-sandwich.toml (paper Sec. 5.3, dimensions chosen):
    // the holed plate and the top plate are held only by frictional contact.
    let path = scene_path("plate-hole-sandwich");
    let scene = lcrpim::scene::load_scene(&path).unwrap();
    let r = lcrpim::simulation::simulate(&scene, path.parent().unwrap()).unwrap();
    let s = &r.summary.steps[0];
    assert_eq!(
        r.summary.lcp_rows,
        3 * (31 + 31),
        "friction: three rows per pair"
    );
    let en = worst((0..2).map(|k| (s.normal_force[k] - 6.0).abs()));
    let et = worst((0..2).map(|k| s.tangential_force[k].abs()));
    println!(
        "sandwich: max |N - 6| = {en:.2e}, max |T| = {et:.2e}, residual {:.2e}",
        s.equilibrium_residual
    );
    // Reach 1.8e-15, 6.5e-16 and 3.9e-16 (residual).
    assert!(en < 1e-13, "normal forces {:?}", s.normal_force);
    assert!(et < 5e-14, "tangential forces {:?}", s.tangential_force);
    assert!(s.equilibrium_residual < 2e-14);
    // The hole makes the pressure non-uniform, still compressive everywhere.
    let upper = &r.pairs[0][1];
    let (lo, hi) = upper.iter().fold((f64::MAX, 0.0_f64), |(a, b), p| {
        (a.min(p.pressure), b.max(p.pressure))
    });
    assert!(lo > 0.0 && hi > 1.1 && lo < 0.9, "{lo} {hi}");
}
