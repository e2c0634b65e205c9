//! Cheap checks on M that decide which methods are proven for it.

use serde::Serialize;

use crate::dense::Dense;
use crate::factor::has_cholesky;
use crate::scan::ColumnScan;
use crate::Lcp;

/// Entries of `M - M^T` below this times `max |M|` count as symmetric.
pub(crate) const SYMMETRY_TOLERANCE: f64 = 1e-12;
/// The symmetric part may be negative by this times `n max |M|` and still
/// count as positive semidefinite (round-off in data built by other codes).
pub(crate) const PSD_TOLERANCE: f64 = 1e-13;

/// Read access to the entries of a square matrix: a [`Dense`] matrix, or
/// a scaled view of one whose copy is never written.
pub(crate) trait Entries {
    /// The order n.
    fn order(&self) -> usize;
    /// Entry `(i, j)`.
    fn at(&self, i: usize, j: usize) -> f64;
}

impl Entries for Dense {
    fn order(&self) -> usize {
        self.nrows()
    }

    #[inline]
    fn at(&self, i: usize, j: usize) -> f64 {
        self[(i, j)]
    }
}

/// What the cheap checks found out about M.
///
/// ```
/// let p = lcpsolve::Lcp::from_rows(2, &[2.0, 1.0, 1.0, 2.0], &[-1.0, 1.0]).unwrap();
/// let c = lcpsolve::MatrixClass::of(&p);
/// assert!(c.symmetric && c.positive_definite && c.p_matrix);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct MatrixClass {
    /// `M = M^T`: entries of `M - M^T` at most `1e-12 max |M|`.
    pub symmetric: bool,
    /// `M + M^T` positive semidefinite, allowing a negative part down to
    /// `-1e-13 n max |M|` (round-off in data built by other codes).
    pub positive_semidefinite: bool,
    /// `M + M^T` positive definite with a margin: its Cholesky succeeds
    /// after shifting by `-1e-13 n max |M|`.
    pub positive_definite: bool,
    /// M is proven a P-matrix: positive definite, or positive diagonal with
    /// strict row diagonal dominance, or triangular with positive diagonal.
    pub p_matrix: bool,
    /// Every diagonal entry is >= 0 (necessary for P and for PSD).
    pub nonnegative_diagonal: bool,
}

impl MatrixClass {
    /// Classifies the problem's M in O(n^3) at most (one Cholesky).
    pub fn of(lcp: &Lcp) -> Self {
        Self::of_dense(lcp.dense())
    }

    /// Classifies `m` (square, finite) from its [`Screen`] (which must be
    /// `Screen::of(m)`): the same answer as [`MatrixClass::of_dense`]
    /// without repeating the screen's O(n^2) checks (the diagonal, the
    /// dominance, the triangular shape and the 2 x 2 minors, whose PSD test
    /// is the negation of [`indefinite_2x2`]'s); only the symmetry check
    /// and, when the screen allows PSD, the Cholesky factorisations remain.
    pub(crate) fn from_screen(m: &Dense, screen: &Screen) -> Self {
        Self::from_screen_of(m, screen, || m)
    }

