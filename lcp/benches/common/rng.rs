//! The benches' random numbers: SplitMix64 (Steele, Lea and Flood 2014),
//! small, seeded, no dependency; shared by `pivoting` and `accuracy_cost`
//! (`#[path]`), so that both draw the same problems from the same seeds.

use nalgebra::{DMatrix, DVector};

pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    /// An n x n matrix of entries uniform in [-1, 1).
    pub fn matrix(&mut self, n: usize) -> DMatrix<f64> {
        DMatrix::from_fn(n, n, |_, _| self.range(-1.0, 1.0))
    }
    /// A planted solution of size n: a random half of the indices active
    /// (`z*_i` in [0.5, 1.5), `w*_i = 0`), the other half inactive
    /// (`z*_i = 0`, `w*_i` in [0.5, 1.5)); `q = w* - M z*` then makes
    /// `z*` the solution of LCP(q, M).
    pub fn planted_half(&mut self, n: usize) -> (DVector<f64>, DVector<f64>) {
        let mut idx: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            let j = (self.next_u64() % (i as u64 + 1)) as usize;
            idx.swap(i, j);
        }
        let mut z = DVector::zeros(n);
        let mut w = DVector::zeros(n);
        for (k, &i) in idx.iter().enumerate() {
            if k < n / 2 {
                z[i] = self.range(0.5, 1.5);
            } else {
                w[i] = self.range(0.5, 1.5);
            }
        }
        (z, w)
    }
}
