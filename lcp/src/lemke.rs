//! Lemke's complementary pivoting method.
//!
//! Adds an artificial variable `z0` with a covering vector `d > 0`:
//! `w = M z + q + d z0`. Starting from `z = 0`, `z0 = max_i(-q_i / d_i)`,
//! it follows the almost-complementary path, each pivot bringing in the
//! complement of the variable that just left, until `z0` leaves (a solution)
//! or no variable blocks the entering one (a secondary ray).
//!
//! Guarantees (Cottle, Pang and Stone, *The Linear Complementarity Problem*,
//! Sec. 4.4): with the lexicographic ratio test the path is finite. For a
//! P-matrix it ends at the unique solution. For copositive-plus M (e.g.
//! positive semidefinite) a ray proves that the LCP has no solution. For
//! other matrices a ray says only that this path found none.
//!
//! Details that matter: the artificial variable leaves whenever it ties in
//! the ratio test (otherwise degenerate problems such as Siconos'
//! `lcp_CPS_5` end on a wrong basis); tolerances are relative to the data;
//! the final z is recomputed from M and q on the final basis.

use std::time::Instant;

use crate::basis::{polish, solve_on_basis_by};
use crate::dense::Dense;
use crate::residual::validate_tolerance;
use crate::tableau::{
    pivot_limits, solve_in_two_passes, validate_pivot_limits, PivotRule, Tableau, TieBreak, Var,
    VALUE_ROUNDOFF,
};
use crate::{Lcp, LcpError, LcpSolution, LcpSolver, LcpStatus, Residual, SOLVED_TOLERANCE};

/// Settings of [`Lemke`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LemkeSettings {
    /// The covering vector `d` (all entries > 0). Default: `None`, all ones.
    pub cover: Option<Vec<f64>>,
    /// The pivot limit. Default: `None`, meaning `50 n + 1000`.
    pub max_pivots: Option<usize>,
    /// Recompute `B^-1` from scratch every this many pivots, to shed the
    /// round-off of rank-one updates. Default: `None`, meaning `max(n, 100)`.
    pub refactor_every: Option<usize>,
    /// The bar for `Solved`: `r <= tolerance`, in (0, 1). Default: `None`,
    /// meaning [`crate::SOLVED_TOLERANCE`] (1e-12).
    pub tolerance: Option<f64>,
}

impl LemkeSettings {
    /// Checks the settings against a problem of dimension `n`.
    pub fn validate(&self, n: usize) -> Result<(), LcpError> {
        if let Some(d) = &self.cover {
            if d.len() != n {
                return Err(LcpError::InvalidSetting {
                    field: "cover",
                    reason: format!("has {} entries, the problem has n = {n}", d.len()),
                });
            }
            if let Some(i) = d.iter().position(|&v| !(v > 0.0 && v.is_finite())) {
                return Err(LcpError::InvalidSetting {
                    field: "cover",
                    reason: format!("entry {i} is {}, every entry must be finite and > 0", d[i]),
                });
            }
        }
        if let Some(t) = self.tolerance {
            validate_tolerance("tolerance", t)?;
        }
        validate_pivot_limits(self.max_pivots, self.refactor_every)
    }
}

/// Lemke's method with a lexicographic ratio test.
///
/// Proven for P-matrices (the unique solution) and copositive-plus M, e.g.
/// positive semidefinite (a solution, or a ray that proves there is none).
///
/// ```
/// use lcpsolve::{Lcp, LcpSolver, LcpStatus, Lemke, LemkeSettings};
/// let p = Lcp::from_rows(2, &[2.0, 1.0, 1.0, 2.0], &[-5.0, -6.0]).unwrap();
/// let sol = Lemke::default().solve(&p).unwrap();
/// assert_eq!(sol.status, LcpStatus::Solved);
/// assert!((sol.z[1] - 7.0 / 3.0).abs() < 1e-12);
///
/// // PSD M, no z >= 0 with M z + q >= 0: the ray is a proof.
/// let none = Lcp::from_rows(1, &[0.0], &[-1.0]).unwrap();
/// let lemke = Lemke::new(LemkeSettings {
///     max_pivots: Some(100),
///     ..Default::default()
/// });
/// assert_eq!(lemke.solve(&none).unwrap().status, LcpStatus::RayTermination);
/// ```
#[derive(Debug, Clone, Default)]
pub struct Lemke {
    /// The settings.
    pub settings: LemkeSettings,
    /// The rule for ties in the ratio test: always lexicographic, except in
    /// the test that shows why.
    tie_break: TieBreak,
}

