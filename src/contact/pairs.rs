//! Contact point-pairs between a named edge of one body and a named edge of
//! another (paper Sec. 3.2, Eq. 3.13).
//!
//! The scheme is an interface setting, `pairs = "auto"` by default
//! ([`PairScheme::Auto`]: dual pairs between two deformable bodies,
//! tributary pairs against a rigid body).
//!
//! ## Tributary pairs (`pairs = "tributary"`, [`PairScheme::Tributary`])
//!
//! The slave side is the deformable side (the finer one when both are
//! deformable: the smaller mean node spacing on the edge, the shorter edge
//! on ties); each slave node on the edge gives one pair. Its tributary
//! segment `T_k` is the part of its clipped Voronoi cell's boundary lying on
//! the contact edge, integrated with the same three-point rule (weights
//! `L/4 (1, 2, 1)`) as the smoothed strains and the traction loads. With the
//! points `x_p` and weights `w_p` of that segment that project onto the
//! master edge, `L_c = sum w_p`, and the pair's gap operator is
//!
//! ```text
//! G_k = (1 / L_c) Theta [ -sum_m pi_km N^(b1)(x_m),  sum_p w_p N^(b2)(x_p) ]
//! pi_km = sum_p w_p |I_m ∩ J_p| / sum_m' |I_m' ∩ J_p|
//! ```
//!
//! (slave = body 2 here). The master side is integrated mortar-style: each
//! of the master's own cell-edge points `x_m` stands for an interval `I_m`
//! of the edge as long as its weight; each slave point `x_p` stands for its
//! piece of the slave cell edge (as long as `w_p`), `J_p` is that piece
//! projected onto the master, and `x_p` hands its weight `w_p` to the master
//! points in proportion to the overlaps. So `sum_m pi_km = L_c` exactly:
//! both sides of every row are partitions of unity and a rigid translation
//! of both bodies leaves every gap unchanged, also where the tributary
//! hangs over the master's end and on curved edges. Where the edges
//! coincide (`|J_p| = w_p`) the shares of a master point add up to its
//! weight, so `C = G^T L_c` applies to each body exactly its own three-point
//! rule of a traction that is constant per tributary: a uniform pressure is
//! reproduced exactly, with matching and non-matching nodes, and `M` is
//! symmetric for `mu = 0`. (With non-matching nodes the share-weighted mean
//! of the `x_m` is not the tributary's centroid, so a rigid rotation `theta`
//! changes a gap by `O(theta h)`.) A rigid master contributes nothing. Arc
//! length along an edge follows the edge's segments by connectivity, modulo
//! the perimeter for a closed loop. The pair's reference point is the
//! tributary centroid, where the mean of a linear field equals its value.
//!
//! ## Dual-mortar pairs (`pairs = "dual"`, [`PairScheme::Dual`])
//!
//! Over the slave points `x_p` (weights `w_p`) that project onto the
//! master, with the slave's shape functions `N_k` on the edge,
//!
//! ```text
//! D_k = sum_p w_p N_k(x_p),   M_kj = sum_p w_p N_k(x_p) N_j(x_p)
//! psi_k = sum_j (D M^-1)_kj N_j             (sum_p w_p psi_k N_j = D_k delta_kj)
//! L_c = sum_p w_p psi_k(x_p)
//! G_k = Theta [ -sum_j (ex_kj + E_kj) N^(b1)_j,  N^(b2) at node k ]
//! ex_kj = sum_p w_p psi_k(x_p) N^(b1)_j(x_p') / L_c   (x_p' the projection of x_p)
//! ```
//!
//! (slave = body 2 here; `k` runs over the nodes with pairs, `j` over the
//! master's nodes). The dual functions `psi_k` make the slave side of the
//! weighted gap `int psi_k (u2 - u1) / L_c` the nodal value
//! (biorthogonality; RPIM is Kronecker at nodes), so the gap is measured at
//! the node and the pressure acts there: there is no averaging over the
//! neighbours, which gave an alternating pressure mode about a quarter of
//! the flexibility of a smooth one and a zigzag of the pressure (issue 8,
//! item 7).
//!
//! The master side `ex` measures the master where the slave points are:
//! each row adds up to 1 (a rigid translation leaves every gap unchanged)
//! and, the master reproducing linear fields, gives a linear field its
//! value at the slave node, matching nodes or not. Alone it would not
//! reproduce a uniform pressure on non-matching nodes (errors of 2 to
//! 3.6 %): the master's stiffness is in equilibrium with its own
//! three-point rule, not with the slave points' quadrature of its shape
//! functions. So each row gets the smallest correction `E`
//! (`corrected_master`) that keeps its sum and its measure of a field
//! linear along the edge and gives the master, summed over the pairs with
//! their `L_c`, the loads of the overlap transfer: each of the master's
//! own cell-edge points `x_m` stands for an interval `I_m` of the edge as
//! long as its weight, each slave point for its piece of the slave cell
//! edge, `J_p` is that piece projected onto the master, and `x_p` hands
//! `psi_k(x_p) w_p` to the master points in proportion to
//! `|I_m ∩ J_p|`. Where the edges coincide these shares of a master point
//! add up to its weight, and since `sum_k psi_k = 1` the master receives
//! exactly its own three-point rule of a uniform traction and the slave
//! `tau D_k` at node `k`: a uniform pressure is reproduced exactly with
//! matching and non-matching nodes, and `M` is symmetric for `mu = 0`.
//! (The transfer alone as the master side samples the master at its own
//! cell points, off by up to half a piece; on the bending master of
//! `scenes/plate-hole-sandwich.toml` that made a beat of the two spacings,
//! 3.5 % against 0.8 % with the correction.) Where slave nodes are left out
//! (beyond the master's end, or `D_k` under [`MIN_LENGTH_FRACTION`] of the
//! tributary) the biorthogonality is over the nodes kept, and `L_c` differs
//! from `D_k` by the part of `psi_k` on the nodes left out. A rigid master
//! contributes nothing. Arc length along an edge follows the edge's
//! segments by connectivity, modulo the perimeter for a closed loop. The
//! pair's reference point is its slave node.
//!
//! ### Which one, and why the tributary pairs stay the default
//!
//! The tributary mean averages the slave's motion over the neighbours: an
//! alternating pressure mode meets about a quarter of the flexibility of
//! a smooth one, so the pressure zigzags from pair to pair. The dual pairs
//! remove that (tests/oscillation.rs has the figures: the flat punch, the
//! non-matching two bodies, the plate-hole sandwich). Against a rigid master a dual pair is a nodal
//! constraint and its pressure is the node's reaction force over `L_c`,
//! i.e. the pressure averaged with the weight `N_k` over two spacings;
//! what is left of the oscillation there is the stiffness's own (the
//! nodal reactions of `K` under the same prescribed motion oscillate the
//! same way, tests/oscillation.rs). At the edge of a contact zone that
//! average lies below the point value of a square-root profile (Hertz,
//! F = 1: 0.633 at the second-to-last closed node, the N_k-weighted mean
//! of the CalculiX ellipse there is 0.651 and its point value 0.710), so
//! the Hertz half-width fitted to the pair pressures moves by -0.49 %
//! from CalculiX (the tributary pairs: within 0.07 %). So the
//! tributary pairs stay the default and the dual ones are chosen per
//! interface.
//!
//! The normal `n` points from body 1 into body 2 of the interface (it is the
//! master edge's outward normal, flipped when the master is body 2); a rigid
//! side has no unknowns, its part of `G` is zero.

