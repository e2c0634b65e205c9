//! The modified Coulomb contact law of one point-pair (paper Sec. 3.1.3,
//! Eqs. 3.7-3.12, as corrected in `NOTES.md` Sec. 2).
//!
//! With the traction `tau = [tau_n, tau_s]` (pressure positive) and the local
//! gap `Theta g = [g_n, g_s]`:
//!
//! ```text
//! lambda = M_c tau + k,   M_c = [[1, 0], [mu, -1], [mu, 1]],  k = [a_n, a_s, a_s]
//! Theta g = M_g delta,    M_g = [[1, 0, 0], [0, -1, 1]]
//! lambda >= 0, delta >= 0, lambda . delta = 0
//! ```
//!
//! so the tension is bounded by `a_n`, `|tau_s| <= a_s + mu tau_n`, the
//! normal gap is `delta_n` and the tangential slip is `delta_s- - delta_s+`.
//!
//! An interface with `mu = 0` and `a_s = 0` carries no shear: its tangential
//! rows are redundant and make `M` singular, so it gets the reduced
//! normal-only form `lambda_n = tau_n + a_n`, `g_n = delta_n` (one LCP row and
//! one traction component per pair).
//!
//! Debonding is irreversible (Sec. 3.1.1, `NOTES.md` Sec. 4): a pair that
//! opens loses its adhesion (`a_n` and `a_s`) for good, while its friction
//! coefficient stays.
#![allow(non_snake_case)]

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use crate::contact::ContactError;

/// The mechanical parameters of an interface: friction and adhesion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct InterfaceLaw {
    /// Coulomb friction coefficient `mu >= 0`.
    pub mu: f64,
    /// Normal adhesion `a_n >= 0`: the tension a bonded pair can carry.
    pub a_n: f64,
    /// Tangential adhesion `a_s >= 0`: the shear carried at zero pressure.
    pub a_s: f64,
}

impl Default for InterfaceLaw {
    /// Frictionless, no adhesion.
    fn default() -> Self {
        Self {
            mu: 0.0,
            a_n: 0.0,
            a_s: 0.0,
        }
    }
}

impl InterfaceLaw {
    /// A frictionless law without adhesion.
    pub fn frictionless() -> Self {
        Self::default()
    }

    /// Checks that every parameter is finite and non-negative.
    pub fn validate(&self) -> Result<(), ContactError> {
        for (name, v) in [("mu", self.mu), ("a_n", self.a_n), ("a_s", self.a_s)] {
            if !v.is_finite() || v < 0.0 {
                return Err(ContactError::InvalidInput(format!(
                    "interface parameter {name} = {v} must be finite and >= 0"
                )));
            }
        }
        Ok(())
    }

    /// Whether the interface carries shear (friction or tangential adhesion).
    /// Without it only the normal row is emitted.
    pub fn has_tangential(&self) -> bool {
        self.mu > 0.0 || self.a_s > 0.0
    }

    /// Whether the interface has any adhesion, hence can debond.
    pub fn has_adhesion(&self) -> bool {
        self.a_n > 0.0 || self.a_s > 0.0
    }

    /// The form of a pair on this interface.
    pub fn form(&self) -> PairForm {
        if self.has_tangential() {
            PairForm::Full
        } else {
            PairForm::NormalOnly
        }
    }

    /// The threshold vector `k` of a pair (Eq. 3.10); zero adhesion once the
    /// pair has debonded.
    pub fn k(&self, debonded: bool) -> DVector<f64> {
        self.k_in(self.form(), debonded)
    }

    /// `k` for a pair of the given form (a pair whose tangential motion the
    /// supports fix is normal-only whatever its law).
    pub fn k_in(&self, form: PairForm, debonded: bool) -> DVector<f64> {
        let (a_n, a_s) = if debonded {
            (0.0, 0.0)
        } else {
            (self.a_n, self.a_s)
        };
        match form {
            PairForm::Full => DVector::from_vec(vec![a_n, a_s, a_s]),
            PairForm::NormalOnly => DVector::from_vec(vec![a_n]),
        }
    }

    /// `M_c` of a pair: 3 x 2 (full) or 1 x 1 (normal only), Eq. 3.10.
    pub fn M_c(&self) -> DMatrix<f64> {
        self.M_c_in(self.form())
    }

    /// `M_c` for a pair of the given form.
    pub fn M_c_in(&self, form: PairForm) -> DMatrix<f64> {
        match form {
            PairForm::Full => {
                DMatrix::from_row_slice(3, 2, &[1.0, 0.0, self.mu, -1.0, self.mu, 1.0])
            }
            PairForm::NormalOnly => DMatrix::from_element(1, 1, 1.0),
        }
    }

    /// `M_g` of a pair: 2 x 3 (full) or 1 x 1 (normal only), Eq. 3.11.
    pub fn M_g(&self) -> DMatrix<f64> {
        PairForm::M_g(self.form())
    }

