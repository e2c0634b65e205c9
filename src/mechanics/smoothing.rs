//! Smoothed strain matrices (Eq. 2.11, the `edge_rule`):
//! `Btilde_j = 1/(4 A_j) sum_e L_e n_e (N(x_s) + 2 N(x_m) + N(x_e))`.
//!
//! `N` is evaluated once per unique cell point (vertices and midpoints are
//! shared by neighbouring cells), in parallel.
//!
//! **Sub-cells** (`[rpim] subcell_weight = beta`): each interior cell is
//! cut into the triangles `T_e` from its node `x_j` to each edge `e`, and
//! each triangle gets its own smoothed gradient
//! `B_e = 1/A_e sum_{dT_e} N n L` (the cell edge with its three points and
//! weights, the two rays from `x_j` with the trapezoid rule on `N(x_j)`,
//! which is `delta_(k, j)` exactly, and `N` at the vertex). No new point is
//! evaluated and no node joins the stencil. The stiffness becomes
//! `sum_j [(1 - beta) A_j B_j^T D B_j + beta sum_e A_e B_e^T D B_e]`.
//! The rays are shared by neighbouring triangles of a cell with opposite
//! normals and the same points, so `sum_e A_e B_e = A_j B_j`, and each
//! `B_e` is exact for linear fields: the patch test still passes. What it
//! adds is energy for the mode SCNI cannot see: on a regular grid the
//! interpolant of a field alternating from node to node vanishes at the
//! cell vertices and edge midpoints (halfway between nodes), so `B_j` of
//! that field is zero and the stiffness lets it through; it was the
//! pair-to-pair zigzag of the contact pressure under a flat punch and on
//! non-matching interfaces (`tests/oscillation.rs`). The rays see the
//! node's own value. Boundary cells (whose node lies on their edges) are
//! integrated as one; the interior cells hold the mode. This is a
//! sub-domain stabilisation of nodal integration in the spirit of the
//! modified SCNI variants of the meshfree literature; `beta = 0` is the
//! paper's SCNI.

use super::edge_rule;
use crate::error::Error;
use crate::geometry::voronoi::{Cell, Cells};
use crate::geometry::Point;
use crate::rpim::{ShapeFunctions, ShapeValues};
use rayon::prelude::*;

/// The smoothed gradient of one cell: `dN_k/dx ~ bx[k]`, `dN_k/dy ~ by[k]`
/// for the listed nodes. Its strain matrix rows are
/// `[bx 0; 0 by; by bx]` per node.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CellStrain {
    /// Nodes (sorted) whose shape functions reach the cell boundary.
    pub nodes: Vec<u32>,
    /// Smoothed `dN/dx`.
    pub bx: Vec<f64>,
    /// Smoothed `dN/dy`.
    pub by: Vec<f64>,
    /// Cell area `A_j`.
    pub area: f64,
}

/// Default sub-cell weight `beta` (module docs): enough to hold the
/// alternating mode SCNI lets through (a flat punch's pressure zigzag from
/// 3.2 % to 0.23 %), small enough to leave graded node sets as accurate as
/// SCNI (larger values stiffen elongated cells: Hertz at F = 0.1 on graded
/// nodes misses a by 6.7 % at 0.5, `tests/contact_hertz.rs`). An
/// integration setting; the shape functions do not use it.
pub const DEFAULT_SUBCELL_WEIGHT: f64 = 0.1;

/// How a body's stiffness is integrated (module docs).
///
/// **Contact cells** (`[rpim] contact_subcell_weight = beta_c`, opt-in):
/// the cells whose node lies on a contact edge get sub-cells too (a
/// boundary cell's triangles run from its centroid, where `N` is
/// evaluated, so that every ray stays inside the cell) and the weight
/// `beta_c`. A contact pair constrains the surface nodes one by one, and
/// the alternating mode of those nodes is held only by the cells at the
/// surface: at `beta_c = 1` a flat punch's pressure zigzags by 0.73 %
/// instead of 3.8 % over 0.2 <= x <= 0.8 of its half width at 81 x 41
/// nodes (issue 19, item 7, `tests/oscillation.rs`). It is not the
/// default: at 1 the tributary pairs between two deformable bodies
/// oscillate more (a sandwich 6.5 % -> 11.9 %), and the block on its
/// rigid floor moves 0.6 % further from CalculiX next to its corner.
#[derive(Debug, Clone, PartialEq)]
pub struct Integration {
    /// `beta` of every cell not on a contact edge.
    pub subcell_weight: f64,
    /// `beta_c` of the cells whose node lies on a contact edge (`None`:
    /// they are integrated as the others).
    pub contact_subcell_weight: Option<f64>,
    /// The body's contact edges (indices into its domain's edges).
    pub contact_edges: Vec<usize>,
}

