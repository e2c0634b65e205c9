//! `solve_lcp`: the entry point for other codes.
//!
//! It screens M with O(n^2) checks, tries block pivoting first when M may
//! be P or PSD, classifies M ([`MatrixClass`]) only when that attempt
//! fails, tries the methods proven for the class next, verifies every
//! answer with the shared residual, and can cross-check a pivoting answer
//! against the QP. The report says which solver produced the answer and
//! what every attempt gave.
//!
//! Order of attempts:
//!
//! | M (equilibrated)                                   | order                           |
//! |----------------------------------------------------|---------------------------------|
//! | may be P or PSD (O(n^2) screen, see below)         | BPP (from a guess, then from the empty set); then Lemke, Dantzig, QP (if PSD) |
//! | anything else                                      | Lemke, Dantzig, BPP             |
//! | (every order, when all fail and M's diagonal is positive) | then PGS                 |
//!
//! The screen: every diagonal entry and 2 x 2 principal minor of M
//! positive (necessary for P), or nonnegative diagonal and no 2 x 2
//! principal minor of `(M + M^T)/2` indefinite (necessary for PSD). Block
//! pivoting's answer is certified like every other, so on these matrices
//! the classification's Cholesky (about n^3/3 flops, more than block
//! pivoting's few factorisations of the free set) is paid only when block
//! pivoting fails; unless M is proven P without a factorisation (diagonal
//! dominance, triangular), a stall of the block exchanges ends it
//! ([`BlockPivotingSettings::stop_at_stall`]). When all of these fail and
//! n <= 16, exhaustive enumeration of the complementary bases follows.
//! Without the `qp` feature the QP is left out (see [`SolveOptions`]).
//! Last, when M has a positive diagonal and no attempt proved that there
//! is no solution, projected Gauss-Seidel (at most
//! [`LAST_RESORT_SWEEPS`] sweeps unless its settings give a limit): it
//! proves nothing when it fails, but an answer it reaches is certified like
//! every other. A frictional contact LCP of a suspended block
//! (`tests/data/contact/hold-and-pull-step3.dat`: not P, not PSD) ended Lemke
//! on a ray and block pivoting inaccurate; 93 sweeps solve it to 2.6e-13.
//!
//! The guess: without a caller's warm start, and when M has a positive
//! diagonal, a few projected Gauss-Seidel sweeps from `z = 0` (at most 8,
//! one pass over M each, stopping when the set of `z_i > 0` has not changed
//! for two sweeps) give block pivoting its starting set: one factorisation
//! instead of two to four on well-conditioned problems. Block pivoting from
//! the guess is certified like every attempt; when it fails, block
//! pivoting runs again from the empty set, then the order goes on.
//!
//! Before all of these, one O(n^2) pass finds a row that no `z >= 0` can
//! make feasible ([`infeasible_row`]: `q_i < 0` and no positive entry in
//! row i of M); such a problem is reported `infeasible` at once. When no
//! attempt solves the problem and one proved it infeasible (the QP), the
//! report says `infeasible`.

use std::time::Instant;

use serde::Serialize;

use crate::equilibrate::Equilibrated;
use crate::infeasible::{strongest_status, trivially_infeasible};
use crate::options::SolveOptions;

use crate::classify::Screen;
use crate::scan::ColumnScan;
use crate::{
    BlockPivoting, BlockPivotingSettings, Dantzig, Enumeration, Lcp, LcpError, LcpSolution,
    LcpSolver, LcpStatus, Lemke, MatrixClass, Method, PgsSettings, ProjectedGaussSeidel,
};
#[cfg(feature = "qp")]
use crate::{QpSolver, Residual};

/// The largest n for which `solve_lcp` falls back to enumeration: all
/// of [`crate::MAX_ENUMERATION_DIM`]. Its `2^16` bases took 0.14-0.41 s on
/// the review's planted n = 16 problems that every other method failed
/// (`lcp/tests/data/review/`), a last resort's price.
pub(crate) const ENUMERATION_FALLBACK_DIM: usize = crate::MAX_ENUMERATION_DIM;

