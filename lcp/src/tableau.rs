//! The basis-inverse tableau shared by the pivoting methods.
//!
//! Both Lemke and Cottle-Dantzig walk through bases of the system
//!
//! ```text
//! w - M z - d z0 = q        (columns: I, -M, -d)
//! ```
//!
//! keeping the explicit inverse `B^-1` of the current basis and the basic
//! values `B^-1 q`. A pivot costs one matrix-vector product (the entering
//! column) and one rank-one update, both O(n^2). `B^-1` is held by columns
//! ([`InverseColumns`]): a column no pivot has touched is the unit vector
//! of the starting basis `B = I` and takes no memory, so a walk of k
//! pivots holds at most k + 1 columns (not n^2 entries) until a
//! refactorisation.

use std::borrow::Cow;
use std::time::Instant;

use crate::dense::{amax, axpy, Dense, Lu};

use crate::classify::MatrixClass;
use crate::{Lcp, LcpSolution, LcpStatus};

/// Pivot entries below `PIVOT_RELATIVE_TOLERANCE * ||column||_inf` are zero.
pub(crate) const PIVOT_RELATIVE_TOLERANCE: f64 = 1024.0 * f64::EPSILON;
/// The careful second pass, taken when the first ends without a certified
/// answer, accepts a pivot entry only above this times `n eps` times its
/// own round-off bound `(|B^-1| |A_j|)_i`: entries at round-off are what
/// derails a path on nearly singular data, while a column-relative test
/// also drops real pivots of badly scaled columns.
pub(crate) const CAREFUL_ROUNDOFF_FACTOR: f64 = 64.0;

/// How a pivot entry is told from zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum PivotRule {
    /// `|col_i| > PIVOT_RELATIVE_TOLERANCE ||col||_inf`: O(n), first pass.
    ColumnRelative,
    /// `|col_i| > CAREFUL_ROUNDOFF_FACTOR n eps (|B^-1| |A_j|)_i`: O(n^2).
    RoundoffBound,
}
/// The careful pass recomputes `B^-1` from scratch this often (pivots),
/// for n up to `CAREFUL_EXACT_DIM`, and every `n / 16` pivots beyond.
pub(crate) const CAREFUL_EXACT_DIM: usize = 64;
/// The round-off of a basic value, relative to the largest one.
pub(crate) const VALUE_ROUNDOFF: f64 = 64.0 * f64::EPSILON;
/// Two ratios closer than this, relative to their scale, are a tie.
pub(crate) const RATIO_TIE_TOLERANCE: f64 = 1e-11;

/// How the ratio test breaks ties.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) enum TieBreak {
    /// Lexicographic: finite on degenerate problems. The default.
    #[default]
    Lexicographic,
    /// The first row among the ties. Can cycle on degenerate problems; kept
    /// only to show (in tests) why the lexicographic rule is needed.
    FirstIndex,
}

/// A variable of the pivoting system.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Var {
    /// The slack `w_i`.
    W(usize),
    /// The unknown `z_i`.
    Z(usize),
    /// Lemke's artificial variable `z0`.
    Artificial,
}

impl Var {
    /// The complementary partner (`w_i` <-> `z_i`).
    pub(crate) fn complement(self) -> Var {
        match self {
            Var::W(i) => Var::Z(i),
            Var::Z(i) => Var::W(i),
            Var::Artificial => Var::Artificial,
        }
    }
}

/// `B^-1` column by column: `None` for a column that no pivot has touched
/// since the starting basis `B = I`, which is then exactly the unit vector
/// `e_k` (so it reads as the dense identity's column would, bit for bit);
/// a pivot stores a column the first time it changes it.
struct InverseColumns {
    cols: Vec<Option<Vec<f64>>>,
}

impl InverseColumns {
    /// The identity of order n, nothing stored.
    fn identity(n: usize) -> Self {
        Self {
            cols: vec![None; n],
        }
    }

    /// Every column of `inv` stored.
    fn from_dense(inv: &Dense) -> Self {
        Self {
            cols: (0..inv.ncols())
                .map(|k| Some(inv.col(k).to_vec()))
                .collect(),
        }
    }

    /// Entry `(i, k)`.
    fn entry(&self, i: usize, k: usize) -> f64 {
        match &self.cols[k] {
            None => f64::from(u8::from(i == k)),
            Some(c) => c[i],
        }
    }

