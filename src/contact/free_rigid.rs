//! Force-controlled rigid bodies: free rigid motions `rho` (translations
//! and small rotations; the contact layer sees only their columns of
//! `W`), driven by given forces and moments, eliminated exactly from the
//! mixed LCP.
//!
//! A pair against a rigid body whose motion is free sees the gap
//! increment `W rho` (`W`, components x free motions, the gap's
//! derivative in `rho`, normal and, where the pair has them, tangential
//! rows), so its force is
//! `f = S1^-1 (M_g delta - b - W rho) + f1` (`S1^-1` the condensed
//! stiffness, with the suspended bodies' modes
//! already removed, `f1` their force offset, `b` the rest of the free
//! gap). The rigid body is in equilibrium, `W^T f + F = 0` (`W^T f` is the
//! contact force or moment on `rho`, `F` the applied one): the free rows
//! of the mixed LCP, with `A = W^T S1^-1 W` symmetric positive definite
//! when the pairs hold every free motion. Eliminating `rho` (a Schur complement,
//! exactly as [`ContactModel::with_rigid_modes`](crate::contact::ContactModel::with_rigid_modes) does for the modes of a
//! suspended body) leaves an LCP of the same form:
//!
//! ```text
//! H    = S1^-1 W,   A = W^T H
//! S^-1 = S1^-1 - H A^-1 H^T
//! f0   = f1 - H A^-1 (W^T f1 + F)
//! rho  = A^-1 (H^T (M_g delta - b) + W^T f1 + F)
//! ```
#![allow(non_snake_case)]

use nalgebra::{Cholesky, DMatrix, DVector};

use crate::contact::condense::CondensedFlexibility;
use crate::contact::law::PairForm;
use crate::contact::ContactError;

/// The free rigid motions (translations, rotations) eliminated from the
/// contact problem.
pub(crate) struct FreeTranslations {
    /// Per model pair, `[normal, tangential]` rows of `W` over the free
    /// motions (the tangential row also where the layout dropped it).
    pub(crate) pair_rows: Vec<[Vec<f64>; 2]>,
    /// `W` over the layout's components.
    pub(crate) W: DMatrix<f64>,
    /// `H = S1^-1 W`.
    pub(crate) H: DMatrix<f64>,
    /// `A^-1`, `A = W^T H`.
    pub(crate) Ainv: DMatrix<f64>,
}

impl FreeTranslations {
    /// Number of free motions.
    pub(crate) fn len(&self) -> usize {
        self.W.ncols()
    }

    /// The force offset `f0 = f1 - H A^-1 (W^T f1 + F)`.
    pub(crate) fn offset(&self, f1: &DVector<f64>, force: &DVector<f64>) -> DVector<f64> {
        f1 - &self.H * (&self.Ainv * (self.W.transpose() * f1 + force))
    }

    /// The motions `rho = A^-1 (H^T (gap - b) + W^T f1 + F)`.
    pub(crate) fn motion(
        &self,
        gap_minus_free: &DVector<f64>,
        f1: &DVector<f64>,
        force: &DVector<f64>,
    ) -> DVector<f64> {
        &self.Ainv * (self.H.transpose() * gap_minus_free + self.W.transpose() * f1 + force)
    }

    /// Pair `p`'s gap increment `[normal, tangential]` from `rho`.
    pub(crate) fn pair_shift(&self, p: usize, rho: &DVector<f64>) -> [f64; 2] {
        let dot = |row: &[f64]| row.iter().zip(rho.iter()).map(|(a, b)| a * b).sum();
        let [n, t] = &self.pair_rows[p];
        [dot(n), dot(t)]
    }
}

impl FreeTranslations {
    /// Frees `m` rigid motions held by the contact (translations or small
    /// rotations: only their columns of `W` matter) from the condensed
    /// problem `cond` of `pairs` pairs: `pair_rows[p]` are pair `p`'s
    /// `[normal, tangential]` gap derivatives in them (module docs). The
    /// eliminated motions and the condensed problem left, `None` when
    /// there are none; an error when the pairs do not hold every one.
    pub(crate) fn eliminate(
        cond: Option<&CondensedFlexibility>,
        pairs: usize,
        pair_rows: Vec<[Vec<f64>; 2]>,
    ) -> Result<Option<(Self, CondensedFlexibility)>, ContactError> {
        let m = pair_rows.first().map_or(0, |r| r[0].len());
        if pair_rows.len() != pairs || pair_rows.iter().any(|r| r.iter().any(|v| v.len() != m)) {
            return Err(ContactError::InvalidInput(
                "free translations: one [normal, tangential] row pair of equal length per pair"
                    .into(),
            ));
        }
        if m == 0 {
            return Ok(None);
        }
        let Some(cond) = cond else {
            return Err(ContactError::Singular(
                "free rigid translations and no contact pair to hold them".into(),
            ));
        };
        let layout = cond.layout().clone();
        let mut W = DMatrix::zeros(layout.components(), m);
        for (p, rows) in pair_rows.iter().enumerate() {
            let c0 = layout.comp_offset[p];
            for j in 0..m {
                W[(c0, j)] = rows[0][j];
                if layout.forms[p] == PairForm::Full {
                    W[(c0 + 1, j)] = rows[1][j];
                }
            }
        }
        let H = cond.S_inv() * &W;
        let A = W.transpose() * &H;
        let Ainv = Cholesky::new((&A + A.transpose()) * 0.5)
            .ok_or_else(|| {
                ContactError::Singular(
                    "the contact pairs do not hold the free translations of a force-controlled \
                     rigid body"
                        .into(),
                )
            })?
            .inverse();
        let S_inv = cond.S_inv() - &H * &Ainv * H.transpose();
        let condensed = CondensedFlexibility::from_inverse(layout.forms.clone(), &S_inv)?;
        let free = Self {
            pair_rows,
            W,
            H,
            Ainv,
        };
        Ok(Some((free, condensed)))
    }
}
