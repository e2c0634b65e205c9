//! Voronoi cells of the nodes, clipped to the body's domain.
//!
//! The Delaunay triangulation (and so the Voronoi diagram) comes from
//! `spade`; a ring of far ghost points makes every real node's cell bounded.
//! Cells that touch the boundary are intersected with the domain by
//! `i_overlay`. That crate snaps to an integer grid, so its output vertices
//! are matched back to exact points: a circumcentre, a domain vertex, or the
//! intersection of a Voronoi edge with a boundary segment, computed once from
//! the exact inputs. Every cell vertex and every edge midpoint is stored once
//! in [`Cells::points`] and referenced by index, so neighbouring cells share
//! bit-identical edge points (start, mid, end): the condition for the
//! smoothed strains to pass the patch test exactly.

use super::body::{dist, Domain, Point, Segment};
use crate::error::Error;
use i_overlay::core::fill_rule::FillRule;
use i_overlay::core::overlay_rule::OverlayRule;
use i_overlay::float::single::SingleFloatOverlay;
use rayon::prelude::*;
use rstar::primitives::{GeomWithData, Line};
use rstar::{RTree, AABB};
use spade::{DelaunayTriangulation, Point2, Triangulation};
use std::collections::HashMap;

/// Number of ghost points on the far circle.
const GHOSTS: usize = 64;
/// Circumcentres of adjacent Delaunay faces closer than this (relative to the
/// shared edge length) are the same Voronoi vertex (co-circular nodes).
const WELD_RTOL: f64 = 1e-9;
/// Clipped output vertices are matched to the nearest exact point (domain
/// vertex, circumcentre or Voronoi-edge/boundary crossing) within this
/// distance, relative to the cell's size (the clipping crate snaps to about
/// 1e-9 of the input's extent).
const MATCH_RTOL: f64 = 1e-5;
/// Voronoi vertices closer than this (relative to the domain's diameter) to
/// a boundary segment are moved onto it.
const SNAP_RTOL: f64 = 1e-12;
/// Relative tolerance of [`Cells::sanity_check`] on the total area.
pub const AREA_RTOL: f64 = 1e-10;
/// Relative tolerance of [`Cells::sanity_check`] on the normal integrals.
pub const NORMAL_RTOL: f64 = 1e-12;

/// Where a cell point lies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PointKind {
    /// Inside the domain (or at least not on a boundary segment).
    Interior,
    /// On boundary segment `segment` at parameter `t`.
    Boundary {
        /// Global segment index (see [`Domain::segments`]).
        segment: u32,
        /// Parameter along the segment in [0, 1].
        t: f64,
        /// For a domain vertex: the other segment it ends (at `t = 1`).
        also: Option<u32>,
    },
}

impl PointKind {
    /// Parameter along segment `s` if the point lies on it.
    pub fn t_on(&self, s: u32) -> Option<f64> {
        match *self {
            PointKind::Boundary { segment, t, also } => {
                if segment == s {
                    Some(t)
                } else if also == Some(s) {
                    Some(1.0)
                } else {
                    None
                }
            }
            PointKind::Interior => None,
        }
    }
}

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

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum VRef {
    Face(u32),
    DomainVertex(u32),
    /// Voronoi edge between two (welded) faces, lo < hi, crossing a segment.
    Crossing(u32, u32, u32),
}

fn find(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        parent[x as usize] = parent[parent[x as usize] as usize];
        x = parent[x as usize];
    }
    x
}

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

