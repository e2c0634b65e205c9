//! The Cholesky factor of the contact flexibility `S = G K^-1 G^T = Y^T Y`
//! (Eq. 4.23; `Y = L_tt^-1 G_c^T` from the factor's trailing block, see
//! [`super::FactorizedStiffness::condensed_flexibility`]) taken from `Y`
//! itself, without forming `S`.
//!
//! With the columns of `Y` sorted by their first nonzero row (`lead`), `Y`
//! is a staircase. Where every column reaches at most a few rows above the
//! diagonal of its bottom square (`lead[j] >= m - nc + j - few`: a contact
//! node's two unknowns per pair, as against a rigid master), an orthogonal
//! `Q` with `Y = Q [0; L]`, `L` lower triangular (`nc x nc`), costs
//! `O(nc^2 few)` by Householder reflections over those few rows (the QL
//! factorisation), and `S = L^T L`. Forming `Y^T Y` and factorising it would
//! cost `nc^2 m / 3 + nc^3 / 3`, and squares `Y`'s condition number.

use faer::reborrow::ReborrowMut;
use faer::{Mat, MatMut};
use nalgebra::DMatrix;
use rayon::prelude::*;

/// Columns whose reflections are formed together and then applied to the
/// columns before them in one pass over each (so each column segment is
/// read once per panel, not once per reflection).
const PANEL: usize = 32;

/// The QL path is taken when its reflections cost at most this fraction of
/// the flops of `Y^T Y` and the Cholesky of `S` (they run at a fraction of
/// the product's speed: short vectors, one column at a time).
const QL_COST_FRACTION: f64 = 0.05;

/// `S^-1` for the contact components (in their order, exactly symmetric)
/// with `norm = ||A^-1||_inf` of the unit-diagonal `A = D^-1/2 S D^-1/2`
/// (`D = diag(S)`): an upper bound on `1 / lambda_min(A)`.
#[derive(Debug, Clone)]
pub struct CondensedInverse {
    /// `S^-1`.
    pub s_inv: DMatrix<f64>,
    /// `||A^-1||_inf`.
    pub norm: f64,
    /// Whether it came from the Schur complement of `K` on the contact
    /// unknowns (`crate::mechanics::solve`'s `schur_inverse`), not from the
    /// QL factor of `S`.
    pub schur: bool,
}

/// `S = P^T L^T L P` for the contact components: `L` lower triangular in
/// the sorted order `order` (`order[k]` the component at position `k`).
pub struct CondensedFactor {
    order: Vec<usize>,
    l: Mat<f64>,
}

/// Whether the QL of the staircase `lead` (`m` rows, columns sorted by
/// `lead`) is cheap beside forming and factorising `Y^T Y`; `false` too when
/// a column starts below its diagonal (its factor would have a structural
/// zero there: dependent components, which the general path diagnoses).
pub(crate) fn ql_pays(lead: &[usize], m: usize) -> bool {
    let nc = lead.len();
    if nc == 0 || m < nc {
        return false;
    }
    let off = m - nc;
    let mut ql = 0.0;
    for (j, &a) in lead.iter().enumerate() {
        if a > off + j {
            return false;
        }
        ql += 4.0 * (off + j + 1 - a) as f64 * (j + 1) as f64;
    }
    let product: f64 = lead
        .iter()
        .enumerate()
        .map(|(j, &a)| 2.0 * (j + 1) as f64 * (m - a) as f64)
        .sum();
    let cholesky = (nc as f64).powi(3) / 3.0;
    ql <= QL_COST_FRACTION * (product + cholesky)
}

/// The reflection `H = I - beta v v^T` that maps `x` onto a multiple of its
/// last unit vector; `x` becomes `H x` (zeros, then that multiple), `v` is
/// returned with `beta`.
fn reflect_to_last(x: &mut [f64]) -> (Vec<f64>, f64) {
    let n = x.len();
    let last = x[n - 1];
    let sigma = x.iter().map(|v| v * v).sum::<f64>().sqrt();
    if sigma == 0.0 || n == 1 {
        return (vec![0.0; n], 0.0);
    }
    let alpha = if last >= 0.0 { -sigma } else { sigma };
    let mut v = x.to_vec();
    v[n - 1] -= alpha;
    let vv: f64 = v.iter().map(|a| a * a).sum();
    let beta = if vv > 0.0 { 2.0 / vv } else { 0.0 };
    x.iter_mut().for_each(|a| *a = 0.0);
    x[n - 1] = alpha;
    (v, beta)
}

