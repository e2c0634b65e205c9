//! The bodies' flexibility `K^-1` as the contact frontend sees it: a
//! factorised stiffness applied to many right-hand sides at once.
#![allow(non_snake_case)]

use nalgebra::{Cholesky, DMatrix, Dyn};

use crate::contact::ContactError;

/// A factorised stiffness `K` (symmetric positive definite): applies `K^-1`
/// to many right-hand sides at once. Never forms `K^-1`.
pub trait Flexibility {
    /// Number of unknowns.
    fn ndof(&self) -> usize;
    /// Overwrites every column `b` of `rhs` with `K^-1 b`.
    fn solve_in_place(&self, rhs: &mut DMatrix<f64>);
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
}