/// One method's outcome during `solve_lcp`.
#[derive(Debug, Clone, Serialize)]
pub struct Attempt {
    /// The method.
    pub solver: String,
    /// Its status.
    pub status: LcpStatus,
    /// Its residual `r` on the original data.
    pub residual: f64,
    /// Its residual on the equilibrated problem, when one was solved.
    pub residual_equilibrated: Option<f64>,
    /// Its pivots or iterations.
    pub pivots: usize,
    /// Wall-clock seconds of this attempt (solve, unscaling, residual).
    pub seconds: f64,
    /// Wall-clock seconds inside the method itself: its solve of the
    /// working data, with its own judgement of its answer on that data,
    /// but without the unscaling and the judgement on the original data
    /// (the rest of `seconds`).
    pub method_seconds: f64,
}

/// The difference between the chosen answer and the QP's.
#[derive(Debug, Clone, Serialize)]
pub struct CrossCheck {
    /// The QP's status.
    pub qp_status: LcpStatus,
    /// The QP's residual.
    pub qp_residual: f64,
    /// `||z - z_qp||_inf / ||z||_inf` (relative, no absolute floor).
    pub z_difference: f64,
}

/// What `solve_lcp` did and found.
#[derive(Debug, Clone, Serialize)]
pub struct LcpReport {
    /// The best answer found (solved, or the smallest residual if none was).
    pub solution: LcpSolution,
    /// What the classification found out about M ([`MatrixClass::of`]),
    /// when it ran: always with `classify` or `cross_check`, otherwise
    /// only when the order of attempts needed it. `auto` does not classify
    /// when its first attempt, block pivoting, is certified (it goes first
    /// whenever O(n^2) checks allow M to be P or PSD), nor does a single
    /// named method: `None` then.
    pub class: Option<MatrixClass>,
    /// Every method tried, in order.
    pub attempts: Vec<Attempt>,
    /// The QP cross-check, when asked for and applicable.
    pub cross_check: Option<CrossCheck>,
    /// Whether the methods ran on an equilibrated problem (false when the
    /// data were already well scaled, or with `equilibrate: false`).
    pub equilibrated: bool,
    /// The chosen answer's residual on the equilibrated problem.
    pub residual_equilibrated: Option<f64>,
}

/// Solves LCP(q, M) for a row-major `M` (n x n), choosing the method.
pub fn solve_lcp(n: usize, m_row_major: &[f64], q: &[f64]) -> Result<LcpReport, LcpError> {
    let lcp = Lcp::from_rows(n, m_row_major, q)?;
    solve_lcp_with(&lcp, &SolveOptions::default())
}

/// Solves LCP(q, M) for nalgebra data, choosing the method (feature
/// `nalgebra`).
#[cfg(feature = "nalgebra")]
pub fn solve_lcp_dense(
    m: nalgebra::DMatrix<f64>,
    q: nalgebra::DVector<f64>,
) -> Result<LcpReport, LcpError> {
    solve_lcp_with(&Lcp::new(m, q)?, &SolveOptions::default())
}

