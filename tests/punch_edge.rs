//! Issue 19, item 5: the flat rigid punch (`scenes/paper/punch.toml` at
//! 41 x 21 nodes) on block nodes graded towards the punch edge
//! (`refine = { point = [1.0, 2.0], spacing, growth }`), and the punch's
//! contact edge as the punch width changes on the uniform grid.
//!
//! Before: the pairs took the slave's cell points that happened to project
//! onto the punch, so a node beyond the punch edge whose tributary reached
//! back over it by a sliver became a pair of its own, constrained at one
//! point next to the corner. It carried the corner's force alone and
//! pushed its neighbour open: at refine spacing 0.01 the pair at
//! x = 0.9936 was open (gap 2.4e-5) between closed pairs carrying 26.1 and
//! 2.94; at 0.0075 the same (30.1); peaks 4.4, 5.1, 24.3, 26.1, 30.1 over
//! spacings 0.02 .. 0.0075; punch widths 1.0 .. 1.04 on the uniform grid
//! gave identical answers. Now the tributaries are cut where the punch
//! ends, a sliver under a quarter of its tributary joins the neighbour's
//! pair, and the edge pair measures its gap towards the corner
//! (`src/contact/pairs/tributary.rs`).

mod common;

use common::{crate_path, try_simulate};
use lcrpim::simulation::MAX_SD_PASSES;

fn punch_scene(geometry: &str, width: f64) -> String {
    let text = std::fs::read_to_string(crate_path("scenes/paper/punch.toml")).unwrap();
    let from = "nx = 81, ny = 41 }";
    assert!(text.contains(from) && text.contains("width = 1.0\n"));
    text.replace(from, &format!("{geometry} }}"))
        .replace("width = 1.0\n", &format!("width = {width}\n"))
}

/// `(x, pressure, open)` of the punch interface's pairs, by `x`.
fn pairs(text: &str) -> Result<Vec<(f64, f64, bool)>, lcrpim::Error> {
    let r = try_simulate(text, None, MAX_SD_PASSES)?;
    let mut v: Vec<(f64, f64, bool)> = r.pairs.last().unwrap()[0]
        .iter()
        .map(|p| (p.x[0], p.pressure, p.state.is_open()))
        .collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(v)
}

#[test]
fn graded_grids_have_no_open_pair_between_closed_ones() {
    for growth in [0.25, 1.0] {
        for spacing in [0.02, 0.015, 0.0125, 0.01, 0.0075, 0.005] {
            let g = format!(
                "nx = 41, ny = 21, refine = {{ point = [1.0, 2.0], spacing = {spacing}, growth = {growth} }}"
            );
            let name = format!("refine spacing {spacing}, growth {growth}");
            let p = pairs(&punch_scene(&g, 1.0)).unwrap_or_else(|e| panic!("{name}: {e}"));
            let closed: Vec<usize> = (0..p.len()).filter(|&i| !p[i].2).collect();
            let (first, last) = (closed[0], *closed.last().unwrap());
            let open_between: Vec<f64> =
                (first..last).filter(|&i| p[i].2).map(|i| p[i].0).collect();
            let peak = p.iter().map(|q| q.1).fold(0.0, f64::max);
            println!(
                "{name}: {} pairs, peak {peak:.2}, last closed at x = {:.4}",
                p.len(),
                p[last].0
            );
            assert!(
                open_between.is_empty(),
                "{name}: open pairs at {open_between:?}"
            );
            // The contact zone is the punch face: closed up to its edge.
            assert!(
                p[last].0 > 0.98,
                "{name}: last closed pair at {}",
                p[last].0
            );
            // No spike: the edge pair within a few times its neighbour.
            assert!(peak < 12.0, "{name}: peak {peak}");
        }
    }
}

#[test]
fn the_contact_edge_moves_with_the_punch_width() {
    // Uniform 41 x 21 grid (spacing 0.1): the total force grows with the
    // punch width, strictly, where it used to stay put from 1.0 to 1.04.
    let force = |w: f64| -> f64 {
        let r = try_simulate(&punch_scene("nx = 41, ny = 21", w), None, MAX_SD_PASSES).unwrap();
        r.pairs.last().unwrap()[0]
            .iter()
            .map(|q| q.pressure * q.length)
            .sum()
    };
    let f: Vec<f64> = [1.0, 1.01, 1.02, 1.03, 1.04]
        .into_iter()
        .map(force)
        .collect();
    println!("force against width 1.0 .. 1.04: {f:?}");
    for w in f.windows(2) {
        assert!(w[1] > w[0] * (1.0 + 1e-4), "{f:?}");
    }
}
