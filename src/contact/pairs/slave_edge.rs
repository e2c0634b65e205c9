//! The slave edge's tributaries (each node's part of its contact edge,
//! integrated by the three-point rule, Eq. 2.11) and the part of one over
//! a master edge, cut where the master ends, with the slave where its
//! displacements put it ([`SlaveMotion`]).

use std::borrow::Cow;

use crate::error::Error;
use crate::geometry::edge::{self, normal_on_segment, project};
use crate::geometry::{dist, Domain, Point};
use crate::mechanics::edge_rule;
use crate::model::BodyModel;
use crate::rpim::ShapeValues;

/// One point of the three-point rule (Eq. 2.11) on a piece of a slave edge.
#[derive(Clone)]
pub(super) struct EdgePoint<'a> {
    pub(super) x: Point,
    /// Its absolute weight.
    pub(super) w: f64,
    /// The cell point it is; `None` for a point of a piece cut where the
    /// projection leaves the master ([`clipped`]).
    pub(super) cell_point: Option<u32>,
    /// The slave's shape functions there.
    pub(super) values: Cow<'a, ShapeValues>,
    /// The slave edge's outward normal there.
    pub(super) normal: Point,
}

/// A node's tributary segment: pieces of cell edges on the contact edge,
/// three points per piece (start, mid, end).
#[derive(Clone)]
pub(super) struct Tributary<'a> {
    pub(super) points: Vec<EdgePoint<'a>>,
    /// The slave segment of each piece.
    pub(super) segments: Vec<u32>,
}

impl Tributary<'_> {
    /// The tributary's length (the sum of its weights).
    pub(super) fn length(&self) -> f64 {
        self.points.iter().map(|p| p.w).sum()
    }
}

/// The tributary points of every node on the edge. A piece of the edge
/// whose Voronoi cell belongs to a node off the edge (irregular nodes near the
/// boundary) goes to the nearest node on the edge: on the edge only the edge
/// nodes' boundary trace is non-zero, so such a node would repeat another
/// pair's motion, and its piece must not be lost from the integration.
pub(super) fn tributaries(body: &BodyModel, edge: usize) -> Vec<(u32, Tributary<'_>)> {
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
                let d = |k: &u32| dist(body.nodes[*k as usize], pm);
                match on_edge.iter().min_by(|a, b| d(a).total_cmp(&d(b))) {
                    Some(&k) => k,
                    None => continue,
                }
            };
            let t = by_node.entry(owner).or_insert(Tributary {
                points: Vec::new(),
                segments: Vec::new(),
            });
            t.segments.push(s);
            for (pid, w) in edge_rule::points(e) {
                // The edge's own normal where the master's is measured: at
                // a vertex of the edge the bisector of its two segments, as
                // `project` gives the master's there.
                let x = body.cells.points[pid as usize];
                t.points.push(EdgePoint {
                    x,
                    w: edge_rule::weight(l, w),
                    cell_point: Some(pid),
                    values: Cow::Borrowed(&body.strains.point_values[pid as usize]),
                    normal: normal_on_segment(&segs, s as usize, x),
                });
            }
        }
    }
    by_node.into_iter().collect()
}

/// Bisection steps that place the cut of a piece at the master's end (to
/// 2^-60 of the piece, below round-off).
const CUT_STEPS: usize = 60;
/// A cut piece shorter than this fraction of the piece is dropped (a piece
/// that only touches the master's end).
pub(super) const CUT_RTOL: f64 = 1e-9;

