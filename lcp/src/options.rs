//! [`SolveOptions`]: what a caller of [`crate::solve_lcp_with`] sets, one
//! place for every method's settings and their validation.

use crate::bpp::validate_warm_start;
use crate::residual::validate_tolerance;
#[cfg(feature = "qp")]
use crate::QpSettings;
use crate::{
    BlockPivotingSettings, DantzigSettings, LcpError, LemkeSettings, Method, PgsSettings,
    SOLVED_TOLERANCE,
};

/// Options of [`solve_lcp_with`](crate::solve_lcp_with): the method, the tolerance, the pivot
/// limit, a warm start, equilibration, and each method's own settings.
/// Build it with `..Default::default()` (new fields may be added); every
/// setting is validated by [`solve_lcp_with`](crate::solve_lcp_with), an invalid one is an
/// [`LcpError::InvalidSetting`] naming the field.
///
/// ```
/// use lcpsolve::{solve_lcp_with, Lcp, Method, SolveOptions};
/// let p = Lcp::from_rows(2, &[2.0, 1.0, 1.0, 2.0], &[-5.0, -6.0]).unwrap();
/// let options = SolveOptions {
///     solver: Method::Auto,
///     tolerance: 1e-10,
///     max_pivots: Some(100),
///     ..Default::default()
/// };
/// let report = solve_lcp_with(&p, &options).unwrap();
/// assert!(report.solution.status.is_solved());
///
/// // A warm start: the indices expected to have z_i > 0 (both, here).
/// let warm = SolveOptions {
///     warm_start: Some(vec![true, true]),
///     ..Default::default()
/// };
/// let again = solve_lcp_with(&p, &warm).unwrap();
/// assert_eq!(again.solution.solver, "bpp");
/// assert_eq!(again.solution.pivots, 1); // one factorisation, certified
///
/// let bad = SolveOptions { tolerance: f64::NAN, ..Default::default() };
/// assert!(solve_lcp_with(&p, &bad).is_err());
/// let short = SolveOptions { warm_start: Some(vec![true]), ..Default::default() };
/// assert!(solve_lcp_with(&p, &short).unwrap_err().to_string().contains("warm_start"));
/// ```
///
/// **Without the `qp` feature** (`default-features = false`): the field
/// `qp` does not exist, [`Method::Qp`] and `cross_check: true` are an
/// [`LcpError::InvalidSetting`] ("needs the `qp` feature"), and `auto`
/// leaves the QP out of its order. On a proven P-matrix nothing changes
/// (block pivoting and Lemke are proven there and come first). On a PSD
/// matrix that is not proven P, an answer that only the QP found
/// (after block pivoting, Lemke and Dantzig all failed: a `max_pivots`,
/// `ray_termination`, `numerical_failure` or `inaccurate` attempt) is
/// reported with the best of the other attempts' statuses instead of
/// `solved` (or the QP's `infeasible`); for n <= 16 enumeration still runs
/// after them.
#[derive(Debug, Clone)]
pub struct SolveOptions {
    /// The method. Default: [`Method::Auto`]. `Enumerate` is limited to
    /// n <= [`crate::MAX_ENUMERATION_DIM`] (an error beyond).
    pub solver: Method,
    /// The bar for `Solved`: `r <= tolerance` (see [`Residual`](crate::Residual)), for every
    /// method; in (0, 1). Default: 1e-12 ([`crate::SOLVED_TOLERANCE`]).
    pub tolerance: f64,
    /// The pivot limit of Lemke and Dantzig, replacing their own settings'
    /// `max_pivots` when given; > 0. Default: `None` (their default,
    /// `50 n + 1000`). Block pivoting keeps its own iteration limit, and
    /// projected Gauss-Seidel its sweep limit (`pgs.max_sweeps`).
    pub max_pivots: Option<usize>,
    /// With `Auto`, also solve by the QP (when M is PSD) and report the
    /// difference. Default: false.
    pub cross_check: bool,
    /// Solve an equilibrated problem (rows and columns of M, and q, scaled
    /// by powers of 2, see the crate docs) and call an answer `Solved` only
    /// when it meets the bar on it and on the original data. Default: true.
    pub equilibrate: bool,
    /// Classify M ([`MatrixClass::of`](crate::MatrixClass::of), one Cholesky of `(M + M^T)/2`:
    /// about n^3 / 3 flops) even when the order of attempts does not need
    /// it, so that [`LcpReport::class`](crate::LcpReport::class) is always there. Default: false.
    pub classify: bool,
    /// A starting active set, n entries: `warm_start[i]` true when `z_i`
    /// is expected to be positive, e.g. from the previous solve of a
    /// nearby problem (`z_i > 0` of its answer). Used by block pivoting
    /// (`bpp`, and `auto` when it tries block pivoting), which starts from
    /// it instead of the empty set; a wrong guess costs iterations, not the
    /// answer (the same certification). Lemke, Dantzig, the QP and
    /// enumeration cannot use it and ignore it. It overrides
    /// `bpp.warm_start`. Default: `None`.
    pub warm_start: Option<Vec<bool>>,
    /// Settings for Lemke.
    pub lemke: LemkeSettings,
    /// Settings for Dantzig.
    pub dantzig: DantzigSettings,
    /// Settings for block principal pivoting.
    pub bpp: BlockPivotingSettings,
    /// Settings for projected Gauss-Seidel / SOR ([`Method::Pgs`]): its
    /// sweep limit `max_sweeps` and its `relaxation`; its bar is
    /// `tolerance` above.
    pub pgs: PgsSettings,
    /// Settings for the QP (feature `qp`).
    #[cfg(feature = "qp")]
    pub qp: QpSettings,
}

