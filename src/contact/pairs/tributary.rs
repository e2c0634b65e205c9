//! Tributary pairs ([`super::PairScheme::Tributary`], the module docs of
//! [`super`]): each slave node's gap is the mean over its tributary segment
//! of the contact edge.

use crate::contact::pairs::{
    add_shape, compress, contact_normal, ContactPair, PairRows, Setting, Side,
};
use crate::geometry::edge::{normal_on_segment, project, ArcMap};
use crate::geometry::{Domain, Point};
use crate::mechanics::edge_rule;
use crate::model::BodyModel;

pub(super) struct Tributary {
    pub(super) points: Vec<(Point, f64, u32)>, // (x, weight, cell point index)
    /// The slave edge's outward normal at each point.
    pub(super) normals: Vec<Point>,
}

/// The tributary points of every node on the edge. A piece of the edge
/// whose Voronoi cell belongs to a node off the edge (irregular nodes near the
/// boundary) goes to the nearest node on the edge: on the edge only the edge
/// nodes' boundary trace is non-zero, so such a node would repeat another
/// pair's motion, and its piece must not be lost from the integration.
pub(super) fn tributaries(body: &BodyModel, edge: usize) -> Vec<(u32, Tributary)> {
    let segs = body.domain.segments();
    let on_edge = body.boundary.nodes_on_edge(&body.domain, edge);
    let mut by_node: std::collections::BTreeMap<u32, Tributary> = Default::default();
    for (i, c) in body.cells.cells.iter().enumerate() {
        for e in &c.edges {
            let Some(s) = e.segment else { continue };
            if segs[s as usize].edge != edge {
                continue;
            }
            let pa = body.cells.points[e.a as usize];
            let pb = body.cells.points[e.b as usize];
            let l = ((pb[0] - pa[0]).powi(2) + (pb[1] - pa[1]).powi(2)).sqrt();
            if l == 0.0 {
                continue;
            }
            let owner = if on_edge.contains(&(i as u32)) {
                i as u32
            } else {
                let pm = body.cells.points[e.m as usize];
                let d = |k: &u32| crate::geometry::dist(body.nodes[*k as usize], pm);
                match on_edge.iter().min_by(|a, b| d(a).total_cmp(&d(b))) {
                    Some(&k) => k,
                    None => continue,
                }
            };
            let t = by_node.entry(owner).or_insert(Tributary {
                points: Vec::new(),
                normals: Vec::new(),
            });
            for (pid, w) in edge_rule::points(e) {
                // The edge's own normal where the master's is measured: at
                // a vertex of the edge the bisector of its two segments, as
                // `project` gives the master's there.
                let x = body.cells.points[pid as usize];
                t.normals.push(normal_on_segment(&segs, s as usize, x));
                t.points.push((
                    body.cells.points[pid as usize],
                    edge_rule::weight(l, w),
                    pid,
                ));
            }
        }
    }
    by_node.into_iter().collect()
}

/// The [`super::PairScheme::Tributary`] pairs of one interface.
pub(super) fn pairs(s: &Setting<'_>) -> Vec<ContactPair> {
    let Setting {
        master,
        me,
        sb,
        so,
        se,
        sign,
        master_deforms,
        law,
        gap,
        max_gap,
        slave_is_body2,
        ..
    } = *s;
    let (arc, master_points) = (&s.arc, &s.master_points);
    let mut pairs = Vec::new();
    for (node, trib) in tributaries(sb, se) {
        let Some(slave_part) = slave_rows(master.domain(), me, sb, so, &trib, sign, master_deforms)
        else {
            continue;
        };
        let SlaveRows {
            length,
            centroid,
            n,
            mut normal,
            mut tangential,
            gap0,
        } = slave_part;
        if let (
            Side::Deformable {
                dof_offset: mo,
                body: mb,
            },
            Some(mi),
        ) = (master, &master_points)
        {
            let share = master_shares(&mb.domain, me, arc, &trib, mi);
            let s = [-n[1], n[0]];
            for (&(_, pid), &sh) in mi.iter().zip(&share) {
                if sh > 0.0 {
                    let vm = &mb.strains.point_values[pid as usize];
                    add_shape(&mut normal, mo, vm, n, -sign * sh / length);
                    add_shape(&mut tangential, mo, vm, s, -sign * sh / length);
                }
            }
        }
        let gap0 = gap0 + gap;
        if gap0 > max_gap {
            continue;
        }
        pairs.push(ContactPair {
            slave_node: node,
            slave_is_body2,
            x: [centroid[0] / length, centroid[1] / length],
            normal: n,
            rows: PairRows {
                law,
                length,
                gap0,
                normal: compress(normal),
                tangential: compress(tangential),
                held_slip: None,
            },
        });
    }
    pairs
}

