//! Cattaneo-Mindlin (issue 21): `scenes/cattaneo-mindlin.toml`, two
//! identical cylinders pressed together and sheared with the normal
//! approach held (amplitudes). The stick zone's half-width against
//! `c = a sqrt(1 - Q / (mu P))` and the shear profile against
//! `tau = mu p0 (sqrt(1 - x^2/a^2) - c/a sqrt(1 - x^2/c^2))` (the second
//! term only for |x| < c), with `a` and `p0` from Hertz for the measured P.

mod common;
use common::*;

use lcrpim::contact::cattaneo_mindlin::{loading_step, unloading_step, CattaneoContact};
use lcrpim::scene::parse_scene;
use lcrpim::simulation::{simulate, Results};

/// The scene's contact: mu, and for two cylinders of R = 1, E = 20,
/// nu = 0.3 in plane strain `E* = E / (2 (1 - nu^2))` and `R / 2`.
const CONTACT: CattaneoContact = CattaneoContact {
    mu: 0.3,
    e_star: 20.0 / (2.0 * (1.0 - 0.3 * 0.3)),
    radius: 0.5,
};

/// The bundled scene's results, solved once for both tests (7 s).
fn results() -> &'static Results {
    static RESULTS: std::sync::OnceLock<Results> = std::sync::OnceLock::new();
    RESULTS.get_or_init(|| {
        let text = std::fs::read_to_string(crate_path("scenes/cattaneo-mindlin.toml")).unwrap();
        let scene = parse_scene(&text, std::path::Path::new("<test>")).unwrap();
        simulate(&scene, std::path::Path::new(".")).unwrap()
    })
}

#[test]
fn the_stick_zone_shrinks_as_cattaneo_and_mindlin_say() {
    // The stick zone from the stuck pairs' slip deficit (a least-squares
    // fit: the pairs alone place the edge only to half a spacing, 2.5 to
    // 7 % of c here); the shear over the slip zones and the stick zone
    // short of the transition: the pair nearest c sits on the theory's
    // kink, half stuck (0.067 mu p0 at the finest grid of
    // scripts/cattaneo_mindlin.py). Both as `lcrpim reproduce` reads them.
    let r = results();
    for (k, want_ratio) in [(0, 0.0), (1, 0.27), (2, 0.5), (3, 0.8)] {
        let step = &r.summary.steps[k];
        let (p, q) = (step.normal_force[0], step.tangential_force[0]);
        let s = loading_step(&r.pairs[k][0], p, q, &CONTACT);
        let c = s
            .c_fitted
            .clone()
            .unwrap_or_else(|e| panic!("step {}: {e}", k + 1));
        println!(
            "step {}: Q/(mu P) = {:.4}, a = {:.5}, c = {c:.5} against {:.5} \
             ({:+.2} %), shear off the theory by {:.4} mu p0 (slip zones, stick \
             zone below 0.9 c)",
            k + 1,
            s.ratio,
            s.a,
            s.c_theory,
            100.0 * (c - s.c_theory) / s.c_theory,
            s.shear_error
        );
        assert!(
            (s.ratio - want_ratio).abs() < 0.02,
            "step {}: {}",
            k + 1,
            s.ratio
        );
        assert!(
            (c - s.c_theory).abs() <= 0.02 * s.c_theory,
            "step {}: c = {c} against {}",
            k + 1,
            s.c_theory
        );
        assert!(s.shear_error <= 0.02, "step {}: {}", k + 1, s.shear_error);
    }
}

#[test]
fn taking_the_load_back_reverses_the_slip_at_the_edges() {
    // Mindlin-Deresiewicz: taking Q* down to Q subtracts a Cattaneo
    // distribution of twice the friction, so the shear is
    // mu p0 (2 f(c*) - sqrt(1 - x^2/a^2) - f(c)), f(r) = r/a sqrt(1 - x^2/r^2)
    // for |x| < r, with c from Q* and c* = a sqrt(1 - (Q* - Q) / (2 mu P)):
    // reversed slip (-mu p) beyond c*. Judged away from the new kink at c*
    // (one pair spacing there).
    let r = results();
    let (peak, back) = (&r.summary.steps[3], &r.summary.steps[4]);
    let p = back.normal_force[0];
    let (q_star, q) = (
        peak.tangential_force[0].abs(),
        back.tangential_force[0].abs(),
    );
    assert!(q < 0.9 * q_star && q > 0.3 * q_star, "{q} after {q_star}");
    let u = unloading_step(&r.pairs[3][0], &r.pairs[4][0], p, q_star, q, &CONTACT);
    println!(
        "Q* = {q_star:.5}, Q = {q:.5}: c = {:.5}, c* = {:.5}, {} pairs in \
         reversed slip, shear off the theory by {:.4} mu p0 away from c*",
        u.c, u.c_star, u.reversed, u.shear_error
    );
    assert_eq!(u.not_reversed, 0, "slip beyond c* in the loading direction");
    assert!(u.reversed >= 2, "{} pairs in reversed slip", u.reversed);
    assert!(u.shear_error <= 0.02, "{}", u.shear_error);
}
