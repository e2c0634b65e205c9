//! Polygonal 2D domains with named boundary edges.
//!
//! A [`Domain`] is an outer loop (counter-clockwise) and any number of holes
//! (clockwise). Every straight segment of a loop belongs to one named edge;
//! boundary conditions, loads and contact refer to edges by name. Edge names
//! are interned once ([`Domain::from_named_loops`]): a loop stores an edge id
//! per segment and the domain the table of names.

use crate::error::Error;

/// Names of a rectangle's edges, in the order of its segments (from the
/// lower-left corner, counter-clockwise).
pub const RECTANGLE_EDGES: [&str; 4] = ["bottom", "right", "top", "left"];

/// Name of the edge of a circular hole in a plate.
pub const HOLE_EDGE: &str = "hole";

/// A 2D point.
pub type Point = [f64; 2];

/// One closed boundary loop: vertices in order, segment `i` joins vertex `i`
/// to vertex `i + 1` (cyclically) and belongs to edge `edge_of_segment[i]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Loop {
    /// Vertices; the loop closes implicitly.
    pub points: Vec<Point>,
    /// Index into [`Domain::edge_names`] for each segment.
    pub edge_of_segment: Vec<usize>,
}

/// A straight boundary segment, with its place in the domain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Start point (the domain's interior lies on its left).
    pub a: Point,
    /// End point.
    pub b: Point,
    /// Named edge it belongs to.
    pub edge: usize,
    /// Loop index (0 = outer).
    pub loop_index: usize,
}

impl Segment {
    /// Length of the segment.
    pub fn length(&self) -> f64 {
        dist(self.a, self.b)
    }
    /// Unit outward normal (the interior is on the left of a -> b).
    pub fn outward_normal(&self) -> Point {
        let l = self.length();
        [(self.b[1] - self.a[1]) / l, -(self.b[0] - self.a[0]) / l]
    }
    /// Point at parameter `t` in [0, 1].
    pub fn at(&self, t: f64) -> Point {
        [
            self.a[0] + t * (self.b[0] - self.a[0]),
            self.a[1] + t * (self.b[1] - self.a[1]),
        ]
    }
    /// Parameter of the orthogonal projection of `p` (not clamped) and the
    /// distance of `p` to the segment's line.
    pub fn project(&self, p: Point) -> (f64, f64) {
        let d = [self.b[0] - self.a[0], self.b[1] - self.a[1]];
        let l2 = d[0] * d[0] + d[1] * d[1];
        let w = [p[0] - self.a[0], p[1] - self.a[1]];
        let t = (w[0] * d[0] + w[1] * d[1]) / l2;
        let off = (d[0] * w[1] - d[1] * w[0]).abs() / l2.sqrt();
        (t, off)
    }
    /// Distance of `p` to the (closed) segment.
    pub fn distance(&self, p: Point) -> f64 {
        let (t, _) = self.project(p);
        dist(p, self.at(t.clamp(0.0, 1.0)))
    }
}

/// Where a point lies relative to a domain's boundary (cell points, shape
/// function evaluation points).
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

/// A polygonal domain with holes and named edges.
#[derive(Debug, Clone, PartialEq)]
pub struct Domain {
    /// `loops[0]` is the outer boundary (CCW); the others are holes (CW).
    pub loops: Vec<Loop>,
    /// Names of the boundary edges.
    pub edge_names: Vec<String>,
}

/// Euclidean distance.
pub fn dist(a: Point, b: Point) -> f64 {
    dist2(a, b).sqrt()
}

/// Squared Euclidean distance.
pub fn dist2(a: Point, b: Point) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)
}

/// Signed area of a closed polygon (positive if CCW).
pub fn signed_area(points: &[Point]) -> f64 {
    let n = points.len();
    let mut s = 0.0;
    for i in 0..n {
        let p = points[i];
        let q = points[(i + 1) % n];
        s += p[0] * q[1] - q[0] * p[1];
    }
    0.5 * s
}

