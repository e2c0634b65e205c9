//! Geometry of one named boundary edge: projection of a point onto it and
//! arc length along it (the contact pairs' mortar integration, Eq. 3.13,
//! measures overlaps of intervals in arc length).

use super::domain::{dist, Domain, Point};

/// Relative tolerance (of the master edge length) for a projection that
/// falls just past the master edge's ends.
pub const PROJECTION_RTOL: f64 = 1e-9;

/// A closest point of an edge to a point: (segment, t, point, outward
/// normal).
pub type Foot = (u32, f64, Point, Point);

/// The closest point of the named edge to `x`: (segment, t, point, outward
/// normal), or `None` if it falls past the edge's free ends. Where two
/// feet are equally close ([`project_all`]) the first of them: callers
/// that integrate over the slave points or measure a gap take all.
///
/// Ties are decided by geometry, not by round-off (issue 19, items 3 and
/// 6). Two segments meeting at a vertex both clamp a point in the vertex's
/// wedge to the vertex, at distances equal to round-off: the segment onto
/// which the point projects with the smaller overshoot `|t - t_clamped|`
/// wins (the lower index on an exact tie), the foot is the vertex itself
/// (not `a + 1 (b - a)`, which can miss it by an ulp, and then a free end
/// was read: a slave node next to the first touching point of two curved
/// bodies lost its pair), and the normal at a vertex is the direction from
/// the vertex to `x` (continuous: it is the segment's normal on the
/// segment's end normal line), or for a point on the vertex itself the
/// bisector of the two segments' normals, the same for a mirror image.
pub fn project(domain: &Domain, edge: usize, x: Point) -> Option<Foot> {
    project_all(domain, edge, x).into_iter().next()
}

/// Every closest point of the named edge to `x` that is not past a free
/// end ([`project`] for one): one foot, or several equally close ones at
/// different places. A point on the bisector of a vertex, on the side
/// where the two segments meet at less than 180 degrees (inside a convex
/// master, as a slave point pressed into a pin's polygon; outside a
/// concave one, as a slave point in a hole's), is as far from both
/// segments, with one foot on each side of the vertex; which of the two
/// was the closest was decided by round-off, and so were the normal, the
/// foot and its arc length: a mirror-symmetric pin in a hole of another
/// polygon read pressures 2 to 3.5 % of the peak off their mirror images
/// (issue 19, item 6). The first foot is the one [`project`] always chose;
/// the others follow by segment index, and the callers give each an equal
/// part. Empty when `x` falls past the edge's free ends.
pub fn project_all(domain: &Domain, edge: usize, x: Point) -> Vec<Foot> {
    let segs = domain.segments();
    // (distance, overshoot, segment, t clamped)
    let mut best: Option<(f64, f64, usize, f64)> = None;
    for (k, sg) in segs.iter().enumerate() {
        if sg.edge != edge {
            continue;
        }
        let (t, _) = sg.project(x);
        let tc = snapped(t);
        let d = dist(x, foot(sg, tc));
        let over = (t - tc).abs();
        let tie = TIE_RTOL * sg.length().max(d);
        let better = match best {
            None => true,
            Some((bd, bo, _, _)) => d < bd - tie || (d <= bd + tie && over < bo),
        };
        if better {
            best = Some((d, over, k, tc));
        }
    }
    let Some((d, over, k, tc)) = best else {
        return Vec::new();
    };
    let mut feet = vec![(k, tc, over)];
    feet.extend(
        tied(&segs, edge, x, (k, tc, d), snapped)
            .into_iter()
            .map(|(j, t, tj)| (j, tj, (t - tj).abs())),
    );
    feet.into_iter()
        .filter_map(|(k, tc, over)| {
            let sg = segs[k];
            let vertex = foot(&sg, tc);
            let neighbour = corner(&segs, edge, k, tc);
            if over > PROJECTION_RTOL && neighbour.is_none() {
                // Past a free end of the edge.
                return None;
            }
            let normal = normal_at(&sg, neighbour, (vertex, x), d);
            Some((k as u32, tc, vertex, normal))
        })
        .collect()
}

