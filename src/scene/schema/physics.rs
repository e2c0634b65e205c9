//! The file's spelling of the kernel's numerical types: the TOML tables
//! deserialise into these, and one conversion each hands the kernel its own
//! types (which know nothing of serde). So the file decides how a setting
//! is spelled, not where the kernel keeps it: `[rpim] subcell_weight` is an
//! integration setting of the stiffness, not a shape-function parameter.

use serde::{Deserialize, Serialize};

use crate::contact::pairs::PairScheme;
use crate::error::Error;
use crate::mechanics::smoothing::{
    validate_contact_subcell_weight, validate_subcell_weight, DEFAULT_SUBCELL_WEIGHT,
};
use crate::mechanics::{Material, PlaneMode};
use crate::rpim::RpimParams;

/// `material = { E, nu }`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
pub struct MaterialSpec {
    /// Young's modulus, > 0.
    #[serde(rename = "E")]
    pub E: f64,
    /// Poisson's ratio, 0 <= nu < 0.5.
    pub nu: f64,
}

impl MaterialSpec {
    /// The kernel's material.
    pub fn material(&self) -> Material {
        Material {
            E: self.E,
            nu: self.nu,
        }
    }
}

/// `plane = "plane_stress" | "plane_strain"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlaneSpec {
    /// `sigma_zz = 0`.
    PlaneStress,
    /// `eps_zz = 0`.
    PlaneStrain,
}

impl PlaneSpec {
    /// The kernel's plane mode.
    pub fn mode(self) -> PlaneMode {
        match self {
            Self::PlaneStress => PlaneMode::PlaneStress,
            Self::PlaneStrain => PlaneMode::PlaneStrain,
        }
    }
}

/// `[rpim]` (or a body's `rpim = {...}`): the shape functions' parameters
/// (paper's Table 1, case C0 by default) and the stiffness's sub-cell
/// weight (`mechanics::smoothing`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RpimSpec {
    /// Support radius factor `alpha_s`.
    pub alpha_s: f64,
    /// MQ shape parameter factor `alpha_c`.
    pub alpha_c: f64,
    /// MQ exponent `q`.
    pub q: f64,
    /// Sub-cell weight `beta` of the stiffness (0: the paper's SCNI).
    pub subcell_weight: f64,
    /// Sub-cell weight of the cells on a contact edge (opt-in; absent:
    /// they are integrated as the others, `mechanics::smoothing::Integration`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact_subcell_weight: Option<f64>,
}

impl Default for RpimSpec {
    fn default() -> Self {
        let p = RpimParams::default();
        Self {
            alpha_s: p.alpha_s,
            alpha_c: p.alpha_c,
            q: p.q,
            subcell_weight: DEFAULT_SUBCELL_WEIGHT,
            contact_subcell_weight: None,
        }
    }
}

impl RpimSpec {
    /// Checks the shape functions' parameters and the sub-cell weight; the
    /// error names the field.
    pub fn validate(&self) -> Result<(), Error> {
        self.params().validate()?;
        validate_subcell_weight(self.subcell_weight)?;
        self.contact_subcell_weight
            .map_or(Ok(()), validate_contact_subcell_weight)
    }

    /// The shape functions' parameters.
    pub fn params(&self) -> RpimParams {
        RpimParams {
            alpha_s: self.alpha_s,
            alpha_c: self.alpha_c,
            q: self.q,
        }
    }
}

/// `sliding = "small" | "finite"` of an `[[interface]]` between two
/// deformable bodies.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SlidingSpec {
    /// The pairs of the reference geometry; a closed pair may slide along
    /// its master by its length or 2 % of the contact zone, the larger
    /// (`checks.small_sliding`).
    #[default]
    Small,
    /// The pairs found again where the bodies move, every step.
    Finite,
}

/// `pairs = "auto" | "tributary" | "dual"` of an `[[interface]]`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PairSchemeSpec {
    /// The mean gap over the slave node's tributary segment.
    Tributary,
    /// Dual mortar.
    Dual,
    /// Dual between deformable bodies, tributary against a rigid one.
    #[default]
    Auto,
}

impl PairSchemeSpec {
    /// The kernel's pair scheme.
    pub fn scheme(self) -> PairScheme {
        match self {
            Self::Tributary => PairScheme::Tributary,
            Self::Dual => PairScheme::Dual,
            Self::Auto => PairScheme::Auto,
        }
    }
}
