//! Rigid-body motion of both sides of an interface leaves every pair's gap
//! unchanged: for a translation `t` of both bodies (every node of a
//! deformable body moves by `t`, a rigid body by the same `t` through the
//! step's rigid-motion term `Theta (d2 - d1)`), `G_k u + Theta (d2 - d1) = 0`
//! for every pair `k`, normal and tangential. For a (linearised) rotation
//! about any point (checked on the closed pairs) the same holds exactly with
//! matching nodes, against a rigid body, and where the master's ends fall
//! on slave cell boundaries. With non-matching nodes it is only measured
//! (printed), not asserted: the master is integrated at its own three-point
//! points (that keeps a uniform pressure exact), whose share-weighted mean
//! is not the slave tributary's centroid, so a rotation `theta` changes the
//! normal gap by `O(theta h)` (about `1e-2 theta` here).
//!
//! Cases: flat deformable blocks with matching and non-matching nodes, a
//! slave edge overhanging the ends of the master edge, curved deformable
//! masters (half disk, quarter disk, a full disk whose loop starts at the
//! contact point), and deformable bodies against rigid ones.

use std::path::Path;

use lcrpim::contact::law::InterfaceLaw;
use lcrpim::contact::pairs::{build_pairs, ContactPair, Side};
use lcrpim::geometry::{Domain, Loop};
use lcrpim::scene::{build_body, parse_scene, BuiltBody};

const E: f64 = 100.0;
const NU: f64 = 0.3;

fn bodies(geoms: &[&str]) -> Vec<BuiltBody> {
    let mut text = String::from("[analysis]\nplane = \"plane_stress\"\n");
    for (i, g) in geoms.iter().enumerate() {
        text += &format!(
            "\n[[body]]\nname = \"b{i}\"\nmaterial = {{ E = {E}, nu = {NU} }}\ngeometry = {g}\n"
        );
    }
    let scene = parse_scene(&text, Path::new("<test>")).unwrap();
    (0..geoms.len())
        .map(|i| build_body(&scene, i, Path::new(".")).unwrap())
        .collect()
}

fn rect_geom(o: [f64; 2], w: f64, h: f64, nx: usize, ny: usize, irr: f64) -> String {
    let g = format!(
        "{{ shape = \"rectangle\", origin = [{}, {}], width = {w}, height = {h}, nx = {nx}, ny = {ny} }}",
        o[0], o[1]
    );
    if irr > 0.0 {
        format!("{g}\nirregularity = {{ alpha_ir = {irr}, seed = 5 }}")
    } else {
        g
    }
}

fn rigid_rect(o: [f64; 2], w: f64, h: f64) -> Domain {
    let pts = vec![o, [o[0] + w, o[1]], [o[0] + w, o[1] + h], [o[0], o[1] + h]];
    Domain::new(
        vec![Loop {
            points: pts,
            edge_of_segment: vec![0, 1, 2, 3],
        }],
        ["bottom", "right", "top", "left"]
            .map(String::from)
            .to_vec(),
    )
    .unwrap()
}

const LAW: InterfaceLaw = InterfaceLaw {
    mu: 0.5,
    a_n: 0.0,
    a_s: 0.0,
};

/// A displacement field of both bodies: `f(x)`.
type Field<'a> = &'a dyn Fn([f64; 2]) -> [f64; 2];

/// Max over the pairs of |normal| and |tangential| gap increment under the
/// field `f` applied to every node of the deformable bodies, and, for a
/// rigid side, to the rigid body at the pair's point.
fn max_gap_change(
    pairs: &[ContactPair],
    deformable: &[(&BuiltBody, usize)],
    rigid1: bool,
    rigid2: bool,
    f: Field<'_>,
    only_closed: bool,
) -> Option<(f64, f64)> {
    let ndof: usize = deformable
        .iter()
        .map(|(b, o)| o + b.model.ndof())
        .max()
        .unwrap();
    let mut u = vec![0.0; ndof];
    for (b, o) in deformable {
        for (j, x) in b.model.nodes.iter().enumerate() {
            let v = f(*x);
            u[o + 2 * j] = v[0];
            u[o + 2 * j + 1] = v[1];
        }
    }
    let dot = |row: &[(usize, f64)]| row.iter().map(|&(i, v)| v * u[i]).sum::<f64>();
    let (mut en, mut es) = (0.0f64, 0.0f64);
    let mut counted = 0;
    for p in pairs {
        if only_closed && p.rows.gap0.abs() > 1e-9 {
            continue;
        }
        counted += 1;
        let d = f(p.x);
        let (d1, d2) = (
            if rigid1 { d } else { [0.0; 2] },
            if rigid2 { d } else { [0.0; 2] },
        );
        let rel = [d2[0] - d1[0], d2[1] - d1[1]];
        let n = p.normal;
        let gn = dot(&p.rows.normal) + n[0] * rel[0] + n[1] * rel[1];
        let gs = dot(&p.rows.tangential) - n[1] * rel[0] + n[0] * rel[1];
        en = en.max(gn.abs());
        es = es.max(gs.abs());
    }
    (counted > 0).then_some((en, es))
}

