//! Node generators and the boundary map (which nodes lie on which segment).
//!
//! Every generator puts nodes on every vertex of the domain polygon, so that
//! each boundary segment carries at least its two end nodes: the boundary
//! trace of the RPIM interpolation (see `rpim::shape`) uses the nodes of one
//! segment only.

use super::domain::{
    circle_points, dist, Domain, Loop, Point, Segment, HOLE_EDGE, RECTANGLE_EDGES,
};
use crate::error::Error;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

/// Relative tolerance (times the domain diameter) for "a node lies on a segment".
pub const ON_BOUNDARY_RTOL: f64 = 1e-9;

/// Nodes of one body, with their domain.
#[derive(Debug, Clone)]
pub struct NodeSet {
    /// Node coordinates.
    pub points: Vec<Point>,
    /// Nominal spacing `(dx, dy)` of the generator, used by Eq. 5.1.
    pub spacing: [f64; 2],
}

/// Which nodes lie on which boundary segment.
#[derive(Debug, Clone)]
pub struct BoundaryMap {
    /// For every global segment, its nodes as `(t, node)` sorted by `t`.
    pub on_segment: Vec<Vec<(f64, u32)>>,
    /// For every node, the segments it lies on (empty for interior nodes,
    /// two for nodes on a polygon vertex).
    pub segments_of_node: Vec<Vec<u32>>,
}

impl BoundaryMap {
    /// Classifies the nodes against the domain's segments.
    pub fn new(domain: &Domain, nodes: &[Point]) -> Self {
        let segs = domain.segments();
        let (lo, hi) = domain.bbox();
        let tol = ON_BOUNDARY_RTOL * dist(lo, hi);
        let mut on_segment = vec![Vec::new(); segs.len()];
        let mut segments_of_node = vec![Vec::new(); nodes.len()];
        for (s, seg) in segs.iter().enumerate() {
            let slo = [seg.a[0].min(seg.b[0]) - tol, seg.a[1].min(seg.b[1]) - tol];
            let shi = [seg.a[0].max(seg.b[0]) + tol, seg.a[1].max(seg.b[1]) + tol];
            let len = seg.length();
            for (i, &p) in nodes.iter().enumerate() {
                if p[0] < slo[0] || p[0] > shi[0] || p[1] < slo[1] || p[1] > shi[1] {
                    continue;
                }
                let (t, off) = seg.project(p);
                if off <= tol && t >= -tol / len && t <= 1.0 + tol / len {
                    on_segment[s].push((t.clamp(0.0, 1.0), i as u32));
                    segments_of_node[i].push(s as u32);
                }
            }
            on_segment[s].sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        Self {
            on_segment,
            segments_of_node,
        }
    }

    /// Checks that every segment carries at least two nodes.
    pub fn check(&self, domain: &Domain) -> Result<(), Error> {
        let segs = domain.segments();
        for (s, list) in self.on_segment.iter().enumerate() {
            if list.len() < 2 {
                return Err(Error::geometry(format!(
                    "boundary segment {s} of edge '{}' ({:?} -> {:?}) carries {} node(s); \
                     every boundary segment needs at least 2 (put nodes on the polygon vertices)",
                    domain.edge_names[segs[s].edge],
                    segs[s].a,
                    segs[s].b,
                    list.len()
                )));
            }
        }
        Ok(())
    }

    /// Nodes lying on the named edge `edge` (sorted, unique).
    pub fn nodes_on_edge(&self, domain: &Domain, edge: usize) -> Vec<u32> {
        let segs = domain.segments();
        let mut v: Vec<u32> = segs
            .iter()
            .enumerate()
            .filter(|(_, s)| s.edge == edge)
            .flat_map(|(i, _)| self.on_segment[i].iter().map(|x| x.1))
            .collect();
        v.sort_unstable();
        v.dedup();
        v
    }
}

fn check_count(name: &str, n: usize, min: usize) -> Result<(), Error> {
    if n < min {
        return Err(Error::geometry(format!("{name} = {n} must be >= {min}")));
    }
    Ok(())
}

/// The domain `[x0, x0 + w] x [y0, y0 + h]`; edges `bottom`, `right`,
/// `top`, `left`.
pub(super) fn rectangle_domain(x0: f64, y0: f64, w: f64, h: f64) -> Result<Domain, Error> {
    Domain::from_named_segments(
        vec![[x0, y0], [x0 + w, y0], [x0 + w, y0 + h], [x0, y0 + h]],
        RECTANGLE_EDGES.to_vec(),
    )
}

/// Rectangle `[x0, x0 + w] x [y0, y0 + h]` with a regular `nx x ny` grid.
/// Edges: `bottom`, `right`, `top`, `left`.
pub fn rectangle(
    x0: f64,
    y0: f64,
    w: f64,
    h: f64,
    nx: usize,
    ny: usize,
) -> Result<(Domain, NodeSet), Error> {
    check_count("nx", nx, 2)?;
    check_count("ny", ny, 2)?;
    let domain = rectangle_domain(x0, y0, w, h)?;
    let dx = w / (nx - 1) as f64;
    let dy = h / (ny - 1) as f64;
    let mut points = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            // Exact end values so that boundary nodes lie exactly on the edges.
            let x = if i == nx - 1 {
                x0 + w
            } else {
                x0 + i as f64 * dx
            };
            let y = if j == ny - 1 {
                y0 + h
            } else {
                y0 + j as f64 * dy
            };
            points.push([x, y]);
        }
    }
    Ok((
        domain,
        NodeSet {
            points,
            spacing: [dx, dy],
        },
    ))
}

