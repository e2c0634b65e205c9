//! The overlap check on two squares.

use super::*;
use crate::geometry::domain::Loop;

fn square(origin: Point, side: f64) -> Domain {
    let o = origin;
    Domain::new(
        vec![Loop {
            points: vec![
                o,
                [o[0] + side, o[1]],
                [o[0] + side, o[1] + side],
                [o[0], o[1] + side],
            ],
            edge_of_segment: vec![0, 0, 0, 0],
        }],
        vec!["all".into()],
    )
    .unwrap()
}

#[test]
fn a_corner_pushed_into_a_body_is_found_at_its_depth() {
    let a = BoundarySamples::rigid("a", &square([0.0, 0.0], 1.0), 0.25);
    let b = BoundarySamples::rigid("b", &square([0.0, 1.0], 1.0), 0.25);
    // Touching: nothing inside.
    let mut b_flex = b.clone();
    b_flex.rigid = false;
    let bodies = [a.clone(), b_flex.clone()];
    let touching = [a.deformed(&[], [0.0, 0.0]), b.deformed(&[], [0.0, 0.0])];
    assert!(worst_overlap(&bodies, &touching, (1.0, 1e-12), &|_, _| None).ratio < 1e-3);
    // b moved 0.1 down: a's top edge lies 0.1 inside b; the bar is
    // the smaller of 1.0 and SPACING_RTOL times the spacing 0.25.
    let moved = [a.deformed(&[], [0.0, 0.0]), b.deformed(&[], [0.0, -0.1])];
    let o = worst_overlap(&bodies, &moved, (1.0, 0.0), &|_, _| None);
    assert!(
        (o.ratio - 0.1 / (SPACING_RTOL * 0.25)).abs() < 1e-9,
        "{o:?}"
    );
    assert!(o.at.unwrap().contains("lies 1.000e-1 inside body 'b'"));
    let o = worst_overlap(&bodies, &moved, (1e-3, 0.0), &|_, _| None);
    assert!((o.ratio - 100.0).abs() < 1e-9, "{o:?}");
    // Two rigid bodies are not compared.
    let rigid = [a, b];
    assert_eq!(
        worst_overlap(&rigid, &moved, (1.0, 0.0), &|_, _| None).ratio,
        0.0
    );
}

#[test]
fn a_loaded_point_apart_from_the_body_it_presses_is_found_at_its_distance() {
    let a = BoundarySamples::rigid("a", &square([0.0, 0.0], 1.0), 0.25);
    let mut b = BoundarySamples::rigid("b", &square([0.0, 1.0], 1.0), 0.25);
    b.rigid = false;
    let bodies = [a.clone(), b.clone()];
    let outlines = [a.deformed(&[], [0.0, 0.0]), b.deformed(&[], [0.0, 0.0])];
    // A point of b's bottom, given off the surface (as a tributary's
    // centroid on a curved edge is): the nearest surface point is taken.
    let pair = [LoadedPoint {
        slave: 1,
        master: 0,
        x: [0.5, 1.01],
        label: "interface 'i' pair 0".into(),
    }];
    // b's points lifted by `gap` (a's are where they are).
    let lifted =
        |gap: f64| move |k: usize, x: Point| Some([x[0], x[1] + if k == 1 { gap } else { 0.0 }]);
    // On the surface it presses: nothing.
    let o = worst_loaded_gap(&bodies, &outlines, (1.0, 0.0), &pair, &lifted(0.0));
    assert!(o.ratio < 1e-12, "{o:?}");
    // 0.1 above it: over the bar SPACING_RTOL times the spacing 0.25.
    let o = worst_loaded_gap(&bodies, &outlines, (1.0, 0.0), &pair, &lifted(0.1));
    assert!(
        (o.ratio - 0.1 / (SPACING_RTOL * 0.25)).abs() < 1e-9,
        "{o:?}"
    );
    assert!(o.at.unwrap().contains("interface 'i' pair 0"));
    // Inside it is the overlap check's, not this one's.
    let o = worst_loaded_gap(&bodies, &outlines, (1.0, 0.0), &pair, &lifted(-0.1));
    assert_eq!(o.ratio, 0.0);
}
