//! Geometry of one named boundary edge: projection of a point onto it and
//! arc length along it (the contact pairs' mortar integration, Eq. 3.13,
//! measures overlaps of intervals in arc length).

use super::domain::{dist, Domain, Point};

/// Relative tolerance (of the master edge length) for a projection that
/// falls just past the master edge's ends.
pub const PROJECTION_RTOL: f64 = 1e-9;

/// The closest point of the named edge to `x`: (segment, t, point, outward
/// normal), or `None` if it falls past the edge's free ends.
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
pub fn project(domain: &Domain, edge: usize, x: Point) -> Option<(u32, f64, Point, Point)> {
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
    let (d, over, k, tc) = best?;
    let sg = segs[k];
    let vertex = foot(&sg, tc);
    let neighbour = corner(&segs, edge, k, tc);
    if over > PROJECTION_RTOL && neighbour.is_none() {
        // Past a free end of the edge.
        return None;
    }
    let normal = normal_at(&sg, neighbour, (vertex, x), d);
    Some((k as u32, tc, vertex, normal))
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

/// The closest point of the named edge to `x`, clamped to the edge's ends:
/// (segment, t).
pub fn project_clamped(domain: &Domain, edge: usize, x: Point) -> Option<(u32, f64)> {
    let mut best: Option<(f64, u32, f64)> = None;
    for (k, sg) in domain.segments().iter().enumerate() {
        if sg.edge != edge {
            continue;
        }
        let tc = sg.project(x).0.clamp(0.0, 1.0);
        let d = dist(x, sg.at(tc));
        if best.is_none_or(|b| d < b.0) {
            best = Some((d, k as u32, tc));
        }
    }
    best.map(|b| (b.1, b.2))
}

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
        }
    }

    /// Arc length at parameter `t` of segment `seg`.
    pub fn at(&self, seg: u32, t: f64) -> f64 {
        self.segs
            .iter()
            .find(|c| c.0 == seg)
            .map_or(f64::NAN, |c| c.1 + t * c.2)
    }

    /// Arc length of the closest point of the edge to `x`.
    pub fn of_point(&self, domain: &Domain, edge: usize, x: Point) -> f64 {
        project_clamped(domain, edge, x).map_or(f64::NAN, |(k, t)| self.at(k, t))
    }

    /// The signed arc from `a` to `b` (the short way round a closed loop).
    pub fn delta(&self, a: f64, b: f64) -> f64 {
        let d = b - a;
        match self.perimeter {
            Some(p) => d - p * (d / p).round(),
            None => d,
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
    }
}