    /// The shear bound `a_s + mu tau_n` for a total pressure `tau_n`.
    pub fn shear_limit(&self, tau_n: f64, debonded: bool) -> f64 {
        let a_s = if debonded { 0.0 } else { self.a_s };
        a_s + self.mu * tau_n
    }
}

/// How many traction components and LCP rows a pair has.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PairForm {
    /// Normal and tangential: traction `[tau_n, tau_s]`, LCP rows
    /// `[n, s+, s-]`.
    Full,
    /// Normal only: traction `[tau_n]`, LCP row `[n]`.
    NormalOnly,
}

impl PairForm {
    /// Traction components (rows of `G` for this pair): 2 or 1.
    pub fn components(self) -> usize {
        match self {
            PairForm::Full => 2,
            PairForm::NormalOnly => 1,
        }
    }

    /// LCP rows: 3 or 1.
    pub fn rows(self) -> usize {
        match self {
            PairForm::Full => 3,
            PairForm::NormalOnly => 1,
        }
    }

    /// `M_g` for this form.
    pub fn M_g(self) -> DMatrix<f64> {
        match self {
            PairForm::Full => DMatrix::from_row_slice(2, 3, &[1.0, 0.0, 0.0, 0.0, -1.0, 1.0]),
            PairForm::NormalOnly => DMatrix::from_element(1, 1, 1.0),
        }
    }
}

/// The state of a pair after a solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PairState {
    /// Gap open, the pair never had adhesion to lose.
    Open,
    /// Gap open, the pair has lost its adhesion (now or in an earlier solve).
    Debonded,
    /// Closed and in tension, held by the normal adhesion `a_n`.
    Bonded,
    /// Closed, shear strictly inside the bound, no slip.
    Stick,
    /// Closed, shear on the bound: the pair may slip.
    Slip,
    /// Closed, on an interface without tangential rows (`mu = 0`,
    /// `a_s = 0`): it carries no shear and has no stick or slip.
    Closed,
    /// Closed, with the slave node's normal motion prescribed by the
    /// supports against a master that cannot move: the support carries the
    /// contact reaction, the pair carries no traction (docs/contact.md,
    /// "Supports on contact nodes").
    Supported,
}

impl PairState {
    /// The lower-case name used in CSV files.
    pub fn as_str(self) -> &'static str {
        match self {
            PairState::Open => "open",
            PairState::Debonded => "debonded",
            PairState::Bonded => "bonded",
            PairState::Stick => "stick",
            PairState::Slip => "slip",
            PairState::Closed => "closed",
            PairState::Supported => "supported",
        }
    }

    /// Whether the gap is open.
    pub fn is_open(self) -> bool {
        matches!(self, PairState::Open | PairState::Debonded)
    }
}

/// Relative tolerance for classifying a pair: a gap below
/// `STATE_REL_TOL * displacement scale` counts as closed, a traction margin
/// below `STATE_REL_TOL * traction scale` as on the bound. The LCP is solved to
/// `lcp::SOLVED_TOLERANCE = 1e-12` relative to `q`; this leaves room for
/// conditioning.
pub const STATE_REL_TOL: f64 = 1e-8;

/// Relative tolerance for the slip of a pair whose tangential row was
/// dropped. A pair held by the supports reports its slave node's own
/// motion ([`crate::contact::pairs::PairRows::held_slip`]), exact up to
/// round-off; a pair dropped because the other pairs already determine its
/// slip reports the RPIM interpolation of their motion. A slip above this
/// (relative to the step's displacement scale, which counts the open
/// pairs' gaps and so can be far above the deformation) is reported as
/// slip: the checks judge a stuck pair's slip against the deformation, so
/// a looser bar here called a pair stuck that the checks then found
/// slipping (a held pair on a symmetry line against a deformable master,
/// whose row spreads over the master's free neighbours: 1e-8 of slip).
pub const DROPPED_SLIP_RTOL: f64 = 1e-9;