use nalgebra::DVector;

use crate::error::Error;
use crate::geometry::edge::{project, ArcMap};
use crate::geometry::{Domain, Point};
use crate::mechanics::edge_rule;
use crate::model::BodyModel;

use crate::contact::law::InterfaceLaw;

pub use crate::geometry::edge::PROJECTION_RTOL;

/// How an interface's pairs measure the gap (module docs).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PairScheme {
    /// The gap is the mean over the slave node's tributary segment.
    Tributary,
    /// Dual mortar: the gap at the slave node, the pressure with the
    /// biorthogonal weight `psi_k`.
    Dual,
    /// `Dual` between two deformable bodies (whose nodes need not match),
    /// `Tributary` against a rigid body (whose surface is exact, so the
    /// pairing has nothing to reconcile). Measured in `tests/oscillation.rs`
    /// and `tests/contact_hertz.rs`: dual pairs remove the zigzag of a
    /// non-matching interface (`scenes/plate-hole-sandwich.toml`, 6.5 % to
    /// 0.8 %), tributary pairs fit Hertz's half-width closer against a
    /// rigid plane.
    #[default]
    Auto,
}

impl PairScheme {
    /// The scheme an interface uses: `Auto` resolved by whether the master
    /// side is rigid.
    pub fn resolve(self, master_is_rigid: bool) -> Self {
        match self {
            Self::Auto if master_is_rigid => Self::Tributary,
            Self::Auto => Self::Dual,
            s => s,
        }
    }
}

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
    /// Reference point: the tributary centroid on the slave edge
    /// ([`PairScheme::Tributary`]) or the slave node, where the gap is
    /// measured ([`PairScheme::Dual`]).
    pub x: Point,
    /// Unit normal from body 1 into body 2.
    pub normal: Point,
    /// The rows of `G`, the law, `L_c` and the initial gap.
    pub rows: PairRows,
}

