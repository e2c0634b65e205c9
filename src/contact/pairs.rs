//! Contact point-pairs between a named edge of one body and a named edge of
//! another (paper Sec. 3.2, Eq. 3.13).
//!
//! The slave side is the deformable side (the finer one when both are
//! deformable); each slave node on the edge gives one pair. Its tributary
//! segment `T_k` is the part of its clipped Voronoi cell's boundary lying on
//! the contact edge, integrated with the same three-point rule (weights
//! `L/4 (1, 2, 1)`) as the smoothed strains and the traction loads. With the
//! points `x_p` and weights `w_p` of that segment, `L_c = sum w_p`, and the
//! pair's gap operator is
//!
//! ```text
//! G_k = (1 / L_c) Theta [ -sum_m |I_m ∩ T_k| N^(b1)(x_m),  sum_p w_p N^(b2)(x_p) ]
//! ```
//!
//! (slave = body 2 here). The master side is integrated mortar-style: each
//! of the master's own cell-edge points `x_m` stands for an interval `I_m`
//! of the edge as long as its weight, and the pair takes the part of it that
//! its tributary (projected onto the master) covers. The shares of a master
//! point add up to its weight, those of a pair to `L_c`. So `C = G^T L_c`
//! applies to each body exactly its own three-point rule of a traction that
//! is constant per tributary: a uniform pressure is reproduced exactly, with
//! matching and non-matching nodes (node-to-node and node-to-projected-point
//! contact), and `M` is symmetric for `mu = 0`. A rigid master contributes
//! nothing. The pair's reference point is the tributary centroid, where the
//! mean of a linear field equals its value.
//!
//! The normal `n` points from body 1 into body 2 of the interface (it is the
//! master edge's outward normal, flipped when the master is body 2); a rigid
//! side has no unknowns, its part of `G` is zero.

use crate::error::Error;
use crate::geometry::{Domain, Point};
use crate::model::BodyModel;

use crate::contact::law::InterfaceLaw;
use crate::contact::step::PairRows;

/// Relative tolerance (of the master edge length) for a projection that
/// falls just past the master edge's ends.
pub const PROJECTION_RTOL: f64 = 1e-9;

/// One side of an interface.
#[derive(Clone, Copy)]
pub enum Side<'a> {
    /// A deformable body whose unknowns start at `dof_offset` globally.
    Deformable {
        /// The body.
        body: &'a BodyModel,
        /// Its first global unknown.
        dof_offset: usize,
    },
    /// A rigid body: geometry only.
    Rigid {
        /// Its domain.
        domain: &'a Domain,
    },
}

impl Side<'_> {
    fn domain(&self) -> &Domain {
        match self {
            Side::Deformable { body, .. } => &body.domain,
            Side::Rigid { domain } => domain,
        }
    }
}

/// A contact point-pair with its geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactPair {
    /// The slave node it belongs to.
    pub slave_node: u32,
    /// Whether the slave is body 2 of the interface.
    pub slave_is_body2: bool,
    /// Reference point: the tributary centroid on the slave edge.
    pub x: Point,
    /// Unit normal from body 1 into body 2.
    pub normal: Point,
    /// The rows of `G`, the law, `L_c` and the initial gap.
    pub rows: PairRows,
}

struct Tributary {
    points: Vec<(Point, f64, u32)>, // (x, weight, cell point index)
}

/// The tributary points of every node on the edge. A piece of the edge
/// whose Voronoi cell belongs to a node off the edge (irregular nodes near the
/// boundary) goes to the nearest node on the edge: on the edge only the edge
/// nodes' boundary trace is non-zero, so such a node would repeat another
/// pair's motion, and its piece must not be lost from the integration.
fn tributaries(body: &BodyModel, edge: usize) -> Vec<(u32, Tributary)> {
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
                let d = |k: &u32| crate::geometry::body::dist(body.nodes[*k as usize], pm);
                match on_edge.iter().min_by(|a, b| d(a).total_cmp(&d(b))) {
                    Some(&k) => k,
                    None => continue,
                }
            };
            let t = by_node
                .entry(owner)
                .or_insert(Tributary { points: Vec::new() });
            for (pid, w) in [(e.a, 1.0), (e.m, 2.0), (e.b, 1.0)] {
                t.points
                    .push((body.cells.points[pid as usize], 0.25 * l * w, pid));
            }
        }
    }
    by_node.into_iter().collect()
}

