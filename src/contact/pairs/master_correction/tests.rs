//! The master correction's elimination against the dense SVD.

use super::*;
use crate::geometry::Point;

/// A deterministic pseudo-random number in [-1, 1).
fn noise(i: usize) -> f64 {
    let x = (i as f64 * 12.9898 + 78.233).sin() * 43758.5453;
    2.0 * (x - x.floor()) - 1.0
}

/// Master nodes at `node_s` (arc positions), pairs at `pair_s` with the
/// nodes within `radius` as their pattern (arc offsets by `delta`),
/// weights near 1 and a right-hand side of pseudo-random values.
fn system(
    node_s: &[f64],
    pair_s: &[f64],
    radius: f64,
    delta: impl Fn(f64, f64) -> f64,
) -> CorrectionSystem {
    let mut pattern = Vec::new();
    let mut offsets = Vec::new();
    for &sk in pair_s {
        let p: Vec<usize> = (0..node_s.len())
            .filter(|&j| delta(sk, node_s[j]).abs() <= radius)
            .collect();
        offsets.push(p.iter().map(|&j| delta(sk, node_s[j])).collect());
        pattern.push(p);
    }
    // Entry weights as the rows' own sizes: 1 at the pair, falling off
    // along the edge to 1e-4 at the pattern's ends (smaller weights make
    // the SVD, the oracle here, truncate directions that are not null).
    let capacity = offsets
        .iter()
        .map(|o: &Vec<f64>| {
            o.iter()
                .map(|s| (-9.2 * (s.abs() / radius).powi(2)).exp())
                .collect()
        })
        .collect();
    CorrectionSystem {
        node_ids: (0..node_s.len() as u32).collect(),
        pattern,
        offsets,
        weight: (0..pair_s.len()).map(|k| 1.0 + 0.3 * noise(k)).collect(),
        capacity,
        rhs: (0..node_s.len()).map(|j| noise(1000 + j)).collect(),
    }
}

fn largest_difference(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    a.iter()
        .flatten()
        .zip(b.iter().flatten())
        .fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

fn scale_of(e: &[Vec<f64>]) -> f64 {
    e.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()))
}

#[test]
fn elimination_equals_the_svd() {
    // (what the case exercises, nodes, pairs, radius)
    let open = |a: f64, b: f64| b - a;
    let cases: Vec<(&str, Vec<f64>, Vec<f64>)> = vec![
        // non-matching spacings along an open edge: one stretch, two
        // null vectors, the inconsistent linear moment projected off
        (
            "open edge",
            (0..60).map(|j| j as f64 * 0.8).collect(),
            (0..70).map(|k| 0.35 + k as f64 * 0.66).collect(),
        ),
        // two contact zones that share no master node: two stretches
        (
            "two zones",
            (0..60).map(|j| j as f64).collect(),
            (0..12)
                .map(|k| 2.0 + k as f64 * 0.9)
                .chain((0..15).map(|k| 35.3 + k as f64 * 0.85))
                .collect(),
        ),
        // graded nodes
        (
            "graded",
            (0..50).map(|j| (j as f64 * 0.1).powf(1.6)).collect(),
            (0..40).map(|k| 0.2 + (k as f64 * 0.11).powf(1.6)).collect(),
        ),
    ];
    for (name, nodes, pairs) in &cases {
        let sys = system(nodes, pairs, 2.5, open);
        let fast = sys.by_elimination().unwrap_or_else(|| panic!("{name}"));
        let svd = sys.by_svd().unwrap();
        let d = largest_difference(&fast, &svd);
        assert!(d <= 1e-10 * scale_of(&svd), "{name}: {d:e}");
    }
}

#[test]
fn a_closed_ring_has_only_the_constant_null_vector() {
    // Pairs all round a loop of perimeter 40: the offsets wrap, no arc
    // coordinate is consistent, one null vector, one pinned node.
    let perimeter = 40.0;
    let wrap = |a: f64, b: f64| {
        let d = (b - a).rem_euclid(perimeter);
        if d > perimeter / 2.0 {
            d - perimeter
        } else {
            d
        }
    };
    let nodes: Vec<f64> = (0..40).map(|j| j as f64).collect();
    let pairs: Vec<f64> = (0..46).map(|k| 0.2 + k as f64 * perimeter / 46.0).collect();
    let sys = system(&nodes, &pairs, 2.5, wrap);
    let st = sys.stretch(sys.stretches().remove(0)).unwrap();
    assert_eq!(st.basis.len(), 1);
    let fast = sys.by_elimination().expect("ring");
    let svd = sys.by_svd().unwrap();
    assert!(largest_difference(&fast, &svd) <= 1e-10 * scale_of(&svd));
}