impl Domain {
    /// The domain translated by `by`.
    pub fn translated(&self, by: Point) -> Domain {
        Domain {
            loops: self
                .loops
                .iter()
                .map(|l| Loop {
                    points: l
                        .points
                        .iter()
                        .map(|p| [p[0] + by[0], p[1] + by[1]])
                        .collect(),
                    edge_of_segment: l.edge_of_segment.clone(),
                })
                .collect(),
            edge_names: self.edge_names.clone(),
        }
    }

    /// Builds a domain and checks it: at least 3 vertices per loop, outer CCW,
    /// holes CW, every segment with a valid edge index, every edge used.
    pub fn new(loops: Vec<Loop>, edge_names: Vec<String>) -> Result<Self, Error> {
        if loops.is_empty() {
            return Err(Error::geometry("domain has no boundary loop"));
        }
        for (k, l) in loops.iter().enumerate() {
            if l.points.len() < 3 || l.points.len() != l.edge_of_segment.len() {
                return Err(Error::geometry(format!(
                    "loop {k}: needs >= 3 vertices and one edge per segment"
                )));
            }
            if l.points.iter().flatten().any(|c| !c.is_finite()) {
                return Err(Error::geometry(format!("loop {k}: non-finite vertex")));
            }
            let a = signed_area(&l.points);
            if (k == 0 && a <= 0.0) || (k > 0 && a >= 0.0) {
                return Err(Error::geometry(format!(
                    "loop {k}: orientation must be CCW for the outer loop and CW for holes"
                )));
            }
            if l.edge_of_segment.iter().any(|&e| e >= edge_names.len()) {
                return Err(Error::geometry(format!(
                    "loop {k}: edge index out of range"
                )));
            }
        }
        for (e, name) in edge_names.iter().enumerate() {
            if !loops.iter().any(|l| l.edge_of_segment.contains(&e)) {
                return Err(Error::geometry(format!("edge '{name}' has no segment")));
            }
        }
        Ok(Self { loops, edge_names })
    }

    /// Builds a domain from loops given as vertices and one edge name per
    /// segment (outer loop first). Names are interned in order of first
    /// appearance: the first name met gets edge id 0, and so on.
    pub fn from_named_loops<S: AsRef<str>>(
        loops: Vec<(Vec<Point>, Vec<S>)>,
    ) -> Result<Self, Error> {
        let mut names: Vec<String> = Vec::new();
        let mut intern = |name: &str| match names.iter().position(|n| n == name) {
            Some(i) => i,
            None => {
                names.push(name.to_string());
                names.len() - 1
            }
        };
        let loops = loops
            .into_iter()
            .map(|(points, segment_names)| Loop {
                points,
                edge_of_segment: segment_names.iter().map(|n| intern(n.as_ref())).collect(),
            })
            .collect();
        Self::new(loops, names)
    }

    /// [`Domain::from_named_loops`] for a domain without holes.
    pub fn from_named_segments<S: AsRef<str>>(
        points: Vec<Point>,
        segment_names: Vec<S>,
    ) -> Result<Self, Error> {
        Self::from_named_loops(vec![(points, segment_names)])
    }

    /// Area of the domain (outer minus holes).
    pub fn area(&self) -> f64 {
        self.loops.iter().map(|l| signed_area(&l.points)).sum()
    }

    /// All segments, loop by loop; the index is the global segment index used
    /// everywhere else.
    pub fn segments(&self) -> Vec<Segment> {
        let mut out = Vec::new();
        for (k, l) in self.loops.iter().enumerate() {
            let n = l.points.len();
            for i in 0..n {
                out.push(Segment {
                    a: l.points[i],
                    b: l.points[(i + 1) % n],
                    edge: l.edge_of_segment[i],
                    loop_index: k,
                });
            }
        }
        out
    }

    /// Index of the edge called `name`.
    pub fn edge_id(&self, name: &str) -> Option<usize> {
        self.edge_names.iter().position(|n| n == name)
    }

    /// Bounding box `(min, max)`.
    pub fn bbox(&self) -> (Point, Point) {
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        for p in self.loops.iter().flat_map(|l| l.points.iter()) {
            for d in 0..2 {
                lo[d] = lo[d].min(p[d]);
                hi[d] = hi[d].max(p[d]);
            }
        }
        (lo, hi)
    }

