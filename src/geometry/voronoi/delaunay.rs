//! The unclipped Voronoi diagram of the nodes, from `spade`'s Delaunay
//! triangulation: one circumcentre per Delaunay face, snapped onto the
//! boundary where it lies on it up to round-off, welded where adjacent faces
//! share it (co-circular nodes), and each node's cell as a ring of faces.

use super::{next_seg, SegmentTree, VRef, SNAP_RTOL};
use crate::error::Error;
use crate::geometry::domain::{circle_points, dist, Domain, Point, Segment};
use spade::{DelaunayTriangulation, Point2, Triangulation};

/// Number of ghost points on the far circle.
const GHOSTS: usize = 64;
/// Circumcentres of adjacent Delaunay faces closer than this (relative to the
/// shared edge length) are the same Voronoi vertex (co-circular nodes).
const WELD_RTOL: f64 = 1e-9;

/// The Voronoi diagram of the nodes before clipping.
pub(super) struct Diagram {
    /// Voronoi vertex (circumcentre) of each Delaunay face, by fixed face
    /// index; NaN for the outer face. Welded faces share their root's value.
    pub centres: Vec<Point>,
    /// Faces whose vertex lies on a boundary segment: (segment, t).
    pub face_on: Vec<Option<(u32, f64)>>,
    /// Faces whose vertex is a domain vertex.
    pub face_alias: Vec<Option<VRef>>,
    /// Each node's cell as welded face indices, CCW.
    pub raw: Vec<Vec<u32>>,
}

fn find(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        parent[x as usize] = parent[parent[x as usize] as usize];
        x = parent[x as usize];
    }
    x
}

/// Checks the nodes: at least 3, finite, inside the domain (up to `1e-9`
/// of its diameter `diag`).
pub(super) fn check_nodes(domain: &Domain, nodes: &[Point], diag: f64) -> Result<(), Error> {
    if nodes.len() < 3 {
        return Err(Error::geometry("need at least 3 nodes"));
    }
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
    Ok(())
}

impl Diagram {
    /// The diagram of `nodes` in `domain` (bounding box `lo`, `hi`, diameter
    /// `diag`), its vertices snapped to the boundary segments `segs`.
    pub fn new(
        domain: &Domain,
        nodes: &[Point],
        (lo, hi, diag): (Point, Point, f64),
        segs: &[Segment],
        seg_tree: &SegmentTree,
    ) -> Result<Self, Error> {
        let n = nodes.len();
        let centre = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])];
        let mut pts: Vec<Point2<f64>> = nodes.iter().map(|p| Point2::new(p[0], p[1])).collect();
        for g in circle_points(centre, 2.0 * diag, GHOSTS, 0.1, false) {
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
        let mut diagram = Diagram {
            centres,
            face_on: vec![None; nf],
            face_alias: vec![None; nf],
            raw: Vec::new(),
        };
        diagram.snap_to_boundary(domain, diag, segs, seg_tree);
        let parent = diagram.weld(&tri);
        diagram.raw = raw_cells(&tri, n, &parent)?;
        Ok(diagram)
    }

    /// Voronoi vertices on the boundary (up to round-off) are put exactly
    /// on it, so that they are not confused with the crossings there; those
    /// on a domain vertex become that domain vertex.
    fn snap_to_boundary(
        &mut self,
        domain: &Domain,
        diag: f64,
        segs: &[Segment],
        seg_tree: &SegmentTree,
    ) {
        use rstar::PointDistance;
        for (f, c) in self.centres.iter_mut().enumerate() {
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
                        self.face_alias[f] = Some(VRef::DomainVertex(g.data));
                    } else if t >= 1.0 - teps {
                        *c = seg.b;
                        self.face_alias[f] = Some(VRef::DomainVertex(next_seg(domain, g.data)));
                    } else {
                        *c = seg.at(t);
                        self.face_on[f] = Some((g.data, t));
                    }
                }
            }
        }
    }

    /// Welds circumcentres of adjacent faces that coincide (co-circular
    /// nodes); returns each face's root. A root takes over a boundary
    /// position from the faces welded to it.
    fn weld(&mut self, tri: &DelaunayTriangulation<Point2<f64>>) -> Vec<u32> {
        let nf = self.centres.len();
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
                if dist(self.centres[a], self.centres[b]) <= WELD_RTOL * l {
                    let (ra, rb) = (find(&mut parent, a as u32), find(&mut parent, b as u32));
                    if ra != rb {
                        parent[ra.max(rb) as usize] = ra.min(rb);
                    }
                }
            }
        }
        let (face_on, face_alias, centres) =
            (&mut self.face_on, &mut self.face_alias, &mut self.centres);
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
        parent
    }
}

/// Raw (unclipped) cell polygons of the first `n` vertices (the real nodes)
/// as welded face indices, CCW.
fn raw_cells(
    tri: &DelaunayTriangulation<Point2<f64>>,
    n: usize,
    parent: &[u32],
) -> Result<Vec<Vec<u32>>, Error> {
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
    Ok(raw)
}