impl Cells {
    /// Builds the clipped Voronoi cells of `nodes` in `domain`.
    pub fn build(domain: &Domain, nodes: &[Point]) -> Result<Self, Error> {
        let n = nodes.len();
        if n < 3 {
            return Err(Error::geometry("need at least 3 nodes"));
        }
        let (lo, hi) = domain.bbox();
        let diag = dist(lo, hi);
        for (i, p) in nodes.iter().enumerate() {
            if !p[0].is_finite() || !p[1].is_finite() {
                return Err(Error::geometry(format!(
                    "node {i} has a non-finite coordinate"
                )));
            }
            if !domain.contains(*p) && domain.boundary_distance(*p) > 1e-9 * diag {
                return Err(Error::geometry(format!(
                    "node {i} at {p:?} lies outside the domain"
                )));
            }
        }
        let centre = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])];
        let mut pts: Vec<Point2<f64>> = nodes.iter().map(|p| Point2::new(p[0], p[1])).collect();
        for g in super::body::circle_points(centre, 2.0 * diag, GHOSTS, 0.1, false) {
            pts.push(Point2::new(g[0], g[1]));
        }
        let tri = DelaunayTriangulation::<Point2<f64>>::bulk_load_stable(pts)
            .map_err(|e| Error::geometry(format!("Delaunay triangulation failed: {e:?}")))?;
        if tri.num_vertices() != n + GHOSTS {
            return Err(Error::geometry("duplicate nodes"));
        }
        // Circumcentres per inner face (index = fixed face index).
        let nf = tri.all_faces().len();
        let mut centres = vec![[f64::NAN; 2]; nf];
        for f in tri.inner_faces() {
            let c = f.circumcenter();
            centres[f.fix().index()] = [c.x, c.y];
        }
        let segs = domain.segments();
        let seg_tree = RTree::bulk_load(
            segs.iter()
                .enumerate()
                .map(|(i, s)| GeomWithData::new(Line::new(s.a, s.b), i as u32))
                .collect(),
        );
        // Voronoi vertices on the boundary (up to round-off) are put exactly
        // on it, so that they are not confused with the crossings there.
        let mut face_on: Vec<Option<(u32, f64)>> = vec![None; nf];
        // Voronoi vertices on a domain vertex become that domain vertex.
        let mut face_alias: Vec<Option<VRef>> = vec![None; nf];
        {
            use rstar::PointDistance;
            for (f, c) in centres.iter_mut().enumerate() {
                if !c[0].is_finite() {
                    continue;
                }
                if let Some(g) = seg_tree.nearest_neighbor(c) {
                    if g.distance_2(c).sqrt() <= SNAP_RTOL * diag {
                        let seg = &segs[g.data as usize];
                        let t = seg.project(*c).0.clamp(0.0, 1.0);
                        let teps = SNAP_RTOL * diag / seg.length();
                        if t <= teps {
                            *c = seg.a;
                            face_alias[f] = Some(VRef::DomainVertex(g.data));
                        } else if t >= 1.0 - teps {
                            *c = seg.b;
                            face_alias[f] = Some(VRef::DomainVertex(next_seg(domain, g.data)));
                        } else {
                            *c = seg.at(t);
                            face_on[f] = Some((g.data, t));
                        }
                    }
                }
            }
        }
        // Weld circumcentres of adjacent faces that coincide (co-circular nodes).
        let mut parent: Vec<u32> = (0..nf as u32).collect();
        for e in tri.undirected_edges() {
            let [d0, d1] = [e.as_directed(), e.as_directed().rev()];
            if let (Some(f0), Some(f1)) = (d0.face().as_inner(), d1.face().as_inner()) {
                let [v0, v1] = e.vertices();
                let l = dist(
                    [v0.position().x, v0.position().y],
                    [v1.position().x, v1.position().y],
                );
                let (a, b) = (f0.fix().index(), f1.fix().index());
                if dist(centres[a], centres[b]) <= WELD_RTOL * l {
                    let (ra, rb) = (find(&mut parent, a as u32), find(&mut parent, b as u32));
                    if ra != rb {
                        parent[ra.max(rb) as usize] = ra.min(rb);
                    }
                }
            }
        }
        for i in 0..nf as u32 {
            let r = find(&mut parent, i);
            parent[i as usize] = r;
            if face_on[r as usize].is_none() && face_on[i as usize].is_some() {
                face_on[r as usize] = face_on[i as usize];
                centres[r as usize] = centres[i as usize];
            }
            if face_alias[r as usize].is_none() && face_alias[i as usize].is_some() {
                face_alias[r as usize] = face_alias[i as usize];
                centres[r as usize] = centres[i as usize];
            }
        }
        // Raw (unclipped) cell polygons as welded face indices, CCW.
        let mut raw: Vec<Vec<u32>> = Vec::with_capacity(n);
        let handles: Vec<_> = tri.vertices().take(n).collect();
        for v in &handles {
            let mut poly = Vec::new();
            for e in v.out_edges() {
                let f = e
                    .face()
                    .as_inner()
                    .ok_or_else(|| Error::geometry("unbounded cell (ghost ring too small)"))?;
                let id = parent[f.fix().index()];
                if poly.last() != Some(&id) {
                    poly.push(id);
                }
            }
            while poly.len() > 1 && poly.first() == poly.last() {
                poly.pop();
            }
            raw.push(poly);
        }
        // Domain vertex j is the start of global segment j.
        let seg_prev: Vec<u32> = {
            let mut v = Vec::with_capacity(segs.len());
            let mut base = 0;
            for l in &domain.loops {
                let m = l.points.len();
                for i in 0..m {
                    v.push((base + (i + m - 1) % m) as u32);
                }
                base += m;
            }
            v
        };
        let contours = domain.contours();

        let canon = |r: VRef| match r {
            VRef::Face(f) => face_alias[f as usize].unwrap_or(r),
            other => other,
        };
        // Phase A (parallel): each cell as loops of exact point references.
        let loops: Vec<Result<Vec<Vec<VRef>>, Error>> = raw
            .par_iter()
            .enumerate()
            .map(|(i, poly)| {
                let cp: Vec<Point> = poly.iter().map(|&f| centres[f as usize]).collect();
                let mut blo = [f64::INFINITY; 2];
                let mut bhi = [f64::NEG_INFINITY; 2];
                for p in &cp {
                    for d in 0..2 {
                        blo[d] = blo[d].min(p[d]);
                        bhi[d] = bhi[d].max(p[d]);
                    }
                }
                let size = dist(blo, bhi);
                let pad = 1e-9 * size;
                let env =
                    AABB::from_corners([blo[0] - pad, blo[1] - pad], [bhi[0] + pad, bhi[1] + pad]);
                let cand: Vec<u32> = seg_tree
                    .locate_in_envelope_intersecting(&env)
                    .map(|g| g.data)
                    .collect();
                if cand.is_empty() {
                    let mut lp: Vec<VRef> = poly.iter().map(|&f| canon(VRef::Face(f))).collect();
                    lp.dedup();
                    while lp.len() > 1 && lp.first() == lp.last() {
                        lp.pop();
                    }
                    return Ok(vec![lp]);
                }
                let shapes = cp.overlay(&contours, OverlayRule::Intersect, FillRule::EvenOdd);
                if shapes.is_empty() {
                    return Err(Error::geometry(format!(
                        "cell of node {i} does not meet the domain"
                    )));
                }
                let tol = MATCH_RTOL * size.min(diag);
                let mut out = Vec::new();
                for shape in shapes {
                    for contour in shape {
                        let mut lp: Vec<VRef> = Vec::with_capacity(contour.len());
                        for q in contour {
                            let mut best: Option<(f64, VRef)> = None;
                            fn consider(best: &mut Option<(f64, VRef)>, tol: f64, d: f64, r: VRef) {
                                if d <= tol && best.is_none_or(|b| d < b.0) {
                                    *best = Some((d, r));
                                }
                            }
                            for &s in &cand {
                                consider(
                                    &mut best,
                                    tol,
                                    dist(q, segs[s as usize].a),
                                    VRef::DomainVertex(s),
                                );
                                consider(
                                    &mut best,
                                    tol,
                                    dist(q, segs[s as usize].b),
                                    VRef::DomainVertex(next_seg(domain, s)),
                                );
                            }
                            {
                                for (k, &f) in poly.iter().enumerate() {
                                    consider(&mut best, tol, dist(q, cp[k]), canon(VRef::Face(f)));
                                }
                            }
                            {
                                for k in 0..poly.len() {
                                    let (f0, f1) = (poly[k], poly[(k + 1) % poly.len()]);
                                    let (fl, fh) = (f0.min(f1), f0.max(f1));
                                    for &s in &cand {
                                        if [fl, fh]
                                            .iter()
                                            .any(|&f| face_on[f as usize].is_some_and(|o| o.0 == s))
                                        {
                                            continue;
                                        }
                                        let seg = &segs[s as usize];
                                        if let Some(t) = crossing_t(
                                            centres[fl as usize],
                                            centres[fh as usize],
                                            seg,
                                        ) {
                                            if (-1e-9..=1.0 + 1e-9).contains(&t) {
                                                let teps = SNAP_RTOL * diag / seg.length();
                                                let r = if t <= teps {
                                                    VRef::DomainVertex(s)
                                                } else if t >= 1.0 - teps {
                                                    VRef::DomainVertex(next_seg(domain, s))
                                                } else {
                                                    VRef::Crossing(fl, fh, s)
                                                };
                                                consider(&mut best, tol, dist(q, seg.at(t)), r);
                                            }
                                        }
                                    }
                                }
                            }
                            match best {
                                Some((_, r)) => {
                                    if lp.last() != Some(&r) {
                                        lp.push(r)
                                    }
                                }
                                None => {
                                    return Err(Error::geometry(format!(
                                    "cell of node {i}: clipped vertex {q:?} matches no exact point"
                                )))
                                }
                            }
                        }
                        while lp.len() > 1 && lp.first() == lp.last() {
                            lp.pop();
                        }
                        let lp = restore_collinear_vertices(
                            domain, &segs, &seg_prev, lp, &centres, &face_on,
                        );
                        if lp.len() >= 3 {
                            out.push(lp);
                        }
                    }
                }
                Ok(out)
            })
            .collect();

        // Phase B: global point table.
        let mut points: Vec<Point> = Vec::new();
        let mut kinds: Vec<PointKind> = Vec::new();
        let mut ids: HashMap<VRef, u32> = HashMap::new();
        let mut cell_loops: Vec<Vec<Vec<u32>>> = Vec::with_capacity(n);
        for l in loops {
            let l = l?;
            let mut cl = Vec::with_capacity(l.len());
            for lp in l {
                let mut v = Vec::with_capacity(lp.len());
                for r in lp {
                    let id = *ids.entry(r).or_insert_with(|| {
                        let (p, k) = match r {
                            VRef::Face(f) => (
                                centres[f as usize],
                                match face_on[f as usize] {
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
                                let t = crossing_t(centres[fl as usize], centres[fh as usize], seg)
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
        // Phase C: edges, shared midpoints, areas.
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
        Ok(Self {
            points,
            kinds,
            cells,
        })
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

fn ref_point(r: VRef, segs: &[Segment], centres: &[Point]) -> Point {
    match r {
        VRef::Face(f) => centres[f as usize],
        VRef::DomainVertex(s) => segs[s as usize].a,
        VRef::Crossing(fl, fh, s) => {
            let seg = &segs[s as usize];
            seg.at(crossing_t(centres[fl as usize], centres[fh as usize], seg)
                .unwrap_or(0.5)
                .clamp(0.0, 1.0))
        }
    }
}

/// The clipping crate merges collinear edges, and so drops domain vertices
/// with a straight angle (e.g. the centre of a half-disk's diameter). Put
/// them back: a cell edge from a point on segment `s` to a point on a later
/// segment of the same loop, with the skipped vertices on the edge, runs
/// along the boundary through those vertices.
fn restore_collinear_vertices(
    domain: &Domain,
    segs: &[Segment],
    seg_prev: &[u32],
    lp: Vec<VRef>,
    centres: &[Point],
    face_on: &[Option<(u32, f64)>],
) -> Vec<VRef> {
    let on = |r: VRef| -> [Option<u32>; 2] {
        match r {
            VRef::Face(f) => [face_on[f as usize].map(|o| o.0), None],
            VRef::DomainVertex(s) => [Some(s), Some(seg_prev[s as usize])],
            VRef::Crossing(_, _, s) => [Some(s), None],
        }
    };
    let m = lp.len();
    let mut out = Vec::with_capacity(m + 2);
    for k in 0..m {
        let (a, b) = (lp[k], lp[(k + 1) % m]);
        out.push(a);
        let (sa, sb) = (on(a), on(b));
        let Some(s0) = sa[0] else { continue };
        if sb[0].is_none() || sa.iter().flatten().any(|x| sb.contains(&Some(*x))) {
            continue;
        }
        let (pa, pb) = (ref_point(a, segs, centres), ref_point(b, segs, centres));
        let lab = dist(pa, pb);
        let mut s = s0;
        let mut extra = Vec::new();
        let mut ok = false;
        for _ in 0..segs.len() {
            s = next_seg(domain, s);
            let v = segs[s as usize].a;
            let (t, off) = Segment {
                a: pa,
                b: pb,
                edge: 0,
                loop_index: 0,
            }
            .project(v);
            if off > 1e-9 * lab || !(0.0..=1.0).contains(&t) {
                break;
            }
            extra.push(VRef::DomainVertex(s));
            if sb.contains(&Some(s)) {
                ok = true;
                break;
            }
        }
        if ok {
            out.extend(extra.into_iter().filter(|r| *r != b));
        }
    }
    out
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