    /// [`MatrixClass::from_screen`] for a matrix read through `m`, whose
    /// dense form `dense` is asked for only by the Cholesky factorisations
    /// (when the screen allows PSD).
    pub(crate) fn from_screen_of<'d, E: Entries + ?Sized>(
        m: &E,
        screen: &Screen,
        dense: impl FnOnce() -> &'d Dense,
    ) -> Self {
        let n = m.order();
        let (positive_semidefinite, positive_definite) = if screen.psd_possible {
            let d = dense();
            let shift = PSD_TOLERANCE * (n as f64) * screen.amax.max(f64::MIN_POSITIVE);
            let pd = shifted_cholesky_succeeds(d, -shift);
            let psd = pd || shifted_cholesky_succeeds(d, shift);
            (psd, pd)
        } else {
            (false, false)
        };
        Self {
            symmetric: is_symmetric_within(m, screen.amax),
            positive_semidefinite,
            positive_definite,
            p_matrix: positive_definite || screen.p_proven,
            nonnegative_diagonal: screen.nonnegative_diagonal,
        }
    }

    /// Classifies `m` (square, finite).
    pub(crate) fn of_dense(m: &Dense) -> Self {
        let n = m.nrows();
        let scale = m.amax();
        let symmetric = is_symmetric(m);
        let nonnegative_diagonal = (0..n).all(|i| m[(i, i)] >= 0.0);
        let positive_diagonal = (0..n).all(|i| m[(i, i)] > 0.0);
        let shift = PSD_TOLERANCE * (n as f64) * scale.max(f64::MIN_POSITIVE);
        let (positive_semidefinite, positive_definite) =
            if nonnegative_diagonal && !indefinite_2x2(m, shift) {
                // Definite only with a margin above round-off: an unshifted
                // Cholesky succeeds on some exactly singular matrices.
                let pd = shifted_cholesky_succeeds(m, -shift);
                let psd = pd || shifted_cholesky_succeeds(m, shift);
                (psd, pd)
            } else {
                (false, false)
            };
        let dominant = positive_diagonal && diagonally_dominant(m);
        let triangular = positive_diagonal && is_triangular(m);
        Self {
            symmetric,
            positive_semidefinite,
            positive_definite,
            p_matrix: positive_definite || dominant || triangular,
            nonnegative_diagonal,
        }
    }
}

/// What O(n^2) checks on M say, before any factorisation: enough for
/// [`crate::solve_lcp_with`] to decide whether block pivoting goes first
/// (its answer is certified by the residual whatever the class, so the
/// Cholesky of [`MatrixClass::of`] is only paid for when it fails).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Screen {
    /// Proven a P-matrix without a factorisation: positive diagonal and
    /// strict row diagonal dominance, or triangular with positive diagonal.
    pub(crate) p_proven: bool,
    /// Every diagonal entry and every 2 x 2 principal minor of M is
    /// positive: necessary for a P-matrix.
    pub(crate) p_possible: bool,
    /// Nonnegative diagonal and no 2 x 2 principal minor of `(M + M^T)/2`
    /// indefinite by a margin: necessary for PSD within the tolerance of
    /// [`MatrixClass`].
    pub(crate) psd_possible: bool,
    /// Every diagonal entry is >= 0.
    pub(crate) nonnegative_diagonal: bool,
    /// The 2 x 2 P-minor test (every `m_ii m_jj > m_ij m_ji`), when the
    /// diagonal is positive (false otherwise).
    pub(crate) p_minors: bool,
    /// The PSD part of the 2 x 2 test passed without the shift (`shift =
    /// 0`, the strictest form), when the diagonal is nonnegative: then it
    /// passes on `D M D` for any positive diagonal `D` of powers of 2 and
    /// any shift (see [`Screen::from_scaled_scan`]).
    pub(crate) psd_minors_unshifted: bool,
    /// `max |m_ij|`.
    pub(crate) amax: f64,
}

impl Screen {
    /// The checks on `m` given its [`ColumnScan`] (`ColumnScan::of(m)`):
    /// the dominance comes from the scan's row sums, the 2 x 2 minors and
    /// the triangular shape from one more pass at most.
    pub(crate) fn from_scan(m: &Dense, scan: &ColumnScan) -> Self {
        Self::from_scan_with(m, scan, None, None)
    }

    /// [`Screen::from_scan`] for `m = D1 M D2` (positive powers of 2 on
    /// the diagonals, as equilibration makes it) given the screen of M,
    /// `original`: each side of `m_ii m_jj > m_ij m_ji` is the original's
    /// times the same power of 2, `2^(r_i + c_i + r_j + c_j)`, so the test
    /// gives the same answer (products in the normal range) and is not
    /// repeated. Nor is the PSD part when the scaling is symmetric
    /// (`D1 = D2 = D`, `symmetric`) and M passed it without the shift: the
    /// scaled `s_ij^2` and `m_ii m_jj` are the original's times the same
    /// power of 2, `2^(2 (e_i + e_j))`, and a shift only raises the right
    /// side, so it passes. Otherwise the PSD part runs, and it stops at
    /// the first indefinite minor.
    pub(crate) fn from_scaled_scan<E: Entries + ?Sized>(
        m: &E,
        scan: &ColumnScan,
        original: &Screen,
        symmetric: bool,
    ) -> Self {
        let psd_known = (symmetric && original.psd_minors_unshifted).then_some(true);
        Self::from_scan_with(m, scan, Some(original.p_minors), psd_known)
    }

