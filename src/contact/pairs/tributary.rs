//! Tributary pairs ([`super::PairScheme::Tributary`], the module docs of
//! [`super`]): each slave node's gap is the mean over its tributary segment
//! of the contact edge.

use crate::contact::pairs::slave_edge::{
    clipped, moved_piece, tributaries, EdgePoint, Tributary, CUT_RTOL,
};
use crate::contact::pairs::{
    add_shape, compress, contact_normal, corner_weight, ContactPair, PairRows, Setting, Side,
    SlaveMotion,
};
use crate::error::Error;
use crate::geometry::edge::{at_free_end, project, project_all, ArcMap};
use crate::geometry::{dist, Domain, Point};
use crate::mechanics::edge_rule;
use crate::model::BodyModel;
use crate::rpim::ShapeValues;

/// The [`super::PairScheme::Tributary`] pairs of one interface, on the
/// tributaries [`over_master`] gives.
pub(super) fn pairs(s: &Setting<'_>) -> Result<Vec<ContactPair>, Error> {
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
    let (arc, master_points, motion) = (&s.arc, &s.master_points, s.slave_motion);
    let mut pairs = Vec::new();
    for (node, trib, own) in over_master(s)? {
        let at = (sb.nodes[node as usize], own);
        let Some(slave_part) = slave_rows(
            (master.domain(), me),
            (sb, se),
            (so, s.slave_motion),
            (&trib, at),
            sign,
            master_deforms,
        ) else {
            continue;
        };
        let SlaveRows {
            length,
            centroid,
            n,
            mut normal,
            mut tangential,
            gap0,
            at_end,
        } = slave_part;
        let on_mean = at_end.map_or(1.0, |e| 1.0 - e.4);
        if let (
            Side::Deformable {
                dof_offset: mo,
                body: mb,
            },
            Some(mi),
        ) = (master, &master_points)
        {
            let s = [-n[1], n[0]];
            if let Some((sg, t, xq, _, theta)) = at_end {
                let vm = mb.shapes.eval_on_segment(sg, t, xq)?;
                add_shape(&mut normal, mo, &vm, n, -sign * theta);
                add_shape(&mut tangential, mo, &vm, s, -sign * theta);
            }
            if on_mean > 0.0 {
                let share = master_shares((&mb.domain, me, arc), (sb, &trib), mi, motion)?;
                for (&(_, pid), &sh) in mi.iter().zip(&share) {
                    if sh > 0.0 {
                        let vm = &mb.strains.point_values[pid as usize];
                        let c = -sign * on_mean * sh / length;
                        add_shape(&mut normal, mo, vm, n, c);
                        add_shape(&mut tangential, mo, vm, s, c);
                    }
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
            // Where the gap is measured: a linear field's value there is
            // the measure's.
            x: {
                let c = [centroid[0] / length, centroid[1] / length];
                match at_end {
                    Some((_, _, _, e, theta)) => {
                        [on_mean * c[0] + theta * e[0], on_mean * c[1] + theta * e[1]]
                    }
                    None => c,
                }
            },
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
    Ok(pairs)
}

/// The largest weight of a tributary pair's gap at the master's corner:
/// the pair keeps at least half of its measure on its mean, so that its
/// node's part of the surface stays held. At 1 a pair whose tributary had
/// taken a neighbour's sliver past the corner ([`over_master`]) measured
/// at the corner alone, and its node rose through the punch face (a flat
/// punch on a block graded to spacing 0.01 at its edge, growth 0.25: 4.5e-4
/// against a bar of 3.0e-4, with the slave paired where it moves). The
/// dual pairs take the same cap (`dual::corner_blends`): at 1 the slave
/// node nearest a block's corner on an elastic foundation rose into the
/// block (1.8 times the bar, `tests/contact_kinematics.rs`).
pub(super) const MAX_CORNER_WEIGHT: f64 = 0.5;

/// A node beyond the master's end keeps the part of its tributary over the
/// master as its own pair when it is at least this fraction of the whole
/// ([`over_master`]). Measured on the flat punch on graded grids (refine
/// spacings 0.02 .. 0.0075 at the punch edge, growth 0.25 and 1): at 0.5
/// and above the merged edge pairs reach 1.6 spacings and, measured at the
/// punch corner, let the surface inside bulge through the punch face
/// (1.1e-3, against a bar of 3.6e-4); at 0.25 every case passes with no
/// open pair.
const KEPT_FRACTION: f64 = 0.25;

/// The slave nodes' tributaries over the master ([`clipped`]). A node that
/// is not over the master itself (beyond its end) and has less than
/// [`KEPT_FRACTION`] of its tributary over it gives that part to the
/// nearest node over the master whose tributary adjoins its own, so that a
/// sliver of a tributary past the last node inside does not become a pair
/// of its own. Such a sliver, constrained on a piece much
/// shorter than the spacing at the master's corner, carried the corner's
/// force alone and pushed its neighbour's mean gap open (a flat punch on a
/// graded grid: an open pair between closed ones carrying 26.1 and 2.94;
/// issue 19, item 5). The mortar methods treat the slave's boundary nodes
/// the same way (their multipliers merged into the neighbour's). A node
/// without such a neighbour keeps its part (a master narrower than the
/// slave's spacing still meets a pair).
fn over_master<'a>(s: &Setting<'a>) -> Result<Vec<(u32, Tributary<'a>, f64)>, Error> {
    let (md, me, sb) = (s.master.domain(), s.me, s.sb);
    let full = tributaries(sb, s.se);
    let mut parts = Vec::with_capacity(full.len());
    for (node, trib) in &full {
        parts.push((*node, clipped(trib, md, me, sb, s.slave_motion)?));
    }
    let inside: Vec<bool> = full
        .iter()
        .map(|(node, _)| {
            let x = sb.nodes[*node as usize];
            let x = s.slave_motion.map_or(x, |m| m.moved_node(x, *node));
            project(md, me, x).is_some()
        })
        .collect();
    // Two tributaries adjoin when they share an end point.
    let adjoin = |a: &Tributary<'_>, b: &Tributary<'_>| {
        let tol = 1e-9 * a.length().max(b.length());
        a.points
            .iter()
            .any(|p| b.points.iter().any(|q| dist(p.x, q.x) <= tol))
    };
    for i in 0..parts.len() {
        if inside[i] || parts[i].1.points.is_empty() {
            continue;
        }
        if parts[i].1.length() >= KEPT_FRACTION * full[i].1.length() {
            continue;
        }
        let xi = sb.nodes[full[i].0 as usize];
        let to = (0..parts.len())
            .filter(|&j| inside[j] && adjoin(&full[i].1, &full[j].1))
            .min_by(|&a, &b| {
                let d = |j: usize| dist(xi, sb.nodes[full[j].0 as usize]);
                d(a).total_cmp(&d(b))
            });
        if let Some(j) = to {
            let given = std::mem::replace(
                &mut parts[i].1,
                Tributary {
                    points: Vec::new(),
                    segments: Vec::new(),
                },
            );
            parts[j].1.points.extend(given.points);
            parts[j].1.segments.extend(given.segments);
        }
    }
    Ok(parts
        .into_iter()
        .zip(&full)
        .filter(|((_, t), _)| !t.points.is_empty())
        .map(|((node, t), (_, whole))| (node, t, whole.length()))
        .collect())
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
    /// Where the gap is measured when it is at the master's end rather
    /// than the mean over the tributary: the projection onto the master
    /// (segment, parameter, point), the slave's point there and its
    /// weight theta beside `1 - theta` on the mean.
    at_end: Option<(u32, f64, Point, Point, f64)>,
}

/// The slave node's pair rows, or `None` when none of its tributary points
/// projects onto the master edge.
fn slave_rows(
    (master, me): (&Domain, usize),
    (sb, se): (&BodyModel, usize),
    (so, motion): (usize, Option<SlaveMotion<'_>>),
    (trib, node): (&Tributary<'_>, (Point, f64)),
    sign: f64,
    master_deforms: bool,
) -> Option<SlaveRows> {
    // The master point a slave point faces: where it is displaced by
    // `motion`, it must be over the master; the foot is, on a rigid
    // master, its reference position's when that projects too (the same
    // pair as without motion; the face is rigid), else its displaced
    // position's; on a deformable one the master point under it.
    let facing = |x: Point, values: &ShapeValues| match motion {
        None => project_all(master, me, x),
        Some(m) if m.master_deforms() => project_all(master, me, m.moved(x, values)),
        Some(m) => {
            let y = m.moved(x, values);
            if project(master, me, y).is_none() {
                return Vec::new();
            }
            let feet = project_all(master, me, x);
            if feet.is_empty() {
                project_all(master, me, y)
            } else {
                feet
            }
        }
    };
    let mut length = 0.0;
    let mut centroid = [0.0; 2];
    let mut nsum = [0.0; 2];
    let mut own_sum = [0.0; 2];
    let mut proj = Vec::with_capacity(trib.points.len());
    for p in &trib.points {
        let (x, w, own) = (p.x, p.w, p.normal);
        // A point with several equally close feet on the master (on the
        // bisector of a vertex) gives each an equal part of its
        // weight: geometry decides, not round-off (`project_all`).
        let feet = facing(x, &p.values);
        if feet.is_empty() {
            continue;
        }
        length += w;
        centroid[0] += w * x[0];
        centroid[1] += w * x[1];
        own_sum[0] += w * own[0];
        own_sum[1] += w * own[1];
        let wf = w / feet.len() as f64;
        for (_, _, xp, nm) in feet {
            nsum[0] += wf * nm[0];
            nsum[1] += wf * nm[1];
            proj.push((x, wf, &*p.values, xp));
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
    // A tributary that ends where the master does (a corner of the master
    // over the slave edge) measures its gap there, so that the master's
    // corner does not sink into the slave between the pairs: with the
    // weight theta = 2 d / T (at most 1; d the distance from the node to
    // the corner, T its whole tributary), beside 1 - theta on the mean. A
    // node at the corner keeps the mean (its nodal value holds the corner),
    // a tributary that reaches half a tributary or more past its node
    // measures at the corner alone, and the measure is continuous in where
    // the master ends.
    let mut at_end = None;
    if let Some(end) = master_corner((master, me), (sb, se), trib, motion) {
        let at = motion.map_or(end.x, |m| m.moved(end.x, &end.values));
        if let Some((sg, t, xp, _)) = project(master, me, at) {
            let theta = corner_weight(dist(node.0, end.x), node.1, MAX_CORNER_WEIGHT);
            for e in proj.iter_mut() {
                e.1 *= 1.0 - theta;
            }
            proj.push((end.x, theta * length, &*end.values, xp));
            at_end = Some((sg, t, xp, end.x, theta));
        }
    }
    for &(x, w, vs, xp) in &proj {
        let scale = w / length;
        // Gap: (x_slave - x_master) . nu >= 0 when apart.
        gap0 += scale * ((x[0] - xp[0]) * nu[0] + (x[1] - xp[1]) * nu[1]);
        // u2 - u1: the slave enters with `sign`, the master with `-sign`.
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
        at_end,
    })
}

/// The point of a tributary where the master's edge ends over the slave's
/// (a corner of the master pressed into the slave edge): its one point
/// whose projection is a free end of the master edge and that is not an
/// end of the slave edge itself (a master and a slave ending together, as
/// on a symmetry line, make no corner). `None` when there is no such point
/// or more than one place.
fn master_corner<'t, 'a>(
    (master, me): (&Domain, usize),
    (sb, se): (&BodyModel, usize),
    trib: &'t Tributary<'a>,
    motion: Option<SlaveMotion<'_>>,
) -> Option<&'t EdgePoint<'a>> {
    let tol = CUT_RTOL * trib.length();
    let mut found: Option<&EdgePoint<'a>> = None;
    for p in &trib.points {
        let at = motion.map_or(p.x, |m| m.moved(p.x, &p.values));
        if !at_free_end(master, me, at) || at_free_end(&sb.domain, se, p.x) {
            continue;
        }
        match found {
            Some(q) if dist(q.x, p.x) > tol => return None,
            Some(_) => {}
            None => found = Some(p),
        }
    }
    found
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
    (md, me, arc): (&Domain, usize, &ArcMap),
    (sb, trib): (&BodyModel, &Tributary<'_>),
    mi: &[((f64, f64), u32)],
    motion: Option<SlaveMotion<'_>>,
) -> Result<Vec<f64>, Error> {
    let mut share = vec![0.0; mi.len()];
    for (tri, &seg) in trib.points.chunks(3).zip(&trib.segments) {
        for k in 0..tri.len() {
            let moved = moved_piece(motion, sb, (seg, tri, k))?;
            if project(md, me, moved.map_or(tri[k].x, |p| p[2])).is_none() {
                continue;
            }
            for (m, sh) in point_shares(md, me, arc, tri, (k, moved), mi) {
                share[m] += sh;
            }
        }
    }
    Ok(share)
}

/// Mortar-type master side of slave point `k` of the cell edge `tri`: it
/// stands for its piece of the slave cell edge (weight `w_p`); that piece,
/// projected onto the master, is `J_p`, and `x_p` hands `w_p` to the master
/// points in proportion to `|I_m ∩ J_p|`. So the shares add up to `w_p`, and
/// where the two edges coincide (`J_p` has length `w_p`) the shares of a
/// master point over all slave points add up to its weight: the master sees
/// its own three-point rule.
pub(super) fn point_shares(
    md: &Domain,
    me: usize,
    arc: &ArcMap,
    tri: &[EdgePoint<'_>],
    (k, moved): (usize, Option<[Point; 3]>),
    mi: &[((f64, f64), u32)],
) -> Vec<(usize, f64)> {
    // The piece's ends and point: where `moved` puts them against the
    // master (finite sliding, `slave_edge::moved_piece`), else in the
    // reference geometry.
    let (xa, xb) = (tri[0].x, tri[2].x);
    let along = |f: f64| [xa[0] + f * (xb[0] - xa[0]), xa[1] + f * (xb[1] - xa[1])];
    let (f0, f1) = edge_rule::PIECES[k];
    let w = tri[k].w;
    let [ya, yb, x] = moved.unwrap_or([along(f0), along(f1), tri[k].x]);
    let a = arc.of_point(md, me, ya);
    let jp = arc.interval(a, arc.delta(a, arc.of_point(md, me, yb)));
    let o: Vec<f64> = mi.iter().map(|&(im, _)| arc.overlap(im, jp)).collect();
    let osum: f64 = o.iter().sum();
    if osum > 1e-12 * w {
        return o
            .iter()
            .enumerate()
            .filter(|(_, &om)| om > 0.0)
            .map(|(m, &om)| (m, w * om / osum))
            .collect();
    }
    // J_p has no length (it hangs over the master's end): the master point
    // whose interval is nearest the projection of x takes all of w.
    let sx = arc.of_point(md, me, x);
    let dist = |im: (f64, f64)| (arc.delta(sx, im.0 + 0.5 * im.1).abs() - 0.5 * im.1).max(0.0);
    (0..mi.len())
        .min_by(|&i, &j| dist(mi[i].0).total_cmp(&dist(mi[j].0)))
        .map(|m| vec![(m, w)])
        .unwrap_or_default()
}
