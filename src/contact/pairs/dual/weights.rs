//! The dual-mortar weights of the slave nodes ([`slave_weights`]): which
//! nodes get a pair, their lengths `L_c`, normals and shares of the master.

use std::collections::BTreeMap;

use super::MIN_LENGTH_FRACTION;
use crate::contact::pairs::band::Band;
use crate::contact::pairs::slave_edge::{clipped, moved_piece, Tributary};
use crate::contact::pairs::tributary::point_shares;
use crate::contact::pairs::SlaveMotion;
use crate::error::Error;
use crate::geometry::edge::{project, project_all, ArcMap};
use crate::geometry::{dist, Domain, Point};
use crate::model::BodyModel;

/// Entries of a row of the inverse slave mass matrix below this fraction
/// of its largest are left out of the dual functions (cut at 1e-17 or
/// 1e-12 instead, the 481-pair bench moves by 2e-12 and 4e-12).
const DUAL_DROP_RTOL: f64 = 1e-14;

/// What the slave points hand to one slave node with a pair.
#[derive(Default)]
pub(super) struct NodeWeights {
    /// `L_c = sum_p w_p psi_k(x_p)` over the points that project.
    pub(super) length: f64,
    /// `sum_p w_p N_k(x_p) n_p` (`n_p`: master outward normal at the
    /// projection of `x_p`); only its direction is used.
    pub(super) nsum: Point,
    /// `sum_p w_p N_k(x_p) o_p` (`o_p`: the slave's own outward normal at
    /// `x_p`); only its direction is used.
    pub(super) own_sum: Point,
    /// `sum_p psi_k(x_p) pi_mp` per master point `m` (index into the master
    /// intervals).
    pub(super) share: std::collections::BTreeMap<usize, f64>,
    /// `sum_p w_p psi_k(x_p) N_j(x_p')` per master node `j` (`x_p'`: the
    /// projection of `x_p`; empty for a rigid master).
    pub(super) exact: std::collections::BTreeMap<u32, f64>,
    /// For a node past the master's end whose own tributary reaches over
    /// it: the point of that part nearest the node (where the master
    /// ends over the slave) and the slave's shape functions there.
    pub(super) overhang: Option<(Point, crate::rpim::ShapeValues)>,
}

/// One slave cell-edge point that projects onto the master.
struct SlavePoint<'a> {
    w: f64,
    values: &'a crate::rpim::ShapeValues,
    normal: Point,
    /// The slave's own outward normal at the point.
    own_normal: Point,
    /// `(m, pi_mp)`, adding up to `w` (empty for a rigid master).
    shares: Vec<(usize, f64)>,
    /// The master's shape functions at the projection (`None` for a rigid
    /// master).
    mvals: Option<crate::rpim::ShapeValues>,
}