/// Disk, half-disk or any sector of radius `r` around `c`, from angle `theta0`
/// to `theta1` (radians, CCW), by `rings` concentric rings; the outer ring
/// carries `arc_nodes` nodes (spacing ~ arc length / (arc_nodes - 1)).
/// Edges: `arc`, and for a sector (span < 2 pi) also `start` (radius at
/// `theta0`) and `end` (radius at `theta1`).
pub fn sector(
    c: Point,
    r: f64,
    theta0: f64,
    theta1: f64,
    rings: usize,
    arc_nodes: usize,
) -> Result<(Domain, NodeSet), Error> {
    check_count("rings", rings, 1)?;
    check_count("arc_nodes", arc_nodes, 3)?;
    let span = theta1 - theta0;
    if !(span > 0.0 && span <= 2.0 * PI + 1e-12) {
        return Err(Error::geometry("sector: need 0 < theta1 - theta0 <= 2 pi"));
    }
    let full = (span - 2.0 * PI).abs() < 1e-12;
    let mut points = vec![c];
    let at = |rad: f64, th: f64| [c[0] + rad * th.cos(), c[1] + rad * th.sin()];
    let mut outer = Vec::new();
    for k in 1..=rings {
        let rk = r * k as f64 / rings as f64;
        let m = sector_ring_segments(full, rings, arc_nodes, k);
        let count = if full { m } else { m + 1 };
        for i in 0..count {
            let th = theta0 + span * i as f64 / m as f64;
            let p = if k == rings { at(r, th) } else { at(rk, th) };
            points.push(p);
            if k == rings {
                outer.push(p);
            }
        }
    }
    let h = r / rings as f64;
    Ok((
        sector_domain(c, outer, full)?,
        NodeSet {
            points,
            spacing: [h, h],
        },
    ))
}

/// Segments of ring `k` of `rings` in [`sector`]: the outer ring's
/// `arc_nodes` (less one for a sector) scaled by `k / rings`, at least 3
/// (disk) or 1 (sector).
fn sector_ring_segments(full: bool, rings: usize, arc_nodes: usize, k: usize) -> usize {
    let outer_segments = if full { arc_nodes } else { arc_nodes - 1 };
    ((outer_segments as f64 * k as f64 / rings as f64).round() as usize).max(if full {
        3
    } else {
        1
    })
}

/// The nodes [`sector`] makes (the centre and every ring's), counted
/// without making them.
pub fn sector_node_count(full: bool, rings: usize, arc_nodes: usize) -> u64 {
    let ring = |k| {
        let m = sector_ring_segments(full, rings, arc_nodes, k) as u64;
        if full {
            m
        } else {
            m + 1
        }
    };
    1 + (1..=rings).map(ring).sum::<u64>()
}

