use super::*;
use crate::contact::law::InterfaceLaw;

/// A frictional pair whose slave node 2 of a body at unknowns 10.. has
/// an interpolated row over its neighbours (unknowns 12 .. 17) and a
/// deformable master at unknowns 0 .. 10.
fn pair(slave_is_body2: bool) -> ContactPair {
    let sign = if slave_is_body2 { 1.0 } else { -1.0 };
    let n = [0.6, 0.8];
    let s = [-n[1], n[0]];
    let slave = [(12, 0.2), (14, 0.5), (16, 0.3)];
    let master = [(2, 0.7), (4, 0.3)];
    let row = |dir: [f64; 2]| {
        let mut r = Vec::new();
        for &(d, w) in &slave {
            r.push((d, sign * w * dir[0]));
            r.push((d + 1, sign * w * dir[1]));
        }
        for &(d, w) in &master {
            r.push((d, -sign * w * dir[0]));
            r.push((d + 1, -sign * w * dir[1]));
        }
        r
    };
    ContactPair {
        slave_node: 2,
        slave_is_body2,
        x: [0.0, 0.0],
        normal: n,
        rows: PairRows {
            law: InterfaceLaw {
                mu: 0.3,
                a_n: 0.0,
                a_s: 0.0,
            },
            length: 1.0,
            gap0: 0.0,
            normal: row(n),
            tangential: row(s),
            held_slip: None,
        },
    }
}

#[test]
fn a_held_pair_slips_as_its_node_against_the_master() {
    // The node's prescribed motion (unknowns 14, 15) against the
    // master's: the same slip as `supported_gap` computes from the
    // node, for the slave as body 1 and as body 2.
    let u = DVector::from_fn(20, |i, _| ((i * 7 + 3) % 11) as f64 * 0.01 - 0.05);
    let mut fixed = vec![false; 10];
    for body2 in [false, true] {
        let mut p = pair(body2);
        mark_supported_tangent(&mut p, &fixed, 14, Some(0..10));
        assert!(p.rows.held_slip.is_none(), "a free node is not held");
        fixed[4] = true;
        fixed[5] = true;
        mark_supported_tangent(&mut p, &fixed, 14, Some(0..10));
        let held = dot_sparse(p.rows.held_slip.as_ref().expect("held"), &u);
        let (_, slip) = supported_gap(&p, &u, Some(14), Some(0..10), [0.0, 0.0]);
        assert!(
            (held - slip).abs() < 1e-15,
            "body2 {body2}: {held} vs {slip}"
        );
        // Not the interpolation at the tributary point.
        assert!((held - dot_sparse(&p.rows.tangential, &u)).abs() > 1e-4);
        fixed = vec![false; 10];
    }
}