/// The segments of `edge` other than the closest one (`k`, its foot at
/// `tc`, `d` from `x`) whose foot `clamp(t)` is as close to `x` (within
/// round-off) and elsewhere: (segment, t, t clamped). A foot is elsewhere
/// when it is off the other foot's segment and the other foot off its own
/// segment: a foot clamped to a vertex of the closest segment (a point
/// just inside that segment's end normal line) is a point of that segment
/// no closer than its own foot, the same closest point, not a second one.
fn tied(
    segs: &[super::domain::Segment],
    edge: usize,
    x: Point,
    (k, tc, d): (usize, f64, f64),
    clamp: fn(f64) -> f64,
) -> Vec<(usize, f64, f64)> {
    let mut out: Vec<(usize, f64, f64)> = Vec::new();
    for (j, sg) in segs.iter().enumerate() {
        if sg.edge != edge || j == k {
            continue;
        }
        let (t, _) = sg.project(x);
        let tj = clamp(t);
        let f = foot(sg, tj);
        if (dist(x, f) - d).abs() > TIE_RTOL * sg.length().max(d) {
            continue;
        }
        let apart = |(i, ti): (usize, f64)| {
            let o = &segs[i];
            let tol = TIE_RTOL * o.length().max(sg.length());
            off(o, f) > tol && off(sg, foot(o, ti)) > tol
        };
        if apart((k, tc)) && out.iter().all(|&(i, _, ti)| apart((i, ti))) {
            out.push((j, t, tj));
        }
    }
    out
}

/// The distance from `p` to the segment `sg`.
fn off(sg: &super::domain::Segment, p: Point) -> f64 {
    dist(p, foot(sg, sg.project(p).0.clamp(0.0, 1.0)))
}

/// Whether `x` projects onto a free end of the named edge (an end that no
/// other segment of the edge continues): onto the end vertex itself, or
/// past it within [`PROJECTION_RTOL`].
pub fn at_free_end(domain: &Domain, edge: usize, x: Point) -> bool {
    let Some((k, tc, _, _)) = project(domain, edge, x) else {
        return false;
    };
    let segs = domain.segments();
    (tc == 0.0 || tc == 1.0) && corner(&segs, edge, k as usize, tc).is_none()
}

/// The outward normal of a domain's edge at `x`, a point of its own
/// segment `k` of `segs` (the domain's segments; a cell point of the
/// edge): what [`project`] gives there, without the search over the
/// edge's segments.
pub fn normal_on_segment(segs: &[super::domain::Segment], k: usize, x: Point) -> Point {
    let sg = &segs[k];
    let tc = snapped(sg.project(x).0);
    let f = foot(sg, tc);
    normal_at(sg, corner(segs, sg.edge, k, tc), (f, x), dist(x, f))
}

/// `t` clamped to the segment, and within round-off of an end the end: a
/// point on a vertex projects to t = 1 - 1e-16 as often as to t = 1.
fn snapped(t: f64) -> f64 {
    match t.clamp(0.0, 1.0) {
        t if t <= TIE_RTOL => 0.0,
        t if t >= 1.0 - TIE_RTOL => 1.0,
        t => t,
    }
}

/// The other segment of `edge` that meets segment `k` at its end `tc`
/// (0 or 1), if the foot is at an end.
fn corner(
    segs: &[super::domain::Segment],
    edge: usize,
    k: usize,
    tc: f64,
) -> Option<&super::domain::Segment> {
    if tc != 0.0 && tc != 1.0 {
        return None;
    }
    let sg = &segs[k];
    let vertex = foot(sg, tc);
    let same = |p: Point| dist(p, vertex) <= TIE_RTOL * sg.length();
    segs.iter()
        .enumerate()
        .find(|&(j, o)| j != k && o.edge == edge && (same(o.a) || same(o.b)))
        .map(|(_, o)| o)
}

/// The outward normal at the foot `vertex` of `x` on `sg` (`d` away): the
/// segment's, or at a vertex shared with `neighbour` the direction from
/// the vertex to `x` (the bisector of the two normals for a point on it).
fn normal_at(
    sg: &super::domain::Segment,
    neighbour: Option<&super::domain::Segment>,
    (vertex, x): (Point, Point),
    d: f64,
) -> Point {
    let Some(o) = neighbour else {
        return sg.outward_normal();
    };
    let (na, nb) = (sg.outward_normal(), o.outward_normal());
    let mean = unit([na[0] + nb[0], na[1] + nb[1]]).unwrap_or(na);
    let away = [x[0] - vertex[0], x[1] - vertex[1]];
    match unit(away) {
        Some(v) if d > TIE_RTOL * sg.length() => {
            // Outward: a point inside a reflex corner is reached from the
            // vertex against the normals.
            let s = if v[0] * mean[0] + v[1] * mean[1] < 0.0 {
                -1.0
            } else {
                1.0
            };
            [s * v[0], s * v[1]]
        }
        _ => mean,
    }
}