struct Tributary {
    points: Vec<(Point, f64, u32)>, // (x, weight, cell point index)
    /// The slave edge's outward normal at each point.
    normals: Vec<Point>,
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
                let own = project(&body.domain, edge, x)
                    .map_or(segs[s as usize].outward_normal(), |p| p.3);
                t.normals.push(own);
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

/// Builds the pairs of one interface with the [`PairScheme::Tributary`]
/// pairs ([`build_pairs_with`]).
pub fn build_pairs(
    side1: Side<'_>,
    edge1: &str,
    side2: Side<'_>,
    edge2: &str,
    law: InterfaceLaw,
    gap: f64,
    max_gap: f64,
) -> Result<Vec<ContactPair>, Error> {
    build_pairs_with(
        PairScheme::Tributary,
        side1,
        edge1,
        side2,
        edge2,
        law,
        gap,
        max_gap,
    )
}

/// Builds the pairs of one interface with the given scheme. `gap` is added
/// to every pair's geometric gap; pairs whose initial gap exceeds `max_gap`
/// are left out. None is not an error here: a rigid master may be moved
/// over the slave later (the caller decides).
#[allow(clippy::too_many_arguments)]
pub fn build_pairs_with(
    scheme: PairScheme,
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
    let slave_is_body2 = slave_is_body2(&side1, e1, edge1, &side2, e2, edge2)?;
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
    let arc = ArcMap::new(master.domain(), me);
    let master_points = match master {
        Side::Deformable { body: mb, .. } => Some(master_intervals(mb, me, &arc)),
        Side::Rigid { .. } => None,
    };
    let master_deforms = matches!(master, Side::Deformable { .. });
    let scheme = scheme.resolve(!master_deforms);
    let mut pairs = match scheme {
        PairScheme::Auto => unreachable!("resolved above"),
        PairScheme::Tributary => {
            let mut pairs = Vec::new();
            for (node, trib) in tributaries(sb, se) {
                let Some(slave_part) =
                    slave_rows(master.domain(), me, sb, so, &trib, sign, master_deforms)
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
                    let share = master_shares(&mb.domain, me, &arc, &trib, mi);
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
        PairScheme::Dual => {
            let tribs = tributaries(sb, se);
            let weights = slave_weights(
                master.domain(),
                me,
                sb,
                &tribs,
                &arc,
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
                let Some((_, _, xp, _)) = project(master.domain(), me, xk) else {
                    continue;
                };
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
                    x: xk,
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
            if let Side::Deformable {
                dof_offset: mo,
                body: mb,
            } = master
            {
                let rows = corrected_master(&mrows, &mb.nodes, &arc, &mb.domain, me)?;
                for (pair, row) in pairs.iter_mut().zip(&rows) {
                    let n = pair.normal;
                    let t = [-n[1], n[0]];
                    let mut normal = std::mem::take(&mut pair.rows.normal);
                    let mut tangential = std::mem::take(&mut pair.rows.tangential);
                    for (&j, &c) in row {
                        let dm = mo + 2 * j as usize;
                        normal.push((dm, -sign * c * n[0]));
                        normal.push((dm + 1, -sign * c * n[1]));
                        tangential.push((dm, -sign * c * t[0]));
                        tangential.push((dm + 1, -sign * c * t[1]));
                    }
                    pair.rows.normal = compress(normal);
                    pair.rows.tangential = compress(tangential);
                }
            }
            pairs
        }
    };
    pairs.sort_by(|a, b| {
        let key = |p: &ContactPair| p.x[0] * p.normal[1] - p.x[1] * p.normal[0];
        key(a).total_cmp(&key(b))
    });
    Ok(pairs)
}

/// A pair's master side before [`corrected_master`]: the transfer row
/// `tr` and the exact row `ex` (master node -> coefficient, both adding up
/// to 1), `L_c` and the slave node.
type MasterRows = (
    std::collections::BTreeMap<u32, f64>,
    std::collections::BTreeMap<u32, f64>,
    f64,
    Point,
);

/// The dual pairs' master side: each pair's exact row
/// `ex_kj = sum_p w_p psi_k(x_p) N_j(x_p') / L_c` (the master's shape
/// functions at the projections `x_p'` of the slave points) plus the
/// smallest correction `E` (least squares over the rows' joint pattern)
/// such that
///
/// - `sum_k L_k (ex + E)_kj = sum_k L_k tr_kj` for every master node `j`:
///   under a uniform traction the master gets the loads of the transfer
///   rows `tr` (the overlap transfer to its own cell-edge points, so its
///   own three-point rule where the edges coincide: a uniform pressure
///   stays exact with non-matching nodes);
/// - `sum_j E_kj = 0` and `sum_j E_kj s_j = 0` (`s_j` the master node's
///   arc length): a row still adds up to 1 (translations) and measures a
///   field linear along the edge as the exact row does.
///
/// The exact rows alone measure the master's motion where the slave
/// points are, but give a uniform pressure errors of 2 to 3.6 % on
/// non-matching nodes (the slave points' quadrature of the master's shape
/// functions is not the master's rule); the transfer rows alone sample the
/// master at its own cell points, off by up to half a master piece, which
/// a bending master turns into a beat of the two spacings
/// (`scenes/plate-hole-sandwich.toml`: 3.5 % against 0.8 % here). With
/// `E = L_k alpha_j + beta_k + gamma_k s_j` on the pattern, the
/// conditions are one symmetric system in `(alpha, beta, gamma)`, rank
/// deficient by the one dependent condition (the first set summed over
/// `j` is the second weighted by `L_k`), solved by SVD. Dense: its size is
/// the master nodes in the rows plus twice the pairs.
fn corrected_master(
    mrows: &[MasterRows],
    mnodes: &[Point],
    arc: &ArcMap,
    md: &Domain,
    me: usize,
) -> Result<Vec<std::collections::BTreeMap<u32, f64>>, Error> {
    use std::collections::BTreeMap;
    let nk = mrows.len();
    if nk == 0 {
        return Ok(Vec::new());
    }
    let mut jl: BTreeMap<u32, usize> = BTreeMap::new();
    let mut pattern: Vec<Vec<u32>> = Vec::with_capacity(nk);
    for (tr, ex, _, _) in mrows {
        let mut v: Vec<u32> = tr.keys().chain(ex.keys()).copied().collect();
        v.sort_unstable();
        v.dedup();
        for &j in &v {
            let next = jl.len();
            jl.entry(j).or_insert(next);
        }
        pattern.push(v);
    }
    let nj = jl.len();
    // Scale-free unknowns: lengths over the mean L_c, arc lengths over the
    // mean pair spacing (the mean L_c).
    let lbar = mrows.iter().map(|r| r.2).sum::<f64>() / nk as f64;
    let sk: Vec<f64> = mrows.iter().map(|r| arc.of_point(md, me, r.3)).collect();
    let sj: BTreeMap<u32, f64> = jl
        .keys()
        .map(|&j| (j, arc.of_point(md, me, mnodes[j as usize])))
        .collect();
    let s_of = |k: usize, j: u32| arc.delta(sk[k], sj[&j]) / lbar;
    // The residual of the exact rows, -sum_k L_k (ex - tr) / lbar.
    let mut rhs = nalgebra::DVector::<f64>::zeros(nj + 2 * nk);
    for (tr, ex, l, _) in mrows {
        for (j, c) in ex {
            rhs[jl[j]] -= l / lbar * c;
        }
        for (j, c) in tr {
            rhs[jl[j]] += l / lbar * c;
        }
    }
    let mut a = nalgebra::DMatrix::<f64>::zeros(nj + 2 * nk, nj + 2 * nk);
    for (k, (_, _, l, _)) in mrows.iter().enumerate() {
        let lk = l / lbar;
        for &j in &pattern[k] {
            let c = [(jl[&j], lk), (nj + k, 1.0), (nj + nk + k, s_of(k, j))];
            for &(r, rw) in &c {
                for &(q, qw) in &c {
                    a[(r, q)] += rw * qw;
                }
            }
        }
    }
    let svd = a.svd(true, true);
    let smax = svd.singular_values.max();
    let sol = svd
        .solve(&rhs, 1e-12 * smax)
        .map_err(|e| Error::numerical(format!("interface: dual master rows: {e}")))?;
    Ok(mrows
        .iter()
        .enumerate()
        .map(|(k, (_, ex, l, _))| {
            let mut out = ex.clone();
            for &j in &pattern[k] {
                let e = l / lbar * sol[jl[&j]] + sol[nj + k] + sol[nj + nk + k] * s_of(k, j);
                *out.entry(j).or_insert(0.0) += e;
            }
            out
        })
        .collect())
}

/// Whether body 2 is the slave: the finer deformable side, i.e. the smaller
/// mean node spacing on the edge (edge length over node intervals), the
/// shorter edge on ties, body 2 on ties of both. A rigid side (or an edge
/// without nodes) is never the slave.
fn slave_is_body2(
    side1: &Side<'_>,
    e1: usize,
    edge1: &str,
    side2: &Side<'_>,
    e2: usize,
    edge2: &str,
) -> Result<bool, Error> {
    let measure = |s: &Side<'_>, e: usize, name: &str| -> (f64, f64) {
        let arc = ArcMap::new(s.domain(), e);
        let n = match s {
            Side::Deformable { body, .. } => body.nodes_on_edge(name).map(|v| v.len()).unwrap_or(0),
            Side::Rigid { .. } => 0,
        };
        let intervals = if arc.perimeter.is_some() {
            n
        } else {
            n.saturating_sub(1)
        };
        let spacing = match n {
            0 => f64::INFINITY,
            _ => arc.total / intervals.max(1) as f64,
        };
        (spacing, arc.total)
    };
    let ((h1, l1), (h2, l2)) = (measure(side1, e1, edge1), measure(side2, e2, edge2));
    if h1.is_infinite() && h2.is_infinite() {
        return Err(Error::geometry(
            "interface between two rigid edges (or edges without nodes)",
        ));
    }
    let rtol = 1e-9;
    Ok(if h2 < h1 * (1.0 - rtol) {
        true
    } else if h1 < h2 * (1.0 - rtol) {
        false
    } else {
        l2 <= l1 * (1.0 + rtol)
    })
}

/// A deformable master's cell-edge points on the edge with their intervals
/// in arc length along the edge: point k of a cell edge stands for the
/// piece `[f0, f1]` of it, as long as its weight (1, 2, 1 over 4, Eq. 2.11).
fn master_intervals(mb: &BodyModel, me: usize, arc: &ArcMap) -> Vec<((f64, f64), u32)> {
    let mut v = Vec::new();
    for (_, t) in tributaries(mb, me) {
        for tri in t.points.chunks(3) {
            let a = arc.of_point(&mb.domain, me, tri[0].0);
            let d = arc.delta(a, arc.of_point(&mb.domain, me, tri[2].0));
            for (k, (f0, f1)) in edge_rule::PIECES.into_iter().enumerate() {
                v.push((arc.interval(a + f0 * d, (f1 - f0) * d), tri[k].2));
            }
        }
    }
    v
}

/// A pair whose `L_c` is below this fraction of its node's tributary length
/// is left out: its node sees the master only through the tails of its shape
/// function, and its traction (a force over `L_c`) would mean nothing.
pub const MIN_LENGTH_FRACTION: f64 = 1e-3;

/// What the slave points hand to one slave node with a pair.
#[derive(Default)]
struct NodeWeights {
    /// `L_c = sum_p w_p psi_k(x_p)` over the points that project.
    length: f64,
    /// `sum_p w_p N_k(x_p) n_p` (`n_p`: master outward normal at the
    /// projection of `x_p`); only its direction is used.
    nsum: Point,
    /// `sum_p w_p N_k(x_p) o_p` (`o_p`: the slave's own outward normal at
    /// `x_p`); only its direction is used.
    own_sum: Point,
    /// `sum_p psi_k(x_p) pi_mp` per master point `m` (index into the master
    /// intervals).
    share: std::collections::BTreeMap<usize, f64>,
    /// `sum_p w_p psi_k(x_p) N_j(x_p')` per master node `j` (`x_p'`: the
    /// projection of `x_p`; empty for a rigid master).
    exact: std::collections::BTreeMap<u32, f64>,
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
fn slave_weights(
    md: &Domain,
    me: usize,
    sb: &BodyModel,
    tribs: &[(u32, Tributary)],
    arc: &ArcMap,
    mi: Option<&[((f64, f64), u32)]>,
    msh: Option<&crate::rpim::ShapeFunctions>,
) -> Result<std::collections::BTreeMap<u32, NodeWeights>, Error> {
    use std::collections::BTreeMap;
    let mut points = Vec::new();
    for (_, trib) in tribs {
        for (tri, own) in trib.points.chunks(3).zip(trib.normals.chunks(3)) {
            for (k, &(x, w, pid)) in tri.iter().enumerate() {
                let Some((sg, tt, xq, nm)) = project(md, me, x) else {
                    continue;
                };
                let mvals = match msh {
                    Some(m) => Some(m.eval_on_segment(sg, tt, xq)?),
                    None => None,
                };
                points.push(SlavePoint {
                    mvals,
                    w,
                    values: &sb.strains.point_values[pid as usize],
                    normal: nm,
                    own_normal: own[k],
                    shares: mi
                        .map(|mi| point_shares(md, me, arc, tri, k, mi))
                        .unwrap_or_default(),
                });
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
    let pair_nodes: Vec<u32> = tribs
        .iter()
        .filter(|(j, t)| {
            let own: f64 = t.points.iter().map(|p| p.1).sum();
            let nl = nsum.get(j).map_or(0.0, |s| s[0].hypot(s[1]));
            d.get(j).is_some_and(|&dj| dj > MIN_LENGTH_FRACTION * own)
                && nl > 0.0
                && project(md, me, sb.nodes[*j as usize]).is_some()
        })
        .map(|(j, _)| *j)
        .collect();
    let local: BTreeMap<u32, usize> = pair_nodes
        .iter()
        .enumerate()
        .map(|(i, &j)| (j, i))
        .collect();
    let np = pair_nodes.len();
    let mut mass = nalgebra::DMatrix::<f64>::zeros(np, np);
    for p in &points {
        let v = p.values;
        for (a, na) in v.nodes.iter().zip(&v.n) {
            let Some(&ia) = local.get(a) else { continue };
            for (b, nb) in v.nodes.iter().zip(&v.n) {
                if let Some(&ib) = local.get(b) {
                    mass[(ia, ib)] += p.w * na * nb;
                }
            }
        }
    }
    let inv = mass
        .clone()
        .cholesky()
        .map(|c| c.inverse())
        .ok_or_else(|| {
            Error::numerical(format!(
                "interface: the slave mass matrix of {np} contact nodes is not positive definite"
            ))
        })?;
    // A = D M^-1: psi_k = sum_j A_kj N_j.
    let a = nalgebra::DMatrix::from_fn(np, np, |k, j| d[&pair_nodes[k]] * inv[(k, j)]);
    let mut acc: Vec<NodeWeights> = (0..np)
        .map(|k| NodeWeights {
            nsum: nsum[&pair_nodes[k]],
            own_sum: own_sum[&pair_nodes[k]],
            ..Default::default()
        })
        .collect();
    for p in &points {
        let v = p.values;
        let on: Vec<(usize, f64)> = v
            .nodes
            .iter()
            .zip(&v.n)
            .filter_map(|(j, &nj)| local.get(j).map(|&i| (i, nj)))
            .collect();
        for (k, nw) in acc.iter_mut().enumerate() {
            let psi: f64 = on.iter().map(|&(i, nj)| a[(k, i)] * nj).sum();
            if psi == 0.0 {
                continue;
            }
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
    }
    let out = pair_nodes.into_iter().zip(acc).collect();
    Ok(out)
}

/// Mortar-type master side of slave point `k` of the cell edge `tri`: it
/// stands for its piece of the slave cell edge (weight `w_p`); that piece,
/// projected onto the master, is `J_p`, and `x_p` hands `w_p` to the master
/// points in proportion to `|I_m ∩ J_p|`. So the shares add up to `w_p`, and
/// where the two edges coincide (`J_p` has length `w_p`) the shares of a
/// master point over all slave points add up to its weight: the master sees
/// its own three-point rule.
fn point_shares(
    md: &Domain,
    me: usize,
    arc: &ArcMap,
    tri: &[(Point, f64, u32)],
    k: usize,
    mi: &[((f64, f64), u32)],
) -> Vec<(usize, f64)> {
    let (xa, xb) = (tri[0].0, tri[2].0);
    let along = |f: f64| [xa[0] + f * (xb[0] - xa[0]), xa[1] + f * (xb[1] - xa[1])];
    let (f0, f1) = edge_rule::PIECES[k];
    let (x, w, _) = tri[k];
    let a = arc.of_point(md, me, along(f0));
    let jp = arc.interval(a, arc.delta(a, arc.of_point(md, me, along(f1))));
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

/// The unit normal of a pair on the master's side (pointing out of the
/// master), from the master's mean outward normal at the projections
/// (`master`) and the slave's own mean outward normal (`slave`); only their
/// directions count. Against a rigid master it is the master's: its surface
/// is exact and does not deform. Between two deformable bodies it is the
/// bisector of the master's normal and the reversed slave normal, one frame
/// that treats both surfaces alike. On non-conforming curved surfaces the
/// master's normal alone is tilted against the surface the two bodies share
/// once pressed together (for two equal cylinders by the angle of the slave
/// point, while the shared surface is flat), so the tangential gap along its
/// tangent read the normal approach as slip: a shear of 0.2 to 0.4 mu p0
/// under a purely normal load (issue 19, item 4; `tests/curved_contact.rs`).
/// On coincident or conforming surfaces the two normals are opposite and the
/// bisector is the master's normal. `None` when the master's normal vanishes
/// or the two surfaces do not face each other.
fn contact_normal(master: Point, slave: Point, master_deforms: bool) -> Option<Point> {
    let unit = |v: Point| {
        let l = v[0].hypot(v[1]);
        (l > 0.0 && l.is_finite()).then(|| [v[0] / l, v[1] / l])
    };
    let m = unit(master)?;
    if !master_deforms {
        return Some(m);
    }
    match unit(slave) {
        // The surfaces face each other: the bisector of m and -o.
        Some(o) if m[0] * o[0] + m[1] * o[1] < 0.0 => unit([m[0] - o[0], m[1] - o[1]]),
        _ => Some(m),
    }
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

/// A tangent component below this counts as zero when deciding whether the
/// supports fix a node's tangential motion.
pub const TANGENT_FIXED_TOL: f64 = 1e-8;

/// Marks a frictional or tangentially adhesive `pair` normal-only when the
/// supports fix its slave node's tangential motion (`fixed` is the slave
/// body's fixed-dof mask): the
/// support then carries the shear. Its slip is then the slave node's own
/// motion (global unknowns from `slave_dof0`) against the master's part of
/// the tangential row (the unknowns in `master_range`), not the
/// interpolation at the tributary point: that point's neighbours move
/// while the node is held.
pub fn mark_supported_tangent(
    pair: &mut ContactPair,
    fixed: &[bool],
    slave_dof0: usize,
    master_range: Option<std::ops::Range<usize>>,
) {
    let j = pair.slave_node as usize;
    let s = [-pair.normal[1], pair.normal[0]];
    let free_x = !fixed[2 * j] && s[0].abs() > TANGENT_FIXED_TOL;
    let free_y = !fixed[2 * j + 1] && s[1].abs() > TANGENT_FIXED_TOL;
    // A frictionless pair has no tangential row to drop and slides with
    // the body at its point.
    if free_x || free_y || !pair.rows.law.has_tangential() {
        pair.rows.held_slip = None;
        return;
    }
    let sign = if pair.slave_is_body2 { 1.0 } else { -1.0 };
    let mut row = vec![(slave_dof0, sign * s[0]), (slave_dof0 + 1, sign * s[1])];
    if let Some(range) = master_range {
        row.extend(
            pair.rows
                .tangential
                .iter()
                .filter(|(d, _)| range.contains(d))
                .copied(),
        );
    }
    pair.rows.held_slip = Some(row);
}

/// Whether the supports prescribe `pair`'s normal motion: every component
/// of `n` at its slave node is on a fixed unknown (`slave_fixed` is the
/// slave body's fixed-dof mask), against a master that cannot move either
/// (`master` is `None` for a rigid master, else the global range of the
/// master's unknowns and its fixed-dof mask: every master unknown in the
/// pair's row is fixed).
///
/// Such a pair gets no LCP row: the slave node's own unknowns drop out of
/// its row and what is left of its tributary mean depends on its
/// neighbours' pairs, which makes `S = G K^-1 G^T` singular. A roller's
/// free direction still takes part: a free normal keeps the pair in the
/// LCP (docs/contact.md, "Supports on contact nodes").
pub fn is_supported(
    pair: &ContactPair,
    slave_fixed: &[bool],
    master: Option<(std::ops::Range<usize>, &[bool])>,
) -> bool {
    let j = pair.slave_node as usize;
    let n = pair.normal;
    let normal_free = (!slave_fixed[2 * j] && n[0].abs() > TANGENT_FIXED_TOL)
        || (!slave_fixed[2 * j + 1] && n[1].abs() > TANGENT_FIXED_TOL);
    let master_fixed = match master {
        None => true,
        Some((range, fixed)) => pair
            .rows
            .normal
            .iter()
            .filter(|(d, _)| range.contains(d))
            .all(|(d, _)| fixed[d - range.start]),
    };
    !normal_free && master_fixed
}

/// The gap and slip of a supported pair ([`is_supported`]) from the
/// prescribed motions alone: its initial gap, the slave node's own
/// displacement (at global unknowns `slave_dofs`, `None` for a rigid slave),
/// the master part of its rows over `master_range`, and the accumulated
/// rigid motions `rigid = [normal, tangential]`.
pub fn supported_gap(
    pair: &ContactPair,
    u: &DVector<f64>,
    slave_dofs: Option<usize>,
    master_range: Option<std::ops::Range<usize>>,
    rigid: [f64; 2],
) -> (f64, f64) {
    let sign = if pair.slave_is_body2 { 1.0 } else { -1.0 };
    let n = pair.normal;
    let (mut gap, mut slip) = (pair.rows.gap0 + rigid[0], rigid[1]);
    if let Some(d0) = slave_dofs {
        let (ux, uy) = (u[d0], u[d0 + 1]);
        gap += sign * (n[0] * ux + n[1] * uy);
        slip += sign * (-n[1] * ux + n[0] * uy);
    }
    if let Some(range) = master_range {
        for &(d, v) in &pair.rows.normal {
            if range.contains(&d) {
                gap += v * u[d];
            }
        }
        for &(d, v) in &pair.rows.tangential {
            if range.contains(&d) {
                slip += v * u[d];
            }
        }
    }
    (gap, slip)
}

/// One point-pair: its law, tributary length, initial normal gap and the two
/// rows of `G_k = Theta [-N^(b1), N^(b2)]` as sparse `(dof, value)` lists
/// over the global unknowns (a rigid side contributes nothing).
#[derive(Debug, Clone, PartialEq)]
pub struct PairRows {
    /// The interface's law.
    pub law: InterfaceLaw,
    /// Tributary length `L_c`.
    pub length: f64,
    /// Initial normal gap (reference configuration).
    pub gap0: f64,
    /// `n . (u2 - u1)` as a sparse row.
    pub normal: Vec<(usize, f64)>,
    /// `s . (u2 - u1)` as a sparse row.
    pub tangential: Vec<(usize, f64)>,
    /// `Some` when the law has a tangential part and the supports fix the
    /// slave node's tangential motion (e.g. on a symmetry line): the
    /// support carries the shear and the pair keeps only its normal row. The row is the slip of a frictional
    /// pair, `s . (u2 - u1)` with the slave node's own motion
    /// ([`mark_supported_tangent`]); a frictionless pair's slip stays the
    /// `tangential` row's.
    pub held_slip: Option<Vec<(usize, f64)>>,
}

impl PairRows {
    /// The supports fix the slave node's tangential motion and the law has
    /// a tangential part ([`Self::held_slip`]).
    pub fn tangential_fixed(&self) -> bool {
        self.held_slip.is_some()
    }
}

/// `row . u` for a sparse row.
pub(crate) fn dot_sparse(row: &[(usize, f64)], u: &DVector<f64>) -> f64 {
    row.iter().map(|&(i, v)| v * u[i]).sum()
}

#[cfg(test)]
mod tests {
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
}