/// Solves `lcp` with the given options.
///
/// With [`Method::Auto`] it tries block pivoting first when O(n^2) checks
/// allow M to be P or PSD, classifies M ([`MatrixClass`]) only when that
/// fails, verifies every answer with the shared residual and falls back to
/// the next method when one fails (the order is in the module docs:
/// block pivoting, a few dense factorisations, then Lemke, then Dantzig,
/// slower than Lemke at large n; the QP on PSD matrices; enumeration for
/// n <= 16). `bpp` is followed by Lemke when it fails; any other method
/// runs alone. Every setting in `options` is validated, whichever methods
/// run.
///
/// ```
/// use lcpsolve::{solve_lcp_with, Lcp, Method, SolveOptions};
/// let p = Lcp::from_rows(2, &[2.0, 1.0, 1.0, 2.0], &[-5.0, -6.0]).unwrap();
/// # #[cfg(feature = "qp")]
/// # {
/// let options = SolveOptions {
///     cross_check: true,
///     ..Default::default()
/// };
/// let report = solve_lcp_with(&p, &options).unwrap();
/// assert!(report.solution.status.is_solved());
/// assert!(report.class.unwrap().p_matrix); // classified for the cross-check
/// assert!(report.cross_check.unwrap().z_difference < 1e-8);
/// # }
///
/// // One method only, by name.
/// let options = SolveOptions {
///     solver: "lemke".parse::<Method>().unwrap(),
///     ..Default::default()
/// };
/// let report = solve_lcp_with(&p, &options).unwrap();
/// assert_eq!(report.solution.solver, "lemke");
/// assert_eq!(report.attempts.len(), 1);
/// ```
pub fn solve_lcp_with(lcp: &Lcp, options: &SolveOptions) -> Result<LcpReport, LcpError> {
    let started = Instant::now();
    // Every setting is checked, not only those of the methods that run.
    options.validate(lcp.dim())?;
    // One pass over M for the screens, the first round of equilibration
    // and the infeasibility screen.
    let scan = ColumnScan::of(lcp.dense());
    if options.solver == Method::Auto {
        if let Some(report) = trivially_infeasible(lcp, &scan.raisable, started) {
            return Ok(report);
        }
    }
    let (scaled, equilibrate, screens) = working_data(lcp, &scan, options.equilibrate);
    // The equilibrated problem, written when a method needs it (Lemke reads
    // the columns it pivots on through the scaling instead).
    let scaled = equilibrate.then_some(&scaled);
    let work = || scaled.and_then(Equilibrated::lcp).unwrap_or(lcp);
    let work_screen = screens.work_screen();
    let full_class = || screens.class(lcp, scaled);
    let mut class: Option<MatrixClass> = (options.classify
        || (options.cross_check && options.solver == Method::Auto))
        .then(full_class);
    let mut lemke_settings = options.lemke_settings();
    if equilibrate {
        // A caller's covering vector d becomes D1 d (the same path as with d
        // on the data); the default, e, is e on the equilibrated problem.
        if let (Some(d), Some(s)) = (&lemke_settings.cover, scaled) {
            lemke_settings.cover = Some(s.cover(d));
        }
    }
    let lemke = Lemke::new(lemke_settings);
    let dantzig = Dantzig::new(options.dantzig_settings());
    let bpp = BlockPivoting::new(options.bpp_settings());
    // Tried first by `auto` whenever the O(n^2) screen allows P or PSD:
    // its answer is certified like every other, so the classification's
    // Cholesky (about n^3 / 3 flops, more than block pivoting's few
    // factorisations of the free set) is paid for only when it fails.
    // Unless M is proven P, a stall ends it (no Murty pivots).
    let bpp_first = BlockPivoting::new(BlockPivotingSettings {
        stop_at_stall: !work_screen.p_proven,
        ..options.bpp_settings()
    });
    #[cfg(feature = "qp")]
    let qp = QpSolver::new(options.qp.clone());
    let enumeration = Enumeration;
    let pgs = ProjectedGaussSeidel::new(options.pgs_settings());
    let pgs_last = ProjectedGaussSeidel::new(PgsSettings {
        max_sweeps: Some(options.pgs.max_sweeps.unwrap_or(LAST_RESORT_SWEEPS)),
        ..options.pgs_settings()
    });
    let mut attempts = Vec::new();
    let mut best: Option<(LcpSolution, Option<f64>)> = None;
    // Whether an attempt proved that there is no solution.
    let proven_infeasible = std::cell::Cell::new(false);
    let mut run = |solvers: &[&dyn LcpSolver]| -> Result<bool, LcpError> {
        for &solver in solvers {
            let (sol, r_eq, attempt) = attempt(solver, &lemke, lcp, scaled, options.tolerance)?;
            if attempt.status == LcpStatus::Infeasible {
                proven_infeasible.set(true);
            }
            attempts.push(attempt);
            let solved = sol.status.is_solved();
            let better = match &best {
                None => true,
                Some((b, _)) => sol.is_better_than(b),
            };
            if better {
                best = Some((sol, r_eq));
            }
            if solved {
                return Ok(true);
            }
        }
        Ok(false)
    };
    match options.solver {
        Method::Lemke => run(&[&lemke])?,
        Method::Dantzig => run(&[&dantzig])?,
        // Lemke takes over when block pivoting stalls.
        Method::Bpp => run(&[&bpp, &lemke])?,
        #[cfg(feature = "qp")]
        Method::Qp => run(&[&qp])?,
        #[cfg(not(feature = "qp"))]
        Method::Qp => return Err(crate::method::qp_unavailable()),
        Method::Enumerate => run(&[&enumeration])?,
        Method::Pgs => run(&[&pgs])?,
        Method::Auto => {
            let tried_bpp = work_screen.block_pivoting_first();
            let guessed = tried_bpp
                .then(|| guessed_start(work(), &bpp_first))
                .flatten();
            if tried_bpp
                && (guessed.as_ref().map_or(Ok(false), |g| run(&[g]))? || run(&[&bpp_first])?)
            {
                true
            } else {
                // The classification decides the rest of the order.
                let c = *class.get_or_insert_with(full_class);
                let mut v: Vec<&dyn LcpSolver> = if tried_bpp {
                    vec![&lemke, &dantzig]
                } else if c.p_matrix || c.positive_semidefinite {
                    vec![&bpp, &lemke, &dantzig]
                } else {
                    vec![&lemke, &dantzig, &bpp]
                };
                #[cfg(feature = "qp")]
                if c.positive_semidefinite {
                    v.push(&qp);
                }
                if lcp.dim() <= ENUMERATION_FALLBACK_DIM {
                    v.push(&enumeration);
                }
                run(&v)?
                    || (!proven_infeasible.get()
                        && work().has_positive_diagonal()
                        && run(&[&pgs_last])?)
            }
        }
    };
    let (mut solution, residual_equilibrated) = best.expect("at least one method is always tried");
    // The strongest status an attempt proved (an infeasibility proof).
    solution.status = strongest_status(solution.status, &attempts);
    #[cfg(feature = "qp")]
    let cross_check = if options.cross_check
        && options.solver == Method::Auto
        && class.is_some_and(|c| c.positive_semidefinite)
        && solution.solver != "qp"
    {
        Some(qp_cross_check(&qp, (lcp, work()), scaled, &solution.z)?)
    } else {
        None
    };
    #[cfg(not(feature = "qp"))]
    let cross_check = None;
    // What the caller waited for: classification, scaling, every attempt.
    solution.seconds = started.elapsed().as_secs_f64();
    Ok(LcpReport {
        solution,
        class,
        attempts,
        cross_check,
        equilibrated: equilibrate,
        residual_equilibrated,
    })
}

