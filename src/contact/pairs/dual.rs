//! Dual-mortar pairs ([`super::PairScheme::Dual`], the module docs of
//! [`super`]): the gap at the slave node, the pressure with the biorthogonal
//! weight `psi_k`.

use crate::contact::pairs::master_correction::{corrected_master, MasterRows};
use crate::contact::pairs::slave_edge::{tributaries, Tributary};
use crate::contact::pairs::tributary::MAX_CORNER_WEIGHT;
use crate::contact::pairs::{
    add_shape, compress, contact_normal, corner_weight, ContactPair, PairRows, Setting, Side,
};
use crate::error::Error;
use crate::geometry::edge::{at_free_end, project, project_all};
use crate::geometry::{dist, Point};
use crate::model::BodyModel;

/// The [`super::PairScheme::Dual`] pairs of one interface.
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
    let (arc, master_points) = (&s.arc, &s.master_points);
    let tribs = tributaries(sb, se);
    let weights = slave_weights(
        (master.domain(), me),
        (sb, s.slave_motion),
        &tribs,
        arc,
        master_points.as_deref(),
        match master {
            Side::Deformable { body: mb, .. } => Some(&mb.shapes),
            Side::Rigid { .. } => None,
        },
    )?;
    let mut pairs: Vec<ContactPair> = Vec::new();
    let mut mrows: Vec<MasterRows> = Vec::new();
    for (node, _) in &tribs {
        let node = *node;
        // A node that does not project onto the master (beyond its end), or
        // sees it only through the tails of its shape function, has no pair.
        let Some(wt) = weights.get(&node) else {
            continue;
        };
        let xk = sb.nodes[node as usize];
        // The gap to the mean of the node's equally close feet (one but on
        // the bisector of a vertex of the master, `project_all`), with the
        // node where it moves (finite sliding).
        let at = s.slave_motion.map_or(xk, |m| m.moved_node(xk, node));
        let mut feet = project_all(master.domain(), me, at);
        // A node past the master's end whose tributary still reaches over
        // it (`NodeWeights::overhang`): its pair stands for the part over
        // the master, and its point is where that part ends, under the
        // master's end.
        let mut point = xk;
        if feet.is_empty() {
            let Some(cut) = &wt.overhang else {
                continue;
            };
            let at = s.slave_motion.map_or(cut.0, |m| m.moved(cut.0, &cut.1));
            feet = project_all(master.domain(), me, at);
            point = cut.0;
        }
        if feet.is_empty() {
            continue;
        }
        let xp = mean_point(feet.iter().map(|f| f.2));
        let Some(nu) = contact_normal(wt.nsum, wt.own_sum, master_deforms) else {
            continue;
        };
        let n = [sign * nu[0], sign * nu[1]];
        let s = [-n[1], n[0]];
        // Gap: (x_slave - x_master) . nu >= 0 when apart.
        let gap0 = (xk[0] - xp[0]) * nu[0] + (xk[1] - xp[1]) * nu[1] + gap;
        if gap0 > max_gap {
            continue;
        }
        // Slave side: the nodal value (Kronecker delta, biorthogonality);
        // u2 - u1: the slave enters with `sign`, the master with `-sign`.
        let d = so + 2 * node as usize;
        let normal = vec![(d, sign * n[0]), (d + 1, sign * n[1])];
        let tangential = vec![(d, sign * s[0]), (d + 1, sign * s[1])];
        if let (Side::Deformable { body: mb, .. }, Some(mi)) = (master, &master_points) {
            let mut tr: std::collections::BTreeMap<u32, f64> = Default::default();
            for (&m, &sh) in &wt.share {
                let vm = &mb.strains.point_values[mi[m].1 as usize];
                for (&j, &nj) in vm.nodes.iter().zip(&vm.n) {
                    *tr.entry(j).or_insert(0.0) += sh / wt.length * nj;
                }
            }
            let ex: std::collections::BTreeMap<u32, f64> =
                wt.exact.iter().map(|(&j, &c)| (j, c / wt.length)).collect();
            mrows.push((tr, ex, wt.length, xk));
        }
        pairs.push(ContactPair {
            slave_node: node,
            slave_is_body2,
            x: point,
            normal: n,
            rows: PairRows {
                law,
                length: wt.length,
                gap0,
                normal: compress(normal),
                tangential: compress(tangential),
                held_slip: None,
            },
        });
    }
    let corners = corner_blends(s, &tribs, &mut pairs)?;
    if let Side::Deformable {
        dof_offset: mo,
        body: mb,
    } = master
    {
        let mut rows = corrected_master(&mrows, &mb.nodes, arc, &mb.domain, me)?;
        for (k, theta, at_corner) in &corners {
            let at = at_corner
                .iter()
                .flat_map(|v| v.nodes.iter().copied().zip(v.n.iter().copied()));
            blend(&mut rows[*k], *theta, at);
        }
        // The slave corners' normal rows (the tangential ones keep `rows`).
        let mut normal_rows: std::collections::BTreeMap<usize, MasterRow> = Default::default();
        for (k, theta, at_foot) in slave_end_blends(s, mb, &pairs)? {
            if corners.iter().any(|c| c.0 == k) {
                continue;
            }
            let mut row = rows[k].clone();
            blend(&mut row, theta, at_foot.into_iter());
            normal_rows.insert(k, row);
        }
        for (k, (pair, row)) in pairs.iter_mut().zip(&rows).enumerate() {
            let normal_row = normal_rows.get(&k).unwrap_or(row);
            let n = pair.normal;
            let t = [-n[1], n[0]];
            let mut normal = std::mem::take(&mut pair.rows.normal);
            let mut tangential = std::mem::take(&mut pair.rows.tangential);
            for (&j, &c) in normal_row {
                let dm = mo + 2 * j as usize;
                normal.push((dm, -sign * c * n[0]));
                normal.push((dm + 1, -sign * c * n[1]));
            }
            for (&j, &c) in row {
                let dm = mo + 2 * j as usize;
                tangential.push((dm, -sign * c * t[0]));
                tangential.push((dm + 1, -sign * c * t[1]));
            }
            pair.rows.normal = compress(normal);
            pair.rows.tangential = compress(tangential);
        }
    }
    Ok(pairs)
}

