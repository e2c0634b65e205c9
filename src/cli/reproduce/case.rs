//! One case of a study as it ran: its scene and its results (or why it
//! failed), what every section of the report reads.

use lcrpim::simulation::Results;

/// One case's outcome.
#[derive(Debug)]
pub struct CaseRun {
    /// Study index in the manifest.
    pub study: usize,
    /// Case index in the study.
    pub case: usize,
    /// The scene it ran.
    pub scene: lcrpim::scene::Scene,
    /// Its results, or the error that stopped it.
    pub results: Result<Results, String>,
    /// Wall time of `simulate` (bodies, factorisation, contact; no output).
    pub seconds: f64,
}

impl CaseRun {
    /// Nodes over all deformable bodies.
    pub fn nodes(&self) -> usize {
        self.results
            .as_ref()
            .map_or(0, |r| r.bodies.iter().map(|b| b.model.nodes.len()).sum())
    }
}