/// The sweep limit of `auto`'s last resort, projected Gauss-Seidel, when
/// its settings give none: about as many passes over M as a factorisation
/// of order 3000 costs in flops at n = 1000.
pub const LAST_RESORT_SWEEPS: usize = 1000;

/// The screens of the original data and, when the methods work on an
/// equilibrated copy, of that copy.
struct Screens {
    original: Screen,
    work: Option<Screen>,
}

impl Screens {
    /// The screen of the working data (a P proof of the original carries
    /// over).
    fn work_screen(&self) -> Screen {
        match self.work {
            Some(s) => Screen {
                p_proven: s.p_proven || self.original.p_proven,
                ..s
            },
            None => self.original,
        }
    }

    /// The classification of `lcp` and its working data (`scaled`, when
    /// the methods work on an equilibrated problem), reusing
    /// the screens' O(n^2) checks.
    fn class(&self, lcp: &Lcp, scaled: Option<&Equilibrated>) -> MatrixClass {
        let original_class = MatrixClass::from_screen(lcp.dense(), &self.original);
        match (&self.work, scaled) {
            (Some(ws), Some(scaled)) if !original_class.positive_semidefinite => {
                let c = match scaled.written() {
                    Some(w) => MatrixClass::from_screen(w.dense(), ws),
                    None => MatrixClass::from_screen_of(&scaled.view(), ws, || {
                        scaled.lcp().expect("an equilibrated problem").dense()
                    }),
                };
                MatrixClass {
                    p_matrix: c.p_matrix || original_class.p_matrix,
                    ..c
                }
            }
            _ => original_class,
        }
    }
}

