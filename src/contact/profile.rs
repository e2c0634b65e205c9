//! Reading a contact-pressure profile: the Hertz half-width and peak.
//!
//! The half-width `a` and peak pressure `p0` of a line contact are taken
//! from a least-squares fit of the Hertz ellipse `p^2 = p0^2 (1 - x^2/a^2)`,
//! which is linear in `x^2`, to the closed pairs, leaving out the last
//! closed one, whose tributary straddles the edge of the contact zone.

/// The fitted Hertz profile of a pressure distribution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzFit {
    /// Peak pressure: the fit's value at `x = 0`.
    pub p0: f64,
    /// Half-width: where the fitted ellipse reaches zero.
    pub a: f64,
    /// The largest pair pressure.
    pub max_pressure: f64,
    /// Closed pairs given.
    pub closed: usize,
}

/// Fits `(x, p)` of the closed pairs, ordered by `x` from the centre.
/// Needs at least three closed pairs; returns NaN fields otherwise.
pub fn fit_hertz(closed: &[(f64, f64)]) -> HertzFit {
    let max_pressure = closed.iter().map(|p| p.1).fold(0.0, f64::max);
    if closed.len() < 3 {
        let nan = f64::NAN;
        return HertzFit {
            p0: nan,
            a: nan,
            max_pressure,
            closed: closed.len(),
        };
    }
    let used = &closed[..closed.len() - 1];
    let n = used.len() as f64;
    let xs: Vec<f64> = used.iter().map(|p| p.0 * p.0).collect();
    let ys: Vec<f64> = used.iter().map(|p| p.1 * p.1).collect();
    let mx = xs.iter().sum::<f64>() / n;
    let my = ys.iter().sum::<f64>() / n;
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    HertzFit {
        p0: intercept.sqrt(),
        a: (-intercept / slope).sqrt(),
        max_pressure,
        closed: closed.len(),
    }
}
/// How far a Hertz-like profile's pairs may lie from the fitted ellipse, as
/// a fraction of its peak ([`is_hertz_like`]).
pub const HERTZ_LIKE_RTOL: f64 = 0.1;

/// Whether `closed` (as [`fit_hertz`] takes them) has a Hertz-like profile
/// by this test: the fit's ellipse closes (finite `a` and `p0`), within
/// twice the farthest pair's distance, and every pair the fit used (all
/// but the farthest) lies within [`HERTZ_LIKE_RTOL`] of `p0` of it. A flat
/// punch or block (pressure level or rising towards the edge) fails it.
pub fn is_hertz_like(closed: &[(f64, f64)], fit: &HertzFit) -> bool {
    let (Some(last), true) = (closed.last(), fit.a.is_finite() && fit.p0.is_finite()) else {
        return false;
    };
    if fit.a <= 0.0 || fit.p0 <= 0.0 || fit.a > 2.0 * last.0 {
        return false;
    }
    closed[..closed.len() - 1].iter().all(|&(x, p)| {
        let on_ellipse = fit.p0 * (1.0 - (x / fit.a).powi(2)).max(0.0).sqrt();
        (p - on_ellipse).abs() <= HERTZ_LIKE_RTOL * fit.p0
    })
}

/// Hertz's line contact of a cylinder of radius `radius` pressed by the
/// line load `load` (force per unit thickness) with the contact modulus
/// `e_star` (`1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2` in plane strain,
/// `1/E1 + 1/E2` in plane stress; a rigid body adds 0): the half-width
/// `a = 2 sqrt(F R / (pi E*))` and peak pressure `p0 = 2 F / (pi a)`
/// (Johnson, Contact Mechanics, Sec. 4.3), as `(a, p0)`.
pub fn hertz_line_contact(load: f64, radius: f64, e_star: f64) -> (f64, f64) {
    let a = 2.0 * (load * radius / (std::f64::consts::PI * e_star)).sqrt();
    (a, 2.0 * load / (std::f64::consts::PI * a))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hertz_line_contact_of_the_bundled_cylinder() {
        // scenes/hertz.toml: F = 1, R = 1, E = 20, nu = 0.3, plane strain,
        // on a rigid plane; its header gives Hertz's a = 0.2407, p0 = 2.645.
        let e_star = 20.0 / (1.0 - 0.3 * 0.3);
        let (a, p0) = hertz_line_contact(1.0, 1.0, e_star);
        assert!((a - 0.2407).abs() < 5e-5, "{a}");
        assert!((p0 - 2.645).abs() < 5e-4, "{p0}");
        // The pressure integrates to the load: pi a p0 / 2 = F.
        assert!((std::f64::consts::PI * a * p0 / 2.0 - 1.0).abs() < 1e-15);
    }
}
