//! Problem generators shared by the lcp tests: proptest strategies for the
//! P-matrix families, and problems with a planted solution.
#![allow(dead_code)]

use lcpsolve::Lcp;
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;

/// The default number of proptest cases, overridden by `PROPTEST_CASES`.
pub fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// The P-matrix families of the property tests.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// Symmetric positive definite: `A A^T / n + delta I`.
    Spd,
    /// Nonsymmetric positive definite: SPD plus a skew-symmetric part.
    NonsymmetricPd,
    /// A permuted unit lower-triangular matrix with large off-diagonal
    /// entries (Murty's kind): a P-matrix whose symmetric part is indefinite.
    TriangularP,
    /// Positive diagonal, strictly diagonally dominant rows, strongly
    /// nonsymmetric: a P-matrix, often not positive definite.
    DominantP,
}

fn entries(len: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-1.0f64..1.0, len)
}

/// Builds M of `family` from raw entries in [-1, 1] (`2 n^2 + n` of them).
pub fn build_matrix(family: Family, n: usize, raw: &[f64], perm_seed: u64) -> DMatrix<f64> {
    let a = DMatrix::from_row_slice(n, n, &raw[..n * n]);
    let b = DMatrix::from_row_slice(n, n, &raw[n * n..2 * n * n]);
    match family {
        Family::Spd => &a * a.transpose() / n as f64 + DMatrix::identity(n, n) * 0.1,
        Family::NonsymmetricPd => {
            &a * a.transpose() / n as f64 + DMatrix::identity(n, n) * 0.1 + (&b - b.transpose())
        }
        Family::TriangularP => {
            let mut t = DMatrix::identity(n, n);
            for i in 0..n {
                for j in 0..i {
                    // Entries ~ 4 / sqrt(n): the symmetric part stays
                    // indefinite while cond(M) stays moderate.
                    t[(i, j)] = 4.0 * b[(i, j)] * (4.0 / n.max(4) as f64).sqrt();
                }
            }
            // A permutation similarity keeps the P-property.
            let mut perm: Vec<usize> = (0..n).collect();
            let mut s = perm_seed | 1;
            for i in (1..n).rev() {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                perm.swap(i, (s % (i as u64 + 1)) as usize);
            }
            DMatrix::from_fn(n, n, |i, j| t[(perm[i], perm[j])])
        }
        Family::DominantP => {
            let mut m = DMatrix::from_fn(n, n, |i, j| {
                if j > i {
                    3.0 * a[(i, j)]
                } else {
                    0.3 * a[(i, j)]
                }
            });
            for i in 0..n {
                let off: f64 = (0..n).filter(|&j| j != i).map(|j| m[(i, j)].abs()).sum();
                m[(i, i)] = off + 0.1 + raw[2 * n * n + i].abs();
            }
            m
        }
    }
}

/// A P-matrix problem of `family` with q of mixed signs (about half the
/// constraints active), for n in `dims`.
pub fn p_problem(
    family: Family,
    dims: std::ops::RangeInclusive<usize>,
) -> impl Strategy<Value = Lcp> {
    dims.prop_flat_map(move |n| {
        (entries(2 * n * n + n), entries(n), any::<u64>()).prop_map(move |(raw, q, seed)| {
            let m = build_matrix(family, n, &raw, seed);
            Lcp::new(m, DVector::from_vec(q)).expect("generated data are finite")
        })
    })
}

/// The 2-norm condition number.
pub fn condition(m: &DMatrix<f64>) -> f64 {
    let sv = m.clone().svd(false, false).singular_values;
    sv.max() / sv.min()
}

/// A small deterministic RNG (xorshift64*) for non-proptest generators.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed.max(1))
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// Uniform in [-1, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// A random orthogonal matrix (QR of a random matrix).
pub fn random_orthogonal(n: usize, rng: &mut Rng) -> DMatrix<f64> {
    let a = DMatrix::from_fn(n, n, |_, _| rng.uniform());
    a.qr().q()
}

/// SPD `Q diag(lambda) Q^T` with eigenvalues log-spaced from `1 / cond` to 1.
pub fn spd_with_condition(n: usize, cond: f64, rng: &mut Rng) -> DMatrix<f64> {
    let q = random_orthogonal(n, rng);
    let lambda = DVector::from_fn(n, |i, _| {
        let t = if n > 1 {
            i as f64 / (n - 1) as f64
        } else {
            0.0
        };
        cond.powf(-t)
    });
    let m = &q * DMatrix::from_diagonal(&lambda) * q.transpose();
    (&m + m.transpose()) * 0.5
}

/// `q = w* - M z*` for a planted complementary pair: about half the
/// indices have `z*_i` in (0.5, 1.5), the others `w*_i` in (0.5, 1.5).
pub fn planted(m: DMatrix<f64>, rng: &mut Rng) -> (Lcp, DVector<f64>) {
    let n = m.nrows();
    let mut z = DVector::zeros(n);
    let mut w = DVector::zeros(n);
    for i in 0..n {
        let v = 1.0 + 0.5 * rng.uniform();
        if rng.next_u64().is_multiple_of(2) {
            z[i] = v;
        } else {
            w[i] = v;
        }
    }
    let q = &w - &m * &z;
    (Lcp::new(m, q).unwrap(), z)
}