/// `s -= beta v (v^T s)`.
fn apply(s: &mut [f64], v: &[f64], beta: f64) {
    let w = beta * v.iter().zip(s.iter()).map(|(a, b)| a * b).sum::<f64>();
    if w != 0.0 {
        s.iter_mut().zip(v).for_each(|(a, b)| *a -= w * b);
    }
}

fn column<'a>(y: &'a mut MatMut<'_, f64>, j: usize) -> &'a mut [f64] {
    y.rb_mut()
        .col_mut(j)
        .try_as_col_major_mut()
        .expect("contiguous column")
        .as_slice_mut()
}

/// The QL factorisation of the staircase `y` (`m x nc`, column `j` zero
/// above row `lead[j]`, `lead` ascending, [`ql_pays`] true) in place: on
/// return its bottom `nc` rows hold `L` (lower triangular) and the rows
/// above are zero, `y_in = Q y_out`.
fn staircase_ql(mut y: MatMut<'_, f64>, lead: &[usize]) {
    let (m, nc) = (y.nrows(), y.ncols());
    let off = m - nc;
    let mut hi = nc;
    while hi > 0 {
        let lo = hi.saturating_sub(PANEL);
        // The panel's reflections, last column first, each over the rows
        // `[lead[j], off + j]` of column `j`: within `[r0, r1)`.
        let (r0, r1) = (lead[lo], off + hi);
        let mut reflections: Vec<(usize, Vec<f64>, f64)> = Vec::with_capacity(hi - lo);
        for j in (lo..hi).rev() {
            let (a, t) = (lead[j], off + j);
            let (v, beta) = reflect_to_last(&mut column(&mut y, j)[a..=t]);
            for k in lo..j {
                apply(&mut column(&mut y, k)[a..=t], &v, beta);
            }
            reflections.push((a, v, beta));
        }
        // Every column before the panel is nonzero from its own lead,
        // at or above `r0`: apply the panel's reflections in order.
        y.rb_mut()
            .subcols_mut(0, lo)
            .par_col_chunks_mut(64)
            .for_each(|mut chunk| {
                for k in 0..chunk.ncols() {
                    let seg = &mut column(&mut chunk, k)[r0..r1];
                    for (a, v, beta) in &reflections {
                        let a = a - r0;
                        apply(&mut seg[a..a + v.len()], v, *beta);
                    }
                }
            });
        hi = lo;
    }
}

impl CondensedFactor {
    /// From `y = L_tt^-1 G_c^T` with its columns sorted (`order`, `lead`
    /// as in [`staircase_ql`]): the QL factorisation, in place.
    pub(crate) fn from_staircase(mut y: Mat<f64>, order: Vec<usize>, lead: &[usize]) -> Self {
        let (m, nc) = (y.nrows(), y.ncols());
        staircase_ql(y.as_mut(), lead);
        let l = y.as_ref().subrows(m - nc, nc).to_owned();
        Self { order, l }
    }

    /// Number of components.
    pub fn len(&self) -> usize {
        self.order.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.order.is_empty()
    }