    fn from_scan_with<E: Entries + ?Sized>(
        m: &E,
        scan: &ColumnScan,
        p_minors_known: Option<bool>,
        psd_minors_known: Option<bool>,
    ) -> Self {
        let n = m.order();
        let shift = PSD_TOLERANCE * (n as f64) * scan.amax.max(f64::MIN_POSITIVE);
        let nonnegative_diagonal = (0..n).all(|i| m.at(i, i) >= 0.0);
        let positive_diagonal = (0..n).all(|i| m.at(i, i) > 0.0);
        let dominant = (0..n).all(|i| m.at(i, i) > scan.off_row_sum[i]);
        let p_proven = positive_diagonal && (dominant || is_triangular(m));
        let p_wanted = positive_diagonal && p_minors_known.is_none();
        let psd_wanted = nonnegative_diagonal && psd_minors_known.is_none();
        let tested = two_by_two_minors(m, shift, p_wanted, psd_wanted);
        let p_minors = p_minors_known.unwrap_or(tested.p);
        let psd_minors = psd_minors_known.unwrap_or(tested.psd);
        Self {
            p_minors,
            p_proven,
            p_possible: p_proven || (positive_diagonal && p_minors),
            psd_possible: nonnegative_diagonal && psd_minors,
            nonnegative_diagonal,
            psd_minors_unshifted: psd_wanted && tested.psd_unshifted,
            amax: scan.amax,
        }
    }

    /// Whether block pivoting is worth trying before the classification:
    /// M may be P or PSD.
    pub(crate) fn block_pivoting_first(&self) -> bool {
        self.p_possible || self.psd_possible
    }
}

/// Strict row diagonal dominance, `m_ii > sum_{j != i} |m_ij|`.
fn diagonally_dominant(m: &Dense) -> bool {
    let n = m.nrows();
    // Row sums of |m_ij|, j != i, accumulated column by column (M is
    // column-major: contiguous reads), in the same order of j as a
    // row-wise sum, hence the same rounding.
    let mut off = vec![0.0_f64; n];
    for j in 0..n {
        for (i, o) in off.iter_mut().enumerate() {
            if i != j {
                *o += m[(i, j)].abs();
            }
        }
    }
    (0..n).all(|i| m[(i, i)] > off[i])
}

/// Lower or upper triangular.
fn is_triangular<E: Entries + ?Sized>(m: &E) -> bool {
    let n = m.order();
    (0..n).all(|i| (i + 1..n).all(|j| m.at(i, j) == 0.0))
        || (0..n).all(|i| (0..i).all(|j| m.at(i, j) == 0.0))
}

/// What [`two_by_two_minors`] found (a check not wanted is false).
struct Minors {
    /// Every `m_ii m_jj > m_ij m_ji`.
    p: bool,
    /// No 2 x 2 minor of `(M + M^T)/2 + shift I` indefinite by the margin.
    psd: bool,
    /// The same with `shift = 0`.
    psd_unshifted: bool,
}

