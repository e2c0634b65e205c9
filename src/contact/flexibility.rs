//! The bodies' flexibility `K^-1` as the contact frontend sees it: a
//! factorised stiffness applied to many right-hand sides at once.
#![allow(non_snake_case)]

use nalgebra::{Cholesky, DMatrix, Dyn};

use crate::contact::ContactError;
use crate::mechanics::condensed_factor::CondensedInverse;

/// Sparse columns over the unknowns, `(unknown, value)` each (the columns
/// of `G^T`, one per traction component).
pub type SparseColumns = Vec<Vec<(usize, f64)>>;

/// How `S = G K^-1 G^T` was formed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CondensationPath {
    /// From the dense trailing block of the sparse Cholesky factor on the
    /// unknowns the contact rows touch (ordered last): one triangular solve
    /// on that block and one product, no solve per row of `G`
    /// (`FactorizedStiffness::condensed_flexibility`).
    TrailingBlock,
    /// From the same trailing block, the Cholesky factor of `S` by a QL
    /// factorisation of `L_tt^-1 G_c^T` without forming `S`
    /// ([`Flexibility::condensed_inverse`]: a single body whose contact rows
    /// touch a few unknowns each, as against a rigid master), then `S^-1`
    /// from that factor.
    TrailingBlockQl,
    /// From the same trailing block, `S^-1` straight from the Schur
    /// complement `L_tt L_tt^T` of `K` on the contact unknowns, without
    /// forming or inverting `S` ([`Flexibility::condensed_inverse`]: a
    /// single body whose contact rows read one node each).
    TrailingBlockSchur,
    /// `K^-1 G^T` by a multi-right-hand-side solve over every unknown, then
    /// `G (K^-1 G^T)`.
    MultiRhs,
    /// Some bodies one way, some the other.
    Mixed,
    /// No contact row.
    None,
}

impl CondensationPath {
    /// The name written to `summary.json`.
    pub fn name(self) -> &'static str {
        match self {
            Self::TrailingBlock => "trailing_block",
            Self::TrailingBlockQl => "trailing_block_ql",
            Self::TrailingBlockSchur => "trailing_block_schur",
            Self::MultiRhs => "multi_rhs",
            Self::Mixed => "mixed",
            Self::None => "none",
        }
    }

    /// The path of two parts together.
    pub fn and(self, other: Self) -> Self {
        match (self, other) {
            (Self::None, o) | (o, Self::None) => o,
            (a, b) if a == b => a,
            _ => Self::Mixed,
        }
    }
}

/// A factorised stiffness `K` (symmetric positive definite): applies `K^-1`
/// to many right-hand sides at once. Never forms `K^-1`.
pub trait Flexibility {
    /// Number of unknowns.
    fn ndof(&self) -> usize;
    /// Overwrites every column `b` of `rhs` with `K^-1 b`.
    fn solve_in_place(&self, rhs: &mut DMatrix<f64>);
    /// `G K^-1 G^T` for the sparse columns `gt` of `G^T`, and how it was
    /// formed. By default by [`multi_rhs_flexibility`].
    fn flexibility_of(&self, gt: &[Vec<(usize, f64)>]) -> (DMatrix<f64>, CondensationPath) {
        (multi_rhs_flexibility(self, gt), CondensationPath::MultiRhs)
    }
    /// `(G K^-1 G^T)^-1` where it comes cheaply without forming
    /// `G K^-1 G^T` ([`CondensedInverse`], from the factor's trailing block);
    /// `None` (the default) where it does not.
    fn condensed_inverse(&self, _gt: &[Vec<(usize, f64)>]) -> Option<CondensedInverse> {
        None
    }
}

/// `G K^-1 G^T` by one multi-right-hand-side solve `K^-1 G^T` (dense
/// columns over every unknown), then the sparse product with `G`.
pub fn multi_rhs_flexibility<F: Flexibility + ?Sized>(
    flex: &F,
    gt: &[Vec<(usize, f64)>],
) -> DMatrix<f64> {
    let nc = gt.len();
    if nc == 0 {
        return DMatrix::zeros(0, 0);
    }
    let mut x = dense_columns(flex.ndof(), gt);
    flex.solve_in_place(&mut x);
    DMatrix::from_fn(nc, nc, |i, j| {
        gt[i].iter().map(|&(d, v)| v * x[(d, j)]).sum()
    })
}