#[test]
fn the_elimination_refuses_what_it_cannot_be_sure_of() {
    // A pair whose pattern is one node: its 2 x 2 block is singular.
    let sys = system(&[0.0, 5.0, 10.0], &[0.1, 5.2], 1.0, |a, b| b - a);
    assert!(sys.by_elimination().is_none());
    // Two groups of pairs joined by a single shared node: an extra
    // null direction (each side's slope on its own): the pinned system
    // is singular.
    let nodes: Vec<f64> = vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
    let mut sys = system(&nodes, &[1.0, 1.5, 4.5, 5.0], 1.1, |a, b| b - a);
    sys.pattern = vec![
        vec![0, 1, 2, 3],
        vec![0, 1, 2, 3],
        vec![3, 4, 5, 6],
        vec![3, 4, 5, 6],
    ];
    sys.offsets = vec![
        vec![-1.0, 0.0, 1.0, 2.0],
        vec![-1.5, -0.5, 0.5, 1.5],
        vec![-1.5, -0.5, 0.5, 1.5],
        vec![-2.0, -1.0, 0.0, 1.0],
    ];
    assert!(sys.by_elimination().is_none());
    assert!(sys.by_svd().is_ok());
}

/// Rows with geometric tails along a straight edge (nodes at `x = j`, pairs
/// at `x = 0.37 + 0.83 k`), as the dual functions give: `ex` decaying as
/// `exp(-1.2 |d|)`, `tr` as `exp(-1.3 |d - 0.1|)`, each adding up to 1;
/// entries below `cut` of their row's largest left out.
fn tailed_rows(cut: f64) -> (Vec<MasterRows>, Vec<Point>) {
    let nodes: Vec<Point> = (0..60).map(|j| [j as f64, 0.0]).collect();
    let row = |xk: f64, rate: f64, shift: f64, seed: usize| {
        let raw: Vec<f64> = (0..nodes.len())
            .map(|j| {
                let d = nodes[j][0] - xk - shift;
                (-rate * d.abs()).exp() * (1.0 + 0.1 * noise(seed + j))
            })
            .collect();
        let total: f64 = raw.iter().sum();
        let top = raw.iter().fold(0.0f64, |m, v| m.max(*v));
        raw.iter()
            .enumerate()
            .filter(|(_, v)| **v >= cut * top)
            .map(|(j, v)| (j as u32, v / total))
            .collect::<BTreeMap<u32, f64>>()
    };
    let rows = (0..70)
        .map(|k| {
            let xk = 0.37 + 0.83 * k as f64;
            let length = 0.83 * (1.0 + 0.2 * noise(5000 + k));
            (
                row(xk, 1.3, 0.1, 7000 + 100 * k),
                row(xk, 1.2, 0.0, 100 * k),
                length,
                [xk, 0.0],
            )
        })
        .collect();
    (rows, nodes)
}

#[test]
fn the_correction_does_not_depend_on_where_the_tails_end() {
    // Entries are weighed by their size, so a tail entry gets a correction
    // about as small as itself: cutting the tails at 1e-10 of each row
    // (down from about 1e-30) moves the corrected rows by 5.4e-8. With
    // every entry weighed alike (as before) the least-norm correction
    // spreads over the whole tail: 2.5e-3 here, and 0.7-1.4 % with the
    // cut on a real interface (docs/scale.md).
    let corrected = |cut: f64, weighed: bool| {
        let (rows, nodes) = tailed_rows(cut);
        let mut sys = CorrectionSystem::from_rows(&rows, &nodes, |x| x[0], |a, b| b - a);
        if !weighed {
            sys.capacity.iter_mut().flatten().for_each(|c| *c = 1.0);
        }
        let e = sys.by_elimination().expect("elimination");
        let svd = sys.by_svd().unwrap();
        assert!(
            largest_difference(&e, &svd) <= 1e-8 * scale_of(&svd),
            "cut {cut}"
        );
        rows.iter()
            .zip(&sys.pattern)
            .zip(&e)
            .map(|(((_, ex, _, _), p), e)| {
                let mut out = ex.clone();
                for (&j, &v) in p.iter().zip(e) {
                    *out.entry(sys.node_ids[j]).or_insert(0.0) += v;
                }
                out
            })
            .collect::<Vec<_>>()
    };
    let moved = |weighed: bool| {
        let (full, cut) = (corrected(0.0, weighed), corrected(1e-10, weighed));
        let mut worst = 0.0f64;
        for (a, b) in full.iter().zip(&cut) {
            for (j, v) in a {
                worst = worst.max((v - b.get(j).copied().unwrap_or(0.0)).abs());
            }
        }
        worst
    };
    let (weighed, alike) = (moved(true), moved(false));
    println!("cut at 1e-10: rows moved by {weighed:e} weighed, {alike:e} alike");
    assert!(weighed < 1e-6, "weighed: {weighed:e}");
    assert!(alike > 1e3 * weighed, "alike: {alike:e}");
}