/// A master row: master node -> coefficient.
type MasterRow = std::collections::BTreeMap<u32, f64>;

/// The largest weight a slave corner's normal row puts on the master at
/// the corner itself ([`slave_end_blends`]). At 1 (the corner's row wholly
/// pointwise halfway between master nodes) two slave corners over nearly
/// the same master point, tied by a third interface, get nearly dependent
/// rows: `scenes/three-bodies.toml` (the corners of A and B 0.002 apart
/// over the base) read its law checks at 1e-12 instead of 1e-16 and its
/// Coulomb bound exceeded by 1.4e-12. At 0.5 both stay at round-off and
/// the corner stays out of the master with margin (at most 0.48 of the
/// geometric check's bar, `tests/contact_kinematics.rs`).
const SLAVE_END_CAP: f64 = 0.5;

/// `row <- (1 - theta) row + theta at`.
fn blend(row: &mut MasterRow, theta: f64, at: impl Iterator<Item = (u32, f64)>) {
    row.values_mut().for_each(|c| *c *= 1.0 - theta);
    for (j, c) in at {
        *row.entry(j).or_insert(0.0) += theta * c;
    }
}

/// The blends of the normal master rows of the pairs whose slave node ends
/// the slave edge (a corner of the slave) over the master's interior:
/// (pair index, `theta`, the master's shape functions at the node's foot),
/// to weigh `theta` against `1 - theta` on the row's mortar mean over the
/// node's tributary, `theta = min(2 d / h,` [`SLAVE_END_CAP`]`)`, `d` the
/// distance along the master from the foot to its nearest master node and
/// `h` the spacing of the two master nodes around it (0 on a master node,
/// continuous as the corner slides). Under a slave corner the master is
/// indented most at the corner itself; where no master node is there to
/// take the indentation, the mortar mean let the corner sink into the
/// master between its nodes (an elastic block on an elastic foundation
/// with `mu = 0.3`, its corner 0.25-0.75 of a spacing past a foundation
/// node: 1.01-1.14 times the geometric check's bar; slid there with finite
/// sliding, 1.41). The tangential row keeps the mortar mean (slip is
/// measured as before). Both rows reproduce a linear field, so a uniform
/// pressure stays exact. The slave edge's free ends are found once, as
/// [`corner_blends`] finds the master's, and each is matched to the pair
/// whose node is nearest to it.
fn slave_end_blends(
    s: &Setting<'_>,
    mb: &BodyModel,
    pairs: &[ContactPair],
) -> Result<Vec<(usize, f64, MasterRow)>, Error> {
    let (md, me, sb, se) = (s.master.domain(), s.me, s.sb, s.se);
    let mut out = Vec::new();
    let segs = sb.domain.segments();
    for sg in segs.iter().filter(|g| g.edge == se) {
        for v in [sg.a, sg.b] {
            if !at_free_end(&sb.domain, se, v) {
                continue;
            }
            let node_at = |p: &ContactPair| dist(sb.nodes[p.slave_node as usize], v);
            let Some(k) =
                (0..pairs.len()).min_by(|&i, &j| node_at(&pairs[i]).total_cmp(&node_at(&pairs[j])))
            else {
                continue;
            };
            let node = pairs[k].slave_node;
            let xk = sb.nodes[node as usize];
            if out.iter().any(|e: &(usize, f64, MasterRow)| e.0 == k)
                || !at_free_end(&sb.domain, se, xk)
            {
                continue;
            }
            let at = s.slave_motion.map_or(xk, |m| m.moved_node(xk, node));
            let feet = project_all(md, me, at);
            if feet.is_empty() || feet.iter().any(|f| at_free_end(md, me, f.2)) {
                continue;
            }
            let mut row = MasterRow::new();
            let (mut theta, share) = (0.0, 1.0 / feet.len() as f64);
            let mut bracketed = true;
            for (seg, t, foot, _) in &feet {
                let on = &mb.boundary.on_segment[*seg as usize];
                let below = on.iter().rev().find(|(ti, _)| ti <= t).map(|e| e.0);
                let above = on.iter().find(|(ti, _)| ti >= t).map(|e| e.0);
                let (Some(ta), Some(tb)) = (below, above) else {
                    bracketed = false;
                    break;
                };
                if tb > ta {
                    theta += share * corner_weight((t - ta).min(tb - t), tb - ta, SLAVE_END_CAP);
                }
                let values = mb.shapes.eval_on_segment(*seg, *t, *foot)?;
                for (&j, &nj) in values.nodes.iter().zip(&values.n) {
                    *row.entry(j).or_insert(0.0) += share * nj;
                }
            }
            if bracketed && theta > 0.0 {
                out.push((k, theta, row));
            }
        }
    }
    Ok(out)
}