/// The part of a tributary over the master edge `me` of `master`: pieces
/// wholly over it as they are, pieces off it dropped, and a piece that
/// hangs over the master's end cut where the projection leaves the master
/// (found by bisection along the piece) and integrated by the same rule on
/// the part that remains, with the slave's shape functions evaluated there.
/// So a pair's `L_c` is the length of its tributary over the master,
/// continuous in where the master ends, instead of the weights of the cell
/// points that happen to project (which snapped the contact edge of a flat
/// punch to the slave's cell points: issue 19, item 5).
pub(super) fn clipped<'a>(
    trib: &Tributary<'a>,
    master: &Domain,
    me: usize,
    sb: &'a BodyModel,
    motion: Option<SlaveMotion<'_>>,
) -> Result<Tributary<'a>, Error> {
    let segs = sb.domain.segments();
    // Where a point of the slave edge is: displaced by `motion`.
    let placed = |s: u32, x: Point, values: Option<&ShapeValues>| -> Result<Point, Error> {
        let Some(m) = motion else {
            return Ok(x);
        };
        Ok(match values {
            Some(v) => m.moved(x, v),
            None => {
                let t = segs[s as usize].project(x).0.clamp(0.0, 1.0);
                m.moved(x, &sb.shapes.eval_on_segment(s, t, x)?)
            }
        })
    };
    let mut out = Tributary {
        points: Vec::with_capacity(trib.points.len()),
        segments: Vec::with_capacity(trib.segments.len()),
    };
    for (piece, &s) in trib.points.chunks(3).zip(&trib.segments) {
        let over: Vec<bool> = piece
            .iter()
            .map(|p| Ok(project(master, me, placed(s, p.x, Some(&p.values))?).is_some()))
            .collect::<Result<_, Error>>()?;
        if over.iter().all(|&o| o) {
            out.points.extend_from_slice(piece);
            out.segments.push(s);
            continue;
        }
        let (xa, xb) = (piece[0].x, piece[2].x);
        let at = |f: f64| [xa[0] + f * (xb[0] - xa[0]), xa[1] + f * (xb[1] - xa[1])];
        let projects = |f: f64| -> Result<bool, Error> {
            Ok(project(master, me, placed(s, at(f), None)?).is_some())
        };
        // The boundary between `inside` (projects) and `outside` (does not).
        let cut = |mut inside: f64, mut outside: f64| -> Result<f64, Error> {
            for _ in 0..CUT_STEPS {
                let mid = 0.5 * (inside + outside);
                if projects(mid)? {
                    inside = mid;
                } else {
                    outside = mid;
                }
            }
            Ok(inside)
        };
        let (lo, hi) = match over[..] {
            [true, _, false] if over[1] => (0.0, cut(0.5, 1.0)?),
            [true, _, false] => (0.0, cut(0.0, 0.5)?),
            [false, _, true] if over[1] => (cut(0.5, 0.0)?, 1.0),
            [false, _, true] => (cut(1.0, 0.5)?, 1.0),
            [false, true, false] => (cut(0.5, 0.0)?, cut(0.5, 1.0)?),
            [false, false, false] => continue,
            // Both ends over the master, the middle not (a master shorter
            // than the gap it bridges): the points that project count.
            _ => {
                out.points.extend_from_slice(piece);
                out.segments.push(s);
                continue;
            }
        };
        let l = dist(xa, xb) * (hi - lo);
        if l <= CUT_RTOL * dist(xa, xb) {
            continue;
        }
        out.segments.push(s);
        for (k, f) in [lo, 0.5 * (lo + hi), hi].into_iter().enumerate() {
            let x = at(f);
            let t = segs[s as usize].project(x).0.clamp(0.0, 1.0);
            out.points.push(EdgePoint {
                x,
                w: edge_rule::weight(l, edge_rule::WEIGHTS[k]),
                cell_point: None,
                values: Cow::Owned(sb.shapes.eval_on_segment(s, t, x)?),
                normal: normal_on_segment(&segs, s as usize, x),
            });
        }
    }
    Ok(out)
}

/// The displacements the pairs are found with: the slave body's unknowns
/// start at `offset` in `u`, a deformable master's at `master.1`.
#[derive(Clone, Copy)]
pub(super) struct SlaveMotion<'a> {
    pub(super) u: &'a [f64],
    pub(super) offset: usize,
    /// A deformable master (finite sliding): its body, the offset of its
    /// unknowns and its contact edge.
    pub(super) master: Option<(&'a BodyModel, usize, usize)>,
}

/// Fixed-point passes that find the master point under a displaced slave
/// point on a deformable master ([`SlaveMotion::relative`]).
const MASTER_POINT_PASSES: usize = 4;