    /// Column k when stored (`None`: it is `e_k`).
    fn stored(&self, k: usize) -> Option<&[f64]> {
        self.cols[k].as_deref()
    }

    /// Column k.
    fn col(&self, k: usize) -> Cow<'_, [f64]> {
        match &self.cols[k] {
            None => {
                let mut e = vec![0.0; self.cols.len()];
                e[k] = 1.0;
                Cow::Owned(e)
            }
            Some(c) => Cow::Borrowed(c),
        }
    }

    /// Column k to change, stored from `e_k` the first time.
    fn col_mut(&mut self, k: usize) -> &mut [f64] {
        let n = self.cols.len();
        self.cols[k].get_or_insert_with(|| {
            let mut e = vec![0.0; n];
            e[k] = 1.0;
            e
        })
    }
}

/// The tableau state: basis, its inverse and the basic values.
pub(crate) struct Tableau<'a> {
    /// M (the original data when `scale` is given).
    lcp: &'a Lcp,
    /// The problem's q (the scaled one when `scale` is given).
    q: &'a [f64],
    /// `(D1, D2)`: the tableau is that of `LCP(q, D1 M D2)`, whose columns
    /// are formed when read (the entries `m_ij d1_i d2_j`, exactly those of
    /// the scaled copy), so that no scaled copy of M is written.
    scale: Option<(&'a [f64], &'a [f64])>,
    cover: Option<&'a [f64]>,
    binv: InverseColumns,
    values: Vec<f64>,
    basic: Vec<Var>,
    /// `w_row[k]`: the row of `w_k` when it is basic. Column k of `B^-1`
    /// is then exactly the unit vector of that row, and products with
    /// `B^-1` skip it: a pivot costs O(n m), m the number of nonbasic `w`.
    w_row: Vec<Option<usize>>,
}

impl<'a> Tableau<'a> {
    /// The starting basis: all `w` basic, `B = I`, values `q`.
    pub(crate) fn new(lcp: &'a Lcp, cover: Option<&'a [f64]>) -> Self {
        Self::of_scaled(lcp, lcp.q(), None, cover)
    }

    /// The starting basis of `LCP(q, D1 M D2)` (M from `lcp`, `scale` =
    /// `(D1, D2)` when given, else M itself).
    pub(crate) fn of_scaled(
        lcp: &'a Lcp,
        q: &'a [f64],
        scale: Option<(&'a [f64], &'a [f64])>,
        cover: Option<&'a [f64]>,
    ) -> Self {
        let n = lcp.dim();
        Self {
            lcp,
            q,
            scale,
            cover,
            binv: InverseColumns::identity(n),
            values: q.to_vec(),
            basic: (0..n).map(Var::W).collect(),
            w_row: (0..n).map(Some).collect(),
        }
    }

    /// `B^-1 a` for `a` given entrywise, skipping the unit columns.
    fn times_binv(&self, a: impl Fn(usize) -> f64) -> Vec<f64> {
        let n = self.dim();
        let mut out = vec![0.0; n];
        for k in 0..n {
            let ak = a(k);
            if ak == 0.0 {
                continue;
            }
            match self.w_row[k] {
                Some(p) => out[p] += ak,
                None => axpy(&mut out, ak, &self.binv.col(k)),
            }
        }
        out
    }

    pub(crate) fn dim(&self) -> usize {
        self.basic.len()
    }

