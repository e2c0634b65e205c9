//! Cattaneo-Mindlin: two identical elastic cylinders (or one on a rigid
//! plane with the same contact modulus) pressed with `P`, then sheared with
//! `Q < mu P` (Johnson, Contact Mechanics, Sec. 7.1). The pressure stays
//! Hertz's; the shear is
//! `tau = mu p0 (sqrt(1 - x^2/a^2) - c/a sqrt(1 - x^2/c^2))`, the second
//! term only in the central stick zone `|x| < c = a sqrt(1 - Q / (mu P))`.
//! Taking the load back from `Q*` to `Q` (Mindlin and Deresiewicz)
//! subtracts a Cattaneo distribution of twice the friction: slip in the
//! reverse direction at the edges, `|x| > c* = a sqrt(1 - (Q* - Q) / (2 mu P))`.
//!
//! These functions read a step's pair records against that theory; the
//! bundled scene's test (`tests/cattaneo_mindlin.rs`) and the study of
//! `lcrpim reproduce` both use them, so they judge alike.

use crate::contact::law::PairState;
use crate::contact::profile::hertz_line_contact;
use crate::contact::record::PairRecord;

/// Fewer stuck pairs at `x >= 0` than this, and the stick zone is not
/// fitted ([`stick_half_width`]).
pub const MIN_STUCK_PAIRS: usize = 5;

/// The stick zone's shear is judged only below this fraction of `c`: the
/// pair nearest `c` sits on the theory's kink, half stuck.
pub const STICK_JUDGED_FRACTION: f64 = 0.9;

/// In the unloading step, pairs within this fraction of `a` of the new
/// kink at `c*` (about one pair spacing) are not judged.
pub const REVERSAL_KINK_BAND: f64 = 0.1;

/// The contact: friction and Hertz's constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CattaneoContact {
    /// Friction coefficient.
    pub mu: f64,
    /// Contact modulus `E*` (`1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2` in
    /// plane strain).
    pub e_star: f64,
    /// Effective radius `R1 R2 / (R1 + R2)`.
    pub radius: f64,
}

impl CattaneoContact {
    /// Hertz's half-width `a` and peak pressure `p0` under the line load `p`.
    pub fn hertz(&self, p: f64) -> (f64, f64) {
        hertz_line_contact(p, self.radius, self.e_star)
    }
}

/// `r/a sqrt(1 - x^2/r^2)` for `|x| < r`, else 0: a Cattaneo term of
/// half-width `r` over `mu p0`.
fn cattaneo_term(a: f64, r: f64, x: f64) -> f64 {
    if x.abs() < r {
        r / a * (1.0 - x * x / (r * r)).sqrt()
    } else {
        0.0
    }
}

/// Cattaneo-Mindlin's `|tau| / (mu p0)` at `x` (half-width `a`, stick zone
/// half-width `c`).
pub fn loading_shear(a: f64, c: f64, x: f64) -> f64 {
    (1.0 - x * x / (a * a)).max(0.0).sqrt() - cattaneo_term(a, c, x)
}

/// Mindlin-Deresiewicz's `tau / (mu p0)` after taking the load back (in
/// the loading direction: negative where the slip has reversed), with `c`
/// the stick zone at the peak and `c_star` the new one.
pub fn unloading_shear(a: f64, c: f64, c_star: f64, x: f64) -> f64 {
    2.0 * cattaneo_term(a, c_star, x)
        - (1.0 - x * x / (a * a)).max(0.0).sqrt()
        - cattaneo_term(a, c, x)
}

