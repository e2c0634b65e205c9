//! The contact problem with `K` factorised: `G`, `K^-1 G^T` and the
//! condensed flexibility `S = G K^-1 G^T` (Eq. 4.23), fixed across load
//! steps and debonding iterations, with the row layout the laws and the
//! supports call for.
#![allow(non_snake_case)]

use std::time::Instant;

use nalgebra::{Cholesky, DMatrix};

use crate::contact::condense::{CondensedFlexibility, Layout};
use crate::contact::flexibility::{transpose_times, CondensationPath, Flexibility, SparseColumns};
use crate::contact::free_rigid::FreeTranslations;
use crate::contact::law::{InterfaceLaw, PairForm};
use crate::contact::pairs::PairRows;
use crate::contact::ContactError;

/// What removes free rigid-body modes exactly (see
/// [`ContactModel::with_rigid_modes`]).
pub(crate) struct RigidRemoval {
    /// The modes, columns over the unknowns.
    pub(crate) R: DMatrix<f64>,
    /// `H = S_perp^-1 G R`.
    pub(crate) H: DMatrix<f64>,
    /// `Y^-1`, `Y = (G R)^T H`.
    pub(crate) Yinv: DMatrix<f64>,
    /// The `z` of the `z (G R)(G R)^T` added to `S_perp`.
    pub(crate) z: f64,
}

/// The contact problem with `K` factorised and `K^-1 G^T` computed: fixed
/// across load steps and debonding iterations.
pub struct ContactModel {
    pub(crate) flex: Box<dyn Flexibility>,
    pub(crate) pairs: Vec<PairRows>,
    tangential_dropped: Vec<usize>,
    /// `G^T`, one sparse column per emitted component.
    pub(crate) Gt: SparseColumns,
    /// How `S` was formed.
    pub condensation_path: CondensationPath,
    pub(crate) condensed: Option<CondensedFlexibility>,
    /// Free rigid-body modes removed exactly: `(R, H = S_perp^-1 G R, Y^-1)`
    /// with `Y = R^T G^T S_perp^-1 G R` (see [`ContactModel::with_rigid_modes`]).
    pub(crate) rigid: Option<RigidRemoval>,
    /// Free rigid translations of force-controlled rigid bodies, eliminated
    /// exactly (see [`ContactModel::with_free_translations`]).
    pub(crate) free: Option<FreeTranslations>,
    /// Seconds spent computing `S`.
    pub setup_seconds: f64,
}

impl ContactModel {
    /// Builds `G` with only the rows the laws call for and
    /// `S = G K^-1 G^T` ([`Flexibility::flexibility_of`]: from the factor's
    /// trailing block where it can, else by one multi-right-hand-side
    /// solve).
    pub fn new(flex: Box<dyn Flexibility>, pairs: Vec<PairRows>) -> Result<Self, ContactError> {
        Self::with_rigid_modes(flex, pairs, None)
    }

