//! What a run tells while it runs: the stage it is in and the load steps
//! done. The library calls a [`Progress`]; the command line draws it
//! (stage lines and a progress bar on stderr), a library caller may log
//! it, and [`Silent`] ignores it.

use crate::simulation::summary::StepSummary;

/// A listener for a run's stages and steps. Every method has an empty
/// default.
pub trait Progress: Send + Sync {
    /// Stage `name` starts (`"bodies"`, `"factorisation"`, `"pairs"`,
    /// `"condensation"`, `"steps"`, `"output"`); `detail` says on what.
    fn stage(&self, _name: &str, _detail: &str) {}
    /// Load step `step.step` of `steps` is done.
    fn step_done(&self, _step: &StepSummary, _steps: usize) {}
    /// Something the user should know that is not an error (a stale
    /// staging directory removed).
    fn note(&self, _message: &str) {}
}

/// Tells nothing.
#[derive(Debug, Default, Clone, Copy)]
pub struct Silent;

impl Progress for Silent {}