/// The sparse columns as a dense `n x columns` matrix.
pub fn dense_columns(n: usize, gt: &[Vec<(usize, f64)>]) -> DMatrix<f64> {
    let mut x = DMatrix::zeros(n, gt.len());
    for (c, col) in gt.iter().enumerate() {
        for &(d, v) in col {
            x[(d, c)] += v;
        }
    }
    x
}

/// `G x` for the sparse columns `gt` of `G^T`.
pub fn transpose_times(gt: &[Vec<(usize, f64)>], x: &DMatrix<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(gt.len(), x.ncols(), |i, j| {
        gt[i].iter().map(|&(d, v)| v * x[(d, j)]).sum()
    })
}

/// A dense Cholesky factorisation, for small systems and tests.
pub struct DenseFlexibility {
    chol: Cholesky<f64, Dyn>,
}

impl DenseFlexibility {
    /// Factorises a dense SPD `K`.
    pub fn new(K: DMatrix<f64>) -> Result<Self, ContactError> {
        if !K.is_square() {
            return Err(ContactError::InvalidInput("K must be square".into()));
        }
        let chol = Cholesky::new(K)
            .ok_or_else(|| ContactError::Singular("K is not positive definite".into()))?;
        Ok(Self { chol })
    }
}

impl Flexibility for DenseFlexibility {
    fn ndof(&self) -> usize {
        self.chol.l_dirty().nrows()
    }
    fn solve_in_place(&self, rhs: &mut DMatrix<f64>) {
        self.chol.solve_mut(rhs);
    }
}

/// Several bodies' factorisations side by side: `K = diag(K_i)`.
pub struct BlockFlexibility {
    blocks: Vec<(usize, Box<dyn Flexibility>)>,
    ndof: usize,
}

impl BlockFlexibility {
    /// Stacks the bodies' unknowns in the given order.
    pub fn new(parts: Vec<Box<dyn Flexibility>>) -> Self {
        let mut blocks = Vec::new();
        let mut off = 0;
        for p in parts {
            let n = p.ndof();
            blocks.push((off, p));
            off += n;
        }
        Self { blocks, ndof: off }
    }
}

impl Flexibility for BlockFlexibility {
    fn ndof(&self) -> usize {
        self.ndof
    }
    fn solve_in_place(&self, rhs: &mut DMatrix<f64>) {
        for (off, f) in &self.blocks {
            let n = f.ndof();
            let mut part = rhs.rows(*off, n).clone_owned();
            f.solve_in_place(&mut part);
            rhs.rows_mut(*off, n).copy_from(&part);
        }
    }
    /// One body's factor, where there is one body.
    fn condensed_inverse(&self, gt: &[Vec<(usize, f64)>]) -> Option<CondensedInverse> {
        match self.blocks.as_slice() {
            [(0, f)] => f.condensed_inverse(gt),
            _ => None,
        }
    }
    /// `G K^-1 G^T = sum_i G_i K_i^-1 G_i^T` over the bodies, each by its
    /// own path.
    fn flexibility_of(&self, gt: &[Vec<(usize, f64)>]) -> (DMatrix<f64>, CondensationPath) {
        let nc = gt.len();
        let mut s = DMatrix::zeros(nc, nc);
        let mut path = CondensationPath::None;
        for (off, f) in &self.blocks {
            let range = *off..*off + f.ndof();
            let mut cols = Vec::new();
            let mut local: SparseColumns = Vec::new();
            for (c, col) in gt.iter().enumerate() {
                let part: Vec<(usize, f64)> = col
                    .iter()
                    .filter(|(d, _)| range.contains(d))
                    .map(|&(d, v)| (d - off, v))
                    .collect();
                if !part.is_empty() {
                    cols.push(c);
                    local.push(part);
                }
            }
            if cols.is_empty() {
                continue;
            }
            let (sb, p) = f.flexibility_of(&local);
            path = path.and(p);
            if cols.len() == nc && self.blocks.len() == 1 {
                return (sb, path);
            }
            for (b, &cb) in cols.iter().enumerate() {
                for (a, &ca) in cols.iter().enumerate() {
                    s[(ca, cb)] += sb[(a, b)];
                }
            }
        }
        (s, path)
    }
}