/// In one pass over the tiles below the diagonal (stopping when both are
/// decided): whether every 2 x 2 principal minor `m_ii m_jj - m_ij m_ji`
/// is positive (compared as products, so that no cancellation decides;
/// checked only when `p_wanted`), and whether none of `(M + M^T)/2` is
/// indefinite by the margin of [`indefinite_2x2`] (only when
/// `psd_wanted`), with the shift and without it.
fn two_by_two_minors<E: Entries + ?Sized>(
    m: &E,
    shift: f64,
    p_wanted: bool,
    psd_wanted: bool,
) -> Minors {
    let n = m.order();
    let d: Vec<f64> = (0..n).map(|i| m.at(i, i)).collect();
    // The factors of the right sides, `((1 + 1e-6) (d_i + shift)) (d_j +
    // shift)` and `((1 + 1e-6) d_i) d_j`, in the order they are evaluated.
    let margin = 1.0 + 1e-6;
    let shifted: Vec<f64> = d.iter().map(|&v| v + shift).collect();
    let shifted_left: Vec<f64> = shifted.iter().map(|&v| margin * v).collect();
    let unshifted_left: Vec<f64> = d.iter().map(|&v| margin * v).collect();
    let mut p_ok = p_wanted;
    let mut psd_ok = psd_wanted;
    let mut unshifted_ok = psd_wanted;
    for (i0, j0) in tiles(n).filter(|&(i0, j0)| j0 <= i0) {
        if !p_ok && !psd_ok {
            break;
        }
        for j in j0..(j0 + TILE).min(n) {
            for i in i0.max(j + 1)..(i0 + TILE).min(n) {
                let (a_ij, a_ji) = (m.at(i, j), m.at(j, i));
                p_ok &= d[i] * d[j] > a_ij * a_ji;
                let s = 0.5 * (a_ij + a_ji);
                psd_ok &= s * s <= shifted_left[i] * shifted[j];
                unshifted_ok &= s * s <= unshifted_left[i] * d[j];
            }
        }
    }
    Minors {
        p: p_ok,
        psd: psd_ok,
        // The pass stops early only once the shifted check failed, and the
        // unshifted one (a smaller right side) failed with it.
        psd_unshifted: unshifted_ok,
    }
}

/// Whether `(M + M^T) / 2 + shift I` has a Cholesky factor (faer's
/// blocked factorisation with the `faer` feature: this is the O(n^3) part
/// of the classification).
fn shifted_cholesky_succeeds(m: &Dense, shift: f64) -> bool {
    let n = m.nrows();
    // (M + M^T) / 2 + shift I, filled in tiles so that both M and M^T are
    // read in cache-sized blocks (a plain `from_fn` reads M^T with stride n).
    let mut a = Dense::zeros(n, n);
    for (i0, j0) in tiles(n) {
        for j in j0..(j0 + TILE).min(n) {
            for i in i0..(i0 + TILE).min(n) {
                let v = 0.5 * (m[(i, j)] + m[(j, i)]);
                a[(i, j)] = if i == j { v + shift } else { v };
            }
        }
    }
    has_cholesky(a)
}

/// Whether a 2 x 2 principal submatrix of `(M + M^T) / 2 + shift I` is
/// indefinite by a wide margin: `s_ij^2 > (1 + 1e-6) (s_ii + shift)
/// (s_jj + shift)`. Then `M + M^T` is not PSD within the tolerance and both
/// Cholesky factorisations of [`MatrixClass::of`] would fail (a Cholesky
/// that succeeds is exact for a matrix within about `n eps |S|` of S, far
/// inside the 1e-6 margin), so they are skipped: O(n^2) instead of O(n^3)
/// on, e.g., frictional contact matrices (zero diagonal beside a nonzero
/// coupling).
fn indefinite_2x2(m: &Dense, shift: f64) -> bool {
    let n = m.nrows();
    let d: Vec<f64> = (0..n).map(|i| m[(i, i)] + shift).collect();
    tiles(n).filter(|&(i0, j0)| j0 <= i0).any(|(i0, j0)| {
        (j0..(j0 + TILE).min(n)).any(|j| {
            (i0.max(j + 1)..(i0 + TILE).min(n)).any(|i| {
                let s = 0.5 * (m[(i, j)] + m[(j, i)]);
                s * s > (1.0 + 1e-6) * d[i] * d[j]
            })
        })
    })
}

/// `M = M^T` within [`SYMMETRY_TOLERANCE`] relative to `max |M|`.
pub(crate) fn is_symmetric(m: &Dense) -> bool {
    is_symmetric_within(m, m.amax())
}

/// [`is_symmetric`] for `m` with `max |m_ij|` = `amax`.
fn is_symmetric_within<E: Entries + ?Sized>(m: &E, amax: f64) -> bool {
    let n = m.order();
    let tol = SYMMETRY_TOLERANCE * amax;
    // Tile by tile below the diagonal: the same comparisons as row by row,
    // with M^T read in cache-sized blocks.
    tiles(n).filter(|&(i0, j0)| j0 <= i0).all(|(i0, j0)| {
        (j0..(j0 + TILE).min(n)).all(|j| {
            (i0.max(j + 1)..(i0 + TILE).min(n)).all(|i| (m.at(i, j) - m.at(j, i)).abs() <= tol)
        })
    })
}