/// The stick zone's half-width from the stuck pairs at `x >= 0`: the slip
/// deficit `mu p - |tau|` is `mu p0 (c/a) sqrt(1 - x^2/c^2)` there, so its
/// square is linear in `x^2` and vanishes at `c` (a least-squares line; the
/// pairs alone place the edge only to half a spacing). An error when there
/// are fewer than [`MIN_STUCK_PAIRS`] or the line does not close.
pub fn stick_half_width(pairs: &[PairRecord], mu: f64) -> Result<f64, String> {
    let pts: Vec<(f64, f64)> = pairs
        .iter()
        .filter(|p| p.state == PairState::Stick && p.x[0] >= 0.0)
        .map(|p| (p.x[0] * p.x[0], (mu * p.pressure - p.shear.abs()).powi(2)))
        .collect();
    if pts.len() < MIN_STUCK_PAIRS {
        return Err(format!(
            "{} stuck pairs at x >= 0, fewer than the {MIN_STUCK_PAIRS} the fit needs",
            pts.len()
        ));
    }
    let n = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |s, p| (s.0 + p.0, s.1 + p.1));
    let (sxx, sxy) = pts
        .iter()
        .fold((0.0, 0.0), |s, p| (s.0 + p.0 * p.0, s.1 + p.0 * p.1));
    let slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    let intercept = (sy - slope * sx) / n;
    let c = (-intercept / slope).sqrt();
    if c.is_finite() && c > 0.0 {
        Ok(c)
    } else {
        Err(format!(
            "the slip deficit of the stuck pairs does not close (slope {slope:e}, intercept {intercept:e})"
        ))
    }
}

/// A loading step against Cattaneo-Mindlin.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadingStep {
    /// `|Q| / (mu P)`.
    pub ratio: f64,
    /// Hertz's half-width and peak pressure for the measured `P`.
    pub a: f64,
    /// Peak pressure.
    pub p0: f64,
    /// `a sqrt(1 - Q / (mu P))`.
    pub c_theory: f64,
    /// [`stick_half_width`] of the pairs.
    pub c_fitted: Result<f64, String>,
    /// Largest `||tau| - tau_theory| / (mu p0)` over the slip zones and the
    /// stick zone below [`STICK_JUDGED_FRACTION`] of `c`.
    pub shear_error: f64,
    /// The same over the rest (the stick-slip transition, the kink).
    pub transition_error: f64,
}

/// Reads one loading step (`p`, `q`: the interface's normal and tangential
/// force) against the theory.
pub fn loading_step(
    pairs: &[PairRecord],
    p: f64,
    q: f64,
    contact: &CattaneoContact,
) -> LoadingStep {
    let ratio = q.abs() / (contact.mu * p);
    let (a, p0) = contact.hertz(p);
    let c_theory = a * (1.0 - ratio).max(0.0).sqrt();
    let (mut shear_error, mut transition_error): (f64, f64) = (0.0, 0.0);
    for pr in pairs.iter().filter(|pr| pr.x[0].abs() < a) {
        let x = pr.x[0];
        let e = (pr.shear.abs() / (contact.mu * p0) - loading_shear(a, c_theory, x)).abs();
        if pr.state == PairState::Slip || x.abs() < STICK_JUDGED_FRACTION * c_theory {
            shear_error = shear_error.max(e);
        } else {
            transition_error = transition_error.max(e);
        }
    }
    LoadingStep {
        ratio,
        a,
        p0,
        c_theory,
        c_fitted: stick_half_width(pairs, contact.mu),
        shear_error,
        transition_error,
    }
}

/// An unloading step against Mindlin-Deresiewicz.
#[derive(Debug, Clone, PartialEq)]
pub struct UnloadingStep {
    /// `Q* / (mu P)` and `Q / (mu P)`.
    pub peak_ratio: f64,
    /// `Q / (mu P)`.
    pub ratio: f64,
    /// Hertz's half-width and peak pressure.
    pub a: f64,
    /// Peak pressure.
    pub p0: f64,
    /// The stick zone at the peak, `a sqrt(1 - Q*/(mu P))`.
    pub c: f64,
    /// The new stick zone, `a sqrt(1 - (Q* - Q) / (2 mu P))`.
    pub c_star: f64,
    /// Pairs slipping beyond `c*`.
    pub reversed: usize,
    /// Of them, those whose shear is not reversed (against the direction of
    /// the load at the peak).
    pub not_reversed: usize,
    /// Largest `|tau - tau_theory| / (mu p0)` away from `c*`
    /// ([`REVERSAL_KINK_BAND`]).
    pub shear_error: f64,
}

