//! Contact point-pairs between a named edge of one body and a named edge of
//! another (paper Sec. 3.2, Eq. 3.13).
//!
//! The scheme is an interface setting, `pairs = "auto"` by default
//! ([`PairScheme::Auto`]: dual pairs between two deformable bodies,
//! tributary pairs against a rigid body).
//!
//! ## Tributary pairs (`pairs = "tributary"`, [`PairScheme::Tributary`])
//!
//! The slave side is the deformable side (when both are deformable, the
//! shorter edge if the mean node spacings on the edges are within a factor
//! 1.5, else the finer one: `slave_is_body2`); each slave node on the
//! edge gives one pair. Its tributary segment `T_k` is the part of its clipped Voronoi cell's boundary lying on
//! the contact edge, integrated with the same three-point rule (weights
//! `L/4 (1, 2, 1)`) as the smoothed strains and the traction loads. With the
//! points `x_p` and weights `w_p` of the part of that segment over the
//! master edge (a piece that hangs over the master's end is cut there and
//! integrated by the same rule on what is left; a node beyond the master's
//! end with less than a quarter of its tributary over it hands that part
//! to its neighbour inside; `tributary::over_master`), `L_c = sum w_p`, and
//! the pair's gap operator is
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
//! The pair whose tributary ends at a corner of the master (a free end of
//! the master edge over the slave edge, as at a punch edge) measures its
//! gap with the weight `theta = 2 d / T` at the corner and `1 - theta` as
//! the mean (`d` the node's distance to the corner, `T` its tributary), so
//! that the corner does not sink into the slave; its reference point is the
//! same blend (`docs/contact.md`).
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
//! functions. So each row gets the smallest correction `E`, each entry
//! weighed by its size (`master_correction::corrected_master`), that keeps its sum and its measure of a field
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
mod band;
mod dual;
mod master_correction;
mod slave_edge;
mod supports;
mod tributary;

use slave_edge::{tributaries, SlaveMotion};

use nalgebra::DVector;

use crate::contact::law::InterfaceLaw;
use crate::error::Error;
use crate::geometry::edge::{unit, ArcMap};
use crate::geometry::{Domain, Point};
use crate::mechanics::edge_rule;
use crate::model::BodyModel;

pub use crate::geometry::edge::PROJECTION_RTOL;
pub use dual::MIN_LENGTH_FRACTION;
pub use supports::{is_supported, mark_supported_tangent, supported_gap, TANGENT_FIXED_TOL};

/// How an interface's pairs measure the gap (module docs).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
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

/// An interface with its slave and master sides resolved: what both
/// schemes' builders need.
pub(super) struct Setting<'a> {
    master: Side<'a>,
    me: usize,
    sb: &'a BodyModel,
    so: usize,
    se: usize,
    sign: f64,
    master_deforms: bool,
    master_points: Option<Vec<((f64, f64), u32)>>,
    arc: ArcMap,
    law: InterfaceLaw,
    gap: f64,
    max_gap: f64,
    slave_is_body2: bool,
    /// Where the slave is ([`build_pairs_on`]): its points are projected
    /// onto the master where these displacements put them.
    slave_motion: Option<SlaveMotion<'a>>,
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
    build_pairs_on(
        scheme,
        (side1, edge1),
        (side2, edge2),
        law,
        (gap, max_gap),
        (None, false),
    )
}