/// The side of the square tiles in which M and M^T are traversed together.
const TILE: usize = 64;

/// The top-left corners `(i0, j0)` of the TILE x TILE tiles of an n x n
/// matrix, column of tiles by column of tiles.
fn tiles(n: usize) -> impl Iterator<Item = (usize, usize)> {
    (0..n)
        .step_by(TILE)
        .flat_map(move |j0| (0..n).step_by(TILE).map(move |i0| (i0, j0)))
}

/// `M + M^T` positive semidefinite within [`PSD_TOLERANCE`].
pub(crate) fn is_positive_semidefinite(m: &Dense) -> bool {
    MatrixClass::of_dense(m).positive_semidefinite
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Small matrices of every kind the screens tell apart.
    fn cases() -> Vec<Dense> {
        let mut out = vec![
            Dense::from_fn(3, 3, |i, j| if i == j { 2.0 } else { 1.0 }), // PD
            Dense::from_fn(3, 3, |i, j| if i == j { 1.0 } else { -0.5 }), // PSD, singular
            Dense::from_fn(3, 3, |i, j| if i == j { 0.0 } else { 1.0 }), // indefinite
            Dense::from_fn(3, 3, |i, j| if i >= j { 1.0 + j as f64 } else { 0.0 }), // triangular
            Dense::from_fn(
                3,
                3,
                |i, j| if i == j { 4.0 } else { (i as f64) - (j as f64) },
            ), // PD + skew
            Dense::from_fn(2, 2, |i, j| [[1.0, 4.0], [0.0, 1.0]][i][j]), // P, not PD
        ];
        // Pseudo-random 6 x 6 matrices with a growing diagonal.
        for k in 0..8_usize {
            let h = |i: usize, j: usize| ((i * 31 + j * 17 + k * 7) % 23) as f64 / 23.0;
            out.push(Dense::from_fn(6, 6, |i, j| {
                if i == j {
                    k as f64 * 0.8 + h(i, j)
                } else {
                    h(i, j) - 0.5
                }
            }));
        }
        out
    }

    #[test]
    fn the_class_from_the_screen_is_the_full_classification() {
        for m in cases() {
            let screen = Screen::from_scan(&m, &ColumnScan::of(&m));
            assert_eq!(
                MatrixClass::from_screen(&m, &screen),
                MatrixClass::of_dense(&m),
                "{m:?}"
            );
        }
    }

    #[test]
    fn the_scaled_screen_that_skips_the_psd_pass_is_the_one_that_runs_it() {
        // Each case, its sign-flipped coupling (an indefinite symmetric
        // part) and its transpose, scaled symmetrically by powers of 2 from
        // 2^-12 to 2^12: where the original passed the PSD minors without
        // the shift, the scaled screen skips that pass; it must say what
        // the pass says.
        let mut skipped = 0;
        for base in cases() {
            let n = base.nrows();
            let flipped = Dense::from_fn(
                n,
                n,
                |i, j| if i < j { -base[(i, j)] } else { base[(i, j)] },
            );
            let transposed = Dense::from_fn(n, n, |i, j| base[(j, i)]);
            for m in [base, flipped, transposed] {
                let original = Screen::from_scan(&m, &ColumnScan::of(&m));
                let d: Vec<f64> = (0..n)
                    .map(|i| 2f64.powi(((i * 5) % 25) as i32 - 12))
                    .collect();
                let scaled = Dense::from_fn(n, n, |i, j| m[(i, j)] * d[i] * d[j]);
                let scan = ColumnScan::of(&scaled);
                let shortcut = Screen::from_scaled_scan(&scaled, &scan, &original, true);
                let full = Screen::from_scan_with(&scaled, &scan, Some(original.p_minors), None);
                skipped += usize::from(original.psd_minors_unshifted);
                assert_eq!(shortcut.psd_possible, full.psd_possible, "{m:?}");
                assert_eq!(shortcut.p_possible, full.p_possible, "{m:?}");
            }
        }
        assert!(skipped > 0, "no case took the shortcut");
    }
}