impl Lemke {
    /// Lemke with the given settings.
    pub fn new(settings: LemkeSettings) -> Self {
        Self {
            settings,
            tie_break: TieBreak::Lexicographic,
        }
    }
}

impl LcpSolver for Lemke {
    fn name(&self) -> &str {
        "lemke"
    }

    fn solve(&self, lcp: &Lcp) -> Result<LcpSolution, LcpError> {
        let started = Instant::now();
        let n = lcp.dim();
        self.settings.validate(n)?;
        let cover = self.settings.cover.clone().unwrap_or_else(|| vec![1.0; n]);
        let (max_pivots, refactor_every) =
            pivot_limits(self.settings.max_pivots, self.settings.refactor_every, n);
        let assemble =
            |status, z, pivots| LcpSolution::assemble(self.name(), lcp, status, z, pivots, started);
        // q >= 0: z = 0 solves it.
        let tolerance = self.settings.tolerance.unwrap_or(SOLVED_TOLERANCE);
        if lcp.q().iter().all(|&v| v >= 0.0) {
            return Ok(assemble(LcpStatus::Solved, vec![0.0; n], 0).judged(tolerance));
        }
        let run = |budget, refactor, rule| self.path(lcp, &cover, budget, refactor, rule);
        Ok(
            solve_in_two_passes(self.name(), lcp, started, max_pivots, refactor_every, &run)
                .judged(tolerance),
        )
    }
}

/// How a walk along the path ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum End {
    /// `z0` left the basis: the complementary basis solves the problem.
    Z0Left,
    /// No variable blocks the entering one.
    Ray,
    /// The pivot limit, or a singular refactorisation.
    Stopped(LcpStatus),
}

impl Lemke {
    /// One walk along the almost-complementary path.
    fn path(
        &self,
        lcp: &Lcp,
        cover: &[f64],
        max_pivots: usize,
        refactor_every: usize,
        rule: PivotRule,
    ) -> (LcpStatus, Vec<f64>, usize) {
        let mut t = Tableau::new(lcp, Some(cover));
        let (end, pivots) = self.walk(&mut t, lcp.q(), cover, (max_pivots, refactor_every), rule);
        match end {
            End::Z0Left => {
                let z = polish(lcp, t.z(), &t.z_basic());
                (LcpStatus::Solved, z, pivots)
            }
            End::Ray => {
                // A ray; but when z0 sits at round-off (degenerate) the
                // complementary part of the basis may already be a solution.
                let z0 = t.row_of(Var::Artificial).map_or(0.0, |r| t.values()[r]);
                if z0.abs() <= VALUE_ROUNDOFF * crate::dense::amax(t.values()) {
                    let z = polish(lcp, t.z(), &t.z_basic());
                    if Residual::of_accurate(lcp, &z).is_solved() {
                        return (LcpStatus::Solved, z, pivots);
                    }
                }
                (LcpStatus::RayTermination, t.z(), pivots)
            }
            End::Stopped(status) => (status, t.z(), pivots),
        }
    }

    /// The pivots of one walk on `t` (the starting tableau of the problem
    /// with this `q`), with `(max_pivots, refactor_every)`: how it ended
    /// and the pivots made.
    fn walk(
        &self,
        t: &mut Tableau<'_>,
        q: &[f64],
        cover: &[f64],
        (max_pivots, refactor_every): (usize, usize),
        rule: PivotRule,
    ) -> (End, usize) {
        let n = q.len();
        // First pivot: z0 enters at max_i(-q_i / d_i); among ties the
        // largest index, which is the lexicographic choice for the
        // perturbation q + (eps, eps^2, ...).
        let mut first = 0;
        let mut best = f64::NEG_INFINITY;
        for (i, (&qi, &di)) in q.iter().zip(cover.iter()).enumerate() {
            let r = -qi / di;
            if r >= best {
                best = r;
                first = i;
            }
        }
        let col = t.column(Var::Artificial);
        t.pivot(first, Var::Artificial, &col);
        let mut entering = Var::Z(first);
        let mut pivots = 1;

        loop {
            if pivots >= max_pivots {
                return (End::Stopped(LcpStatus::MaxPivots), pivots);
            }
            if pivots % refactor_every == 0 && !t.refactor() {
                return (End::Stopped(LcpStatus::NumericalFailure), pivots);
            }
            let col = t.column(entering);
            let tol = t.pivot_thresholds(entering, &col, rule);
            let rows: Vec<usize> = (0..n).filter(|&i| col[i] > tol[i]).collect();
            let artificial_row = t.row_of(Var::Artificial);
            let Some(row) = t.min_ratio(&col, &rows, artificial_row, self.tie_break) else {
                return (End::Ray, pivots);
            };
            let leaving = t.basic()[row];
            t.pivot(row, entering, &col);
            pivots += 1;
            if leaving == Var::Artificial {
                return (End::Z0Left, pivots);
            }
            entering = leaving.complement();
        }
    }

