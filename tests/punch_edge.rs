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

/// The punch scene on the 41 x 21 grid graded to `spacing` at the punch
/// edge, with the pair scheme `scheme`.
fn graded_scene(spacing: f64, growth: f64, scheme: &str) -> String {
    let g = format!(
        "nx = 41, ny = 21, refine = {{ point = [1.0, 2.0], spacing = {spacing}, growth = {growth} }}"
    );
    let text = punch_scene(&g, 1.0);
    assert!(text.contains("mu = 0.0\n"));
    text.replace("mu = 0.0\n", &format!("mu = 0.0\npairs = \"{scheme}\"\n"))
}

#[test]
fn graded_grids_have_no_open_pair_between_closed_ones() {
    for growth in [0.25, 1.0] {
        let mut peaks = Vec::new();
        for spacing in [0.02, 0.015, 0.0125, 0.01, 0.0075, 0.005] {
            let name = format!("refine spacing {spacing}, growth {growth}");
            let p = pairs(&graded_scene(spacing, growth, "auto"))
                .unwrap_or_else(|e| panic!("{name}: {e}"));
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
            peaks.push(peak);
        }
        // The corner is singular: the edge pair's pressure grows as the
        // spacing there shrinks (it wandered with the nearest node's
        // distance to the corner before the grid put a node on it and the
        // pairs followed the surface sliding under it: 5.12, 5.91, 7.67,
        // 6.14, 6.75, 9.64 at growth 0.25).
        assert!(
            peaks.windows(2).all(|w| w[1] > w[0]),
            "growth {growth}: peaks {peaks:?}"
        );
    }
}

/// Tributary (the default against a rigid master) and dual pairs on the
/// graded grids agree away from the punch edge: within 2 % over
/// x <= 0.5 of the half width (measured: 0.11-0.24 %; over x <= 0.8
/// 0.27-2.39 %, `scripts/punch_edge_study.sh graded`).
#[test]
fn tributary_and_dual_pairs_agree_away_from_the_edge() {
    let closed = |text: &str| -> Vec<(f64, f64)> {
        pairs(text)
            .unwrap()
            .into_iter()
            .filter(|p| !p.2)
            .map(|p| (p.0, p.1))
            .collect()
    };
    for (spacing, growth) in [(0.02, 0.25), (0.01, 0.25), (0.0075, 0.25), (0.01, 1.0)] {
        let t = closed(&graded_scene(spacing, growth, "tributary"));
        let d = closed(&graded_scene(spacing, growth, "dual"));
        // The dual pressure at the tributary pair's x, linearly between
        // the dual pairs around it.
        let at = |x: f64| {
            let k = d.partition_point(|q| q.0 < x).clamp(1, d.len() - 1);
            let ((xa, pa), (xb, pb)) = (d[k - 1], d[k]);
            pa + (pb - pa) * (x - xa) / (xb - xa)
        };
        let worst = |hi: f64| {
            t.iter()
                .filter(|q| q.0 <= hi)
                .map(|q| (q.1 / at(q.0) - 1.0).abs())
                .fold(0.0, f64::max)
        };
        let (inner, wide) = (worst(0.5), worst(0.8));
        println!(
            "spacing {spacing}, growth {growth}: tributary against dual x <= 0.5 {:.2} %, x <= 0.8 {:.2} %",
            100.0 * inner,
            100.0 * wide
        );
        assert!(inner <= 0.02, "spacing {spacing}, growth {growth}: {inner}");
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