    /// As [`ContactModel::new`] for bodies whose supports leave rigid-body
    /// modes `R` (columns over the unknowns, zero on supported ones) free,
    /// held only by the contact. `flex` must then apply
    /// `F_perp = K_sd^-1 (I - D R (R^T D R)^-1 R^T)`, a flexibility that sees
    /// only loads balanced against `R` (`K_sd` the regularised stiffness of
    /// Eq. 4.20, `D` its regularising diagonal); the loads handed to
    /// [`ContactDriver::step`](crate::contact::ContactDriver::step) must be the unbalanced ones, and
    /// `free_response` their `F_perp` response.
    ///
    /// The modes are then removed exactly: with `S_perp = G F_perp G^T`,
    /// `H = S_perp^-1 G R` and `Y = (G R)^T H`, the condensed stiffness is
    /// `S^-1 = S_perp^-1 - H Y^-1 H^T`, the pair forces get the offset
    /// `f0 = -H Y^-1 R^T F` (the contact balances the load: `R^T (F + C tau)
    /// = 0`), and the modes' amplitude is
    /// `c = Y^-1 (H^T (gap - free gap) + R^T F)`. None of this divides by
    /// `alpha_sd`, so the round-off does not grow as it shrinks.
    pub fn with_rigid_modes(
        flex: Box<dyn Flexibility>,
        pairs: Vec<PairRows>,
        rigid_modes: Option<DMatrix<f64>>,
    ) -> Result<Self, ContactError> {
        let started = Instant::now();
        let n = flex.ndof();
        check_rows(&pairs, n)?;
        if let Some(R) = &rigid_modes {
            if R.nrows() != n {
                return Err(ContactError::InvalidInput(
                    "R has the wrong number of rows".into(),
                ));
            }
        }
        let laws: Vec<InterfaceLaw> = pairs.iter().map(|p| p.law).collect();
        if rigid_modes.as_ref().is_none_or(|R| R.ncols() == 0) {
            if let Some((Gt, tangential_dropped, condensed, condensation_path)) =
                condensed_by_factor(flex.as_ref(), &pairs, &laws)
            {
                return Ok(Self {
                    flex,
                    pairs,
                    tangential_dropped,
                    Gt,
                    condensation_path,
                    condensed: Some(condensed),
                    rigid: None,
                    free: None,
                    setup_seconds: started.elapsed().as_secs_f64(),
                });
            }
        }
        let (Gt0, mut S0, condensation_path) =
            Self::condensed_parts(flex.as_ref(), &pairs, &Layout::new(&laws));
        let z = match &rigid_modes {
            Some(R) => add_mode_penalty(&Gt0, R, &mut S0),
            None => 0.0,
        };
        let kept = keep_independent_rows(&pairs, &laws, Gt0, S0)?;
        let mut rigid = None;
        let condensed = match (&rigid_modes, pairs.is_empty()) {
            (Some(R), true) if R.ncols() > 0 => {
                return Err(ContactError::Singular(
                    "free rigid-body modes and no contact pair to hold them".into(),
                ))
            }
            (_, true) => None,
            (Some(R), false) if R.ncols() > 0 => {
                let (removal, condensed) = remove_rigid_modes(&kept, R, z)?;
                rigid = Some(removal);
                Some(condensed)
            }
            (_, false) => Some(match kept.S_inv {
                Some(S_inv) => CondensedFlexibility::from_faer_inverse(kept.forms, S_inv),
                None => CondensedFlexibility::with_forms(kept.forms, &kept.S)?,
            }),
        };
        Ok(Self {
            flex,
            pairs,
            tangential_dropped: kept.tangential_dropped,
            Gt: kept.Gt,
            condensation_path,
            condensed,
            rigid,
            free: None,
            setup_seconds: started.elapsed().as_secs_f64(),
        })
    }

    /// Frees `m` rigid motions held by the contact (translations or small
    /// rotations: only their columns of `W` matter): `pair_rows[p]` are
    /// pair `p`'s `[normal, tangential]` gap derivatives in them
    /// (`crate::contact::free_rigid`). An error when the pairs do not hold
    /// every one of them.
    pub fn with_free_translations(
        mut self,
        pair_rows: Vec<[Vec<f64>; 2]>,
    ) -> Result<Self, ContactError> {
        let freed =
            FreeTranslations::eliminate(self.condensed.as_ref(), self.pairs.len(), pair_rows)?;
        if let Some((free, condensed)) = freed {
            self.condensed = Some(condensed);
            self.free = Some(free);
        }
        Ok(self)
    }

    /// Number of free rigid translations.
    pub fn free_translations(&self) -> usize {
        self.free.as_ref().map_or(0, FreeTranslations::len)
    }

    /// `G^T` (sparse) and `S` for the given layout, with the path `S`
    /// took.
    fn condensed_parts(
        flex: &dyn Flexibility,
        pairs: &[PairRows],
        layout: &Layout,
    ) -> (SparseColumns, DMatrix<f64>, CondensationPath) {
        let nc = layout.components();
        let Gt = g_columns(pairs, layout);
        if nc == 0 {
            return (Gt, DMatrix::zeros(0, 0), CondensationPath::None);
        }
        let (S, path) = flex.flexibility_of(&Gt);
        (Gt, S, path)
    }

    /// `G x` for a vector over the unknowns.
    pub(crate) fn g_times(&self, x: &nalgebra::DVector<f64>) -> nalgebra::DVector<f64> {
        nalgebra::DVector::from_iterator(
            self.Gt.len(),
            self.Gt
                .iter()
                .map(|c| c.iter().map(|&(d, v)| v * x[d]).sum()),
        )
    }

    /// `G^T f` over the unknowns.
    pub(crate) fn gt_times(&self, f: &nalgebra::DVector<f64>) -> nalgebra::DVector<f64> {
        let mut out = nalgebra::DVector::zeros(self.ndof());
        for (c, col) in self.Gt.iter().enumerate() {
            for &(d, v) in col {
                out[d] += v * f[c];
            }
        }
        out
    }

    /// Pairs whose tangential component was dropped because the supports
    /// (or other pairs) already determine their slip; they keep only their
    /// normal row and carry no shear.
    pub fn tangential_dropped(&self) -> &[usize] {
        &self.tangential_dropped
    }

    /// Number of unknowns.
    pub fn ndof(&self) -> usize {
        self.flex.ndof()
    }

    /// The pairs.
    pub fn pairs(&self) -> &[PairRows] {
        &self.pairs
    }

    /// LCP rows per solve (0 without contact).
    pub fn lcp_rows(&self) -> usize {
        self.condensed.as_ref().map_or(0, |c| c.layout().rows())
    }

