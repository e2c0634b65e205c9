//! Voronoi cells of the nodes, clipped to the body's domain.
//!
//! The Delaunay triangulation (and so the Voronoi diagram) comes from
//! `spade`; a ring of far ghost points makes every real node's cell bounded.
//! Cells that touch the boundary are intersected with the domain by
//! `i_overlay`. That crate snaps to an integer grid, so its output vertices
//! are matched back to exact points: a circumcentre, a domain vertex, or the
//! intersection of a Voronoi edge with a boundary segment, computed once from
//! the exact inputs (the `delaunay` and `clip` stages). Every cell vertex and every edge midpoint is stored once
//! in [`Cells::points`] and referenced by index, so neighbouring cells share
//! bit-identical edge points (start, mid, end): the condition for the
//! smoothed strains to pass the patch test exactly.

mod clip;
mod delaunay;

use super::domain::{dist, Domain, Point, PointKind, Segment};
use crate::error::Error;
use clip::Clipper;
use delaunay::Diagram;
use rayon::prelude::*;
use rstar::primitives::{GeomWithData, Line};
use rstar::RTree;
use std::collections::HashMap;

/// Voronoi vertices closer than this (relative to the domain's diameter) to
/// a boundary segment are moved onto it.
const SNAP_RTOL: f64 = 1e-12;
/// Relative tolerance of [`Cells::sanity_check`] on the total area.
pub const AREA_RTOL: f64 = 1e-10;
/// Relative tolerance of [`Cells::sanity_check`] on the normal integrals.
pub const NORMAL_RTOL: f64 = 1e-12;

/// One edge of a cell, traversed with the cell on its left.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellEdge {
    /// Start point index.
    pub a: u32,
    /// Midpoint index.
    pub m: u32,
    /// End point index.
    pub b: u32,
    /// The boundary segment it lies on, if any.
    pub segment: Option<u32>,
}

/// A clipped Voronoi cell (the smoothing domain of one node).
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    /// Area `A_j`.
    pub area: f64,
    /// Edges of all its loops (outer loops CCW, holes CW).
    pub edges: Vec<CellEdge>,
}

/// The clipped Voronoi cells of a body: cell `i` belongs to node `i`.
#[derive(Debug, Clone)]
pub struct Cells {
    /// Unique cell points: vertices and edge midpoints.
    pub points: Vec<Point>,
    /// Kind of each point.
    pub kinds: Vec<PointKind>,
    /// One cell per node.
    pub cells: Vec<Cell>,
}

/// An exact cell point, before the global point table numbers it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum VRef {
    /// A Voronoi vertex: the circumcentre of a (welded) Delaunay face.
    Face(u32),
    /// The domain vertex at the start of a global segment.
    DomainVertex(u32),
    /// Voronoi edge between two (welded) faces, lo < hi, crossing a segment.
    Crossing(u32, u32, u32),
}

/// A body whose centre is farther from the origin than this many times
/// its diagonal gets its cells built about its centre ([`Cells::build`]).
const FAR_FROM_ORIGIN: f64 = 16.0;

/// The boundary segments in an R-tree, each with its global index.
type SegmentTree = RTree<GeomWithData<Line<Point>, u32>>;

fn cross(a: Point, b: Point) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// Intersection of segment `p q` with boundary segment `s`, as a parameter on `s`.
fn crossing_t(p: Point, q: Point, s: &Segment) -> Option<f64> {
    let d = [q[0] - p[0], q[1] - p[1]];
    let e = [s.b[0] - s.a[0], s.b[1] - s.a[1]];
    let den = cross(e, d);
    if den == 0.0 {
        return None;
    }
    let w = [p[0] - s.a[0], p[1] - s.a[1]];
    // s.a + t e = p + u d
    let t = cross(w, d) / den;
    Some(t)
}

/// For each global segment `j`, the segment that ends at its start (domain
/// vertex `j`).
fn previous_segments(domain: &Domain) -> Vec<u32> {
    let mut v = Vec::new();
    let mut base = 0;
    for l in &domain.loops {
        let m = l.points.len();
        for i in 0..m {
            v.push((base + (i + m - 1) % m) as u32);
        }
        base += m;
    }
    v
}