fn translation(x: [f64; 2]) -> [f64; 2] {
    let _ = x;
    [0.37, -0.81]
}

/// Linearised rotation (unit angle) about (0.3, -0.7).
fn rotation(x: [f64; 2]) -> [f64; 2] {
    [-(x[1] + 0.7), x[0] - 0.3]
}

/// Translation: reaches 8.6e-16.
const TOL: f64 = 5e-14;
/// Rotation where it is exact: reaches 1.3e-15.
const ROT_TOL: f64 = 1e-13;

struct Case {
    name: &'static str,
    pairs: Vec<ContactPair>,
}

fn report(c: &Case, t: (f64, f64), r: Option<Option<(f64, f64)>>) {
    print!(
        "{}: {} pairs, translation max |G t| = {:.2e} (n) {:.2e} (s)",
        c.name,
        c.pairs.len(),
        t.0,
        t.1
    );
    match r {
        Some(Some(r)) => print!(", rotation = {:.2e} (n) {:.2e} (s)", r.0, r.1),
        Some(None) => print!(", rotation: no closed pair to check"),
        None => {}
    }
    println!();
}

fn two_deformable(
    name: &'static str,
    g1: &str,
    e1: &str,
    g2: &str,
    e2: &str,
    rotation_too: Option<bool>, // Some(assert?)
    expect_pairs: Option<usize>,
) {
    let b = bodies(&[g1, g2]);
    let o2 = b[0].model.ndof();
    let pairs = build_pairs(
        Side::Deformable {
            body: &b[0].model,
            dof_offset: 0,
        },
        e1,
        Side::Deformable {
            body: &b[1].model,
            dof_offset: o2,
        },
        e2,
        LAW,
        0.0,
        f64::INFINITY,
    )
    .unwrap();
    let c = Case { name, pairs };
    let defo = [(&b[0], 0), (&b[1], o2)];
    let t = max_gap_change(&c.pairs, &defo, false, false, &translation, false).unwrap();
    let r = rotation_too.map(|_| max_gap_change(&c.pairs, &defo, false, false, &rotation, true));
    report(&c, t, r);
    if let Some(n) = expect_pairs {
        assert_eq!(c.pairs.len(), n, "{name}: pairs");
    }
    assert!(t.0 < TOL && t.1 < TOL, "{name}: translation {t:?}");
    if let (Some(true), Some(Some(r))) = (rotation_too, r) {
        assert!(r.0 < ROT_TOL && r.1 < ROT_TOL, "{name}: rotation {r:?}");
    }
}

#[test]
fn flat_blocks_matching_nodes() {
    two_deformable(
        "flat matching 11/11",
        &rect_geom([0.0, 0.0], 4.0, 1.0, 11, 5, 0.0),
        "top",
        &rect_geom([0.0, 1.0], 4.0, 4.0, 11, 11, 0.0),
        "bottom",
        Some(true),
        Some(11),
    );
}

#[test]
fn flat_blocks_non_matching_nodes() {
    for irr in [0.0, 0.3] {
        two_deformable(
            if irr > 0.0 {
                "flat non-matching 16/11 irregular"
            } else {
                "flat non-matching 16/11"
            },
            &rect_geom([0.0, 0.0], 4.0, 1.0, 16, 5, irr),
            "top",
            &rect_geom([0.0, 1.0], 4.0, 4.0, 11, 11, irr),
            "bottom",
            Some(false),
            Some(16),
        );
    }
}

#[test]
fn slave_overhangs_the_master_ends() {
    // A finer base (spacing 0.2) under a coarser block (spacing 0.4) that
    // covers only part of it; its ends fall on a base node, then inside a
    // base cell.
    two_deformable(
        "overhang, master ends on slave nodes",
        &rect_geom([0.0, 0.0], 6.0, 2.0, 31, 11, 0.0),
        "top",
        &rect_geom([0.5, 2.0], 2.0, 2.0, 6, 6, 0.0),
        "bottom",
        Some(false),
        None,
    );
}