/// Without a caller's warm start, `bpp_first` started from the active set
/// that a few projected sweeps on `work` guess (one factorisation instead
/// of two to four on well-conditioned problems); `None` without a guess.
/// When block pivoting fails from the guess, `auto` runs it again from the
/// empty set.
fn guessed_start(work: &Lcp, bpp_first: &BlockPivoting) -> Option<BlockPivoting> {
    if bpp_first.settings.warm_start.is_some() {
        return None;
    }
    let guess = crate::guess::pgs_active_set(work)?;
    Some(BlockPivoting::new(BlockPivotingSettings {
        warm_start: Some(guess),
        ..bpp_first.settings.clone()
    }))
}

/// The data the methods work on: `lcp` equilibrated (symmetric scaling,
/// which keeps PSD and P, whenever the O(n^2) screen allows PSD; two-sided
/// scaling, which keeps P only, otherwise) when `equilibrate` asks and the
/// scaling is not the identity; whether it is; and the screens. The
/// scaled matrix is written at once when block pivoting will go first
/// (its factorisations need it), otherwise only when a method asks for it.
fn working_data<'a>(
    lcp: &'a Lcp,
    scan: &ColumnScan,
    equilibrate: bool,
) -> (Equilibrated<'a>, bool, Screens) {
    let screen = Screen::from_scan(lcp.dense(), scan);
    let write = equilibrate && screen.block_pivoting_first();
    let scaled = Equilibrated::new(lcp, screen.psd_possible, scan, write);
    let equilibrate = equilibrate && !scaled.is_identity();
    let work = match scaled.scan() {
        Some(s) if equilibrate => Some(match scaled.written() {
            Some(w) => Screen::from_scaled_scan(w.dense(), s, &screen, screen.psd_possible),
            None => Screen::from_scaled_scan(&scaled.view(), s, &screen, screen.psd_possible),
        }),
        _ => None,
    };
    (
        scaled,
        equilibrate,
        Screens {
            original: screen,
            work,
        },
    )
}

