//! Checks of every result that do not trust the solver: after each step,
//! from the recovered fields (displacements, pair tractions), the contact
//! law on every pair and the force and moment balance of every body.
//!
//! The gap of a pair is recomputed from the displacements,
//! `g = g_0 + n . (u_2 - u_1)` through its row of `G` (Eq. 3.5) plus the
//! prescribed rigid motions, not taken from the LCP. Each check is a
//! dimensionless worst value: tractions over the scene's traction scale,
//! gaps and slips over its displacement scale, forces over the sum of the
//! forces on the body. A run whose worst value exceeds the tolerance fails
//! before anything is written; `summary.json` reports every step's values.

use nalgebra::DVector;
use serde::Serialize;

use crate::contact::law::PairState;
use crate::contact::pairs::{dot_sparse, ContactPair};
use crate::contact::PairResult;
use crate::scene::BuiltBody;
use crate::simulation::master_end::PAST_END_RTOL;

/// A law check passes below this (relative to the traction or
/// displacement scale). The LCP is solved to about 1e-12 relative; states
/// are decided at `STATE_REL_TOL` = 1e-8.
pub const LAW_RTOL: f64 = 1e-6;
/// A body's force or moment balance passes below this, relative to the
/// sum of the magnitudes of the forces on it.
pub const BALANCE_RTOL: f64 = 1e-8;
/// A closed pair between two deformable bodies with `sliding = "small"`
/// may slide along its master by its length `L_c` or by this fraction of
/// the interface's contact zone (the closed pairs' total length), the
/// larger: its master point and shape functions are those of the
/// reference geometry, so a slide `delta` moves its load on the master by
/// `delta`, an error of about `delta / zone` in the pressure profile (and
/// none that a finer mesh removes). Within its own length it is the
/// discretisation's. A rigid master is paired where the slave moves.
pub const SMALL_SLIDING_RTOL: f64 = 0.02;

/// The worst value of one check and where it occurred.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Worst {
    /// Dimensionless worst value (0 when nothing was checked).
    pub value: f64,
    /// Where: `interface 'base' pair 3 at (1.2, 0)` or `body 'block'`.
    pub at: Option<String>,
}

impl Worst {
    pub(crate) fn record(&mut self, value: f64, at: impl FnOnce() -> String) {
        if value > self.value || (value.is_nan() && !self.value.is_nan()) {
            self.value = value;
            self.at = Some(at());
        }
    }
}

/// The worst value of every check after a step.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct StepChecks {
    /// Normal tension beyond the adhesion `a_n` (zero once debonded).
    pub tension: Worst,
    /// Shear beyond the bound `a_s + mu p`.
    pub friction: Worst,
    /// A `bonded` pair on an interface without normal adhesion (1 per pair).
    pub bonded_without_adhesion: Worst,
    /// Traction carried by an open pair.
    pub open_traction: Worst,
    /// Penetration: a negative gap recomputed from the displacements.
    pub penetration: Worst,
    /// The gap of a closed pair, recomputed from the displacements.
    pub closed_gap: Worst,
    /// The slip increment of a stuck pair.
    pub stick_slip: Worst,
    /// The recomputed gap against the one the pair reports.
    pub gap_consistency: Worst,
    /// Per body, the resultant of loads, pair forces and support reactions.
    pub force_balance: Worst,
    /// Per body, the moment of loads, pair forces and support reactions
    /// about the body's centroid.
    pub moment_balance: Worst,
    /// The deepest boundary point of any body inside another, found from
    /// the displacements alone without the pairs
    /// (`simulation::overlap`), over its bar (fails above 1).
    pub overlap: Worst,
    /// The farthest slave point of a pair that carries compression (over
    /// `overlap::LOADED_FRACTION` of the step's largest) from the other
    /// body, found from the displacements and the outlines without the
    /// pair's rows (`simulation::overlap::worst_loaded_gap`), over the
    /// overlap check's bar (fails above 1).
    pub loaded_gap: Worst,
    /// The largest slide of a closed pair between two deformable bodies
    /// with small sliding (its tangential relative displacement from the
    /// reference, through its row), over the larger of its length and
    /// [`SMALL_SLIDING_RTOL`] of the contact zone (fails above 1): such
    /// pairs are built in the reference geometry.
    pub small_sliding: Worst,
}

