//! `--dump-lcp DIR`: each load step's condensed contact LCP (its last
//! solve), Siconos dense format, as `step<k>.dat`; the LCP of the step that
//! failed, when a step fails, as `step<k>-failed.dat`. The directory is an
//! [`OutputDir`] like `--out` (checked and locked before the run, staged,
//! a manifest, `--force` for a directory of other files), committed when
//! the run ends: with every step's LCP after a success, and with those of
//! the steps before and the failing one after a failure.

use std::path::PathBuf;

use crate::error::Error;
use crate::output::dir::OutputDir;

/// The dump of a run in progress.
pub(crate) struct LcpDump {
    out: OutputDir,
    /// The current step's LCP, staged when the step is done or failed.
    pending: Option<(usize, lcp::Lcp)>,
}

impl LcpDump {
    pub(crate) fn new(out: OutputDir) -> Self {
        Self { out, pending: None }
    }

    /// Step `step`'s LCP (its last solve), to be staged when the step is
    /// done or fails.
    pub(crate) fn pending(&mut self, step: usize, problem: Option<lcp::Lcp>) {
        self.pending = problem.map(|p| (step, p));
    }

    /// The step of the pending LCP passed its checks: stages `step<k>.dat`.
    pub(crate) fn step_done(&mut self) -> Result<(), Error> {
        match self.pending.take() {
            Some((k, p)) => self.out.put(
                &format!("step{k}.dat"),
                lcp::to_siconos_dense(&p).as_bytes(),
            ),
            None => Ok(()),
        }
    }

    /// The run succeeded: commits the dumped LCPs.
    pub(crate) fn finish(self) -> Result<Vec<PathBuf>, Error> {
        self.out.commit()
    }

    /// The run failed: stages the pending LCP (of the failing step) as
    /// `step<k>-failed.dat` and commits.
    pub(crate) fn finish_failed(mut self) -> Result<Vec<PathBuf>, Error> {
        if let Some((k, p)) = self.pending.take() {
            self.out.put(
                &format!("step{k}-failed.dat"),
                lcp::to_siconos_dense(&p).as_bytes(),
            )?;
        }
        self.out.commit()
    }
}
