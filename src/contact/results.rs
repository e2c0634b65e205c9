//! What a load step reports: per pair, and about its LCP.

use nalgebra::DVector;
use serde::Serialize;

use lcp::LcpStatus;

use crate::contact::law::PairState;

/// A pair after a step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PairResult {
    /// Total pressure `tau_n` (positive in compression).
    pub pressure: f64,
    /// Total shear `tau_s` on body 2 along `s`.
    pub shear: f64,
    /// Current normal gap.
    pub gap: f64,
    /// Tangential slip of body 2 relative to body 1 along `s` in this step.
    pub slip_increment: f64,
    /// Accumulated tangential slip over all steps.
    pub slip: f64,
    /// The state.
    pub state: PairState,
    /// Whether the pair has lost its adhesion.
    pub debonded: bool,
}

/// What the LCP of a step did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LcpReport {
    /// LCP rows.
    pub rows: usize,
    /// The solver's name.
    pub solver: String,
    /// Status of the last solve.
    pub status: LcpStatus,
    /// The last solve was not `Solved` and was accepted by
    /// `[contact] accept_residual`.
    pub accepted_by_residual: bool,
    /// The last solve was not `Solved` on its own data (a `q` that
    /// vanishes: unloading to zero) and met the bar on the run's scale.
    pub judged_on_run_scale: bool,
    /// Pivots (or iterations) summed over the debonding loop.
    pub pivots: usize,
    /// Natural residual of the last solve.
    pub residual: f64,
    /// Solves in the debonding loop (1 when nothing debonded).
    pub solves: usize,
    /// Whether the scaled `M` is symmetric (every pair frictionless or
    /// normal-only).
    pub symmetric: bool,
    /// Seconds in the LCP solver(s).
    pub seconds: f64,
    /// The QP (or other) cross-check of the final LCP, when asked for and
    /// `M` is symmetric.
    pub cross_check: Option<CrossCheck>,
}

/// A second solver's answer to the final LCP of a step. Its failure is
/// recorded here and does not fail the step: the step's own solver already
/// gave an accepted answer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CrossCheck {
    /// The other solver's name.
    pub solver: String,
    /// The largest traction difference relative to the largest traction;
    /// `None` when the other solver failed.
    pub difference: Option<f64>,
    /// Why the other solver failed, if it did.
    pub error: Option<String>,
}

/// The results of a step.
#[derive(Debug, Clone)]
pub struct StepReport {
    /// Incremental displacement of the unknowns.
    pub u_increment: DVector<f64>,
    /// Per pair.
    pub pairs: Vec<PairResult>,
    /// The LCP, when there is contact.
    pub lcp: Option<LcpReport>,
    /// Pairs that debonded in this step.
    pub newly_debonded: usize,
    /// The condensed LCP of the step's last solve (`z = delta`), when
    /// there is contact and the driver keeps it (`--dump-lcp`).
    pub problem: Option<lcp::Lcp>,
    /// The step's increments of the free rigid translations (empty
    /// without force-controlled rigid bodies).
    pub rigid_motion: Vec<f64>,
}