    /// [`LcpSolver::solve`] on `LCP(q, D1 M D2)` (M from `lcp`, `scale` =
    /// `(D1, D2)`, powers of 2) without its scaled copy: the tableau forms
    /// the columns it reads, and the answer is judged on a matrix holding
    /// only the columns of its basis (all that the polish and the residual
    /// read; the other columns are never written). The same answer, bit
    /// for bit, as `solve` on the scaled copy when the first walk ends with
    /// `z0` leaving and its answer meets the bar; `None` otherwise (and for
    /// `q >= 0`), when the caller solves the scaled copy instead.
    pub(crate) fn solve_scaled(
        &self,
        lcp: &Lcp,
        q: &[f64],
        scale: (&[f64], &[f64]),
    ) -> Result<Option<LcpSolution>, LcpError> {
        let started = Instant::now();
        let n = lcp.dim();
        self.settings.validate(n)?;
        if q.iter().all(|&v| v >= 0.0) {
            return Ok(None);
        }
        let cover = self.settings.cover.clone().unwrap_or_else(|| vec![1.0; n]);
        let limits = pivot_limits(self.settings.max_pivots, self.settings.refactor_every, n);
        let mut t = Tableau::of_scaled(lcp, q, Some(scale), Some(&cover));
        let (end, pivots) = self.walk(&mut t, q, &cover, limits, PivotRule::ColumnRelative);
        if end != End::Z0Left {
            return Ok(None);
        }
        let basis = t.z_basic();
        let on_basis = BasisColumns::new(lcp, scale, &basis);
        let z = on_basis.polish(q, t.z(), &basis);
        let w = on_basis.w_accurate(q, &z);
        let residual = on_basis.residual(q, &z, &w);
        if !residual.is_solved() {
            return Ok(None);
        }
        let sol = LcpSolution {
            solver: self.name().to_string(),
            status: LcpStatus::Solved,
            z,
            w,
            pivots,
            residual,
            seconds: started.elapsed().as_secs_f64(),
        };
        let tolerance = self.settings.tolerance.unwrap_or(SOLVED_TOLERANCE);
        Ok(Some(sol.judged(tolerance)))
    }
}

/// The columns of `D1 M D2` on a basis (in increasing order), all that the
/// polish and the residual of an answer with `z` basic there read: the
/// same sums, in the same order, as on the whole scaled matrix.
struct BasisColumns {
    /// Column k is column `basis[k]` of `D1 M D2`.
    m: Dense,
    /// `position[j]`: the column of index j in `m`.
    position: Vec<usize>,
}

impl BasisColumns {
    fn new(lcp: &Lcp, (d1, d2): (&[f64], &[f64]), basis: &[usize]) -> Self {
        let n = lcp.dim();
        let mut sorted = basis.to_vec();
        sorted.sort_unstable();
        let mut m = Dense::zeros(n, sorted.len());
        let mut position = vec![usize::MAX; n];
        for (k, &j) in sorted.iter().enumerate() {
            position[j] = k;
            let cj = d2[j];
            for ((dst, &v), &ri) in m.col_mut(k).iter_mut().zip(lcp.dense().col(j)).zip(d1) {
                *dst = v * ri * cj;
            }
        }
        Self { m, position }
    }

    fn col(&self, j: usize) -> &[f64] {
        self.m.col(self.position[j])
    }

    /// `z` on the basis columns (zero elsewhere, as every `z` here is).
    fn compact(&self, z: &[f64]) -> Vec<f64> {
        let mut x = vec![0.0; self.m.ncols()];
        for (j, &zj) in z.iter().enumerate() {
            if zj != 0.0 {
                x[self.position[j]] = zj;
            }
        }
        x
    }

    /// [`crate::Lcp::w_accurate`].
    fn w_accurate(&self, q: &[f64], z: &[f64]) -> Vec<f64> {
        crate::residual::accurate_affine(&self.m, &self.compact(z), q)
    }