/// The slave side of one pair: its tributary points that project onto the
/// master.
struct SlaveRows {
    /// `L_c`: the weights of the projecting points.
    length: f64,
    /// Weighted sum of the points (divide by `length`).
    centroid: Point,
    /// Unit normal from body 1 into body 2.
    n: Point,
    /// The slave's part of `n . (u2 - u1)`.
    normal: Vec<(usize, f64)>,
    /// The slave's part of `s . (u2 - u1)`.
    tangential: Vec<(usize, f64)>,
    /// Initial normal gap (without the interface's `gap`).
    gap0: f64,
}

/// The slave node's pair rows, or `None` when none of its tributary points
/// projects onto the master edge.
fn slave_rows(
    master: &Domain,
    me: usize,
    sb: &BodyModel,
    so: usize,
    trib: &Tributary,
    sign: f64,
    master_deforms: bool,
) -> Option<SlaveRows> {
    let mut length = 0.0;
    let mut centroid = [0.0; 2];
    let mut nsum = [0.0; 2];
    let mut own_sum = [0.0; 2];
    let mut proj = Vec::with_capacity(trib.points.len());
    for (&(x, w, pid), own) in trib.points.iter().zip(&trib.normals) {
        if let Some((_, _, xp, nm)) = project(master, me, x) {
            length += w;
            centroid[0] += w * x[0];
            centroid[1] += w * x[1];
            nsum[0] += w * nm[0];
            nsum[1] += w * nm[1];
            own_sum[0] += w * own[0];
            own_sum[1] += w * own[1];
            proj.push((x, w, pid, xp));
        }
    }
    if proj.is_empty() || length <= 0.0 {
        return None;
    }
    let nu = contact_normal(nsum, own_sum, master_deforms)?; // master side outward
    let n = [sign * nu[0], sign * nu[1]];
    let s = [-n[1], n[0]];
    let mut normal = Vec::new();
    let mut tangential = Vec::new();
    let mut gap0 = 0.0;
    for &(x, w, pid, xp) in &proj {
        let scale = w / length;
        // Gap: (x_slave - x_master) . nu >= 0 when apart.
        gap0 += scale * ((x[0] - xp[0]) * nu[0] + (x[1] - xp[1]) * nu[1]);
        // u2 - u1: the slave enters with `sign`, the master with `-sign`.
        let vs = &sb.strains.point_values[pid as usize];
        add_shape(&mut normal, so, vs, n, sign * scale);
        add_shape(&mut tangential, so, vs, s, sign * scale);
    }
    Some(SlaveRows {
        length,
        centroid,
        n,
        normal,
        tangential,
        gap0,
    })
}

/// Mortar-type master side: each master cell-edge point m stands for an
/// interval I_m of the edge (length = its weight). Each slave point p that
/// projects onto the master stands for its own piece of the slave cell edge
/// (weight w_p); that piece, projected onto the master, is J_p, and p hands
/// its weight to the master points in proportion to |I_m ∩ J_p|. So every
/// slave point that counts in L_c has a master counterpart, the master
/// shares of a pair add up to L_c exactly (a rigid translation of both
/// bodies leaves the gap unchanged, on curved edges too), and where the two
/// edges coincide (J_p has length w_p) the shares of a master point add up
/// to its weight: the master sees its own three-point rule.
fn master_shares(
    md: &Domain,
    me: usize,
    arc: &ArcMap,
    trib: &Tributary,
    mi: &[((f64, f64), u32)],
) -> Vec<f64> {
    let mut share = vec![0.0; mi.len()];
    for tri in trib.points.chunks(3) {
        let (xa, xb) = (tri[0].0, tri[2].0);
        let along = |f: f64| [xa[0] + f * (xb[0] - xa[0]), xa[1] + f * (xb[1] - xa[1])];
        for (k, (f0, f1)) in edge_rule::PIECES.into_iter().enumerate() {
            let (x, w, _) = tri[k];
            if project(md, me, x).is_none() {
                continue;
            }
            let a = arc.of_point(md, me, along(f0));
            let jp = arc.interval(a, arc.delta(a, arc.of_point(md, me, along(f1))));
            let o: Vec<f64> = mi.iter().map(|&(im, _)| arc.overlap(im, jp)).collect();
            let osum: f64 = o.iter().sum();
            if osum > 1e-12 * w {
                for (sh, om) in share.iter_mut().zip(&o) {
                    *sh += w * om / osum;
                }
            } else {
                // J_p has no length (it hangs over the master's end): the
                // master point whose interval is nearest the projection of
                // x takes all of w.
                let sx = arc.of_point(md, me, x);
                let dist =
                    |im: (f64, f64)| (arc.delta(sx, im.0 + 0.5 * im.1).abs() - 0.5 * im.1).max(0.0);
                if let Some(m) =
                    (0..mi.len()).min_by(|&i, &j| dist(mi[i].0).total_cmp(&dist(mi[j].0)))
                {
                    share[m] += w;
                }
            }
        }
    }
    share
}