impl Integration {
    /// The default weight, no contact cells.
    pub fn without_contact() -> Self {
        Self {
            subcell_weight: DEFAULT_SUBCELL_WEIGHT,
            contact_subcell_weight: None,
            contact_edges: Vec::new(),
        }
    }
}

/// Checks a sub-cell weight `beta`: in [0, 1] (0 is the paper's SCNI, 1
/// integrates the interior cells on their node triangles alone); the error
/// names the field.
pub fn validate_subcell_weight(beta: f64) -> Result<(), Error> {
    validate_weight("subcell_weight", beta)
}

/// Checks the contact cells' weight as [`validate_subcell_weight`] does.
pub fn validate_contact_subcell_weight(beta: f64) -> Result<(), Error> {
    validate_weight("contact_subcell_weight", beta)
}

fn validate_weight(field: &str, beta: f64) -> Result<(), Error> {
    if !(0.0..=1.0).contains(&beta) {
        return Err(Error::invalid_parameter(
            field,
            format!("must be in [0, 1], got {beta}"),
        ));
    }
    Ok(())
}

/// The smoothed strain matrices of all cells, plus the shape function values
/// at every cell point (reused for boundary loads).
#[derive(Debug, Clone)]
pub struct SmoothedStrains {
    /// One per cell (= node).
    pub cells: Vec<CellStrain>,
    /// `N` at every point of [`Cells::points`].
    pub point_values: Vec<ShapeValues>,
    /// Per cell, the smoothed strains of its centroid triangles (empty for
    /// cells integrated as one: all of them when `subcell_weight` is 0,
    /// and cells whose triangles are not all positive).
    pub subcells: Vec<Vec<CellStrain>>,
    /// `beta` of the module documentation.
    pub subcell_weight: f64,
    /// Per cell, its own `beta` where it is not `subcell_weight` (the
    /// cells on a contact edge, [`SmoothedStrains::with_contact_cells`]).
    pub cell_weights: Vec<Option<f64>>,
}

impl SmoothedStrains {
    /// Evaluates the shape functions at all cell points and forms Eq. 2.11
    /// (and, for `subcell_weight > 0`, the sub-cell strains).
    pub fn new(cells: &Cells, shapes: &ShapeFunctions, subcell_weight: f64) -> Result<Self, Error> {
        Self::with_contact_cells(cells, shapes, subcell_weight, None)
    }

    /// As [`SmoothedStrains::new`], with the cells flagged in `contact`
    /// (`(beta_c, per cell)`: those whose node lies on a contact edge)
    /// integrated on sub-cells with their own weight `beta_c`
    /// ([`Integration`]).
    pub fn with_contact_cells(
        cells: &Cells,
        shapes: &ShapeFunctions,
        subcell_weight: f64,
        contact: Option<(f64, &[bool])>,
    ) -> Result<Self, Error> {
        let point_values: Vec<ShapeValues> = cells
            .points
            .par_iter()
            .zip(cells.kinds.par_iter())
            .map(|(p, k)| shapes.eval_kind(*p, *k))
            .collect::<Result<_, _>>()?;
        let strains = Self::from_point_values(cells, &point_values);
        let subcells = if subcell_weight > 0.0 || contact.is_some_and(|c| c.0 > 0.0) {
            cells
                .cells
                .par_iter()
                .enumerate()
                .map(|(j, c)| {
                    // A boundary cell has sub-cells only where it takes the
                    // contact weight; elsewhere it is integrated as one.
                    let on_contact = contact.is_some_and(|(_, on)| on[j]);
                    subcell_strains(cells, (j, c, on_contact), &point_values, shapes)
                })
                .collect()
        } else {
            vec![Vec::new(); cells.cells.len()]
        };
        Ok(Self {
            cells: strains,
            point_values,
            subcells,
            subcell_weight,
            cell_weights: match contact {
                Some((beta_c, on)) => on.iter().map(|&c| c.then_some(beta_c)).collect(),
                None => vec![None; cells.cells.len()],
            },
        })
    }