    /// [`Residual::of_pair`] (q has a negative entry, so `||M||_inf` is
    /// never needed).
    fn residual(&self, q: &[f64], z: &[f64], w: &[f64]) -> Residual {
        let unused = || unreachable!("q has a negative entry");
        Residual::of_pair_by(q, z, w, unused, &|j| self.col(j))
    }

    /// [`Residual::of`]: `w = M z`, then `+ q`, as [`crate::Lcp::w_of`].
    fn residual_of(&self, q: &[f64], z: &[f64]) -> Residual {
        let mut w = self.m.mul_vec(&self.compact(z));
        for (wi, qi) in w.iter_mut().zip(q) {
            *wi += qi;
        }
        self.residual(q, z, &w)
    }

    /// [`polish`] on the basis `active`.
    fn polish(&self, q: &[f64], tableau_z: Vec<f64>, active: &[usize]) -> Vec<f64> {
        let entry = |i: usize, j: usize| self.m[(i, self.position[j])];
        let Some(recomputed) = solve_on_basis_by(q, entry, active, Some(&tableau_z)) else {
            return tableau_z;
        };
        let r_new = self.residual_of(q, &recomputed).natural;
        let r_old = self.residual_of(q, &tableau_z).natural;
        if r_new <= r_old || r_old.is_nan() {
            recomputed
        } else {
            tableau_z
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn degenerate_problem_cycles_without_the_lexicographic_rule() {
        // Found by a search over small integer problems with q in {0, -1}:
        // the first-index tie rule cycles, the lexicographic rule solves it.
        let m = [
            -1.0, -1.0, 2.0, 1.0, -2.0, 0.0, 2.0, 0.0, -2.0, 0.0, -2.0, -2.0, 1.0, 2.0, 1.0, -2.0,
            0.0, 0.0, 1.0, -2.0, 1.0, 2.0, -2.0, -1.0, -1.0,
        ];
        let p = Lcp::from_rows(5, &m, &[-1.0, 0.0, -1.0, 0.0, -1.0]).unwrap();
        let plain = Lemke {
            settings: LemkeSettings {
                max_pivots: Some(500),
                ..Default::default()
            },
            tie_break: TieBreak::FirstIndex,
        };
        assert_eq!(plain.solve(&p).unwrap().status, LcpStatus::MaxPivots);
        let lex = Lemke::default().solve(&p).unwrap();
        assert_eq!(lex.status, LcpStatus::Solved);
        assert!(lex.pivots < 20);
    }

    #[test]
    fn the_walk_through_the_scaling_is_the_walk_on_the_scaled_copy() {
        // A nonsymmetric P-matrix (positive diagonal, strictly dominant
        // rows) and power-of-2 diagonals D1, D2.
        let n = 4;
        let m = [
            4.0, 1.0, 0.0, 2.0, -1.0, 3.0, 1.0, 0.5, 0.0, 2.0, 5.0, 1.0, 1.0, 0.0, -1.5, 3.0,
        ];
        let q = [-1.0, 0.5, -2.0, -0.25];
        let (d1, d2) = ([0.5, 2.0, 0.25, 1.0], [4.0, 0.5, 1.0, 0.125]);
        let lcp = Lcp::from_rows(n, &m, &q).unwrap();
        let scaled_m: Vec<f64> = (0..n * n).map(|k| m[k] * d1[k / n] * d2[k % n]).collect();
        let scaled_q: Vec<f64> = (0..n).map(|i| q[i] * d1[i]).collect();
        let scaled = Lcp::from_rows(n, &scaled_m, &scaled_q).unwrap();
        let copy = Lemke::default().solve(&scaled).unwrap();
        let viewed = Lemke::default()
            .solve_scaled(&lcp, &scaled_q, (&d1, &d2))
            .unwrap()
            .expect("a certified walk");
        assert_eq!(copy.status, LcpStatus::Solved);
        assert_eq!(viewed.status, copy.status);
        assert_eq!(viewed.pivots, copy.pivots);
        assert_eq!(viewed.z, copy.z);
        assert_eq!(viewed.w, copy.w);
        assert_eq!(viewed.residual, copy.residual);
        // q >= 0: no walk, the caller solves the copy.
        let none = Lemke::default().solve_scaled(&lcp, &[1.0; 4], (&d1, &d2));
        assert!(none.unwrap().is_none());
    }
}