/// The mean of some points (the point itself for one).
fn mean_point(points: impl Iterator<Item = Point>) -> Point {
    let (mut sum, mut n) = ([0.0; 2], 0.0);
    for p in points {
        sum = [sum[0] + p[0], sum[1] + p[1]];
        n += 1.0;
    }
    match n {
        1.0 => sum,
        _ => [sum[0] / n, sum[1] / n],
    }
}

/// Where a free end of the master edge (its corner) lies over the slave
/// edge, not at the slave edge's own end (a punch edge): the pair nearest
/// to it measures its gap with the weight `theta = 2 d / T` (at most
/// [`MAX_CORNER_WEIGHT`], so that the node keeps half of its own measure;
/// `d` the distance from its node to the corner's projection onto the slave
/// edge, `T` its node's tributary length) there and `1 - theta` at its
/// node, as the tributary pairs do (`tributary::slave_rows`), so that the
/// corner does not sink into the slave between the nodes. Returns the
/// blended pairs (index, theta, the master's shape functions at the corner
/// for a deformable master), whose master rows get the same blend.
fn corner_blends(
    s: &Setting<'_>,
    tribs: &[(u32, Tributary<'_>)],
    pairs: &mut [ContactPair],
) -> Result<Vec<(usize, f64, Option<crate::rpim::ShapeValues>)>, Error> {
    let (md, me, sb, se) = (s.master.domain(), s.me, s.sb, s.se);
    let mut out = Vec::new();
    let segs = md.segments();
    for sg in segs.iter().filter(|g| g.edge == me) {
        for v in [sg.a, sg.b] {
            if !at_free_end(md, me, v) {
                continue;
            }
            // On a deformable master under finite sliding, the slave point
            // the corner is over now, and the corner itself as the master
            // point (before, the reference geometry's: a coarse block slid
            // by 0.3 along a finer foundation blended a pair 0.3 from its
            // corner, and that pair pressed 0.15 from the block). A rigid
            // master's corner is where the moves put it, over the slave's
            // reference edge (its small strain left out: a punch corner on
            // a slave node keeps that node's pair nodal).
            let motion = s.slave_motion.filter(|m| m.master_deforms());
            let under = match motion {
                Some(m) => m.slave_point_under(sb, se, v)?,
                None => v,
            };
            let Some((ss, st, foot, _)) = project(&sb.domain, se, under) else {
                continue;
            };
            if at_free_end(&sb.domain, se, foot) {
                continue;
            }
            let d = |p: &ContactPair| dist(p.x, foot);
            let Some(k) = (0..pairs.len()).min_by(|&i, &j| d(&pairs[i]).total_cmp(&d(&pairs[j])))
            else {
                continue;
            };
            let Some((_, own)) = tribs.iter().find(|(j, _)| *j == pairs[k].slave_node) else {
                continue;
            };
            let theta = corner_weight(d(&pairs[k]), own.length(), MAX_CORNER_WEIGHT);
            let facing = if motion.is_some() { v } else { foot };
            let Some((ms, mt, xp, _)) = project(md, me, facing) else {
                continue;
            };
            if theta <= 0.0 {
                continue;
            }
            let p = &mut pairs[k];
            let values = sb.shapes.eval_on_segment(ss, st, foot)?;
            let n = p.normal;
            let t = [-n[1], n[0]];
            let nu = [s.sign * n[0], s.sign * n[1]];
            let g = (foot[0] - xp[0]) * nu[0] + (foot[1] - xp[1]) * nu[1] + s.gap;
            p.rows.gap0 = (1.0 - theta) * p.rows.gap0 + theta * g;
            let scaled =
                |row: &mut Vec<(usize, f64)>| row.iter_mut().for_each(|e| e.1 *= 1.0 - theta);
            scaled(&mut p.rows.normal);
            scaled(&mut p.rows.tangential);
            add_shape(&mut p.rows.normal, s.so, &values, n, s.sign * theta);
            add_shape(&mut p.rows.tangential, s.so, &values, t, s.sign * theta);
            p.rows.normal = compress(std::mem::take(&mut p.rows.normal));
            p.rows.tangential = compress(std::mem::take(&mut p.rows.tangential));
            p.x = [
                (1.0 - theta) * p.x[0] + theta * foot[0],
                (1.0 - theta) * p.x[1] + theta * foot[1],
            ];
            let at_corner = match s.master {
                Side::Deformable { body: mb, .. } => Some(mb.shapes.eval_on_segment(ms, mt, xp)?),
                Side::Rigid { .. } => None,
            };
            out.push((k, theta, at_corner));
        }
    }
    Ok(out)
}

/// A pair whose `L_c` is below this fraction of its node's tributary length
/// is left out: its node sees the master only through the tails of its shape
/// function, and its traction (a force over `L_c`) would mean nothing.
pub const MIN_LENGTH_FRACTION: f64 = 1e-3;

mod weights;
use weights::slave_weights;