/// Distances (relative to the segment length) within this are equal, and
/// points this close are the same vertex.
const TIE_RTOL: f64 = 1e-12;

/// The point at `t` on `sg`, exactly its end point at `t = 0` and `t = 1`.
fn foot(sg: &super::domain::Segment, t: f64) -> Point {
    match t {
        0.0 => sg.a,
        1.0 => sg.b,
        _ => sg.at(t),
    }
}

/// `v` over its length, if it has one.
pub(crate) fn unit(v: Point) -> Option<Point> {
    let l = v[0].hypot(v[1]);
    (l > 0.0 && l.is_finite()).then(|| [v[0] / l, v[1] / l])
}

/// The closest points of the named edge to `x`, clamped to the edge's
/// ends: (segment, t) of the closest (the lowest index on an exact tie),
/// then any equally close foot elsewhere ([`project_all`]).
/// The closest point of the named edge to `x`, past its free ends
/// clamped to the end itself: (segment, t, point). `None` for an edge with
/// no segment.
pub fn nearest(domain: &Domain, edge: usize, x: Point) -> Option<(u32, f64, Point)> {
    let &(k, t) = clamped_feet(domain, edge, x).first()?;
    Some((k, t, domain.segments()[k as usize].at(t)))
}

fn clamped_feet(domain: &Domain, edge: usize, x: Point) -> Vec<(u32, f64)> {
    let segs = domain.segments();
    let mut best: Option<(f64, usize, f64)> = None;
    for (k, sg) in segs.iter().enumerate() {
        if sg.edge != edge {
            continue;
        }
        let tc = sg.project(x).0.clamp(0.0, 1.0);
        let d = dist(x, sg.at(tc));
        if best.is_none_or(|b| d < b.0) {
            best = Some((d, k, tc));
        }
    }
    let Some((d, k, tc)) = best else {
        return Vec::new();
    };
    let mut out = vec![(k as u32, tc)];
    let clamp01 = |t: f64| t.clamp(0.0, 1.0);
    out.extend(
        tied(&segs, edge, x, (k, tc, d), clamp01)
            .into_iter()
            .map(|(j, _, tj)| (j as u32, tj)),
    );
    out
}

/// Two points of a closed loop within this fraction of its perimeter of
/// half the perimeter apart are opposite ([`ArcMap::centred_delta`]).
pub const HALF_LOOP_RTOL: f64 = 1e-9;

/// Arc length along an edge. The edge's segments are ordered by
/// connectivity (segment `j` follows `i` when `j.a == i.b`), not by their
/// place in the domain, so an edge that spans the start of its boundary
/// loop is still one chain; an edge that is a whole closed loop (a hole, a
/// full disk) is cut once and measured modulo its perimeter.
pub struct ArcMap {
    /// (segment index, arc length at its start, its length).
    segs: Vec<(u32, f64, f64)>,
    /// The perimeter when the edge is a closed loop.
    pub perimeter: Option<f64>,
    /// The edge's total length.
    pub total: f64,
    /// The arc lengths at the start and end of each chain of connected
    /// segments (one for an edge in one piece).
    chains: Vec<(f64, f64)>,
}