impl SlaveMotion<'_> {
    /// Whether the master deforms (its points move too).
    pub(super) fn master_deforms(&self) -> bool {
        self.master.is_some()
    }

    /// The displacement at a point of the body whose unknowns start at
    /// `offset`, its shape function values `values`.
    fn at(&self, offset: usize, values: &crate::rpim::ShapeValues) -> Point {
        values.interpolate(&self.u[offset..])
    }

    /// The point `x` of the slave, whose shape function values are
    /// `values`, where it is relative to the master, in the master's
    /// reference frame: displaced, less the displacement of the master
    /// point under it (a rigid master is moved by the caller). Its
    /// projection onto the master's reference edge is the material point
    /// of the master it faces.
    pub(super) fn moved(&self, x: Point, values: &crate::rpim::ShapeValues) -> Point {
        let d = self.at(self.offset, values);
        self.relative([x[0] + d[0], x[1] + d[1]])
    }

    /// Node `k`'s position `x` displaced (the Kronecker delta property),
    /// relative to the master as [`Self::moved`].
    pub(super) fn moved_node(&self, x: Point, k: u32) -> Point {
        let d = self.offset + 2 * k as usize;
        self.relative([x[0] + self.u[d], x[1] + self.u[d + 1]])
    }

    /// `y` less the displacement of the master point `X` that moves onto
    /// it, `X + u_m(X)` nearest `y` (a fixed point from the projection of
    /// `y`; small strain, so it settles in a pass or two).
    fn relative(&self, y: Point) -> Point {
        let Some((mb, mo, me)) = self.master else {
            return y;
        };
        let mut z = y;
        for _ in 0..MASTER_POINT_PASSES {
            // Past the master's end, its end point: a slave point that the
            // master's motion brings over it starts off its reference edge
            // (a block slid by 0.3 over a finer foundation: before, the
            // points beyond its reference end were left unpaired, and its
            // corner sank 4.5e-3 into the foundation).
            let foot = edge::project(&mb.domain, me, z)
                .map(|f| (f.0, f.1, f.2))
                .or_else(|| edge::nearest(&mb.domain, me, z));
            let Some((seg, t, xp)) = foot else {
                break;
            };
            let Ok(values) = mb.shapes.eval_on_segment(seg, t, xp) else {
                break;
            };
            let um = self.at(mo, &values);
            let next = [y[0] - um[0], y[1] - um[1]];
            let settled = (next[0] - z[0]).abs() + (next[1] - z[1]).abs();
            z = next;
            if settled == 0.0 {
                break;
            }
        }
        z
    }
}

impl SlaveMotion<'_> {
    /// The point of the slave's reference edge `se` that the displacements
    /// bring under the master point `v` (of the master's reference edge, or
    /// of a rigid master where the caller moved it): `x` with
    /// `x + u_s(x)` at `v + u_m(v)`, a fixed point from the nearest point
    /// of the edge (small strain, so it settles in a pass or two).
    pub(super) fn slave_point_under(
        &self,
        sb: &BodyModel,
        se: usize,
        v: Point,
    ) -> Result<Point, Error> {
        let y = match self.master {
            Some((mb, mo, me)) => match edge::nearest(&mb.domain, me, v) {
                Some((seg, t, xp)) => {
                    let um = self.at(mo, &mb.shapes.eval_on_segment(seg, t, xp)?);
                    [v[0] + um[0], v[1] + um[1]]
                }
                None => v,
            },
            None => v,
        };
        let mut x = y;
        for _ in 0..MASTER_POINT_PASSES {
            let Some((seg, t, xs)) = edge::nearest(&sb.domain, se, x) else {
                break;
            };
            let us = self.at(self.offset, &sb.shapes.eval_on_segment(seg, t, xs)?);
            let next = [y[0] - us[0], y[1] - us[1]];
            let settled = (next[0] - x[0]).abs() + (next[1] - x[1]).abs();
            x = next;
            if settled == 0.0 {
                break;
            }
        }
        Ok(edge::nearest(&sb.domain, se, x).map_or(x, |f| f.2))
    }
}

/// Piece `k` of the slave cell edge `tri` (on segment `seg`) where
/// `motion` puts it against the master: its two ends and its point, each
/// displaced through the slave's shape functions there (so that the
/// pieces of a tributary still tile once moved). `None` without motion.
pub(super) fn moved_piece(
    motion: Option<SlaveMotion<'_>>,
    sb: &BodyModel,
    (seg, tri, k): (u32, &[EdgePoint<'_>], usize),
) -> Result<Option<[Point; 3]>, Error> {
    let Some(m) = motion else {
        return Ok(None);
    };
    let segs = sb.domain.segments();
    let (xa, xb) = (tri[0].x, tri[2].x);
    let at = |f: f64| -> Result<Point, Error> {
        let x = [xa[0] + f * (xb[0] - xa[0]), xa[1] + f * (xb[1] - xa[1])];
        let t = segs[seg as usize].project(x).0.clamp(0.0, 1.0);
        Ok(m.moved(x, &sb.shapes.eval_on_segment(seg, t, x)?))
    };
    let (f0, f1) = edge_rule::PIECES[k];
    Ok(Some([at(f0)?, at(f1)?, m.moved(tri[k].x, &tri[k].values)]))
}