    /// Column j of the problem's M (`D1 M D2` when scaled).
    fn m_col(&self, j: usize) -> Cow<'a, [f64]> {
        let col = self.lcp.dense().col(j);
        match self.scale {
            None => Cow::Borrowed(col),
            Some((d1, d2)) => {
                let cj = d2[j];
                Cow::Owned(col.iter().zip(d1).map(|(&v, &ri)| v * ri * cj).collect())
            }
        }
    }

    /// The basic variable of each row.
    pub(crate) fn basic(&self) -> &[Var] {
        &self.basic
    }

    /// The current basic values `B^-1 q`.
    pub(crate) fn values(&self) -> &[f64] {
        &self.values
    }

    /// The row in which `var` is basic, if it is.
    pub(crate) fn row_of(&self, var: Var) -> Option<usize> {
        self.basic.iter().position(|&b| b == var)
    }

    /// The tableau column `B^-1 A_var` of a nonbasic variable.
    pub(crate) fn column(&self, var: Var) -> Vec<f64> {
        let negate = |v: Vec<f64>| v.into_iter().map(|x| -x).collect();
        match var {
            Var::W(i) => self.binv.col(i).into_owned(),
            Var::Z(j) => {
                let m = self.m_col(j);
                negate(self.times_binv(|k| m[k]))
            }
            Var::Artificial => {
                let d = self
                    .cover
                    .expect("the artificial column needs a covering vector");
                negate(self.times_binv(|k| d[k]))
            }
        }
    }

    /// Brings `entering` (with tableau column `col`) into the basis in `row`.
    pub(crate) fn pivot(&mut self, row: usize, entering: Var, col: &[f64]) {
        let n = self.dim();
        let p = col[row];
        let inv_p = 1.0 / p;
        // New pivot row of B^-1 and of the values.
        // The pivot row of B^-1 and of the values, divided by the pivot.
        let pivot_row: Vec<f64> = (0..n).map(|j| self.binv.entry(row, j) * inv_p).collect();
        let value_row = self.values[row] * inv_p;
        // Eliminate the entering column from the other rows, column by
        // column (storage order, one axpy each, skipping the unit columns
        // whose pivot-row entry is zero), then restore the pivot row.
        for (j, &r) in pivot_row.iter().enumerate() {
            if r != 0.0 {
                let c = self.binv.col_mut(j);
                axpy(c, -r, col);
                c[row] = r;
            }
        }
        axpy(&mut self.values, -value_row, col);
        self.values[row] = value_row;
        if let Var::W(k) = self.basic[row] {
            self.w_row[k] = None;
        }
        if let Var::W(k) = entering {
            self.w_row[k] = Some(row);
        }
        self.basic[row] = entering;
    }

    /// The pivot threshold for a column.
    /// Per-row thresholds below which an entry of `col` (the column of
    /// `var`) counts as zero.
    pub(crate) fn pivot_thresholds(&self, var: Var, col: &[f64], rule: PivotRule) -> Vec<f64> {
        let n = self.dim();
        match rule {
            PivotRule::ColumnRelative => {
                vec![PIVOT_RELATIVE_TOLERANCE * amax(col).max(f64::MIN_POSITIVE); n]
            }
            PivotRule::RoundoffBound => {
                let a: Vec<f64> = match var {
                    Var::W(i) => {
                        let mut e = vec![0.0; n];
                        e[i] = 1.0;
                        e
                    }
                    Var::Z(j) => self.m_col(j).iter().map(|v| v.abs()).collect(),
                    Var::Artificial => self
                        .cover
                        .expect("the artificial column needs a covering vector")
                        .iter()
                        .map(|v| v.abs())
                        .collect(),
                };
                let factor = CAREFUL_ROUNDOFF_FACTOR * n as f64 * f64::EPSILON;
                let mut bound = vec![0.0; n];
                for (k, &ak) in a.iter().enumerate() {
                    match self.binv.stored(k) {
                        // The unit column e_k: `ak * 0` adds nothing elsewhere.
                        None => bound[k] += ak * 1.0,
                        Some(c) => {
                            for (b, &v) in bound.iter_mut().zip(c) {
                                *b += ak * v.abs();
                            }
                        }
                    }
                }
                for b in bound.iter_mut() {
                    *b *= factor;
                }
                for b in bound.iter_mut() {
                    *b = b.max(f64::MIN_POSITIVE);
                }
                bound
            }
        }
    }

    /// Lexicographic minimum-ratio test over `rows` (each with `col[i] > 0`
    /// in the direction that decreases its value): ties in `values[i] /
    /// col[i]` are broken by the rows of `B^-1 / col[i]`, which are linearly
    /// independent, so the choice is unique and degenerate problems cannot
    /// cycle. A row in `preferred` wins every tie it takes part in.
    pub(crate) fn lexicographic_min_ratio(
        &self,
        col: &[f64],
        rows: &[usize],
        preferred: Option<usize>,
    ) -> Option<usize> {
        self.min_ratio(col, rows, preferred, TieBreak::Lexicographic)
    }

    /// The minimum-ratio test with the given rule for ties.
    pub(crate) fn min_ratio(
        &self,
        col: &[f64],
        rows: &[usize],
        preferred: Option<usize>,
        rule: TieBreak,
    ) -> Option<usize> {
        if rows.is_empty() {
            return None;
        }
        let ratio = |i: usize| self.values[i] / col[i];
        let theta = rows.iter().map(|&i| ratio(i)).fold(f64::INFINITY, f64::min);
        // A tie: equal to `RATIO_TIE_TOLERANCE` relative, or within the
        // round-off of the basic values (a degenerate zero) over the pivot.
        let value_noise = VALUE_ROUNDOFF * amax(&self.values);
        let mut ties: Vec<usize> = rows
            .iter()
            .copied()
            .filter(|&i| {
                ratio(i) - theta <= RATIO_TIE_TOLERANCE * theta.abs() + value_noise / col[i]
            })
            .collect();
        if let Some(p) = preferred {
            if ties.contains(&p) {
                return Some(p);
            }
        }
        if rule == TieBreak::FirstIndex {
            return ties.first().copied();
        }
        let n = self.dim();
        let mut j = 0;
        while ties.len() > 1 && j < n {
            let lex = |i: usize| self.binv.entry(i, j) / col[i];
            let best = ties.iter().map(|&i| lex(i)).fold(f64::INFINITY, f64::min);
            let row_scale = ties.iter().map(|&i| lex(i).abs()).fold(0.0, f64::max);
            ties.retain(|&i| lex(i) - best <= RATIO_TIE_TOLERANCE * row_scale);
            j += 1;
        }
        ties.first().copied()
    }

    /// Recomputes `B^-1` and the values from scratch (LU of the basis), to
    /// shed the round-off of many rank-one updates. Returns false when the
    /// basis matrix is numerically singular (the old inverse is kept).
    pub(crate) fn refactor(&mut self) -> bool {
        let n = self.dim();
        let mut b = Dense::zeros(n, n);
        for (k, &var) in self.basic.iter().enumerate() {
            match var {
                Var::W(i) => b[(i, k)] = 1.0,
                Var::Z(j) => {
                    for (dst, &v) in b.col_mut(k).iter_mut().zip(self.m_col(j).iter()) {
                        *dst = -v;
                    }
                }
                Var::Artificial => {
                    let d = self
                        .cover
                        .expect("the artificial column needs a covering vector");
                    for (dst, &v) in b.col_mut(k).iter_mut().zip(d) {
                        *dst = -v;
                    }
                }
            }
        }
        match Lu::new(b).inverse() {
            Some(mut inv) if inv.as_slice().iter().all(|v| v.is_finite()) => {
                // The columns of basic w are unit vectors in exact arithmetic.
                for (k, row) in self.w_row.iter().enumerate() {
                    if let Some(p) = *row {
                        inv.col_mut(k).fill(0.0);
                        inv[(p, k)] = 1.0;
                    }
                }
                self.values = inv.mul_vec(self.q);
                self.binv = InverseColumns::from_dense(&inv);
                true
            }
            _ => false,
        }
    }

    /// The z of the current basis read off the tableau (artificial ignored).
    pub(crate) fn z(&self) -> Vec<f64> {
        let mut z = vec![0.0; self.lcp.dim()];
        for (row, &var) in self.basic.iter().enumerate() {
            if let Var::Z(j) = var {
                z[j] = self.values[row];
            }
        }
        z
    }

    /// The indices whose `z` is basic.
    pub(crate) fn z_basic(&self) -> Vec<usize> {
        let mut a: Vec<usize> = self
            .basic
            .iter()
            .filter_map(|v| if let Var::Z(j) = v { Some(*j) } else { None })
            .collect();
        a.sort_unstable();
        a
    }
}