    /// The integration cells of the stiffness with their weights (areas
    /// times `1 - beta` or `beta`): each cell, and the sub-cells of the
    /// cells that have them.
    pub fn integration_cells(&self) -> Vec<(&CellStrain, f64)> {
        let beta = self.subcell_weight;
        let mut out = Vec::with_capacity(self.cells.len());
        for ((c, sub), own) in self
            .cells
            .iter()
            .zip(&self.subcells)
            .zip(&self.cell_weights)
        {
            let beta = own.unwrap_or(beta);
            if sub.is_empty() {
                out.push((c, c.area));
                continue;
            }
            if beta < 1.0 {
                out.push((c, (1.0 - beta) * c.area));
            }
            out.extend(sub.iter().map(|s| (s, beta * s.area)));
        }
        out
    }

    /// Eq. 2.11 from precomputed point values.
    pub fn from_point_values(cells: &Cells, values: &[ShapeValues]) -> Vec<CellStrain> {
        cells
            .cells
            .par_iter()
            .map(|c| {
                let mut terms: Vec<(&ShapeValues, f64, [f64; 2])> = Vec::new();
                for e in &c.edges {
                    let pa = cells.points[e.a as usize];
                    let pb = cells.points[e.b as usize];
                    for (pid, w) in edge_rule::points(e) {
                        terms.push((&values[pid as usize], w, outward_ln(pa, pb)));
                    }
                }
                gather(&terms, c.area)
            })
            .collect()
    }

    /// Smoothed strain `[exx, eyy, gxy]` of every cell for nodal
    /// displacements `u` (interleaved `ux, uy`).
    pub fn strains(&self, u: &[f64]) -> Vec<[f64; 3]> {
        self.cells
            .par_iter()
            .map(|c| {
                let mut e = [0.0; 3];
                for ((k, bx), by) in c.nodes.iter().zip(&c.bx).zip(&c.by) {
                    let (ux, uy) = (u[2 * *k as usize], u[2 * *k as usize + 1]);
                    e[0] += bx * ux;
                    e[1] += by * uy;
                    e[2] += by * ux + bx * uy;
                }
                e
            })
            .collect()
    }
}

/// `L n = (dy, -dx)` of the segment `a -> b`, for the region on its left.
fn outward_ln(a: Point, b: Point) -> [f64; 2] {
    [b[1] - a[1], -(b[0] - a[0])]
}

/// `1/(4 A) sum w N L n` over the terms `(N at a point, w, L n)`, summed
/// per node.
fn gather(terms: &[(&ShapeValues, f64, [f64; 2])], area: f64) -> CellStrain {
    let mut acc: Vec<(u32, f64, f64)> = Vec::new();
    for (v, w, ln) in terms {
        for (k, &nk) in v.nodes.iter().zip(&v.n) {
            acc.push((*k, w * nk * ln[0], w * nk * ln[1]));
        }
    }
    acc.sort_unstable_by_key(|a| a.0);
    // 1 / (4 A_j): exact for either form (4 A_j and 1/4 are exact).
    let f = edge_rule::SCALE / area;
    let mut out = CellStrain {
        area,
        ..Default::default()
    };
    for (k, x, y) in acc {
        if out.nodes.last() == Some(&k) {
            *out.bx.last_mut().unwrap() += f * x;
            *out.by.last_mut().unwrap() += f * y;
        } else {
            out.nodes.push(k);
            out.bx.push(f * x);
            out.by.push(f * y);
        }
    }
    out
}

/// Below this fraction of the cell area a sub-cell triangle counts as
/// degenerate, and the cell is integrated as one.
const SLIVER: f64 = 1e-8;

