//! Cattaneo-Mindlin (issue 21): `scenes/cattaneo-mindlin.toml`, two
//! identical cylinders pressed together and sheared with the normal
//! approach held (amplitudes). The stick zone's half-width against
//! `c = a sqrt(1 - Q / (mu P))` and the shear profile against
//! `tau = mu p0 (sqrt(1 - x^2/a^2) - c/a sqrt(1 - x^2/c^2))` (the second
//! term only for |x| < c), with `a` and `p0` from Hertz for the measured P.

mod common;
use common::*;

use lcrpim::contact::law::PairState;
use lcrpim::contact::record::PairRecord;
use lcrpim::scene::parse_scene;
use lcrpim::simulation::{simulate, Results};

const MU: f64 = 0.3;
const E: f64 = 20.0;
const NU: f64 = 0.3;
const R: f64 = 1.0;

/// The bundled scene's results, solved once for both tests (7 s).
fn results() -> &'static Results {
    static RESULTS: std::sync::OnceLock<Results> = std::sync::OnceLock::new();
    RESULTS.get_or_init(|| {
        let text = std::fs::read_to_string(crate_path("scenes/cattaneo-mindlin.toml")).unwrap();
        let scene = parse_scene(&text, std::path::Path::new("<test>")).unwrap();
        simulate(&scene, std::path::Path::new(".")).unwrap()
    })
}

/// Hertz's half-width and peak pressure for two equal cylinders under `p`.
fn hertz(p: f64) -> (f64, f64) {
    let e_star = E / (2.0 * (1.0 - NU * NU));
    let a = (4.0 * p * (R / 2.0) / (std::f64::consts::PI * e_star)).sqrt();
    (a, 2.0 * p / (std::f64::consts::PI * a))
}

/// The stick zone's half-width from the stuck pairs at x >= 0: the slip
/// deficit `mu p - |tau|` is `mu p0 (c/a) sqrt(1 - x^2/c^2)` there, so its
/// square is linear in x^2 and vanishes at c (a least-squares line; the
/// pairs alone place the edge only to half a spacing, 2.5 to 7 % of c
/// here).
fn stick_half_width(pairs: &[PairRecord]) -> f64 {
    let pts: Vec<(f64, f64)> = pairs
        .iter()
        .filter(|p| p.state == PairState::Stick && p.x[0] >= 0.0)
        .map(|p| (p.x[0] * p.x[0], (MU * p.pressure - p.shear.abs()).powi(2)))
        .collect();
    assert!(pts.len() >= 5, "{} stuck pairs", pts.len());
    let n = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |s, p| (s.0 + p.0, s.1 + p.1));
    let (sxx, sxy) = pts
        .iter()
        .fold((0.0, 0.0), |s, p| (s.0 + p.0 * p.0, s.1 + p.0 * p.1));
    let slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    let intercept = (sy - slope * sx) / n;
    (-intercept / slope).sqrt()
}