    /// The layout of components and rows, if there is contact.
    pub fn layout(&self) -> Option<&Layout> {
        self.condensed.as_ref().map(|c| c.layout())
    }
}

/// The sparse columns of `G^T` in `layout`.
fn g_columns(pairs: &[PairRows], layout: &Layout) -> SparseColumns {
    let mut Gt: SparseColumns = vec![Vec::new(); layout.components()];
    for (p, pr) in pairs.iter().enumerate() {
        let c0 = layout.comp_offset[p];
        add_entries(&mut Gt[c0], &pr.normal);
        if layout.forms[p] == PairForm::Full {
            add_entries(&mut Gt[c0 + 1], &pr.tangential);
        }
    }
    Gt
}

/// The forms of the pairs with the tangential components that the supports
/// fix dropped (see [`keep_independent_rows`]), and those pairs.
fn tangential_fixed_dropped(
    pairs: &[PairRows],
    laws: &[InterfaceLaw],
) -> (Vec<PairForm>, Vec<usize>) {
    let mut forms: Vec<PairForm> = laws.iter().map(|l| l.form()).collect();
    let mut dropped = Vec::new();
    for (p, pr) in pairs.iter().enumerate() {
        if pr.tangential_fixed() && forms[p] == PairForm::Full {
            forms[p] = PairForm::NormalOnly;
            dropped.push(p);
        }
    }
    (forms, dropped)
}

/// `S^-1` as the flexibility gives it without forming `S`
/// ([`Flexibility::condensed_inverse`]: from the Schur complement of `K` on
/// the contact unknowns, or from a QL factorisation of `L_tt^-1 G_c^T`),
/// for at least [`FAST_INDEPENDENCE_MIN`] components that are independent
/// beyond doubt (the bound of [`independence::sure_inverse`], with `D = diag(S)` from
/// `L_tt^-1 G_c^T`), and the path it took. `None` sends the caller to the
/// general path, which forms `S` and decides the components by the pivoted
/// elimination.
fn condensed_by_factor(
    flex: &dyn Flexibility,
    pairs: &[PairRows],
    laws: &[InterfaceLaw],
) -> Option<(
    SparseColumns,
    Vec<usize>,
    CondensedFlexibility,
    CondensationPath,
)> {
    let (forms, dropped) = tangential_fixed_dropped(pairs, laws);
    let layout = Layout::from_forms(forms);
    if layout.components() < FAST_INDEPENDENCE_MIN {
        return None;
    }
    let Gt = g_columns(pairs, &layout);
    let inverse = flex.condensed_inverse(&Gt)?;
    if inverse.norm * 4.0 * DEPENDENT_PIVOT_RTOL > 1.0 {
        return None;
    }
    let path = if inverse.schur {
        CondensationPath::TrailingBlockSchur
    } else {
        CondensationPath::TrailingBlockQl
    };
    let condensed = CondensedFlexibility::from_faer_inverse(layout.forms, inverse.s_inv);
    Some((Gt, dropped, condensed, path))
}

/// Adds `entries` to a sparse column, merging repeated unknowns; keeps it
/// sorted by unknown.
fn add_entries(col: &mut Vec<(usize, f64)>, entries: &[(usize, f64)]) {
    for &(i, v) in entries {
        match col.binary_search_by_key(&i, |e| e.0) {
            Ok(k) => col[k].1 += v,
            Err(k) => col.insert(k, (i, v)),
        }
    }
}

/// Checks that every pair's rows address existing unknowns and its gap is
/// finite.
fn check_rows(pairs: &[PairRows], n: usize) -> Result<(), ContactError> {
    for (p, pr) in pairs.iter().enumerate() {
        pr.law.validate()?;
        if let Some(&(i, _)) = pr
            .normal
            .iter()
            .chain(&pr.tangential)
            .chain(pr.held_slip.iter().flatten())
            .find(|(i, _)| *i >= n)
        {
            return Err(ContactError::InvalidInput(format!(
                "pair {p}: dof {i} out of range (n = {n})"
            )));
        }
        if !pr.gap0.is_finite() {
            return Err(ContactError::InvalidInput(format!(
                "pair {p}: non-finite gap"
            )));
        }
    }
    Ok(())
}

/// With free rigid-body modes, `S_perp = G F_perp G^T` may be singular
/// (`F_perp` is blind to `D R`). Adding `z (G R)(G R)^T` changes neither the
/// pair forces, which satisfy `(G R)^T f = -R^T F`, nor anything but the
/// modes' amplitude, corrected by `-z R^T F` (see the driver). Returns `z`.
fn add_mode_penalty(Gt: &SparseColumns, R: &DMatrix<f64>, S: &mut DMatrix<f64>) -> f64 {
    if R.ncols() == 0 || S.nrows() == 0 {
        return 0.0;
    }
    let GR = transpose_times(Gt, R);
    let GRGRt = &GR * GR.transpose();
    let g = GRGRt.diagonal().max();
    if g <= 0.0 {
        return 0.0;
    }
    let z = S.diagonal().max().max(f64::MIN_POSITIVE) / g;
    *S += GRGRt * z;
    z
}