/// The smoothed strains of the triangles from a cell's centre to each of
/// its edges (module documentation). The centre is the cell's node for an
/// interior cell (`N` there is the Kronecker delta, nothing new is
/// evaluated); for a cell on the boundary, whose node lies on its own
/// edges, it is the cell's centroid, with `N` evaluated there, so that
/// every ray runs inside the cell and cancels against its neighbour's (the
/// boundary edges keep their three-point rule, as the loads have it).
/// Empty when a triangle is not positive (a cell clipped by a hole, a
/// non-convex cell) or the centroid's `N` cannot be formed, and for a
/// boundary cell unless `boundary_too` (it is a contact cell).
fn subcell_strains(
    cells: &Cells,
    (node, cell, boundary_too): (usize, &Cell, bool),
    values: &[ShapeValues],
    shapes: &ShapeFunctions,
) -> Vec<CellStrain> {
    let point = |i: u32| cells.points[i as usize];
    let on_boundary = cell.edges.iter().any(|e| e.segment.is_some());
    if on_boundary && !boundary_too {
        return Vec::new();
    }
    let (c, at_centre) = if on_boundary {
        let Some(c) = centroid(cells, cell) else {
            return Vec::new();
        };
        match shapes.eval_interior(c) {
            Ok(v) => (c, v),
            Err(_) => return Vec::new(),
        }
    } else {
        // The Kronecker delta property: N_k(x_node) = delta_(k, node), exactly.
        let at_node = ShapeValues {
            nodes: vec![node as u32],
            n: vec![1.0],
        };
        (shapes.nodes()[node], at_node)
    };
    let areas: Vec<f64> = cell
        .edges
        .iter()
        .map(|e| {
            let (a, b) = (point(e.a), point(e.b));
            0.5 * ((a[0] - c[0]) * (b[1] - c[1]) - (b[0] - c[0]) * (a[1] - c[1]))
        })
        .collect();
    if areas.iter().any(|&a| a.is_nan() || a <= SLIVER * cell.area) {
        return Vec::new();
    }
    // The rays are straight segments between two points whose N is known;
    // the trapezoid rule (weights 2, 2 of the rule's 1/4 L) is exact for
    // linear fields, as the patch test needs.
    cell.edges
        .iter()
        .zip(&areas)
        .map(|(e, &area)| {
            let (pa, pb) = (point(e.a), point(e.b));
            let mut terms: Vec<(&ShapeValues, f64, [f64; 2])> = Vec::with_capacity(7);
            for (pid, w) in edge_rule::points(e) {
                terms.push((&values[pid as usize], w, outward_ln(pa, pb)));
            }
            let ray_in = outward_ln(pb, c);
            terms.push((&values[e.b as usize], 2.0, ray_in));
            terms.push((&at_centre, 2.0, ray_in));
            let ray_out = outward_ln(c, pa);
            terms.push((&at_centre, 2.0, ray_out));
            terms.push((&values[e.a as usize], 2.0, ray_out));
            gather(&terms, area)
        })
        .collect()
}

/// The area centroid of a cell with one loop; `None` for a cell with holes
/// or no area. Summed about the cell's first vertex, so that a body far
/// from the origin gets the centroid of one at the origin (about the
/// origin the cross products cancel: a block 1000 above it read pressures
/// 3.3e-5 off with `contact_subcell_weight = 1`).
fn centroid(cells: &Cells, cell: &Cell) -> Option<Point> {
    let (mut a, mut cx, mut cy) = (0.0, 0.0, 0.0);
    let o = cells.points[cell.edges.first()?.a as usize];
    let local = |i: u32| {
        let p = cells.points[i as usize];
        [p[0] - o[0], p[1] - o[1]]
    };
    for (k, e) in cell.edges.iter().enumerate() {
        let (p, q) = (local(e.a), local(e.b));
        // One closed loop: each edge starts where the previous one ends.
        let prev = cell.edges[(k + cell.edges.len() - 1) % cell.edges.len()];
        if prev.b != e.a {
            return None;
        }
        let cross = p[0] * q[1] - q[0] * p[1];
        a += cross;
        cx += (p[0] + q[0]) * cross;
        cy += (p[1] + q[1]) * cross;
    }
    (a > 0.0).then(|| [o[0] + cx / (3.0 * a), o[1] + cy / (3.0 * a)])
}