impl StepChecks {
    /// The checks that fail, with their values and places.
    pub fn failures(&self) -> Vec<String> {
        let law = [
            ("tension beyond the adhesion", &self.tension),
            ("shear beyond the Coulomb bound", &self.friction),
            (
                "bonded pair without adhesion",
                &self.bonded_without_adhesion,
            ),
            ("traction on an open pair", &self.open_traction),
            ("penetration", &self.penetration),
            ("gap of a closed pair", &self.closed_gap),
            ("slip of a stuck pair", &self.stick_slip),
            ("gap from the displacements", &self.gap_consistency),
        ];
        let balance = [
            ("force balance", &self.force_balance),
            ("moment balance", &self.moment_balance),
        ];
        let fails = |(name, w): (&str, &Worst), tol: f64| {
            (w.value.is_nan() || w.value > tol).then(|| {
                format!(
                    "{name}: {:.3e} (limit {tol:e}) at {}",
                    w.value,
                    w.at.as_deref().unwrap_or("?")
                )
            })
        };
        law.into_iter()
            .filter_map(|c| fails(c, LAW_RTOL))
            .chain(balance.into_iter().filter_map(|c| fails(c, BALANCE_RTOL)))
            .chain(fails(
                ("a body inside another (depth over its bar)", &self.overlap),
                1.0,
            ))
            .chain(fails(
                (
                    "a pair carrying compression apart from the body it presses (its \
                     distance over its bar)",
                    &self.loaded_gap,
                ),
                1.0,
            ))
            .chain(fails(
                (
                    "a slide between two deformable bodies beyond small sliding \
                     (over its bar; the interface's `sliding = \"finite\"` finds the \
                     pairs where the bodies move)",
                    &self.small_sliding,
                ),
                1.0,
            ))
            .collect()
    }
}

/// The scales the checks divide by: the largest of the steps so far, so
/// that a step whose loads vanish (unloading to zero) is judged against the
/// run's scales, not against its own round-off.
#[derive(Debug, Clone, Default)]
pub struct CheckScales {
    /// Tractions: the largest pair traction, adhesion, and the stress
    /// `E d / L` of the displacement scale `d` over the length scale `L`.
    pub traction: f64,
    /// Displacements: the largest deformation plus `1e-5` of the largest
    /// displacement (at least `1e-12 L`): rigid travel does not blind it.
    pub displacement: f64,
    /// Per body, the sum of the magnitudes of the forces on it and `E |u|`.
    pub force: Vec<f64>,
    /// Per body, the sum of the magnitudes of their moments.
    pub moment: Vec<f64>,
    /// The largest deformation of a body (its nodes' displacements
    /// relative to its mean one), set by the caller before the checks.
    pub deformation: f64,
}

impl CheckScales {
    /// Takes a body's deformation (its displacements less its mean
    /// translation) into [`CheckScales::deformation`].
    pub fn include_deformation(&mut self, deformed: &[f64]) {
        let d = deformed.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        self.deformation = self.deformation.max(d);
    }

    /// Scales for `bodies` bodies, before the first step.
    pub fn new(bodies: usize) -> Self {
        Self {
            traction: f64::MIN_POSITIVE,
            displacement: f64::MIN_POSITIVE,
            force: vec![f64::MIN_POSITIVE; bodies],
            moment: vec![f64::MIN_POSITIVE; bodies],
            deformation: 0.0,
        }
    }
}