impl Cells {
    /// Builds the clipped Voronoi cells of `nodes` in `domain`: the raw
    /// diagram, each cell clipped to the domain (in parallel), one table of
    /// unique points, then the cells' edges with shared midpoints.
    pub fn build(domain: &Domain, nodes: &[Point]) -> Result<Self, Error> {
        let (lo, hi) = domain.bbox();
        let diag = dist(lo, hi);
        let centre = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])];
        if centre[0].abs().max(centre[1].abs()) > FAR_FROM_ORIGIN * diag {
            // Circumcentres of points far from the origin lose the digits
            // their coordinates spend on the offset (a block 1e6 from it
            // read a uniform pressure 1e-3 off, at 1e7 its cells did not
            // close): built about the body's centre, then moved back.
            let local = domain.translated([-centre[0], -centre[1]]);
            let nodes: Vec<Point> = nodes
                .iter()
                .map(|p| [p[0] - centre[0], p[1] - centre[1]])
                .collect();
            let mut cells = Self::build(&local, &nodes)?;
            for p in &mut cells.points {
                *p = [p[0] + centre[0], p[1] + centre[1]];
            }
            // Each edge's midpoint exactly between its moved ends again.
            for c in &cells.cells {
                for e in &c.edges {
                    let (a, b) = (cells.points[e.a as usize], cells.points[e.b as usize]);
                    cells.points[e.m as usize] = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
                }
            }
            return Ok(cells);
        }
        delaunay::check_nodes(domain, nodes, diag)?;
        let segs = domain.segments();
        let seg_tree = RTree::bulk_load(
            segs.iter()
                .enumerate()
                .map(|(i, s)| GeomWithData::new(Line::new(s.a, s.b), i as u32))
                .collect(),
        );
        let diagram = Diagram::new(domain, nodes, (lo, hi, diag), &segs, &seg_tree)?;
        let seg_prev = previous_segments(domain);
        let clipper = Clipper {
            domain,
            segs: &segs,
            seg_prev: &seg_prev,
            seg_tree: &seg_tree,
            contours: domain.contours(),
            diagram: &diagram,
            diag,
        };
        let clipped: Vec<Result<Vec<Vec<VRef>>, Error>> = diagram
            .raw
            .par_iter()
            .enumerate()
            .map(|(i, poly)| clipper.clip_cell(i, poly))
            .collect();
        let (mut points, mut kinds, cell_loops) = point_table(clipped, &diagram, &segs, &seg_prev)?;
        let cells = cell_edges(cell_loops, &mut points, &mut kinds);
        Ok(Self {
            points,
            kinds,
            cells,
        })
    }

    /// The largest ratio of a cell's length to its width, measured without
    /// a direction: its diameter (the longest distance between two of its
    /// vertices) over its mean width across it (area / diameter), at least
    /// 1 (2 for a square, about `l / w` for an `l x w` sliver).
    pub fn largest_aspect_ratio(&self) -> f64 {
        self.cells
            .iter()
            .map(|c| {
                let vertices: Vec<Point> =
                    c.edges.iter().map(|e| self.points[e.a as usize]).collect();
                let mut diameter2: f64 = 0.0;
                for (i, p) in vertices.iter().enumerate() {
                    for q in &vertices[i + 1..] {
                        diameter2 = diameter2.max((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2));
                    }
                }
                if c.area > 0.0 {
                    (diameter2 / c.area).max(1.0)
                } else {
                    1.0
                }
            })
            .fold(1.0, f64::max)
    }

    /// Checks the invariants: areas positive and summing to the domain's
    /// area (relative [`AREA_RTOL`]), every cell's normal integral zero
    /// (relative [`NORMAL_RTOL`] of its perimeter), every interior edge shared
    /// with reversed orientation by exactly one other cell, every boundary
    /// edge on its segment.
    pub fn sanity_check(&self, domain: &Domain) -> Result<(), Error> {
        let mut total = 0.0;
        // (uses, orientation balance, a cell using it)
        let mut twins: HashMap<(u32, u32), (u32, i32, usize)> = HashMap::new();
        for (i, c) in self.cells.iter().enumerate() {
            if c.area.is_nan() || c.area <= 0.0 {
                return Err(Error::geometry(format!("cell {i} has area {}", c.area)));
            }
            total += c.area;
            let mut nsum = [0.0; 2];
            let mut per = 0.0;
            for e in &c.edges {
                let (pa, pb) = (self.points[e.a as usize], self.points[e.b as usize]);
                nsum[0] += pb[1] - pa[1];
                nsum[1] -= pb[0] - pa[0];
                per += dist(pa, pb);
                let pm = self.points[e.m as usize];
                if dist([0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1])], pm) > 0.0 {
                    return Err(Error::geometry(format!(
                        "cell {i}: edge midpoint off the edge"
                    )));
                }
                if e.segment.is_none() {
                    let ent = twins
                        .entry((e.a.min(e.b), e.a.max(e.b)))
                        .or_insert((0, 0, i));
                    ent.0 += 1;
                    ent.1 += if e.a < e.b { 1 } else { -1 };
                }
            }
            if nsum[0].hypot(nsum[1]) > NORMAL_RTOL * per {
                return Err(Error::geometry(format!(
                    "cell {i}: boundary integral of the normal is {nsum:?}"
                )));
            }
        }
        for (k, (uses, bal, i)) in twins {
            if uses != 2 || bal != 0 {
                let (pa, pb) = (self.points[k.0 as usize], self.points[k.1 as usize]);
                return Err(Error::geometry(format!(
                    "interior edge {pa:?} -> {pb:?} of cell {i} is used {uses} time(s) (balance {bal}); \
                     it must be shared, reversed, by exactly two cells"
                )));
            }
        }
        let a = domain.area();
        if ((total - a) / a).abs() > AREA_RTOL {
            return Err(Error::geometry(format!(
                "cell areas sum to {total}, domain area is {a}"
            )));
        }
        Ok(())
    }

    /// Number of cells (= nodes).
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// True if there are no cells.
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }
}