/// The domain of a sector around `c` whose arc runs through `outer` (from
/// `theta0` to `theta1`; all round for a full disk): edges `arc` and, for a
/// sector, `start` and `end`.
pub(super) fn sector_domain(c: Point, outer: Vec<Point>, full: bool) -> Result<Domain, Error> {
    if full {
        Domain::new(
            vec![Loop {
                edge_of_segment: vec![0; outer.len()],
                points: outer,
            }],
            vec!["arc".into()],
        )
    } else {
        let mut poly = vec![c];
        let mut edges = vec![1usize];
        edges.extend(std::iter::repeat_n(0, outer.len() - 1));
        edges.push(2);
        poly.extend(outer);
        Domain::new(
            vec![Loop {
                points: poly,
                edge_of_segment: edges,
            }],
            vec!["arc".into(), "start".into(), "end".into()],
        )
    }
}

/// Rectangle with a circular hole fully inside it: a regular `nx x ny` grid
/// with the nodes near the hole removed, plus `hole_nodes` nodes on the hole,
/// which are also the vertices of the hole polygon.
/// Edges: `bottom`, `right`, `top`, `left`, `hole`.
#[allow(clippy::too_many_arguments)]
pub fn plate_with_hole(
    x0: f64,
    y0: f64,
    w: f64,
    h: f64,
    nx: usize,
    ny: usize,
    centre: Point,
    radius: f64,
    hole_nodes: usize,
) -> Result<(Domain, NodeSet), Error> {
    check_count("hole_nodes", hole_nodes, 8)?;
    let (rect, grid) = rectangle(x0, y0, w, h, nx, ny)?;
    let hmax = grid.spacing[0].max(grid.spacing[1]);
    if radius.is_nan()
        || radius <= 0.0
        || centre[0] - radius < x0 + hmax
        || centre[0] + radius > x0 + w - hmax
        || centre[1] - radius < y0 + hmax
        || centre[1] + radius > y0 + h - hmax
    {
        return Err(Error::geometry(
            "plate_with_hole: the hole must lie inside the plate, at least one grid spacing from its edges",
        ));
    }
    let hole = circle_points(centre, radius, hole_nodes, 0.0, true);
    let arc_h = 2.0 * PI * radius / hole_nodes as f64;
    let keep = 0.5 * arc_h.max(grid.spacing[0].min(grid.spacing[1]));
    let mut points: Vec<Point> = grid
        .points
        .into_iter()
        .filter(|p| dist(*p, centre) > radius + keep)
        .collect();
    points.extend(hole.iter().copied());
    let outer = rect.loops[0].points.clone();
    let hole_names = vec![HOLE_EDGE; hole.len()];
    Ok((
        Domain::from_named_loops(vec![(outer, RECTANGLE_EDGES.to_vec()), (hole, hole_names)])?,
        NodeSet {
            points,
            spacing: grid.spacing,
        },
    ))
}

/// Quarter of a square plate `[0, side]^2` with a quarter hole of radius
/// `radius` at the origin (the Kirsch problem's model), by a mapped grid:
/// `arc_nodes` nodes on the hole (odd, so that the 45-degree ray ends in the
/// corner `(side, side)`), matched one to one with nodes spread evenly along
/// the right and top edges, and `radial_nodes` nodes on each ray, graded
/// towards the hole by `t^grading`. The hole polygon's vertices are the arc
/// nodes. Edges: `bottom` (y = 0), `right`, `top`, `left` (x = 0), `hole`.
pub fn quarter_plate_with_hole(
    side: f64,
    radius: f64,
    arc_nodes: usize,
    radial_nodes: usize,
    grading: f64,
) -> Result<(Domain, NodeSet), Error> {
    check_count("arc_nodes", arc_nodes, 3)?;
    check_count("radial_nodes", radial_nodes, 2)?;
    if arc_nodes.is_multiple_of(2) {
        return Err(Error::geometry(
            "quarter_plate_with_hole: arc_nodes must be odd",
        ));
    }
    if !(radius > 0.0 && radius < side && grading > 0.0) {
        return Err(Error::geometry(
            "quarter_plate_with_hole: need 0 < radius < side and grading > 0",
        ));
    }
    let m = arc_nodes - 1;
    let hole: Vec<Point> = (0..arc_nodes)
        .map(|i| {
            if i == 0 {
                return [radius, 0.0];
            }
            if i == m {
                return [0.0, radius];
            }
            let th = 0.5 * PI * i as f64 / m as f64;
            [radius * th.cos(), radius * th.sin()]
        })
        .collect();
    let outer: Vec<Point> = (0..arc_nodes)
        .map(|i| {
            let s = 2.0 * side * i as f64 / m as f64;
            if 2 * i == m {
                [side, side]
            } else if 2 * i < m {
                [side, s]
            } else {
                [2.0 * side - s, side]
            }
        })
        .collect();
    let mut points = Vec::with_capacity(arc_nodes * radial_nodes);
    for j in 0..radial_nodes {
        let t = (j as f64 / (radial_nodes - 1) as f64).powf(grading);
        for i in 0..arc_nodes {
            let (h, o) = (hole[i], outer[i]);
            points.push(if j == radial_nodes - 1 {
                o
            } else {
                let mut p = [h[0] + t * (o[0] - h[0]), h[1] + t * (o[1] - h[1])];
                // Exact zeros on the symmetry edges.
                if i == 0 {
                    p[1] = 0.0;
                }
                if i == m {
                    p[0] = 0.0;
                }
                p
            });
        }
    }
    let mut poly = vec![
        [radius, 0.0],
        [side, 0.0],
        [side, side],
        [0.0, side],
        [0.0, radius],
    ];
    let mut edges = RECTANGLE_EDGES.to_vec();
    for i in (1..m).rev() {
        poly.push(hole[i]);
    }
    edges.extend(std::iter::repeat_n(HOLE_EDGE, m));
    let domain = Domain::from_named_segments(poly, edges)?;
    let h = 0.5 * PI * radius / m as f64;
    Ok((
        domain,
        NodeSet {
            points,
            spacing: [h, h],
        },
    ))
}