/// One interface's pairs with what a step gave them.
pub struct InterfacePairs<'a> {
    /// The interface's name.
    pub name: &'a str,
    /// Its pairs.
    pub pairs: &'a [ContactPair],
    /// Their results, in the same order.
    pub results: &'a [PairResult],
    /// Their accumulated rigid-motion gap shifts `[normal, tangential]`
    /// (empty: none).
    pub rigid_shift: &'a [[f64; 2]],
    /// Per pair, whether the supports prescribe its normal motion (no LCP
    /// row; its gap comes from the prescribed motions of its own node).
    pub supported: Vec<bool>,
    /// Whether both bodies deform and the pairs are those of the reference
    /// geometry (`sliding = "small"`: [`StepChecks::small_sliding`]).
    pub small_sliding: bool,
    /// Per pair (with small sliding; else empty), how far its slave point
    /// has slid past the master edge's end
    /// ([`crate::simulation::master_end::past_master_end`]).
    pub past_master_end: Vec<f64>,
}

/// Checks the law on every pair. `u` holds the total displacements over
/// the global unknowns; `length` is the scene's length scale and `modulus`
/// its largest Young's modulus; `scales` grows with this step's values.
pub fn check_pairs(
    checks: &mut StepChecks,
    interfaces: &[InterfacePairs<'_>],
    u: &DVector<f64>,
    (length, modulus): (f64, f64),
    scales: &mut CheckScales,
) {
    // The deformation, plus 1e-5 of the travel, of the largest gap and of
    // the largest rigid motion in the gaps: gaps are sums of numbers as
    // large as these, so their round-off (and the LCP's 1e-12 of them) is
    // not the deformation's; LAW_RTOL of this is 1e-11 of them. Without the
    // gaps and the rigid motions, a scene that nothing loads (every pair
    // open, no deformation, or a punch slid above the block) judged the
    // round-off of its tractions against a scale of 1e-12 of its length
    // and failed.
    let largest_gap = interfaces
        .iter()
        .flat_map(|it| it.pairs.iter().zip(it.results))
        .fold(0.0_f64, |m, (p, r)| {
            m.max(p.rows.gap0.abs()).max(r.gap.abs())
        });
    let largest_shift = interfaces
        .iter()
        .flat_map(|it| it.rigid_shift.iter())
        .fold(0.0_f64, |m, s| m.max(s[0].abs()).max(s[1].abs()));
    let largest_gap = largest_gap.max(largest_shift);
    scales.displacement = scales
        .displacement
        .max(scales.deformation + 1e-5 * (u.amax() + largest_gap))
        .max(1e-12 * length);
    let d_scale = scales.displacement;
    let mut t_scale = scales.traction.max(modulus * d_scale / length);
    for it in interfaces {
        for (p, r) in it.pairs.iter().zip(it.results) {
            let law = &p.rows.law;
            t_scale = t_scale
                .max(r.pressure.abs())
                .max(r.shear.abs())
                .max(law.a_n)
                .max(law.a_s);
        }
    }
    scales.traction = t_scale;
    for it in interfaces {
        // The contact zone: the closed pairs' total length.
        let zone: f64 = it
            .pairs
            .iter()
            .zip(it.results)
            .filter(|(_, r)| !r.state.is_open())
            .map(|(p, _)| p.rows.length)
            .sum();
        for (j, (p, r)) in it.pairs.iter().zip(it.results).enumerate() {
            let at = || {
                format!(
                    "interface '{}' pair {j} at ({:.6}, {:.6})",
                    it.name, p.x[0], p.x[1]
                )
            };
            if it.supported.get(j).copied().unwrap_or(false) {
                // No row: it carries nothing, and its gap is set by the
                // supports, not by the solve.
                let traction = r.pressure.abs().max(r.shear.abs());
                checks.open_traction.record(traction / t_scale, at);
                continue;
            }
            let law = &p.rows.law;
            let shift = it.rigid_shift.get(j).copied().unwrap_or([0.0; 2]);
            let gap = p.rows.gap0 + dot_sparse(&p.rows.normal, u) + shift[0];
            let a_n = if r.debonded { 0.0 } else { law.a_n };
            let a_s = if r.debonded { 0.0 } else { law.a_s };
            checks
                .tension
                .record((-r.pressure - a_n).max(0.0) / t_scale, at);
            let bound = a_s + law.mu * r.pressure.max(0.0);
            checks
                .friction
                .record((r.shear.abs() - bound).max(0.0) / t_scale, at);
            if r.state == PairState::Bonded && law.a_n == 0.0 {
                checks.bonded_without_adhesion.record(1.0, at);
            }
            checks
                .gap_consistency
                .record((gap - r.gap).abs() / d_scale, at);
            checks.penetration.record((-gap).max(0.0) / d_scale, at);
            if r.state.is_open() {
                let traction = r.pressure.abs().max(r.shear.abs());
                checks.open_traction.record(traction / t_scale, at);
            } else {
                checks.closed_gap.record(gap.abs() / d_scale, at);
                if it.small_sliding {
                    let slide = dot_sparse(&p.rows.tangential, u) + shift[1];
                    let bar = p.rows.length.max(SMALL_SLIDING_RTOL * zone);
                    checks.small_sliding.record(slide.abs() / bar, at);
                    let past = it.past_master_end.get(j).copied().unwrap_or(0.0);
                    checks
                        .small_sliding
                        .record(past / (PAST_END_RTOL * p.rows.length), || {
                            format!("{}, {past:.3e} past the end of its master edge", at())
                        });
                }
            }
            if r.state == PairState::Stick {
                checks
                    .stick_slip
                    .record(r.slip_increment.abs() / d_scale, at);
            }
        }
    }
}

/// Checks each body's force and moment balance: loads `factor f`, pair
/// forces `contact_force` (over the body's unknowns) and the support
/// reactions `K u - f - C tau` on the fixed unknowns, `ku` being `K u`
/// with the unregularised `K`. `u` is the body's deformation (its
/// displacements less their mean translation, which `K` does not see), so
/// the scale, the sum of the magnitudes of these forces and of `E |u|`, is
/// not blinded by rigid travel; `travel` (the body's largest displacement)
/// adds `E 1e-6 travel` per unknown, its round-off at the 1e-8 bar.
#[allow(non_snake_case)]
pub fn check_balance(
    checks: &mut StepChecks,
    (body, index): (&BuiltBody, usize),
    (u, ku, travel): (&[f64], &[f64], f64),
    load: &[f64],
    contact_force: &[f64],
    scales: &mut CheckScales,
) {
    let E = body.model.material.E;
    // The round-off of the travel (crate::simulation::stepping::TRAVEL_FLOOR).
    let floor = E * 1e-6 * travel;
    let nodes = &body.model.nodes;
    let n = nodes.len() as f64;
    let c = nodes
        .iter()
        .fold([0.0, 0.0], |a, p| [a[0] + p[0] / n, a[1] + p[1] / n]);
    let (mut fx, mut fy, mut m) = (0.0, 0.0, 0.0);
    let (mut f_abs, mut m_abs) = (0.0, 0.0);
    for (j, p) in nodes.iter().enumerate() {
        let force = |d: usize| {
            let applied = load[d] + contact_force[d];
            if body.fixed[d] {
                ku[d]
            } else {
                applied
            }
        };
        let (gx, gy) = (force(2 * j), force(2 * j + 1));
        let (rx, ry) = (p[0] - c[0], p[1] - c[1]);
        fx += gx;
        fy += gy;
        m += rx * gy - ry * gx;
        // E u: the size of K u (2-D stiffness entries scale with E), so a
        // body moved rigidly with no load is judged against its motion,
        // not against round-off.
        let (sx, sy) = (
            gx.abs() + E * u[2 * j].abs() + floor,
            gy.abs() + E * u[2 * j + 1].abs() + floor,
        );
        f_abs += sx + sy;
        m_abs += rx.abs() * sy + ry.abs() * sx;
    }
    let at = || format!("body '{}'", body.model.name);
    scales.force[index] = scales.force[index].max(f_abs);
    scales.moment[index] = scales.moment[index].max(m_abs);
    checks
        .force_balance
        .record(fx.abs().max(fy.abs()) / scales.force[index], at);
    checks
        .moment_balance
        .record(m.abs() / scales.moment[index], at);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::law::InterfaceLaw;
    use crate::contact::PairRows;

    /// A pair of a rigid foundation and a body whose slave node moves with
    /// unknown 0 along the normal, initially `gap0` apart.
    fn pair(gap0: f64) -> ContactPair {
        ContactPair {
            slave_node: 0,
            slave_is_body2: true,
            x: [0.0, 0.0],
            normal: [0.0, 1.0],
            rows: PairRows {
                law: InterfaceLaw::frictionless(),
                length: 1.0,
                gap0,
                normal: vec![(0, 1.0)],
                tangential: vec![(1, -1.0)],
                held_slip: None,
            },
        }
    }

    fn result(pressure: f64, gap: f64, state: PairState) -> PairResult {
        PairResult {
            pressure,
            shear: 0.0,
            gap,
            slip_increment: 0.0,
            slip: 0.0,
            state,
            debonded: false,
        }
    }

    fn failures(p: ContactPair, r: PairResult, u0: f64) -> Vec<String> {
        failures_at(p, r, u0, 0.0)
    }

    /// As [`failures`] with the run's largest deformation `deformation`.
    fn failures_at(p: ContactPair, r: PairResult, u0: f64, deformation: f64) -> Vec<String> {
        let mut checks = StepChecks::default();
        let pairs = [p];
        let results = [r];
        let view = InterfacePairs {
            name: "base",
            pairs: &pairs,
            results: &results,
            rigid_shift: &[],
            supported: vec![false],
            small_sliding: false,
            past_master_end: Vec::new(),
        };
        let u = DVector::from_vec(vec![u0, 0.0]);
        let mut scales = CheckScales::new(1);
        scales.deformation = deformation;
        check_pairs(&mut checks, &[view], &u, (1.0, 1.0), &mut scales);
        checks.failures()
    }

    #[test]
    fn travel_does_not_blind_the_gap_bars() {
        // Issue 20, item 2: a pair 1000 above the floor closed by a travel
        // of 1000 and a deformation of 1e-3 (the strip of
        // `tests/data/scales/`). Its bar is 1e-6 of the deformation plus
        // 1e-5 of the travel, about 1.1e-8: 1e-7 of penetration (1e-4 of the
        // deformation) fails, 1e-9 passes.
        let run = |penetration: f64| {
            let closed = result(1.0, 0.0, PairState::Closed);
            failures_at(pair(1000.0), closed, -1000.0 - penetration, 1e-3)
        };
        let f = run(1e-7);
        assert!(f.iter().any(|m| m.starts_with("penetration")), "{f:?}");
        assert!(run(1e-9).is_empty(), "{:?}", run(1e-9));
    }

    #[test]
    fn a_consistent_pair_passes() {
        // Closed: gap0 0.1 closed by u = -0.1, pressure 1.
        assert!(failures(pair(0.1), result(1.0, 0.0, PairState::Closed), -0.1).is_empty());
        // Open: gap 0.1 left, no traction.
        assert!(failures(pair(0.1), result(0.0, 0.1, PairState::Open), 0.0).is_empty());
    }

    #[test]
    fn each_violation_of_the_law_is_named() {
        let cases = [
            // Tension without adhesion, labelled bonded.
            (
                result(-1.0, 0.0, PairState::Bonded),
                -0.1,
                vec![
                    "tension beyond the adhesion",
                    "bonded pair without adhesion",
                ],
            ),
            // Closed across a gap of 0.1 the displacements leave open.
            (
                result(1.0, 0.0, PairState::Closed),
                0.0,
                vec!["gap of a closed pair", "gap from the displacements"],
            ),
            // Open and carrying a pressure.
            (
                result(1.0, 0.1, PairState::Open),
                0.0,
                vec!["traction on an open pair"],
            ),
            // Penetrating.
            (
                result(1.0, 0.0, PairState::Closed),
                -0.2,
                vec!["penetration"],
            ),
        ];
        for (r, u0, expected) in cases {
            let f = failures(pair(0.1), r, u0);
            for e in expected {
                assert!(
                    f.iter()
                        .any(|m| m.starts_with(e) && m.contains("interface 'base' pair 0")),
                    "{e} not in {f:?}"
                );
            }
        }
    }
}
