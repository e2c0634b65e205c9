//! Adhesion on the paper's block (Sec. 5.1): a tangential bond `a_s` holds
//! shear like friction does; a normal bond `a_n` holds tension until it
//! breaks, and then stays broken.

mod common;
use common::*;

#[test]
fn tangential_adhesion_shrinks_the_slip_region() {
    let mut last = usize::MAX;
    let mut counts = Vec::new();
    for a_s in [0.1, 0.15, 0.2, 0.25] {
        let r = simulate_text(
            &block_scene(21, 0.0, &format!("a_s = {a_s}"), "solver = \"auto\""),
            None,
        );
        assert_eq!(r.summary.lcp_rows, 3 * 21 - 2);
        let (slip, excess, stuck) = friction_stats(&r, 0.0, a_s);
        let max_slip = worst(r.pairs[0][0].iter().map(|p| p.slip.abs()));
        println!(
            "a_s = {a_s}: {slip} of 21 pairs slip, max |slip| = {max_slip:.4e}, \
             max(|shear| - a_s) = {excess:.2e}, max stuck |slip| = {stuck:.2e}"
        );
        // Reach 1.0e-15 and 0.
        assert!(excess <= 1e-13, "shear above the bound by {excess}");
        assert!(stuck <= 1e-15, "a stuck pair slipped by {stuck}");
        assert!(slip <= last);
        last = slip;
        counts.push(slip);
    }
    assert!(
        counts[0] > counts[3],
        "the slip region must shrink: {counts:?}"
    );
}

#[test]
fn normal_adhesion_debonds_for_good() {
    // Top pulled up by a prescribed u_y = factor * 0.01; uniform stress
    // 25 u_y (E = 100 over the height 4), a_n = 0.2.
    let text = block_scene(11, 0.0, "a_n = 0.2", "solver = \"auto\"")
        .replace(
            "[[body.load]]\nedge = \"top\"\npressure = 1.0\n",
            "[[body.bc]]\nedge = \"top\"\nuy = 0.01\n",
        )
        + "\n[[step]]\nfactor = 0.5\n[[step]]\nfactor = 2.0\n[[step]]\nfactor = 0.5\n[[step]]\nfactor = -1.0\n";
    let r = simulate_text(&text, None);
    assert!(!r.summary.effects.suspended_regularisation);
    assert!(r.summary.effects.debonding_loop);
    // (state, pressure, gap) per step.
    let expect = [
        ("bonded", -0.125, 0.0),  // tension 0.125 < a_n: held
        ("debonded", 0.0, 0.02),  // tension 0.5 > a_n: lets go
        ("debonded", 0.0, 0.005), // back to 0.125: stays open
        ("closed", 0.25, 0.0),    // pushed shut: plain contact
    ];
    for (k, (state, p, g)) in expect.iter().enumerate() {
        for rec in &r.pairs[k][0] {
            assert_eq!(rec.state.as_str(), *state, "step {}", k + 1);
        }
        let ep = worst(r.pairs[k][0].iter().map(|rec| (rec.pressure - p).abs()));
        let eg = worst(r.pairs[k][0].iter().map(|rec| (rec.gap - g).abs()));
        println!(
            "step {}: max |p - {p}| = {ep:.2e}, max |gap - {g}| = {eg:.2e}",
            k + 1
        );
        // Reach 2.0e-15 and 8.3e-17.
        assert!(ep < 1e-13, "step {}: pressure off by {ep:e}", k + 1);
        assert!(eg < 5e-15, "step {}: gap off by {eg:e}", k + 1);
    }
    assert_eq!(r.summary.steps[1].lcp.as_ref().unwrap().solves, 2);
}