/// Parses nodes from text: one `x y` (or `x,y`) pair per line, `#` comments.
pub fn parse_nodes(text: &str) -> Result<Vec<Point>, Error> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let v: Vec<&str> = line
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|s| !s.is_empty())
            .collect();
        let parse = |s: &str| s.parse::<f64>().ok().filter(|x| x.is_finite());
        match (
            v.len(),
            v.first().and_then(|s| parse(s)),
            v.get(1).and_then(|s| parse(s)),
        ) {
            (2, Some(x), Some(y)) => out.push([x, y]),
            _ => {
                return Err(Error::geometry(format!(
                    "node file line {}: expected two finite numbers 'x y'",
                    i + 1
                )))
            }
        }
    }
    Ok(out)
}

/// Eq. 5.1: `x' = x + dx r alpha_ir`, `y' = y + dy r' alpha_ir`, `r, r'`
/// uniform in [-1, 1] from a seeded ChaCha8 generator. Nodes on one segment
/// slide along it (staying between their neighbours on it); nodes on polygon
/// vertices stay; interior nodes stay inside, at least a quarter spacing from
/// the boundary (the shift is halved until they do).
pub fn irregularize(
    domain: &Domain,
    nodes: &mut NodeSet,
    alpha_ir: f64,
    seed: u64,
) -> Result<(), Error> {
    if !(0.0..0.5).contains(&alpha_ir) {
        return Err(Error::geometry("alpha_ir must be in [0, 0.5)"));
    }
    if alpha_ir == 0.0 {
        return Ok(());
    }
    let map = BoundaryMap::new(domain, &nodes.points);
    let segs: Vec<Segment> = domain.segments();
    let [dx, dy] = nodes.spacing;
    let margin = 0.25 * dx.min(dy);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let old = nodes.points.clone();
    for i in 0..old.len() {
        let rx: f64 = rng.random_range(-1.0..=1.0);
        let ry: f64 = rng.random_range(-1.0..=1.0);
        match map.segments_of_node[i].len() {
            0 => {
                let mut f = 1.0;
                for _ in 0..8 {
                    let p = [
                        old[i][0] + f * dx * rx * alpha_ir,
                        old[i][1] + f * dy * ry * alpha_ir,
                    ];
                    if domain.contains(p) && domain.boundary_distance(p) >= margin {
                        nodes.points[i] = p;
                        break;
                    }
                    f *= 0.5;
                }
            }
            1 => {
                let s = map.segments_of_node[i][0] as usize;
                let seg = segs[s];
                let len = seg.length();
                let tang = [(seg.b[0] - seg.a[0]) / len, (seg.b[1] - seg.a[1]) / len];
                let step = (dx * tang[0].abs() + dy * tang[1].abs()) * rx * alpha_ir / len;
                let list = &map.on_segment[s];
                let k = list
                    .iter()
                    .position(|x| x.1 as usize == i)
                    .expect("node listed on its segment");
                let t = list[k].0;
                let lo = if k > 0 {
                    t - 0.45 * (t - list[k - 1].0)
                } else {
                    t
                };
                let hi = if k + 1 < list.len() {
                    t + 0.45 * (list[k + 1].0 - t)
                } else {
                    t
                };
                nodes.points[i] = seg.at((t + step).clamp(lo, hi));
            }
            _ => {}
        }
    }
    Ok(())
}

