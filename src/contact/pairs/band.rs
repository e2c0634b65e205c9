//! Symmetric positive definite banded matrices and their Cholesky factor,
//! `O(n w^2)` for `n` unknowns and half-bandwidth `w`: the contact pairs'
//! systems along an edge couple only neighbouring nodes (the slave mass
//! matrix of the dual pairs, the master correction's reduced system).

/// A symmetric banded matrix, its lower band stored row by row
/// (`entries[i * (w + 1) + d] = S[i][i - d]`).
pub(super) struct Band {
    n: usize,
    width: usize,
    entries: Vec<f64>,
}

/// The Cholesky factor `L` of a [`Band`] (`S = L L^T`), in the same storage.
pub(super) struct BandCholesky(Band);

impl Band {
    /// The zero matrix of `n` unknowns and half-bandwidth `width`.
    pub(super) fn zeros(n: usize, width: usize) -> Self {
        Band {
            n,
            width,
            entries: vec![0.0; n * (width + 1)],
        }
    }

    fn at(&self, i: usize, j: usize) -> usize {
        i * (self.width + 1) + (i - j)
    }

    /// Adds `v` to `S[i][j]` (and so to `S[j][i]`), `j <= i <= j + width`.
    pub(super) fn add(&mut self, i: usize, j: usize, v: f64) {
        let at = self.at(i, j);
        self.entries[at] += v;
    }

    /// The Cholesky factor; `None` where a pivot is not above `pivot_rtol`
    /// times its diagonal entry (not positive definite, or singular to
    /// that tolerance).
    pub(super) fn cholesky(mut self, pivot_rtol: f64) -> Option<BandCholesky> {
        let w = self.width;
        for i in 0..self.n {
            let first = i.saturating_sub(w);
            for j in first..=i {
                let mut sum = self.entries[self.at(i, j)];
                for k in first.max(j.saturating_sub(w))..j {
                    sum -= self.entries[self.at(i, k)] * self.entries[self.at(j, k)];
                }
                if i == j {
                    let diagonal = self.entries[self.at(i, i)];
                    if sum.is_nan() || sum <= pivot_rtol * diagonal {
                        return None;
                    }
                    let at = self.at(i, i);
                    self.entries[at] = sum.sqrt();
                } else {
                    let at = self.at(i, j);
                    self.entries[at] = sum / self.entries[self.at(j, j)];
                }
            }
        }
        Some(BandCholesky(self))
    }
}

impl BandCholesky {
    /// Solves `S x = b` in place.
    pub(super) fn solve(&self, b: &mut [f64]) {
        let l = &self.0;
        let (n, w) = (l.n, l.width);
        for i in 0..n {
            let mut sum = b[i];
            for k in i.saturating_sub(w)..i {
                sum -= l.entries[l.at(i, k)] * b[k];
            }
            b[i] = sum / l.entries[l.at(i, i)];
        }
        for i in (0..n).rev() {
            let mut sum = b[i];
            for k in i + 1..n.min(i + w + 1) {
                sum -= l.entries[l.at(k, i)] * b[k];
            }
            b[i] = sum / l.entries[l.at(i, i)];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_banded_system_and_refuses_a_singular_one() {
        // The 1D Laplacian plus a shift: tridiagonal, SPD.
        let n = 9;
        let mut s = Band::zeros(n, 2);
        for i in 0..n {
            s.add(i, i, 2.5);
            if i > 0 {
                s.add(i, i - 1, -1.0);
            }
            if i > 1 {
                s.add(i, i - 2, 0.1);
            }
        }
        let x: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        let sx: Vec<f64> = (0..n)
            .map(|i| {
                let v = |j: usize| x[j];
                2.5 * v(i)
                    - if i > 0 { v(i - 1) } else { 0.0 }
                    - if i + 1 < n { v(i + 1) } else { 0.0 }
                    + 0.1
                        * (if i > 1 { v(i - 2) } else { 0.0 }
                            + if i + 2 < n { v(i + 2) } else { 0.0 })
            })
            .collect();
        let mut b = sx.clone();
        s.cholesky(1e-12).expect("SPD").solve(&mut b);
        for (a, e) in b.iter().zip(&x) {
            assert!((a - e).abs() < 1e-13, "{a} {e}");
        }
        // The pure Laplacian with free ends is singular (constants).
        let mut z = Band::zeros(4, 1);
        for i in 0..4 {
            z.add(i, i, if i == 0 || i == 3 { 1.0 } else { 2.0 });
            if i > 0 {
                z.add(i, i - 1, -1.0);
            }
        }
        assert!(z.cholesky(1e-10).is_none());
    }
}