#[test]
fn the_stick_zone_shrinks_as_cattaneo_and_mindlin_say() {
    let r = results();
    for (k, want_ratio) in [(0, 0.0), (1, 0.27), (2, 0.5), (3, 0.8)] {
        let step = &r.summary.steps[k];
        let (p, q) = (step.normal_force[0], step.tangential_force[0]);
        let ratio = q.abs() / (MU * p);
        let (a, p0) = hertz(p);
        let pairs = &r.pairs[k][0];
        let c_theory = a * (1.0 - ratio).sqrt();
        // The slip zones, and the stick zone short of the transition: the
        // pair nearest c sits on the theory's kink, half stuck (0.067 mu p0
        // at the finest grid of scripts/cattaneo_mindlin.py).
        let judged = |pr: &&PairRecord| {
            let x = pr.x[0].abs();
            x < a && (pr.state == PairState::Slip || x < 0.9 * c_theory)
        };
        let shear_error = worst(pairs.iter().filter(judged).map(|pr| {
            let x = pr.x[0];
            let stick_term = if x.abs() < c_theory {
                c_theory / a * (1.0 - x * x / (c_theory * c_theory)).sqrt()
            } else {
                0.0
            };
            let tau = MU * p0 * ((1.0 - x * x / (a * a)).sqrt() - stick_term);
            (pr.shear.abs() - tau).abs() / (MU * p0)
        }));
        let c = stick_half_width(pairs);
        println!(
            "step {}: Q/(mu P) = {ratio:.4}, a = {a:.5}, c = {c:.5} against {c_theory:.5} \
             ({:+.2} %), shear off the theory by {shear_error:.4} mu p0 (slip zones, stick \
             zone below 0.9 c)",
            k + 1,
            100.0 * (c - c_theory) / c_theory
        );
        assert!((ratio - want_ratio).abs() < 0.02, "step {}: {ratio}", k + 1);
        assert!(
            (c - c_theory).abs() <= 0.02 * c_theory,
            "step {}: c = {c} against {c_theory}",
            k + 1
        );
        assert!(shear_error <= 0.02, "step {}: {shear_error}", k + 1);
    }
}

#[test]
fn taking_the_load_back_reverses_the_slip_at_the_edges() {
    // Mindlin-Deresiewicz: taking Q* down to Q subtracts a Cattaneo
    // distribution of twice the friction, so the shear is
    // mu p0 (2 f(c*) - sqrt(1 - x^2/a^2) - f(c)), f(r) = r/a sqrt(1 - x^2/r^2)
    // for |x| < r, with c from Q* and c* = a sqrt(1 - (Q* - Q) / (2 mu P)):
    // reversed slip (-mu p) beyond c*.
    let r = results();
    let (peak, back) = (&r.summary.steps[3], &r.summary.steps[4]);
    let p = back.normal_force[0];
    let (q_star, q) = (
        peak.tangential_force[0].abs(),
        back.tangential_force[0].abs(),
    );
    assert!(q < 0.9 * q_star && q > 0.3 * q_star, "{q} after {q_star}");
    let (a, p0) = hertz(p);
    let c = a * (1.0 - q_star / (MU * p)).sqrt();
    let c_star = a * (1.0 - (q_star - q) / (2.0 * MU * p)).sqrt();
    // The direction of the load: the sign of the central shear at Q*.
    let centre = r.pairs[3][0]
        .iter()
        .min_by(|x, y| x.x[0].abs().total_cmp(&y.x[0].abs()))
        .unwrap();
    let sign = centre.shear.signum();
    let f = |rad: f64, x: f64| {
        if x.abs() < rad {
            rad / a * (1.0 - x * x / (rad * rad)).sqrt()
        } else {
            0.0
        }
    };
    let pairs = &r.pairs[4][0];
    let mut error: f64 = 0.0;
    let mut reversed = 0;
    for pr in pairs.iter().filter(|pr| pr.x[0].abs() < a) {
        let x = pr.x[0];
        let tau = MU * p0 * (2.0 * f(c_star, x) - (1.0 - x * x / (a * a)).sqrt() - f(c, x));
        if x.abs() > c_star && pr.state == PairState::Slip {
            reversed += 1;
            assert!(
                sign * pr.shear < 0.0,
                "reversed slip at x = {x}: {}",
                pr.shear
            );
        }
        // Away from the new kink at c* (one pair spacing there).
        if (x.abs() - c_star).abs() > 0.1 * a {
            error = error.max((sign * pr.shear - tau).abs() / (MU * p0));
        }
    }
    println!(
        "Q* = {q_star:.5}, Q = {q:.5}: c = {c:.5}, c* = {c_star:.5}, {reversed} pairs in \
         reversed slip, shear off the theory by {error:.4} mu p0 away from c*"
    );
    assert!(reversed >= 2, "{reversed} pairs in reversed slip");
    assert!(error <= 0.02, "{error}");
}