    /// Even-odd point-in-polygon test over all loops (boundary points may go
    /// either way; callers use a tolerance band).
    pub fn contains(&self, p: Point) -> bool {
        let mut inside = false;
        for l in &self.loops {
            let n = l.points.len();
            for i in 0..n {
                let a = l.points[i];
                let b = l.points[(i + 1) % n];
                if (a[1] > p[1]) != (b[1] > p[1]) {
                    let x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
                    if p[0] < x {
                        inside = !inside;
                    }
                }
            }
        }
        inside
    }

    /// Distance from `p` to the boundary.
    pub fn boundary_distance(&self, p: Point) -> f64 {
        self.segments()
            .iter()
            .map(|s| s.distance(p))
            .fold(f64::INFINITY, f64::min)
    }

    /// The loops as `Vec<Vec<[f64; 2]>>` (outer first), the form the clipping
    /// crate takes.
    pub fn contours(&self) -> Vec<Vec<Point>> {
        self.loops.iter().map(|l| l.points.clone()).collect()
    }
}

/// A polygon approximating a circle of radius `r` around `c` with `n`
/// vertices starting at angle `phase`, clockwise when `clockwise`.
pub fn circle_points(c: Point, r: f64, n: usize, phase: f64, clockwise: bool) -> Vec<Point> {
    (0..n)
        .map(|i| {
            let mut th = phase + 2.0 * std::f64::consts::PI * i as f64 / n as f64;
            if clockwise {
                th = phase - 2.0 * std::f64::consts::PI * i as f64 / n as f64;
            }
            [c[0] + r * th.cos(), c[1] + r * th.sin()]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square_with_hole() -> Domain {
        Domain::new(
            vec![
                Loop {
                    points: vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]],
                    edge_of_segment: vec![0, 0, 0, 0],
                },
                Loop {
                    points: vec![[0.5, 0.5], [0.5, 1.5], [1.5, 1.5], [1.5, 0.5]],
                    edge_of_segment: vec![1, 1, 1, 1],
                },
            ],
            vec!["outer".into(), "hole".into()],
        )
        .unwrap()
    }

    #[test]
    fn area_contains_and_segments() {
        let d = square_with_hole();
        assert_eq!(d.area(), 3.0);
        // (point, inside?): plate, hole, outside
        for (p, want) in [
            ([0.25, 0.25], true),
            ([1.0, 1.0], false),
            ([2.5, 1.0], false),
            ([1.75, 1.0], true),
        ] {
            assert_eq!(d.contains(p), want, "{p:?}");
        }
        let s = d.segments();
        assert_eq!(s.len(), 8);
        // Outward normals: bottom of the plate points down, the hole's
        // first segment (x = 0.5, going up) points into the hole (+x).
        assert_eq!(s[0].outward_normal(), [0.0, -1.0]);
        assert_eq!(s[4].outward_normal(), [1.0, 0.0]);
        assert_eq!(d.edge_id("hole"), Some(1));
        assert!((d.boundary_distance([1.0, 0.25]) - 0.25).abs() < 1e-15);
    }

    #[test]
    fn bad_domains_are_errors() {
        // (loops, why it is wrong)
        let cw = Loop {
            points: vec![[0.0, 0.0], [0.0, 1.0], [1.0, 1.0]],
            edge_of_segment: vec![0; 3],
        };
        let ccw = Loop {
            points: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]],
            edge_of_segment: vec![0; 3],
        };
        let two = Loop {
            points: vec![[0.0, 0.0], [1.0, 0.0]],
            edge_of_segment: vec![0; 2],
        };
        let nan = Loop {
            points: vec![[0.0, 0.0], [f64::NAN, 0.0], [1.0, 1.0]],
            edge_of_segment: vec![0; 3],
        };
        for (loops, why) in [
            (vec![cw], "outer loop clockwise"),
            (vec![ccw.clone(), ccw.clone()], "hole counter-clockwise"),
            (vec![two], "two vertices"),
            (vec![nan], "NaN vertex"),
            (vec![], "no loop"),
        ] {
            assert!(Domain::new(loops, vec!["e".into()]).is_err(), "{why}");
        }
        assert!(
            Domain::new(vec![ccw], vec!["e".into(), "unused".into()]).is_err(),
            "unused edge name"
        );
    }
}