/// The components that stay in the LCP, with `G^T` and `S` restricted to
/// them.
struct KeptRows {
    forms: Vec<PairForm>,
    tangential_dropped: Vec<usize>,
    Gt: SparseColumns,
    S: DMatrix<f64>,
    /// `S^-1`, where the independence test computed it.
    S_inv: Option<DMatrix<f64>>,
}

/// Drops tangential components that the supports (or the other pairs)
/// already determine, e.g. a pair on a symmetry line with `u_x` fixed: they
/// make `S` singular. Such a pair keeps its normal row only.
fn keep_independent_rows(
    pairs: &[PairRows],
    laws: &[InterfaceLaw],
    Gt0: SparseColumns,
    S0: DMatrix<f64>,
) -> Result<KeptRows, ContactError> {
    let (mut forms, mut tangential_dropped) = tangential_fixed_dropped(pairs, laws);
    let layout = Layout::from_forms(forms.clone());
    if layout.components() == 0 {
        return Ok(KeptRows {
            forms,
            tangential_dropped,
            Gt: Gt0,
            S: S0,
            S_inv: None,
        });
    }
    let layout0 = Layout::new(laws);
    // Columns of the full layout that remain.
    let mut cols0 = Vec::new();
    for p in 0..pairs.len() {
        cols0.push(layout0.comp_offset[p]);
        if forms[p] == PairForm::Full {
            cols0.push(layout0.comp_offset[p] + 1);
        }
    }
    let S = principal_submatrix(S0, &cols0);
    let (keep, S_inv) = independent_components(&S, &layout)?;
    let Gt: SparseColumns = cols0.iter().map(|&c| Gt0[c].clone()).collect();
    let mut cols = Vec::new();
    for p in 0..pairs.len() {
        let c0 = layout.comp_offset[p];
        cols.push(c0);
        if forms[p] == PairForm::Full {
            if keep[c0 + 1] {
                cols.push(c0 + 1);
            } else {
                forms[p] = PairForm::NormalOnly;
                tangential_dropped.push(p);
            }
        }
    }
    tangential_dropped.sort_unstable();
    let S_inv = S_inv.filter(|_| cols.len() == S.nrows());
    Ok(KeptRows {
        forms,
        tangential_dropped,
        Gt: cols.iter().map(|&c| Gt[c].clone()).collect(),
        S: principal_submatrix(S, &cols),
        S_inv,
    })
}

/// The rows and columns `cols` (ascending) of `S`: `S` itself when they
/// are all of them.
fn principal_submatrix(S: DMatrix<f64>, cols: &[usize]) -> DMatrix<f64> {
    if cols.len() == S.nrows() {
        return S;
    }
    DMatrix::from_fn(cols.len(), cols.len(), |i, j| S[(cols[i], cols[j])])
}

/// Removes the free rigid-body modes `R` exactly (see
/// [`ContactModel::with_rigid_modes`]): `S^-1 = S_perp^-1 - H Y^-1 H^T`.
fn remove_rigid_modes(
    kept: &KeptRows,
    R: &DMatrix<f64>,
    z: f64,
) -> Result<(RigidRemoval, CondensedFlexibility), ContactError> {
    let perp = match &kept.S_inv {
        Some(S_inv) => CondensedFlexibility::from_faer_inverse(kept.forms.clone(), S_inv.clone()),
        None => CondensedFlexibility::with_forms(kept.forms.clone(), &kept.S)?,
    };
    let GR = transpose_times(&kept.Gt, R);
    let H = perp.S_inv() * &GR;
    let Y = GR.transpose() * &H;
    let Yinv = Cholesky::new((&Y + Y.transpose()) * 0.5)
        .ok_or_else(|| {
            ContactError::Singular(
                "the contact pairs do not hold the free rigid-body modes of a suspended body"
                    .into(),
            )
        })?
        .inverse();
    let S_inv = perp.S_inv() - &H * &Yinv * H.transpose();
    let condensed = CondensedFlexibility::from_inverse(kept.forms.clone(), &S_inv)?;
    Ok((
        RigidRemoval {
            R: R.clone(),
            H,
            Yinv,
            z,
        },
        condensed,
    ))
}

mod independence;
use independence::independent_components;
#[cfg(test)]
pub(crate) use independence::sure_inverse;
pub use independence::{DEPENDENT_PIVOT_RTOL, FAST_INDEPENDENCE_MIN};