impl Default for SolveOptions {
    fn default() -> Self {
        Self {
            solver: Method::Auto,
            tolerance: SOLVED_TOLERANCE,
            max_pivots: None,
            cross_check: false,
            equilibrate: true,
            classify: false,
            warm_start: None,
            lemke: LemkeSettings::default(),
            dantzig: DantzigSettings::default(),
            bpp: BlockPivotingSettings::default(),
            pgs: PgsSettings::default(),
            #[cfg(feature = "qp")]
            qp: QpSettings::default(),
        }
    }
}

impl SolveOptions {
    /// Checks every setting (those of methods that will not run as well)
    /// against a problem of dimension `n`.
    pub fn validate(&self, n: usize) -> Result<(), LcpError> {
        validate_tolerance("tolerance", self.tolerance)?;
        if self.max_pivots == Some(0) {
            return Err(LcpError::InvalidSetting {
                field: "max_pivots",
                reason: "must be > 0".into(),
            });
        }
        validate_warm_start(self.warm_start.as_deref(), n)?;
        self.lemke.validate(n)?;
        self.dantzig.validate()?;
        self.bpp.validate_for(n)?;
        self.pgs.validate()?;
        #[cfg(feature = "qp")]
        self.qp.validate()?;
        #[cfg(not(feature = "qp"))]
        {
            if self.solver == Method::Qp {
                return Err(crate::method::qp_unavailable());
            }
            if self.cross_check {
                return Err(LcpError::InvalidSetting {
                    field: "cross_check",
                    reason: "the QP cross-check needs the `qp` feature of the lcp crate".into(),
                });
            }
        }
        Ok(())
    }

    /// Lemke's settings with the options' pivot limit and tolerance.
    pub(crate) fn lemke_settings(&self) -> LemkeSettings {
        LemkeSettings {
            max_pivots: self.max_pivots.or(self.lemke.max_pivots),
            tolerance: Some(self.tolerance),
            ..self.lemke.clone()
        }
    }

    /// Block pivoting's settings with the options' tolerance (its iteration
    /// limit is its own: one factorisation per iteration).
    pub(crate) fn bpp_settings(&self) -> BlockPivotingSettings {
        BlockPivotingSettings {
            tolerance: Some(self.tolerance),
            warm_start: self
                .warm_start
                .clone()
                .or_else(|| self.bpp.warm_start.clone()),
            ..self.bpp.clone()
        }
    }

    /// Projected Gauss-Seidel's settings with the options' tolerance (its
    /// sweep limit is its own).
    pub(crate) fn pgs_settings(&self) -> PgsSettings {
        PgsSettings {
            tolerance: Some(self.tolerance),
            ..self.pgs.clone()
        }
    }

    /// Dantzig's settings with the options' pivot limit and tolerance.
    pub(crate) fn dantzig_settings(&self) -> DantzigSettings {
        DantzigSettings {
            max_pivots: self.max_pivots.or(self.dantzig.max_pivots),
            tolerance: Some(self.tolerance),
            ..self.dantzig.clone()
        }
    }
}
