//! What `lcrpim run` shows on stderr while it runs: one line per stage
//! (with the time since the start), a progress bar over the load steps
//! (drawn only when stderr is a terminal) and, with `-v`, one line per
//! step. `--quiet` shows nothing but errors.

use std::sync::Mutex;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use lcrpim::simulation::{Progress, StepSummary};

/// How much a run tells.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Verbosity {
    /// Errors only.
    Quiet,
    /// Stage lines, the step bar and the final table.
    Normal,
    /// And one line per load step.
    Verbose,
}

/// Draws a run's progress on stderr.
pub struct TerminalProgress {
    verbosity: Verbosity,
    start: Instant,
    bar: Mutex<Option<ProgressBar>>,
}

impl TerminalProgress {
    /// A listener at `verbosity`, its clock started now.
    pub fn new(verbosity: Verbosity) -> Self {
        Self {
            verbosity,
            start: Instant::now(),
            bar: Mutex::new(None),
        }
    }

    /// Prints `line` on stderr above the bar, if there is one.
    fn line(&self, line: &str) {
        let bar = self.bar.lock().unwrap_or_else(|e| e.into_inner());
        match bar.as_ref() {
            Some(b) if !b.is_hidden() => b.suspend(|| eprintln!("{line}")),
            _ => eprintln!("{line}"),
        }
    }

    /// Removes the bar.
    pub fn finish(&self) {
        let mut bar = self.bar.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(b) = bar.take() {
            b.finish_and_clear();
        }
    }
}

impl Progress for TerminalProgress {
    fn stage(&self, name: &str, detail: &str) {
        if name != "steps" {
            self.finish();
        }
        if self.verbosity >= Verbosity::Normal {
            let t = self.start.elapsed().as_secs_f64();
            self.line(&format!("[{t:8.2} s] {name}: {detail}"));
        }
    }

    fn note(&self, message: &str) {
        if self.verbosity >= Verbosity::Normal {
            self.line(&format!("note: {message}"));
        }
    }

    fn step_done(&self, step: &StepSummary, steps: usize) {
        if self.verbosity == Verbosity::Quiet {
            return;
        }
        if self.verbosity == Verbosity::Verbose {
            let lcp = step.lcp.as_ref().map_or("no LCP".to_string(), |l| {
                format!(
                    "LCP {} rows {} by {}, {} pivots, residual {:.1e}",
                    l.rows, l.status, l.solver, l.pivots, l.residual
                )
            });
            let states: Vec<String> = step
                .states
                .iter()
                .map(|(s, n)| format!("{n} {s}"))
                .collect();
            self.line(&format!(
                "  step {}/{steps} (factor {}): {lcp}; {}",
                step.step,
                step.factor,
                states.join(", ")
            ));
        }
        let mut bar = self.bar.lock().unwrap_or_else(|e| e.into_inner());
        let b = bar.get_or_insert_with(|| {
            let b = ProgressBar::new(steps as u64);
            b.set_style(
                ProgressStyle::with_template("  steps {bar:30} {pos}/{len} [{elapsed_precise}]")
                    .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            b
        });
        b.set_position(step.step as u64);
    }
}