/// The closest point of the named edge to `x`: (segment, t, point, outward
/// normal), or `None` if it falls past the edge's free ends.
fn project(domain: &Domain, edge: usize, x: Point) -> Option<(u32, f64, Point, Point)> {
    let segs = domain.segments();
    let mut best: Option<(f64, usize, f64, f64)> = None; // (distance, seg, t clamped, t)
    for (k, sg) in segs.iter().enumerate() {
        if sg.edge != edge {
            continue;
        }
        let (t, _) = sg.project(x);
        let tc = t.clamp(0.0, 1.0);
        let d = crate::geometry::body::dist(x, sg.at(tc));
        if best.is_none_or(|b| d < b.0) {
            best = Some((d, k, tc, t));
        }
    }
    let (_, k, tc, t) = best?;
    let sg = segs[k];
    if (t - tc).abs() > PROJECTION_RTOL {
        // Past an end of this segment: fine if another segment of the edge
        // continues there (a corner of a polyline edge), else off the edge.
        let end = sg.at(tc);
        let joined = segs
            .iter()
            .enumerate()
            .any(|(j, o)| j != k && o.edge == edge && (o.a == end || o.b == end));
        if !joined {
            return None;
        }
    }
    Some((k as u32, tc, sg.at(tc), sg.outward_normal()))
}

/// Arc length at the start of every segment of `edge`, in domain order.
fn arc_chain(domain: &Domain, edge: usize) -> Vec<(u32, f64, f64)> {
    let mut s0 = 0.0;
    let mut out = Vec::new();
    for (k, sg) in domain.segments().iter().enumerate() {
        if sg.edge == edge {
            out.push((k as u32, s0, sg.length()));
            s0 += sg.length();
        }
    }
    out
}

/// Arc length along the edge at parameter `t` of segment `seg`.
fn arc_at(chain: &[(u32, f64, f64)], seg: u32, t: f64) -> f64 {
    chain
        .iter()
        .find(|c| c.0 == seg)
        .map_or(f64::NAN, |c| c.1 + t * c.2)
}

fn add_shape(
    row: &mut Vec<(usize, f64)>,
    offset: usize,
    values: &crate::rpim::ShapeValues,
    dir: Point,
    scale: f64,
) {
    for (k, nk) in values.nodes.iter().zip(&values.n) {
        let d = offset + 2 * *k as usize;
        row.push((d, scale * nk * dir[0]));
        row.push((d + 1, scale * nk * dir[1]));
    }
}

fn compress(row: Vec<(usize, f64)>) -> Vec<(usize, f64)> {
    let mut row = row;
    row.sort_by_key(|e| e.0);
    let mut out: Vec<(usize, f64)> = Vec::with_capacity(row.len());
    for (i, v) in row {
        match out.last_mut() {
            Some(last) if last.0 == i => last.1 += v,
            _ => out.push((i, v)),
        }
    }
    out.retain(|e| e.1 != 0.0);
    out
}