#[test]
fn slave_overhangs_the_master_ends_inside_cells() {
    two_deformable(
        "overhang, master ends inside slave cells",
        &rect_geom([0.0, 0.0], 6.0, 2.0, 31, 11, 0.0),
        "top",
        &rect_geom([0.53, 2.0], 1.94, 2.0, 6, 6, 0.0),
        "bottom",
        Some(false),
        None,
    );
}

#[test]
fn three_bodies_a_on_base() {
    // The three-bodies scene's A on the base: equal spacing, the shorter
    // edge (A's bottom) is the slave.
    two_deformable(
        "three-bodies A_base",
        &rect_geom([0.0, 0.0], 6.0, 2.0, 31, 11, 0.0),
        "top",
        &rect_geom([0.5, 2.0], 2.0, 2.0, 11, 11, 0.0),
        "bottom",
        Some(false),
        Some(11),
    );
}

#[test]
fn curved_deformable_half_disk() {
    two_deformable(
        "half disk (25 arc nodes) on a 41x21 block",
        &rect_geom([-1.0, -1.0], 2.0, 1.0, 41, 21, 0.0),
        "top",
        "{ shape = \"sector\", centre = [0.0, 1.0], radius = 1.0, theta0 = 180.0, theta1 = 360.0, rings = 8, arc_nodes = 25 }",
        "arc",
        Some(false),
        None,
    );
}

#[test]
fn curved_deformable_quarter_disk() {
    two_deformable(
        "quarter disk (21 arc nodes) on a 21x11 block",
        &rect_geom([0.0, -0.5], 1.0, 0.5, 21, 11, 0.0),
        "top",
        "{ shape = \"sector\", centre = [0.0, 1.0], radius = 1.0, theta0 = 270.0, theta1 = 360.0, rings = 8, arc_nodes = 21 }",
        "arc",
        Some(false),
        None,
    );
}

#[test]
fn curved_deformable_full_disk_across_the_loop_start() {
    // A full disk: its arc is a closed loop starting at angle 0, which is
    // where the block touches it.
    two_deformable(
        "full disk (48 arc nodes) against a block's left side",
        "{ shape = \"sector\", centre = [0.0, 0.0], radius = 1.0, rings = 8, arc_nodes = 48 }",
        "arc",
        &rect_geom([1.0, -1.0], 1.0, 2.0, 11, 41, 0.0),
        "left",
        Some(false),
        None,
    );
}

fn against_rigid(
    name: &'static str,
    geom: &str,
    edge: &str,
    rigid: Domain,
    redge: &str,
    rigid_is_1: bool,
) {
    let b = bodies(&[geom]);
    let (s_def, s_rig) = (
        Side::Deformable {
            body: &b[0].model,
            dof_offset: 0,
        },
        Side::Rigid { domain: &rigid },
    );
    let pairs = if rigid_is_1 {
        build_pairs(s_rig, redge, s_def, edge, LAW, 0.0, f64::INFINITY)
    } else {
        build_pairs(s_def, edge, s_rig, redge, LAW, 0.0, f64::INFINITY)
    }
    .unwrap();
    let c = Case { name, pairs };
    let defo = [(&b[0], 0)];
    let t = max_gap_change(
        &c.pairs,
        &defo,
        rigid_is_1,
        !rigid_is_1,
        &translation,
        false,
    )
    .unwrap();
    let r = max_gap_change(&c.pairs, &defo, rigid_is_1, !rigid_is_1, &rotation, true);
    report(&c, t, Some(r));
    assert!(t.0 < TOL && t.1 < TOL, "{name}: translation {t:?}");
    if let Some(r) = r {
        assert!(r.0 < ROT_TOL && r.1 < ROT_TOL, "{name}: rotation {r:?}");
    }
}

#[test]
fn deformable_against_rigid() {
    against_rigid(
        "block on a rigid foundation",
        &rect_geom([0.0, 1.0], 4.0, 4.0, 11, 11, 0.2),
        "bottom",
        rigid_rect([0.0, 0.0], 5.0, 1.0),
        "top",
        true,
    );
    against_rigid(
        "rigid punch on a block (overhanging block edge)",
        &rect_geom([0.0, 0.0], 4.0, 1.0, 21, 6, 0.0),
        "top",
        rigid_rect([1.03, 1.0], 1.5, 1.0),
        "bottom",
        false,
    );
    against_rigid(
        "quarter disk on a rigid plane",
        "{ shape = \"sector\", centre = [0.0, 1.0], radius = 1.0, theta0 = -90.0, theta1 = 0.0, rings = 8, arc_nodes = 21 }",
        "arc",
        rigid_rect([-1.0, -1.0], 3.0, 1.0),
        "top",
        true,
    );
}
