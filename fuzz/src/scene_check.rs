//! The scene target's invariant, shared with `tests/fuzz_scene_replay.rs`:
//! any text is parsed to a validated scene or an error, never a panic; a
//! scene that parses is estimated by the resource guard and, when it is
//! small (at most [`MAX_SIMULATED_NODES`] nodes, no node file), simulated,
//! which must give results or an error, never a panic.

use std::path::Path;

/// Largest scene the check simulates (a few milliseconds).
pub const MAX_SIMULATED_NODES: u64 = 400;

/// Checks one input.
pub fn check_scene(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(scene) = lcrpim::scene::parse_scene(text, Path::new("<fuzz>")) else {
        return;
    };
    let Ok(problem) = lcrpim::scene::Problem::from_scene(&scene, Path::new("/nonexistent")) else {
        return;
    };
    let Ok(estimate) = lcrpim::simulation::resources::check(&problem, Some(2e9)) else {
        return;
    };
    let nodes: u64 = estimate.bodies.iter().map(|b| b.nodes).sum();
    if nodes <= MAX_SIMULATED_NODES {
        let _ = lcrpim::simulation::simulate(&scene, Path::new("/nonexistent"));
    }
}