    /// `S^-1` in the components' order, exactly symmetric, with
    /// `||A^-1||_inf` of the unit-diagonal `A = D^-1/2 S D^-1/2`
    /// (`D = diag(S)`, the squared column norms of `L`): an upper bound on
    /// `1 / lambda_min(A)`. `None` when `L` has a zero or non-finite
    /// diagonal entry.
    ///
    /// With `J` the reversal, `J S J = C C^T` with `C = J L^T J` lower
    /// triangular: faer's inverse from a Cholesky factor gives
    /// `(J S J)^-1`.
    pub fn inverse(&self) -> Option<(DMatrix<f64>, f64)> {
        let nc = self.len();
        let l = &self.l;
        if (0..nc).any(|i| !(l[(i, i)].is_finite() && l[(i, i)] != 0.0)) {
            return None;
        }
        let d: Vec<f64> = (0..nc)
            .map(|j| l.col_as_slice(j)[j..].iter().map(|v| v * v).sum())
            .collect();
        let mut c = Mat::<f64>::zeros(nc, nc);
        for_lower_tiles(nc, |i, j| c[(i, j)] = l[(nc - 1 - j, nc - 1 - i)]);
        let par = faer::get_global_parallelism();
        let mut inv = Mat::<f64>::zeros(nc, nc);
        {
            use faer::dyn_stack::{MemBuffer, MemStack};
            let mut mem = MemBuffer::new(faer::linalg::cholesky::llt::inverse::inverse_scratch::<
                f64,
            >(nc, par));
            faer::linalg::cholesky::llt::inverse::inverse(
                inv.as_mut(),
                c.as_ref(),
                par,
                MemStack::new(&mut mem),
            );
        }
        drop(c);
        // `S^-1` sorted at `(a, b)` is `inv` at `(nc-1-a, nc-1-b)`, whose
        // lower triangle holds `a <= b`, mirrored.
        scatter_with_bound(&self.order, &d, |a, b| {
            let (i, j) = (nc - 1 - a, nc - 1 - b);
            inv[(i.max(j), i.min(j))]
        })
    }

    /// `S` in the components' order (`L^T L`, exactly symmetric).
    pub fn flexibility(&self) -> DMatrix<f64> {
        let nc = self.len();
        let par = faer::get_global_parallelism();
        let mut s = Mat::<f64>::zeros(nc, nc);
        faer::linalg::matmul::triangular::matmul(
            s.as_mut(),
            faer::linalg::matmul::triangular::BlockStructure::TriangularLower,
            faer::Accum::Replace,
            self.l.transpose(),
            faer::linalg::matmul::triangular::BlockStructure::TriangularUpper,
            self.l.as_ref(),
            faer::linalg::matmul::triangular::BlockStructure::TriangularLower,
            1.0,
            par,
        );
        let mut out = DMatrix::<f64>::zeros(nc, nc);
        for_lower_tiles(nc, |i, j| {
            let (ci, cj) = (self.order[i], self.order[j]);
            out[(ci, cj)] = s[(i, j)];
            out[(cj, ci)] = s[(i, j)];
        });
        out
    }
}

/// `S^-1` in the components' order from its sorted entries, with
/// `||A^-1||_inf` of the unit-diagonal `A` (`d = diag(S)` sorted):
/// `value(a, b)` is the (symmetric) entry at sorted position `(a, b)`,
/// written at `(order[a], order[b])`. Tiles of 64 sorted columns on both
/// threads, each tile's entries read by tiles of rows (a value read with
/// its mirror stays in cache). `None` where the bound is not finite or
/// `order` is not a permutation.
pub(crate) fn scatter_with_bound(
    order: &[usize],
    d: &[f64],
    value: impl Fn(usize, usize) -> f64 + Sync,
) -> Option<(DMatrix<f64>, f64)> {
    use rayon::prelude::*;
    const TILE: usize = 64;
    let nc = order.len();
    let mut out = DMatrix::<f64>::zeros(nc, nc);
    if nc == 0 {
        return Some((out, 0.0));
    }
    let mut by_sorted: Vec<Option<&mut [f64]>> = (0..nc).map(|_| None).collect();
    let mut position = vec![nc; nc];
    for (b, &c) in order.iter().enumerate() {
        *position.get_mut(c)? = b;
    }
    for (c, col) in out.as_mut_slice().chunks_mut(nc).enumerate() {
        by_sorted[*position.get(c).filter(|&&b| b < nc)?] = Some(col);
    }
    let mut sorted: Vec<&mut [f64]> = by_sorted.into_iter().collect::<Option<_>>()?;
    let norm = sorted
        .par_chunks_mut(TILE)
        .enumerate()
        .map(|(tile, cols)| {
            let b0 = tile * TILE;
            let mut sums = vec![0.0; cols.len()];
            for a0 in (0..nc).step_by(TILE) {
                for (bb, col) in cols.iter_mut().enumerate() {
                    let b = b0 + bb;
                    for a in a0..(a0 + TILE).min(nc) {
                        let v = value(a, b);
                        col[order[a]] = v;
                        sums[bb] += (d[a] * d[b]).sqrt() * v.abs();
                    }
                }
            }
            sums.into_iter().fold(0.0, f64::max)
        })
        .reduce(|| 0.0, f64::max);
    norm.is_finite().then_some((out, norm))
}