/// Two nodes nearer to each other than this fraction of the distance to
/// their next neighbour are one node given twice (their shape functions
/// coincide and `K` is singular to round-off).
pub const COINCIDENT_RTOL: f64 = 1e-4;

/// The pair of nodes `(i, j)` whose distance `d1` is the smallest against
/// the distance `d2` from `i` to its next neighbour, when
/// `d1 < COINCIDENT_RTOL d2`: `(i, j, d1, d2)`.
pub fn coincident_nodes(points: &[Point]) -> Option<(usize, usize, f64, f64)> {
    use rstar::primitives::GeomWithData;
    let tree = rstar::RTree::bulk_load(
        points
            .iter()
            .enumerate()
            .map(|(i, p)| GeomWithData::new(*p, i))
            .collect(),
    );
    let mut worst: Option<(usize, usize, f64, f64)> = None;
    for (i, p) in points.iter().enumerate() {
        let near: Vec<(usize, f64)> = tree
            .nearest_neighbor_iter(p)
            .filter(|e| e.data != i)
            .take(2)
            .map(|e| (e.data, dist(*p, *e.geom())))
            .collect();
        if let [(j, d1), (_, d2)] = near[..] {
            if d1 < COINCIDENT_RTOL * d2 && worst.is_none_or(|w| d1 / d2 < w.2 / w.3) {
                worst = Some((i.min(j), i.max(j), d1, d2));
            }
        }
    }
    worst
}

#[cfg(test)]
mod tests {

    #[test]
    fn sector_node_count_is_what_sector_makes() {
        for (theta1, rings, arc) in [
            (2.0 * PI, 8, 48),
            (PI / 2.0, 64, 101),
            (PI, 3, 4),
            (0.3, 17, 5),
        ] {
            let (_, set) = sector([0.0, 0.0], 1.0, 0.0, theta1, rings, arc).unwrap();
            let full = (theta1 - 2.0 * PI).abs() < 1e-12;
            assert_eq!(sector_node_count(full, rings, arc), set.points.len() as u64);
        }
    }

    use super::*;

    #[test]
    fn generators_put_nodes_on_every_segment() {
        let cases = [
            rectangle(0.0, 0.0, 1.0, 2.0, 3, 4).unwrap(),
            sector([0.0, 0.0], 1.0, 0.0, 2.0 * PI, 3, 12).unwrap(),
            sector([0.0, 0.0], 1.0, 0.0, 0.5 * PI, 3, 5).unwrap(),
            plate_with_hole(0.0, 0.0, 2.0, 2.0, 9, 9, [1.0, 1.0], 0.4, 12).unwrap(),
            quarter_plate_with_hole(4.0, 1.0, 7, 5, 1.0).unwrap(),
        ];
        for (d, s) in &cases {
            BoundaryMap::new(d, &s.points).check(d).unwrap();
        }
    }

    #[test]
    fn irregular_boundary_nodes_stay_on_their_segments() {
        let (d, mut s) = rectangle(0.0, 0.0, 1.0, 1.0, 6, 6).unwrap();
        let before = BoundaryMap::new(&d, &s.points);
        irregularize(&d, &mut s, 0.45, 3).unwrap();
        let after = BoundaryMap::new(&d, &s.points);
        assert_eq!(before.segments_of_node, after.segments_of_node);
        assert_eq!(s.points[0], [0.0, 0.0], "corner stays");
        assert!(irregularize(&d, &mut s, 0.5, 0).is_err());
    }

    #[test]
    fn node_file_parsing() {
        assert_eq!(
            parse_nodes("# c\n0 1\n2,3 # t\n\n").unwrap(),
            vec![[0.0, 1.0], [2.0, 3.0]]
        );
        for bad in ["1", "1 2 3", "x y", "nan 1"] {
            assert!(parse_nodes(bad).is_err(), "{bad}");
        }
    }
}