/// As [`build_pairs_with`], with the slave where the global displacements
/// `u` put it: against a rigid master, the pairs take the part of the
/// slave edge that is over the master once displaced (a slave point that
/// slides past the master's end under it, or from beyond it under it), so
/// that the contact zone follows finite tangential motion of the slave
/// against the master's corner. Against a deformable master only with
/// `finite` (`sliding = "finite"`): each slave point then faces the master's
/// material point that moves under it, whose shape functions its rows
/// take. The rows stay linear in the displacement increment (small
/// strain); only where the pairs are is decided on the displaced bodies.
pub fn build_pairs_on(
    scheme: PairScheme,
    (side1, edge1): (Side<'_>, &str),
    (side2, edge2): (Side<'_>, &str),
    law: InterfaceLaw,
    (gap, max_gap): (f64, f64),
    (u, finite): (Option<&[f64]>, bool),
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
    let setting = Setting {
        master,
        me,
        sb,
        so,
        se,
        sign,
        master_deforms,
        master_points,
        arc,
        law,
        gap,
        max_gap,
        slave_is_body2,
        slave_motion: u
            .filter(|_| !master_deforms || finite)
            .map(|u| SlaveMotion {
                u,
                offset: so,
                master: match master {
                    Side::Deformable { body, dof_offset } => Some((body, dof_offset, me)),
                    Side::Rigid { .. } => None,
                },
            }),
    };
    let pairs = match scheme {
        PairScheme::Auto => unreachable!("resolved above"),
        PairScheme::Tributary => tributary::pairs(&setting)?,
        PairScheme::Dual => dual::pairs(&setting)?,
    };
    Ok(sorted_along_slave_edge(pairs, sb, se))
}

/// Orders the pairs along the slave edge (its arc length, a geometric
/// order that units and round-off do not change), in the direction of
/// `x x n` (the position across the normal: left to right along a floor
/// whose normal points up). Before, `x x n` alone was the key: on a closed
/// loop it ties on mirror points (`c x n` of a circle about `c`), and which
/// of the two came first changed with the units (a review, 2026-12-25).
fn sorted_along_slave_edge(pairs: Vec<ContactPair>, sb: &BodyModel, se: usize) -> Vec<ContactPair> {
    let arc = ArcMap::new(&sb.domain, se);
    let mut keyed: Vec<(f64, ContactPair)> = pairs
        .into_iter()
        .map(|p| (arc.of_point(&sb.domain, se, p.x), p))
        .collect();
    keyed.sort_by(|a, b| a.0.total_cmp(&b.0));
    let across = |p: &ContactPair| p.x[0] * p.normal[1] - p.x[1] * p.normal[0];
    if let (Some(first), Some(last), None) = (keyed.first(), keyed.last(), arc.perimeter) {
        let (a, b) = (across(&first.1), across(&last.1));
        if a - b > 1e-9 * (a.abs() + b.abs() + arc.total) {
            keyed.reverse();
        }
    }
    keyed.into_iter().map(|(_, p)| p).collect()
}

/// A deformable side is the slave for being finer only where its mean node
/// spacing on the edge is below the other's by more than this factor;
/// within it the shorter edge is the slave (`slave_is_body2`).
pub const SLAVE_SPACING_RATIO: f64 = 1.5;

/// An edge shorter than the other by more than this fraction of the longer
/// is the smaller surface (`slave_is_body2`); two closed loops (a pin in
/// its hole) are never that different.
pub const SMALLER_SURFACE_RTOL: f64 = 0.1;

/// Whether body 2 is the slave. Between two deformable sides: the shorter
/// edge (the smaller surface, by more than [`SMALLER_SURFACE_RTOL`]) where
/// the mean node spacings on the edges (edge length over node intervals)
/// are within [`SLAVE_SPACING_RATIO`] of each other, else the finer side; the finer on equal lengths, body 2 on
/// ties of both. The longer edge as the slave puts the master's corners
/// over it, and master nodes beside a corner pressed through a slave of
/// about their own spacing: of 120 random blocks on a foundation
/// (`scripts/two_body_sweep.py`, seeds 1 to 4; dual pairs) 10 failed the
/// geometric check with the finer side as the slave, 2 this way. A rigid
/// side (or an edge without nodes) is never the slave.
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
    if h1.max(h2) <= SLAVE_SPACING_RATIO * h1.min(h2)
        && (l1 - l2).abs() > SMALLER_SURFACE_RTOL * l1.max(l2)
    {
        return Ok(l2 < l1);
    }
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
            let a = arc.of_point(&mb.domain, me, tri[0].x);
            let d = arc.delta(a, arc.of_point(&mb.domain, me, tri[2].x));
            for (k, (f0, f1)) in edge_rule::PIECES.into_iter().enumerate() {
                // A master's own tributaries are never clipped: every point
                // is a cell point.
                let pid = tri[k].cell_point.expect("an unclipped tributary");
                v.push((arc.interval(a + f0 * d, (f1 - f0) * d), pid));
            }
        }
    }
    v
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

/// The weight on the master's corner of the gap of the pair nearest to it
/// (both schemes; module docs): `theta = 2 d / T`, at most `cap`, `d` the
/// distance from the pair's node to the corner, `T` its tributary length.
fn corner_weight(distance: f64, tributary: f64, cap: f64) -> f64 {
    (2.0 * distance / tributary).min(cap)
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
mod tests;