impl ArcMap {
    /// The arc-length map of edge `edge` of `domain`.
    pub fn new(domain: &Domain, edge: usize) -> Self {
        let all = domain.segments();
        let mine: Vec<usize> = (0..all.len()).filter(|&k| all[k].edge == edge).collect();
        let total: f64 = mine.iter().map(|&k| all[k].length()).sum();
        let tol = 1e-12 * total.max(f64::MIN_POSITIVE);
        let same = |p: Point, q: Point| dist(p, q) <= tol;
        let mut used = vec![false; mine.len()];
        let mut segs = Vec::with_capacity(mine.len());
        let mut s0 = 0.0;
        let mut chains = Vec::new();
        let mut closed = false;
        loop {
            // A chain starts where no other segment of the edge ends; when
            // only closed loops are left, cut the first one anywhere.
            let open_start = (0..mine.len()).filter(|&i| !used[i]).find(|&i| {
                !(0..mine.len()).any(|j| j != i && !used[j] && same(all[mine[j]].b, all[mine[i]].a))
            });
            let start = match open_start {
                Some(i) => i,
                None => match (0..mine.len()).find(|&i| !used[i]) {
                    Some(i) => {
                        closed = true;
                        i
                    }
                    None => break,
                },
            };
            let mut i = start;
            let chain_start = s0;
            loop {
                used[i] = true;
                let sg = &all[mine[i]];
                segs.push((mine[i] as u32, s0, sg.length()));
                s0 += sg.length();
                match (0..mine.len()).find(|&j| !used[j] && same(all[mine[j]].a, sg.b)) {
                    Some(j) => i = j,
                    None => break,
                }
            }
            chains.push((chain_start, s0));
        }
        // One closed loop and nothing else: arc lengths are modulo it.
        let perimeter = (closed && segs.len() == mine.len() && {
            let first = &all[segs[0].0 as usize];
            let last = &all[segs[segs.len() - 1].0 as usize];
            same(first.a, last.b)
        })
        .then_some(total);
        ArcMap {
            segs,
            perimeter,
            total,
            chains,
        }
    }

    /// The arc lengths at the ends of the chain of connected segments that
    /// holds segment `seg` (the edge's free ends, for an edge in one open
    /// piece); `None` on a closed loop, which has no end, or for a segment
    /// not on the edge.
    pub fn chain_ends(&self, seg: u32) -> Option<(f64, f64)> {
        if self.perimeter.is_some() {
            return None;
        }
        let s = self.at(seg, 0.0);
        self.chains
            .iter()
            .copied()
            .find(|&(lo, hi)| lo <= s && s < hi)
    }

    /// Arc length at parameter `t` of segment `seg`.
    pub fn at(&self, seg: u32, t: f64) -> f64 {
        self.segs
            .iter()
            .find(|c| c.0 == seg)
            .map_or(f64::NAN, |c| c.1 + t * c.2)
    }

    /// Arc length of the closest point of the edge to `x`; where several
    /// feet are equally close ([`project_all`]), their mean (for a point on
    /// the bisector of a vertex the vertex's, up to round-off), not
    /// the one round-off picks.
    pub fn of_point(&self, domain: &Domain, edge: usize, x: Point) -> f64 {
        let feet = clamped_feet(domain, edge, x);
        let Some(&(k, t)) = feet.first() else {
            return f64::NAN;
        };
        let s0 = self.at(k, t);
        if feet.len() == 1 {
            return s0;
        }
        let mean = feet
            .iter()
            .map(|&(j, tj)| self.delta(s0, self.at(j, tj)))
            .sum::<f64>()
            / feet.len() as f64;
        match self.perimeter {
            Some(p) => (s0 + mean).rem_euclid(p),
            None => s0 + mean,
        }
    }

    /// The signed arc from `a` to `b` (the short way round a closed loop).
    pub fn delta(&self, a: f64, b: f64) -> f64 {
        let d = b - a;
        match self.perimeter {
            Some(p) => d - p * (d / p).round(),
            None => d,
        }
    }

    /// [`Self::delta`] as a coordinate centred on `a`: on a closed loop,
    /// where both ways round are as long (`b` opposite `a`, within
    /// [`HALF_LOOP_RTOL`] of the perimeter) the sawtooth `delta` jumps from
    /// `p / 2` to `-p / 2` and round-off chose; there it is their mean, 0.
    pub fn centred_delta(&self, a: f64, b: f64) -> f64 {
        let d = self.delta(a, b);
        match self.perimeter {
            Some(p) if (d.abs() - 0.5 * p).abs() <= HALF_LOOP_RTOL * p => 0.0,
            _ => d,
        }
    }

    /// An interval `(lo, length)` from `a` along the signed arc `d`.
    pub fn interval(&self, a: f64, d: f64) -> (f64, f64) {
        let lo = if d >= 0.0 { a } else { a + d };
        let lo = match self.perimeter {
            Some(p) => lo.rem_euclid(p),
            None => lo,
        };
        (lo, d.abs())
    }