/// Reads the step that took the tangential load back from `q_star` (whose
/// pairs are `peak`: the sign of their central shear is the direction of
/// the load) to `q`, with `p` held.
pub fn unloading_step(
    peak: &[PairRecord],
    back: &[PairRecord],
    p: f64,
    q_star: f64,
    q: f64,
    contact: &CattaneoContact,
) -> UnloadingStep {
    let (q_star, q) = (q_star.abs(), q.abs());
    let (a, p0) = contact.hertz(p);
    let mu_p = contact.mu * p;
    let c = a * (1.0 - q_star / mu_p).max(0.0).sqrt();
    let c_star = a * (1.0 - (q_star - q) / (2.0 * mu_p)).max(0.0).sqrt();
    let sign = peak
        .iter()
        .min_by(|x, y| x.x[0].abs().total_cmp(&y.x[0].abs()))
        .map_or(1.0, |centre| centre.shear.signum());
    let (mut reversed, mut not_reversed, mut shear_error) = (0, 0, 0.0f64);
    for pr in back.iter().filter(|pr| pr.x[0].abs() < a) {
        let x = pr.x[0];
        if x.abs() > c_star && pr.state == PairState::Slip {
            reversed += 1;
            if sign * pr.shear >= 0.0 {
                not_reversed += 1;
            }
        }
        if (x.abs() - c_star).abs() > REVERSAL_KINK_BAND * a {
            let tau = unloading_shear(a, c, c_star, x);
            shear_error = shear_error.max((sign * pr.shear / (contact.mu * p0) - tau).abs());
        }
    }
    UnloadingStep {
        peak_ratio: q_star / mu_p,
        ratio: q / mu_p,
        a,
        p0,
        c,
        c_star,
        reversed,
        not_reversed,
        shear_error,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pair(x: f64, pressure: f64, shear: f64, state: PairState) -> PairRecord {
        PairRecord {
            pair: 0,
            x: [x, 0.0],
            normal: [0.0, 1.0],
            pressure,
            shear,
            gap: 0.0,
            slip: 0.0,
            state,
            length: 0.01,
        }
    }

    /// Pairs that follow the theory exactly: the fit finds `c`, the errors
    /// vanish, and a planted error is seen.
    #[test]
    fn pairs_on_the_theory_fit_c_and_judge_zero() {
        let contact = CattaneoContact {
            mu: 0.3,
            e_star: 10.0,
            radius: 0.5,
        };
        let p = 0.02;
        let (a, p0) = contact.hertz(p);
        let ratio: f64 = 0.5;
        let c = a * (1.0 - ratio).sqrt();
        let mut pairs: Vec<PairRecord> = (-40..=40)
            .map(|k| {
                let x = a * k as f64 / 41.0;
                let pressure = p0 * (1.0 - x * x / (a * a)).sqrt();
                let shear = contact.mu * p0 * loading_shear(a, c, x);
                let state = if x.abs() < c {
                    PairState::Stick
                } else {
                    PairState::Slip
                };
                pair(x, pressure, shear, state)
            })
            .collect();
        let step = loading_step(&pairs, p, ratio * contact.mu * p, &contact);
        assert!((step.c_fitted.clone().unwrap() / c - 1.0).abs() < 1e-9);
        assert!(step.shear_error < 1e-12 && step.transition_error < 1e-12);
        // The centre pair (x = 0) off by 0.1 mu p0.
        pairs[40].shear += 0.1 * contact.mu * p0;
        let planted = loading_step(&pairs, p, ratio * contact.mu * p, &contact);
        assert!(
            (planted.shear_error - 0.1).abs() < 1e-12,
            "{}",
            planted.shear_error
        );
        // Fewer than five stuck pairs: a clear error, no NaN.
        let few: Vec<PairRecord> = pairs
            .iter()
            .filter(|p| p.x[0].abs() > 0.9 * c)
            .cloned()
            .collect();
        let e = stick_half_width(&few, contact.mu).unwrap_err();
        assert!(e.contains("stuck pairs"), "{e}");
    }

    #[test]
    fn unloading_reverses_the_shear_beyond_c_star() {
        let (a, c, c_star) = (1.0, 0.5, 0.8);
        // At the centre the unloading adds 2 c* - 1 - c = 0.1; past c* the
        // shear is -sqrt(1 - x^2): reversed slip.
        assert!((unloading_shear(a, c, c_star, 0.0) - 0.1).abs() < 1e-15);
        let x: f64 = 0.9;
        assert!((unloading_shear(a, c, c_star, x) + (1.0 - x * x).sqrt()).abs() < 1e-15);
    }
}