/// Calls `f(i, j)` for every `i >= j` of an `n x n` matrix, tile by tile
/// (a matrix read or written with its transpose stays in cache).
pub(crate) fn for_lower_tiles(n: usize, mut f: impl FnMut(usize, usize)) {
    const TILE: usize = 64;
    for j0 in (0..n).step_by(TILE) {
        for i0 in (j0..n).step_by(TILE) {
            for j in j0..(j0 + TILE).min(n) {
                for i in i0.max(j)..(i0 + TILE).min(n) {
                    f(i, j);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A staircase `Y` (`m = nc + 3` rows, column `j` nonzero from row
    /// `j + 1` on, as pairs on the nodes of a rigid master give), scrambled
    /// component order.
    fn staircase(nc: usize) -> (Mat<f64>, Vec<usize>, Vec<usize>) {
        let m = nc + 3;
        let lead: Vec<usize> = (0..nc).map(|j| (j + 1).min(m - 1)).collect();
        let y = Mat::<f64>::from_fn(m, nc, |i, j| {
            if i < lead[j] {
                0.0
            } else {
                let x = ((i * 37 + j * 101) % 53) as f64 / 53.0 - 0.5;
                if i == lead[j] + 1 {
                    2.0 + x
                } else {
                    x / (1.0 + (i - lead[j]) as f64)
                }
            }
        });
        let order: Vec<usize> = (0..nc).map(|k| (k * 7) % nc).collect();
        (y, order, lead)
    }

    #[test]
    fn the_ql_factor_gives_y_transpose_y_and_its_inverse() {
        let nc = 97; // coprime with the scrambling's 7
        let (y, order, lead) = staircase(nc);
        let yn = DMatrix::from_fn(y.nrows(), nc, |i, j| y[(i, j)]);
        let s_sorted = yn.transpose() * &yn;
        // `S` in the components' order: component `order[k]` is column `k`.
        let mut s = DMatrix::zeros(nc, nc);
        for a in 0..nc {
            for b in 0..nc {
                s[(order[a], order[b])] = s_sorted[(a, b)];
            }
        }
        let factor = CondensedFactor::from_staircase(y, order, &lead);
        let scale = s.amax();
        let diff = (factor.flexibility() - &s).amax() / scale;
        assert!(diff < 1e-13, "L^T L against Y^T Y: {diff:e}");
        let (inv, norm) = factor.inverse().expect("positive definite");
        assert_eq!(inv, inv.transpose());
        let residual = (&s * &inv - DMatrix::identity(nc, nc)).amax();
        assert!(residual < 1e-11, "S S^-1 - I: {residual:e}");
        // The bound: ||A^-1||_inf >= 1 / lambda_min(A) of the unit-diagonal A.
        let d: Vec<f64> = (0..nc).map(|i| s[(i, i)].sqrt()).collect();
        let a = DMatrix::from_fn(nc, nc, |i, j| s[(i, j)] / (d[i] * d[j]));
        let lambda_min = a.symmetric_eigenvalues().min();
        assert!(norm * lambda_min >= 1.0 - 1e-9, "{norm} x {lambda_min}");
    }

    #[test]
    fn a_column_below_its_diagonal_or_a_steep_staircase_is_not_taken() {
        // A column starting below its bottom square's diagonal.
        assert!(!ql_pays(&[0, 1, 5, 5], 6));
        // Columns spread over twice as many rows (two bodies' unknowns).
        let lead: Vec<usize> = (0..2000usize).map(|j| 2 * j).collect();
        assert!(!ql_pays(&lead, 4000));
        // A rigid master's nodes: a few rows above the diagonal.
        let lead: Vec<usize> = (0..2000usize).map(|j| j.saturating_sub(2)).collect();
        assert!(ql_pays(&lead, 2003));
    }
}