/// One run of a pivoting method: `(max_pivots, refactor_every, rule)` to
/// `(claimed status, z, pivots)`.
pub(crate) type PivotRun<'a> = dyn Fn(usize, usize, PivotRule) -> (LcpStatus, Vec<f64>, usize) + 'a;

/// The two-pass driver shared by Lemke and Dantzig: a fast pass; when it
/// ends without a certified answer (and not at the pivot limit), a careful
/// pass with an exact `B^-1` and round-off-bounded pivots, within the
/// remaining pivot budget. The better answer is kept. A ray on a proven
/// P-matrix (which always has a solution) is reported as a numerical
/// failure, not as a ray.
pub(crate) fn solve_in_two_passes(
    name: &str,
    lcp: &Lcp,
    started: Instant,
    max_pivots: usize,
    refactor_every: usize,
    run: &PivotRun<'_>,
) -> LcpSolution {
    let n = lcp.dim();
    let (status, z, pivots) = run(max_pivots, refactor_every, PivotRule::ColumnRelative);
    let first = LcpSolution::assemble(name, lcp, status, z, pivots, started);
    let mut best = if first.status.is_solved()
        || first.status == LcpStatus::MaxPivots
        || pivots >= max_pivots
    {
        first
    } else {
        let budget = max_pivots - pivots;
        let (status, z, more) = run(budget, careful_refactor_period(n), PivotRule::RoundoffBound);
        let second = LcpSolution::assemble(name, lcp, status, z, pivots + more, started);
        if second.is_better_than(&first) {
            second
        } else {
            LcpSolution {
                pivots: pivots + more,
                ..first
            }
        }
    };
    if best.status == LcpStatus::RayTermination && MatrixClass::of(lcp).p_matrix {
        best.status = LcpStatus::NumericalFailure;
    }
    best.seconds = started.elapsed().as_secs_f64();
    best
}