/// Builds the pairs of one interface. `gap` is added to every pair's
/// geometric gap; pairs whose initial gap exceeds `max_gap` are left out
/// (they cannot close under small deformation).
#[allow(clippy::too_many_arguments)]
pub fn build_pairs(
    side1: Side<'_>,
    edge1: &str,
    side2: Side<'_>,
    edge2: &str,
    law: InterfaceLaw,
    gap: f64,
    max_gap: f64,
) -> Result<Vec<ContactPair>, Error> {
    let edge_id = |s: &Side<'_>, name: &str| {
        s.domain()
            .edge_id(name)
            .ok_or_else(|| Error::geometry(format!("interface: no edge '{name}'")))
    };
    let (e1, e2) = (edge_id(&side1, edge1)?, edge_id(&side2, edge2)?);
    let count = |s: &Side<'_>, e: &str| match s {
        Side::Deformable { body, .. } => body.nodes_on_edge(e).map(|v| v.len()).unwrap_or(0),
        Side::Rigid { .. } => 0,
    };
    let (n1, n2) = (count(&side1, edge1), count(&side2, edge2));
    if n1 == 0 && n2 == 0 {
        return Err(Error::geometry(
            "interface between two rigid edges (or edges without nodes)",
        ));
    }
    // The slave is the deformable side with more nodes on the edge (body 2 on ties).
    let slave_is_body2 = n2 >= n1;
    let (slave, se, master, me) = if slave_is_body2 {
        (side2, e2, side1, e1)
    } else {
        (side1, e1, side2, e2)
    };
    let Side::Deformable {
        body: sb,
        dof_offset: so,
    } = slave
    else {
        unreachable!()
    };
    // n = sign * master outward normal, from body 1 into body 2.
    let sign = if slave_is_body2 { 1.0 } else { -1.0 };
    // A deformable master's cell-edge points on the edge with their
    // intervals in arc length along the edge.
    let master_points: Option<Vec<(f64, f64, u32)>> = match master {
        Side::Deformable { body: mb, .. } => {
            let chain = arc_chain(&mb.domain, me);
            let mut v = Vec::new();
            for (_, t) in tributaries(mb, me) {
                for tri in t.points.chunks(3) {
                    let ends: Vec<f64> = [tri[0].0, tri[2].0]
                        .iter()
                        .map(|&x| {
                            project(&mb.domain, me, x)
                                .map_or(f64::NAN, |p| arc_at(&chain, p.0, p.1))
                        })
                        .collect();
                    let (a, b) = (ends[0], ends[1]);
                    let q = 0.25 * (b - a);
                    for (k, (s0, s1)) in [(a, a + q), (a + q, b - q), (b - q, b)]
                        .into_iter()
                        .enumerate()
                    {
                        v.push((s0.min(s1), s0.max(s1), tri[k].2));
                    }
                }
            }
            Some(v)
        }
        Side::Rigid { .. } => None,
    };
    let mut pairs = Vec::new();
    for (node, trib) in tributaries(sb, se) {
        let mut length = 0.0;
        let mut centroid = [0.0; 2];
        let mut nsum = [0.0; 2];
        let mut proj = Vec::with_capacity(trib.points.len());
        for &(x, w, pid) in &trib.points {
            if let Some((_, _, xp, nm)) = project(master.domain(), me, x) {
                length += w;
                centroid[0] += w * x[0];
                centroid[1] += w * x[1];
                nsum[0] += w * nm[0];
                nsum[1] += w * nm[1];
                proj.push((x, w, pid, xp));
            }
        }
        if proj.is_empty() || length <= 0.0 {
            continue;
        }
        let nl = nsum[0].hypot(nsum[1]);
        let nu = [nsum[0] / nl, nsum[1] / nl]; // master outward normal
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
        if let (
            Side::Deformable {
                dof_offset: mo,
                body: mb,
            },
            Some(mi),
        ) = (master, &master_points)
        {
            // Mortar-type master side: each master cell-edge point m stands
            // for an interval I_m of the edge (length = its weight); the pair
            // takes |I_m ∩ T_k| of it, T_k the pair's tributary projected
            // onto the master. The shares of a point add up to its weight,
            // so the master sees exactly its own three-point rule, and the
            // shares of a pair add up to L_c.
            let chain = arc_chain(master.domain(), me);
            let mut tk: Vec<(f64, f64)> = Vec::new();
            for tri in trib.points.chunks(3) {
                let (xa, xb) = (tri[0].0, tri[2].0);
                if let (Some(pa), Some(pb)) = (
                    project(master.domain(), me, xa),
                    project(master.domain(), me, xb),
                ) {
                    let (a, b) = (arc_at(&chain, pa.0, pa.1), arc_at(&chain, pb.0, pb.1));
                    tk.push((a.min(b), a.max(b)));
                }
            }
            for &(lo, hi, pid) in mi {
                let o: f64 = tk
                    .iter()
                    .map(|&(a, b)| (hi.min(b) - lo.max(a)).max(0.0))
                    .sum();
                if o > 0.0 {
                    let vm = &mb.strains.point_values[pid as usize];
                    add_shape(&mut normal, mo, vm, n, -sign * o / length);
                    add_shape(&mut tangential, mo, vm, s, -sign * o / length);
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
                tangential_fixed: false,
            },
        });
    }
    if pairs.is_empty() {
        return Err(Error::geometry(
            "interface produced no contact pairs: do the edges face each other?",
        ));
    }
    pairs.sort_by(|a, b| {
        let key = |p: &ContactPair| p.x[0] * p.normal[1] - p.x[1] * p.normal[0];
        key(a).total_cmp(&key(b))
    });
    Ok(pairs)
}