/// One method's attempt on the working data (`lcp` equilibrated by
/// `scaled`, or `lcp` itself): its solution judged on the original data
/// (status `solved` only when both the equilibrated and the original
/// residual meet `tolerance`), the equilibrated residual, and the attempt's
/// record. Lemke (`lemke`, the instance `auto` runs) on an equilibrated
/// problem first walks through the scaling without the scaled copy
/// ([`Lemke::solve_scaled`]: the same answer, bit for bit); only when that
/// gives no certified answer is the copy written and solved as usual.
fn attempt(
    solver: &dyn LcpSolver,
    lemke: &Lemke,
    lcp: &Lcp,
    scaled: Option<&Equilibrated>,
    tolerance: f64,
) -> Result<(LcpSolution, Option<f64>, Attempt), LcpError> {
    let attempt_started = Instant::now();
    let viewed = match scaled {
        Some(s) if solver.name() == lemke.name() => {
            let (q, scale) = s.scaling();
            lemke.solve_scaled(lcp, q, scale)?
        }
        _ => None,
    };
    let on_work = match viewed {
        Some(sol) => sol,
        None => solver.solve(scaled.and_then(Equilibrated::lcp).unwrap_or(lcp))?,
    }
    .judged(tolerance);
    let method_seconds = attempt_started.elapsed().as_secs_f64();
    let (sol, r_eq) = match scaled {
        Some(scaled) => {
            // Solved on both the equilibrated and the original data.
            let z = scaled.unscale(&on_work.z);
            let sol = LcpSolution::assemble(
                &on_work.solver,
                lcp,
                on_work.status,
                z,
                on_work.pivots,
                attempt_started,
            )
            .judged(tolerance);
            let status = if on_work.status.is_solved() {
                sol.status
            } else {
                on_work.status
            };
            let r_eq = on_work.residual.natural;
            (LcpSolution { status, ..sol }, Some(r_eq))
        }
        None => (on_work, None),
    };
    let record = Attempt {
        solver: sol.solver.clone(),
        status: sol.status,
        residual: sol.residual.natural,
        residual_equilibrated: r_eq,
        pivots: sol.pivots,
        seconds: attempt_started.elapsed().as_secs_f64(),
        method_seconds,
    };
    Ok((sol, r_eq, record))
}

/// The QP's answer beside `z` (the answer of `auto`), on the same working
/// data: its status, its residual on the original data, and the largest
/// difference of the two `z` relative to `z`'s largest entry.
#[cfg(feature = "qp")]
fn qp_cross_check(
    qp: &QpSolver,
    (lcp, work): (&Lcp, &Lcp),
    scaled: Option<&Equilibrated>,
    z: &[f64],
) -> Result<CrossCheck, LcpError> {
    let q_work = qp.solve(work)?;
    let q_z = match scaled {
        Some(scaled) => scaled.unscale(&q_work.z),
        None => q_work.z,
    };
    let diff = z
        .iter()
        .zip(&q_z)
        .fold(0.0_f64, |a, (x, y)| a.max((x - y).abs()))
        / crate::dense::amax(z).max(f64::MIN_POSITIVE);
    Ok(CrossCheck {
        qp_status: q_work.status,
        qp_residual: Residual::of(lcp, &q_z).natural,
        z_difference: diff,
    })
}

/// [`solve_lcp_with`] behind the trait, so that a caller choosing its solver
/// at run time can choose `auto`. The returned solution names the method
/// that produced it; [`LcpSolver::name`] is that of `options.solver`.
///
/// ```
/// use lcpsolve::{AutoSolver, Lcp, LcpSolver};
/// let p = Lcp::from_rows(2, &[2.0, 1.0, 1.0, 2.0], &[-5.0, -6.0]).unwrap();
/// let sol = AutoSolver::default().solve(&p).unwrap();
/// assert!(sol.status.is_solved());
/// assert_eq!(sol.solver, "bpp"); // first choice on a P-matrix
/// ```
#[derive(Debug, Clone, Default)]
pub struct AutoSolver {
    /// Options handed to [`solve_lcp_with`]. Default: `auto`, no cross-check.
    pub options: SolveOptions,
}

impl LcpSolver for AutoSolver {
    fn name(&self) -> &str {
        self.options.solver.name()
    }

    fn solve(&self, lcp: &Lcp) -> Result<LcpSolution, LcpError> {
        Ok(solve_lcp_with(lcp, &self.options)?.solution)
    }

    fn solve_warm(&self, lcp: &Lcp, warm_start: Option<&[bool]>) -> Result<LcpSolution, LcpError> {
        match warm_start {
            None => self.solve(lcp),
            Some(w) => {
                let options = SolveOptions {
                    warm_start: Some(w.to_vec()),
                    ..self.options.clone()
                };
                Ok(solve_lcp_with(lcp, &options)?.solution)
            }
        }
    }
}