    /// The length of the intersection of two intervals.
    pub fn overlap(&self, i: (f64, f64), j: (f64, f64)) -> f64 {
        let lin =
            |a: (f64, f64), b: (f64, f64)| ((a.0 + a.1).min(b.0 + b.1) - a.0.max(b.0)).max(0.0);
        match self.perimeter {
            Some(p) => [-p, 0.0, p].iter().map(|&sh| lin((i.0 + sh, i.1), j)).sum(),
            None => lin(i, j),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Loop;

    fn square(edges: Vec<usize>, names: &[&str]) -> Domain {
        Domain::new(
            vec![Loop {
                points: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
                edge_of_segment: edges,
            }],
            names.iter().map(|s| s.to_string()).collect(),
        )
        .unwrap()
    }

    #[test]
    fn an_edge_spanning_the_loop_start_is_one_chain() {
        // Edge 0 = segment 3 ((0,1) -> (0,0)) followed by segment 0.
        let d = square(vec![0, 1, 1, 0], &["a", "b"]);
        let m = ArcMap::new(&d, 0);
        assert!(m.perimeter.is_none());
        assert!((m.at(3, 0.5) - 0.5).abs() < 1e-15);
        assert!((m.at(0, 0.5) - 1.5).abs() < 1e-15);
        assert!((m.of_point(&d, 0, [0.25, -0.1]) - 1.25).abs() < 1e-15);
    }

    #[test]
    fn chains_end_where_their_edge_stops() {
        // Edge 0 spans the loop's start (segments 3, 0): one chain 0..2;
        // edge 1 in two pieces (segments 1 and 3 are not connected).
        let d = square(vec![0, 1, 1, 0], &["a", "b"]);
        let m = ArcMap::new(&d, 0);
        assert_eq!(m.chain_ends(3), Some((0.0, 2.0)));
        assert_eq!(m.chain_ends(0), Some((0.0, 2.0)));
        let d = square(vec![1, 0, 1, 0], &["a", "b"]);
        let m = ArcMap::new(&d, 0);
        let (one, three) = (m.chain_ends(1).unwrap(), m.chain_ends(3).unwrap());
        assert!(one != three && one.1 - one.0 == 1.0 && three.1 - three.0 == 1.0);
        // A closed loop has no end.
        let d = square(vec![0, 0, 0, 0], &["all"]);
        assert_eq!(ArcMap::new(&d, 0).chain_ends(2), None);
    }

    #[test]
    fn a_closed_edge_is_measured_modulo_its_perimeter() {
        let d = square(vec![0, 0, 0, 0], &["all"]);
        let m = ArcMap::new(&d, 0);
        assert_eq!(m.perimeter, Some(4.0));
        assert!((m.delta(3.9, 0.1) - 0.2).abs() < 1e-12);
        let i = m.interval(3.9, 0.2);
        assert!((i.0 - 3.9).abs() < 1e-12 && (i.1 - 0.2).abs() < 1e-12);
        assert!((m.overlap(i, (0.0, 0.05)) - 0.05).abs() < 1e-12);
        assert!((m.overlap(i, (3.8, 0.15)) - 0.05).abs() < 1e-12);
        assert!((m.overlap(m.interval(0.1, -0.2), i) - 0.2).abs() < 1e-12);
        // Half the loop apart is neither way round.
        assert_eq!(m.centred_delta(0.5, 2.5), 0.0);
        assert!((m.centred_delta(0.5, 2.4) - 1.9).abs() < 1e-12);
    }

    #[test]
    fn a_point_on_the_bisector_inside_a_corner_has_two_feet() {
        // (0.9, 0.9) is 0.1 from the right side and the top: both feet, in
        // index order, and the arc length of the corner between them.
        let d = square(vec![0, 0, 0, 0], &["all"]);
        let feet = project_all(&d, 0, [0.9, 0.9]);
        assert_eq!(feet.len(), 2, "{feet:?}");
        assert_eq!((feet[0].0, feet[1].0), (1, 2));
        assert!(dist(feet[0].2, [1.0, 0.9]) < 1e-15 && dist(feet[1].2, [0.9, 1.0]) < 1e-15);
        assert_eq!(feet[0].3, [1.0, 0.0]);
        let m = ArcMap::new(&d, 0);
        assert!((m.of_point(&d, 0, [0.9, 0.9]) - 2.0).abs() < 1e-15);
        // Just inside the right side's end normal line, beyond the corner
        // (1, 0): the bottom's foot (the corner) is as close to round-off
        // but a point of the right side, not a second foot.
        let x = [1.0 + 1e-7, 5e-11];
        let feet = project_all(&d, 0, x);
        assert_eq!(feet.len(), 1, "{feet:?}");
        assert_eq!(clamped_feet(&d, 0, x).len(), 1);
    }
}