/// Classifies a pair from its total traction and its gaps.
///
/// `gap_n` is the current normal gap, `slip_increment` the tangential slip of
/// this step, `d_scale` and `t_scale` the displacement and traction scales of
/// the problem (positive).
pub fn classify(
    law: &InterfaceLaw,
    debonded: bool,
    tau_n: f64,
    tau_s: f64,
    gap_n: f64,
    d_scale: f64,
    t_scale: f64,
) -> PairState {
    let gap_tol = STATE_REL_TOL * d_scale;
    let t_tol = STATE_REL_TOL * t_scale;
    if gap_n > gap_tol {
        // Only a pair that was bonded and let go is `debonded`; one that
        // never closed is plain `open`, adhesive interface or not.
        return if debonded {
            PairState::Debonded
        } else {
            PairState::Open
        };
    }
    // Tension held by the bond. Without adhesion a tension is round-off (or
    // an error, which the independent checks name: `verify`), not a bond.
    if tau_n < -t_tol && law.a_n > 0.0 && !debonded {
        return PairState::Bonded;
    }
    if !law.has_tangential() {
        return PairState::Closed;
    }
    let limit = law.shear_limit(tau_n, debonded);
    if tau_s.abs() < limit - t_tol {
        PairState::Stick
    } else {
        PairState::Slip
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tension_without_adhesion_is_not_a_bond() {
        let frictionless = InterfaceLaw {
            mu: 0.0,
            a_n: 0.0,
            a_s: 0.0,
        };
        let adhesive = InterfaceLaw {
            a_n: 0.5,
            ..frictionless
        };
        let state =
            |law: &InterfaceLaw, debonded| classify(law, debonded, -1e-3, 0.0, 0.0, 1.0, 1.0);
        assert_eq!(state(&adhesive, false), PairState::Bonded);
        assert_eq!(state(&adhesive, true), PairState::Closed);
        assert_eq!(state(&frictionless, false), PairState::Closed);
    }

    #[test]
    fn full_law_matrices_match_notes() {
        let law = InterfaceLaw {
            mu: 0.5,
            a_n: 0.1,
            a_s: 0.2,
        };
        let mc = law.M_c();
        assert_eq!(mc.shape(), (3, 2));
        assert_eq!(
            mc,
            DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.5, -1.0, 0.5, 1.0])
        );
        assert_eq!(law.M_g().shape(), (2, 3));
        assert_eq!(law.k(false).as_slice(), &[0.1, 0.2, 0.2]);
        assert_eq!(law.k(true).as_slice(), &[0.0, 0.0, 0.0]);
        // lambda = M_c tau + k: tau_s at +bound makes lambda_s+ zero.
        let tau = DVector::from_vec(vec![2.0, 0.2 + 0.5 * 2.0]);
        let lambda = &mc * tau + law.k(false);
        assert!((lambda[1]).abs() < 1e-15);
        assert!(lambda[2] > 0.0);
    }

    #[test]
    fn frictionless_is_normal_only_and_mc_is_mg_transpose() {
        // mu = 0 with a_s > 0 still needs the tangential rows.
        let law = InterfaceLaw {
            mu: 0.0,
            a_n: 0.0,
            a_s: 0.1,
        };
        assert_eq!(law.form(), PairForm::Full);
        assert_eq!(law.M_c(), law.M_g().transpose());
        let law = InterfaceLaw {
            mu: 0.0,
            a_n: 0.3,
            a_s: 0.0,
        };
        assert_eq!(law.form(), PairForm::NormalOnly);
        assert_eq!(law.form().rows(), 1);
        assert_eq!(law.k(false).as_slice(), &[0.3]);
    }

    #[test]
    fn validate_rejects_bad_parameters() {
        assert!(InterfaceLaw {
            mu: -0.1,
            ..Default::default()
        }
        .validate()
        .is_err());
        assert!(InterfaceLaw {
            a_n: f64::NAN,
            ..Default::default()
        }
        .validate()
        .is_err());
        assert!(InterfaceLaw {
            a_s: f64::INFINITY,
            ..Default::default()
        }
        .validate()
        .is_err());
        assert!(InterfaceLaw {
            mu: 0.7,
            a_n: 0.1,
            a_s: 0.2
        }
        .validate()
        .is_ok());
    }

    #[test]
    fn classify_covers_every_state() {
        let fric = InterfaceLaw {
            mu: 0.5,
            a_n: 0.0,
            a_s: 0.0,
        };
        let adh = InterfaceLaw {
            mu: 0.5,
            a_n: 0.2,
            a_s: 0.0,
        };
        // (law, debonded, tau_n, tau_s, gap_n, expected): what branch.
        let cases = [
            (fric, false, 0.0, 0.0, 1e-3, PairState::Open), // open, no adhesion
            (adh, false, 0.0, 0.0, 1e-3, PairState::Open),  // open, never bonded
            (adh, true, 0.0, 0.0, 1e-3, PairState::Debonded), // stays debonded
            (adh, false, -0.1, 0.0, 0.0, PairState::Bonded), // held by a_n
            (fric, false, 1.0, 0.2, 0.0, PairState::Stick), // |tau_s| < mu p
            (fric, false, 1.0, -0.5, 0.0, PairState::Slip), // on the bound
            (
                InterfaceLaw::frictionless(),
                false,
                1.0,
                0.0,
                0.0,
                PairState::Closed,
            ), // no tangential rows: closed, not slip
        ];
        for (law, deb, tn, ts, g, want) in cases {
            assert_eq!(
                classify(&law, deb, tn, ts, g, 1.0, 1.0),
                want,
                "{law:?} {tn} {ts} {g}"
            );
        }
    }
}
