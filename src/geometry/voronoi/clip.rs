//! Clipping of the raw Voronoi cells to the domain (`i_overlay`) and the
//! matching of the clipped (grid-snapped) vertices back to exact points:
//! a circumcentre, a domain vertex, or the crossing of a Voronoi edge with a
//! boundary segment.

use super::delaunay::Diagram;
use super::{crossing_t, next_seg, SegmentTree, VRef, SNAP_RTOL};
use crate::error::Error;
use crate::geometry::domain::{dist, Domain, Point, Segment};
use i_overlay::core::fill_rule::FillRule;
use i_overlay::core::overlay_rule::OverlayRule;
use i_overlay::float::single::SingleFloatOverlay;
use rstar::AABB;

/// Clipped output vertices are matched to the nearest exact point (domain
/// vertex, circumcentre or Voronoi-edge/boundary crossing) within this
/// distance, relative to the cell's size (the clipping crate snaps to about
/// 1e-9 of the input's extent).
const MATCH_RTOL: f64 = 1e-5;

/// What clipping a cell needs to know about the domain and the diagram.
pub(super) struct Clipper<'a> {
    pub domain: &'a Domain,
    pub segs: &'a [Segment],
    /// `seg_prev[j]`: the segment ending at domain vertex `j` (the start of
    /// segment `j`).
    pub seg_prev: &'a [u32],
    pub seg_tree: &'a SegmentTree,
    pub contours: Vec<Vec<Point>>,
    pub diagram: &'a Diagram,
    /// The domain's diameter.
    pub diag: f64,
}

/// Keeps the nearest candidate within `tol` (the first one on ties).
fn consider(best: &mut Option<(f64, VRef)>, tol: f64, d: f64, r: VRef) {
    if d <= tol && best.is_none_or(|b| d < b.0) {
        *best = Some((d, r));
    }
}

impl Clipper<'_> {
    /// A face's vertex, or the domain vertex it was snapped to.
    fn canon(&self, r: VRef) -> VRef {
        match r {
            VRef::Face(f) => self.diagram.face_alias[f as usize].unwrap_or(r),
            other => other,
        }
    }

    /// Cell `i` (raw polygon `poly`) clipped to the domain, as loops of
    /// exact point references.
    pub fn clip_cell(&self, i: usize, poly: &[u32]) -> Result<Vec<Vec<VRef>>, Error> {
        let centres = &self.diagram.centres;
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
        let env = AABB::from_corners([blo[0] - pad, blo[1] - pad], [bhi[0] + pad, bhi[1] + pad]);
        let cand: Vec<u32> = self
            .seg_tree
            .locate_in_envelope_intersecting(&env)
            .map(|g| g.data)
            .collect();
        if cand.is_empty() {
            let mut lp: Vec<VRef> = poly.iter().map(|&f| self.canon(VRef::Face(f))).collect();
            lp.dedup();
            while lp.len() > 1 && lp.first() == lp.last() {
                lp.pop();
            }
            return Ok(vec![lp]);
        }
        let shapes = cp.overlay(&self.contours, OverlayRule::Intersect, FillRule::EvenOdd);
        if shapes.is_empty() {
            return Err(Error::geometry(format!(
                "cell of node {i} does not meet the domain"
            )));
        }
        let tol = MATCH_RTOL * size.min(self.diag);
        let mut out = Vec::new();
        for shape in shapes {
            for contour in shape {
                let mut lp: Vec<VRef> = Vec::with_capacity(contour.len());
                for q in contour {
                    match self.match_vertex(q, poly, &cp, &cand, tol) {
                        Some(r) => {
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
                let lp = self.restore_collinear_vertices(lp);
                if lp.len() >= 3 {
                    out.push(lp);
                }
            }
        }
        Ok(out)
    }

    /// The exact point nearest the clipped vertex `q` within `tol`: a domain
    /// vertex of a candidate segment `cand`, a vertex of the raw cell
    /// (`poly`, at `cp`), or the crossing of a raw cell edge with a
    /// candidate segment.
    fn match_vertex(
        &self,
        q: Point,
        poly: &[u32],
        cp: &[Point],
        cand: &[u32],
        tol: f64,
    ) -> Option<VRef> {
        let (segs, domain, diag) = (self.segs, self.domain, self.diag);
        let (centres, face_on) = (&self.diagram.centres, &self.diagram.face_on);
        let mut best: Option<(f64, VRef)> = None;
        for &s in cand {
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
        for (k, &f) in poly.iter().enumerate() {
            consider(&mut best, tol, dist(q, cp[k]), self.canon(VRef::Face(f)));
        }
        for k in 0..poly.len() {
            let (f0, f1) = (poly[k], poly[(k + 1) % poly.len()]);
            let (fl, fh) = (f0.min(f1), f0.max(f1));
            for &s in cand {
                if [fl, fh]
                    .iter()
                    .any(|&f| face_on[f as usize].is_some_and(|o| o.0 == s))
                {
                    continue;
                }
                let seg = &segs[s as usize];
                if let Some(t) = crossing_t(centres[fl as usize], centres[fh as usize], seg) {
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
        best.map(|(_, r)| r)
    }

    /// The clipping crate merges collinear edges, and so drops domain
    /// vertices with a straight angle (e.g. the centre of a half-disk's
    /// diameter). Put them back: a cell edge from a point on segment `s` to a
    /// point on a later segment of the same loop, with the skipped vertices
    /// on the edge, runs along the boundary through those vertices.
    fn restore_collinear_vertices(&self, lp: Vec<VRef>) -> Vec<VRef> {
        let (domain, segs, seg_prev) = (self.domain, self.segs, self.seg_prev);
        let (centres, face_on) = (&self.diagram.centres, &self.diagram.face_on);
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
}

/// The position of an exact point reference.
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