/// The weights of the slave nodes on the edge that get a pair (dual
/// mortar). With the slave points `x_p` that project onto the master, the
/// mass matrix `M_kj = sum_p w_p N_k(x_p) N_j(x_p)` over the pair nodes
/// `P` and `D_k = sum_p w_p N_k(x_p)`, the dual functions
/// `psi_k = sum_j (D M^-1)_kj N_j` are biorthogonal to the slave's shape
/// functions, `sum_p w_p psi_k N_j = D_k delta_kj` for `j` in `P`. A node is
/// in `P` when it projects onto the master and `D_k` exceeds
/// [`MIN_LENGTH_FRACTION`] of its tributary length `own`. `mi` and `msh`
/// are a deformable master's cell-edge intervals and shape functions
/// (`None` for a rigid master).
pub(super) fn slave_weights(
    (md, me): (&Domain, usize),
    (sb, motion): (&BodyModel, Option<SlaveMotion<'_>>),
    tribs: &[(u32, Tributary<'_>)],
    arc: &ArcMap,
    mi: Option<&[((f64, f64), u32)]>,
    msh: Option<&crate::rpim::ShapeFunctions>,
) -> Result<std::collections::BTreeMap<u32, NodeWeights>, Error> {
    let mut points = Vec::new();
    let over: Vec<Tributary<'_>> = tribs
        .iter()
        .map(|(_, t)| clipped(t, md, me, sb, motion))
        .collect::<Result<_, _>>()?;
    for trib in &over {
        for (tri, &seg) in trib.points.chunks(3).zip(&trib.segments) {
            for (k, p) in tri.iter().enumerate() {
                // A point with several equally close feet on the master (on
                // the bisector of a vertex) is one point per foot,
                // each with an equal part of its weight and its shares:
                // geometry decides, not round-off (`project_all`). The
                // point is where the displacements put it (with motion);
                // its piece's ends are moved only for a deformable
                // master's shares.
                let at = motion.map_or(p.x, |m| m.moved(p.x, &p.values));
                let feet = project_all(md, me, at);
                if feet.is_empty() {
                    continue;
                }
                let part = 1.0 / feet.len() as f64;
                let shares = match mi {
                    Some(mi) => {
                        let moved = moved_piece(motion, sb, (seg, tri, k))?;
                        point_shares(md, me, arc, tri, (k, moved), mi)
                    }
                    None => Vec::new(),
                };
                for (sg, tt, xq, nm) in feet {
                    let mvals = match msh {
                        Some(m) => Some(m.eval_on_segment(sg, tt, xq)?),
                        None => None,
                    };
                    points.push(SlavePoint {
                        mvals,
                        w: part * p.w,
                        values: &p.values,
                        normal: nm,
                        own_normal: p.normal,
                        shares: shares.iter().map(|&(m, sh)| (m, part * sh)).collect(),
                    });
                }
            }
        }
    }
    let mut d: BTreeMap<u32, f64> = BTreeMap::new();
    let mut nsum: BTreeMap<u32, Point> = BTreeMap::new();
    let mut own_sum: BTreeMap<u32, Point> = BTreeMap::new();
    for p in &points {
        for (&j, &nj) in p.values.nodes.iter().zip(&p.values.n) {
            *d.entry(j).or_insert(0.0) += p.w * nj;
            let s = nsum.entry(j).or_insert([0.0; 2]);
            s[0] += p.w * nj * p.normal[0];
            s[1] += p.w * nj * p.normal[1];
            let o = own_sum.entry(j).or_insert([0.0; 2]);
            o[0] += p.w * nj * p.own_normal[0];
            o[1] += p.w * nj * p.own_normal[1];
        }
    }
    // A node has a pair when it projects onto the master, or, with the
    // slave paired where it moves, when it is past the master's end but at
    // least `MIN_LENGTH_FRACTION` of its own tributary is over it: so that
    // the pairs change continuously as the master's end moves over the
    // slave. Before, a node counted only when
    // it projected, and two elastic strips ending together, under finite
    // sliding, lost and regained their end pairs from one detection pass
    // to the next (the slave's end 7e-5 in and out past the master's).
    let mut overhangs: BTreeMap<u32, (Point, crate::rpim::ShapeValues)> = BTreeMap::new();
    let mut pair_nodes: Vec<u32> = Vec::new();
    for ((j, t), part) in tribs.iter().zip(&over) {
        let own = t.length();
        let nl = nsum.get(j).map_or(0.0, |s| s[0].hypot(s[1]));
        if !d.get(j).is_some_and(|&dj| dj > MIN_LENGTH_FRACTION * own) || nl <= 0.0 {
            continue;
        }
        let x = sb.nodes[*j as usize];
        if project(md, me, motion.map_or(x, |m| m.moved_node(x, *j))).is_none() {
            // Only where the slave is paired where it moves: in the
            // reference geometry (small sliding) the pairs are never
            // found again, and the neighbour over the master measures the
            // corner (`corner_blends`) with its point inside the master.
            // An end pair there, its point at the master's end, read a
            // slide of 3.5e-4 of the master as a loaded gap (a random
            // block of `scripts/two_body_sweep.py`, seed 1, scene 20).
            if motion.is_none() || part.length() <= MIN_LENGTH_FRACTION * own {
                continue;
            }
            let nearest = part
                .points
                .iter()
                .min_by(|a, b| dist(a.x, x).total_cmp(&dist(b.x, x)));
            let Some(cut) = nearest else { continue };
            overhangs.insert(*j, (cut.x, cut.values.clone().into_owned()));
        }
        pair_nodes.push(*j);
    }
    let local: BTreeMap<u32, usize> = pair_nodes
        .iter()
        .enumerate()
        .map(|(i, &j)| (j, i))
        .collect();
    let np = pair_nodes.len();
    // Each point's shape functions of the pair nodes.
    let on_pairs: Vec<Vec<(usize, f64)>> = points
        .iter()
        .map(|p| {
            let v = p.values;
            v.nodes
                .iter()
                .zip(&v.n)
                .filter_map(|(j, &nj)| local.get(j).map(|&i| (i, nj)))
                .collect()
        })
        .collect();
    // The mass matrix, banded along the edge.
    let width = on_pairs
        .iter()
        .filter_map(|on| {
            let lo = on.iter().map(|e| e.0).min()?;
            Some(on.iter().map(|e| e.0).max()? - lo)
        })
        .max()
        .unwrap_or(0);
    let mut mass = Band::zeros(np, width);
    for (p, on) in points.iter().zip(&on_pairs) {
        for &(ia, na) in on {
            for &(ib, nb) in on.iter().filter(|e| e.0 <= ia) {
                mass.add(ia, ib, p.w * na * nb);
            }
        }
    }
    let mass = mass.cholesky(0.0).ok_or_else(|| {
        Error::numerical(format!(
            "interface: the slave mass matrix of {np} contact nodes is not positive definite"
        ))
    })?;
    // A = D M^-1, psi_k = sum_j A_kj N_j, by columns. Row k of M^-1 is its
    // column k (a banded solve, O(np w)); it decays geometrically away from
    // the diagonal (1e-17 of it 40 nodes away on
    // `benches/two-blocks-friction-481`), and its entries below
    // `DUAL_DROP_RTOL` of its largest are left out, so that the rows stay
    // local (the master correction weighs each entry by its size, so what
    // is left out would have got no correction either).
    let mut by_column: Vec<Vec<(usize, f64)>> = vec![Vec::new(); np];
    let mut row = vec![0.0; np];
    for (k, node) in pair_nodes.iter().enumerate() {
        row.fill(0.0);
        row[k] = 1.0;
        mass.solve(&mut row);
        let largest = row.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (j, &v) in row.iter().enumerate() {
            if v.abs() > DUAL_DROP_RTOL * largest {
                by_column[j].push((k, d[node] * v));
            }
        }
    }
    let mut acc: Vec<NodeWeights> = (0..np)
        .map(|k| NodeWeights {
            nsum: nsum[&pair_nodes[k]],
            own_sum: own_sum[&pair_nodes[k]],
            overhang: overhangs.remove(&pair_nodes[k]),
            ..Default::default()
        })
        .collect();
    let mut psi_of = vec![0.0; np];
    let mut touched: Vec<usize> = Vec::new();
    for (p, on) in points.iter().zip(&on_pairs) {
        for &(i, nj) in on {
            for &(k, a) in &by_column[i] {
                if psi_of[k] == 0.0 {
                    touched.push(k);
                }
                psi_of[k] += a * nj;
            }
        }
        touched.sort_unstable();
        touched.dedup();
        for &k in &touched {
            let psi = std::mem::take(&mut psi_of[k]);
            if psi == 0.0 {
                continue;
            }
            let nw = &mut acc[k];
            nw.length += p.w * psi;
            for &(m, sh) in &p.shares {
                *nw.share.entry(m).or_insert(0.0) += psi * sh;
            }
            if let Some(mv) = &p.mvals {
                for (&j, &nj) in mv.nodes.iter().zip(&mv.n) {
                    *nw.exact.entry(j).or_insert(0.0) += psi * p.w * nj;
                }
            }
        }
        touched.clear();
    }
    let out = pair_nodes.into_iter().zip(acc).collect();
    Ok(out)
}