/// The global point table: every exact point of the clipped cells once,
/// with its kind; the cells as loops of point indices.
#[allow(clippy::type_complexity)]
fn point_table(
    clipped: Vec<Result<Vec<Vec<VRef>>, Error>>,
    diagram: &Diagram,
    segs: &[Segment],
    seg_prev: &[u32],
) -> Result<(Vec<Point>, Vec<PointKind>, Vec<Vec<Vec<u32>>>), Error> {
    let n = clipped.len();
    let mut points: Vec<Point> = Vec::new();
    let mut kinds: Vec<PointKind> = Vec::new();
    let mut ids: HashMap<VRef, u32> = HashMap::new();
    let mut cell_loops: Vec<Vec<Vec<u32>>> = Vec::with_capacity(n);
    for l in clipped {
        let l = l?;
        let mut cl = Vec::with_capacity(l.len());
        for lp in l {
            let mut v = Vec::with_capacity(lp.len());
            for r in lp {
                let id = *ids.entry(r).or_insert_with(|| {
                    let (p, k) = match r {
                        VRef::Face(f) => (
                            diagram.centres[f as usize],
                            match diagram.face_on[f as usize] {
                                Some((segment, t)) => PointKind::Boundary {
                                    segment,
                                    t,
                                    also: None,
                                },
                                None => PointKind::Interior,
                            },
                        ),
                        VRef::DomainVertex(s) => (
                            segs[s as usize].a,
                            PointKind::Boundary {
                                segment: s,
                                t: 0.0,
                                also: Some(seg_prev[s as usize]),
                            },
                        ),
                        VRef::Crossing(fl, fh, s) => {
                            let seg = &segs[s as usize];
                            let t = crossing_t(
                                diagram.centres[fl as usize],
                                diagram.centres[fh as usize],
                                seg,
                            )
                            .unwrap_or(0.5)
                            .clamp(0.0, 1.0);
                            (
                                seg.at(t),
                                PointKind::Boundary {
                                    segment: s,
                                    t,
                                    also: None,
                                },
                            )
                        }
                    };
                    points.push(p);
                    kinds.push(k);
                    (points.len() - 1) as u32
                });
                v.push(id);
            }
            cl.push(v);
        }
        cell_loops.push(cl);
    }
    Ok((points, kinds, cell_loops))
}

/// The cells' edges, each with a midpoint shared with the neighbour (added
/// to `points`), and the cells' areas.
fn cell_edges(
    cell_loops: Vec<Vec<Vec<u32>>>,
    points: &mut Vec<Point>,
    kinds: &mut Vec<PointKind>,
) -> Vec<Cell> {
    let n = cell_loops.len();
    let mut mids: HashMap<(u32, u32), u32> = HashMap::new();
    let mut cells = Vec::with_capacity(n);
    for cl in cell_loops {
        let mut edges = Vec::new();
        let mut area = 0.0;
        for lp in cl {
            let m = lp.len();
            for k in 0..m {
                let (a, b) = (lp[k], lp[(k + 1) % m]);
                let (pa, pb) = (points[a as usize], points[b as usize]);
                area += 0.5 * cross(pa, pb);
                let ka = kinds[a as usize];
                let kb = kinds[b as usize];
                let mut segment = None;
                let mut tm = 0.0;
                for s in candidate_segments(&ka) {
                    if let (Some(ta), Some(tb)) = (ka.t_on(s), kb.t_on(s)) {
                        segment = Some(s);
                        tm = 0.5 * (ta + tb);
                        break;
                    }
                }
                let key = (a.min(b), a.max(b));
                let mid = *mids.entry(key).or_insert_with(|| {
                    let (p, q) = (points[key.0 as usize], points[key.1 as usize]);
                    points.push([0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])]);
                    kinds.push(match segment {
                        Some(s) => PointKind::Boundary {
                            segment: s,
                            t: tm,
                            also: None,
                        },
                        None => PointKind::Interior,
                    });
                    (points.len() - 1) as u32
                });
                edges.push(CellEdge {
                    a,
                    m: mid,
                    b,
                    segment,
                });
            }
        }
        cells.push(Cell { area, edges });
    }
    cells
}

fn candidate_segments(k: &PointKind) -> Vec<u32> {
    match *k {
        PointKind::Boundary { segment, also, .. } => {
            let mut v = vec![segment];
            if let Some(a) = also {
                v.push(a);
            }
            v
        }
        PointKind::Interior => vec![],
    }
}

fn next_seg(domain: &Domain, s: u32) -> u32 {
    let mut base = 0u32;
    for l in &domain.loops {
        let m = l.points.len() as u32;
        if s < base + m {
            return base + (s - base + 1) % m;
        }
        base += m;
    }
    unreachable!("segment index out of range")
}