/// The careful pass's refactorisation period for dimension `n`.
fn careful_refactor_period(n: usize) -> usize {
    if n <= CAREFUL_EXACT_DIM {
        1
    } else {
        (n / 16).max(1)
    }
}

/// The checks shared by the pivoting methods' settings: a pivot limit and
/// a refactorisation period, when given, must be positive.
pub(crate) fn validate_pivot_limits(
    max_pivots: Option<usize>,
    refactor_every: Option<usize>,
) -> Result<(), crate::LcpError> {
    for (field, value) in [
        ("max_pivots", max_pivots),
        ("refactor_every", refactor_every),
    ] {
        if value == Some(0) {
            return Err(crate::LcpError::InvalidSetting {
                field,
                reason: "must be > 0".into(),
            });
        }
    }
    Ok(())
}

/// The pivot limit and refactorisation period of the pivoting methods:
/// the settings' values, or the defaults `50 n + 1000` and `max(n, 100)`.
pub(crate) fn pivot_limits(
    max_pivots: Option<usize>,
    refactor_every: Option<usize>,
    n: usize,
) -> (usize, usize) {
    (
        max_pivots.unwrap_or(50 * n + 1000),
        refactor_every.unwrap_or(n.max(100)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_walk_of_k_pivots_stores_at_most_k_columns_of_the_inverse() {
        // M diagonally dominant (every principal pivot nonzero), q < 0.
        let n = 40;
        let h = |i: usize, j: usize| ((i * 37 + j * 11) % 19) as f64 / 19.0 - 0.5;
        let m: Vec<f64> = (0..n * n)
            .map(|k| {
                let (i, j) = (k / n, k % n);
                if i == j {
                    n as f64
                } else {
                    h(i, j)
                }
            })
            .collect();
        let q: Vec<f64> = (0..n).map(|i| -1.0 - h(i, 3)).collect();
        let lcp = Lcp::from_rows(n, &m, &q).unwrap();
        let mut t = Tableau::new(&lcp, None);
        assert_eq!((0..n).filter(|&k| t.binv.stored(k).is_some()).count(), 0);
        for (k, j) in [3, 17, 5, 29, 11, 38].into_iter().enumerate() {
            let col = t.column(Var::Z(j));
            t.pivot(j, Var::Z(j), &col);
            let stored = (0..n).filter(|&c| t.binv.stored(c).is_some()).count();
            assert!(stored <= k + 1, "{stored} columns after {} pivots", k + 1);
            // B^-1 times each basic variable's column of [I, -M] is the
            // unit vector of its row.
            for (row, &var) in t.basic().iter().enumerate() {
                let a: Vec<f64> = match var {
                    Var::W(i) => (0..n).map(|r| f64::from(u8::from(r == i))).collect(),
                    Var::Z(c) => (0..n).map(|r| -lcp.m_entry(r, c)).collect(),
                    Var::Artificial => unreachable!(),
                };
                let e = t.times_binv(|r| a[r]);
                for (r, v) in e.iter().enumerate() {
                    let want = f64::from(u8::from(r == row));
                    assert!((v - want).abs() < 1e-12, "row {row}, entry {r}: {v}");
                }
            }
        }
    }
}
