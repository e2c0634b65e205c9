//! The geometric check of every result: nothing passes through anything,
//! judged from the displacements alone, without the contact pairs.
//!
//! Each deformable body's boundary is sampled once, in loop order: its
//! boundary nodes (RPIM is Kronecker there, so the node moves by its nodal
//! value), the polygon vertices, and the midpoint between each two
//! neighbouring samples, where the boundary moves by the RPIM interpolation
//! `x + sum_j N_j(x) u_j` (Eq. 2.4). A rigid body's outline is its polygon
//! moved by the prescribed translations, its edges sampled at the finest
//! deformable boundary spacing. After a step every sample of a body is
//! tested against the deformed polygon of every other body whose bounding
//! box it can reach (even-odd rule, holes included); the depth of a sample
//! inside another body is its distance to that body's deformed boundary.
//!
//! The check passes when the deepest sample is within [`OVERLAP_RTOL`] of
//! the deformation scale (the largest displacement of a deformable body's
//! node relative to the body's mean displacement: a scale that rigid-body
//! travel does not change) plus round-off of the coordinates. The pairs
//! close the gap at their own points (tributary means, or the nodes); the
//! boundary between them can sink by the discretisation error, `O(h^2)` of
//! the deformed surface's curvature, which the tolerance admits; an unpaired
//! stretch of boundary that sinks as deep as the bodies deform does not
//! pass.

use crate::error::Error;
use crate::geometry::{Domain, Point};
use crate::model::BodyModel;

/// A sample may lie this far inside another body relative to the
/// deformation scale ...
pub const OVERLAP_RTOL: f64 = 0.1;
/// ... and relative to the local spacing of the boundary samples (the
/// larger of the penetrating sample's and the penetrated segment's), the
/// smaller of the two bars applying.
pub const SPACING_RTOL: f64 = 0.05;
/// On a curved boundary a pair closes the gap on average over its
/// tributary (or at its node), and the boundary between sags by the
/// curvature: a sample may also lie `CURVATURE_RTOL h theta` deep, `theta`
/// the angle the boundary turns over one spacing `h` either side of it
/// (`h^2 / (24 R)` is the mean-to-node sag of a tributary on a circle of
/// radius `R`, `h theta / 48`). Only where the boundary is smooth (`theta`
/// below [`SMOOTH_TURN`]): a corner gets no such allowance. The sample's
/// allowance and the penetrated outline's add: two curved outlines that
/// conform (a pin's polygon in a hole's of another count, the hole's nodes
/// closed onto the pin's chords) overlap by the sag of the pin's chord
/// under the hole's nodes plus the sag of the hole's chord over the pin's
/// vertex (96 hole nodes on 64 pin nodes pulled by 0.01: 2.5e-3, against
/// 1.8e-3 and 0.8e-3).
pub const CURVATURE_RTOL: f64 = 1.0 / 8.0;
/// A turn above this (radians, over two spacings) is a corner.
const SMOOTH_TURN: f64 = 0.5;
/// Round-off of the coordinates: relative to the scene's length plus the
/// largest displacement.
pub const COORDINATE_RTOL: f64 = 1e-10;
/// At most this many samples per rigid segment.
const MAX_RIGID_SAMPLES: usize = 100_000;

/// A point of a boundary and how it moves: `x + sum_k n_k u(nodes_k)`
/// (no nodes: it does not deform).
#[derive(Debug, Clone)]
struct Sample {
    x: Point,
    nodes: Vec<u32>,
    n: Vec<f64>,
}

/// A body's boundary as samples, loop by loop in loop order.
#[derive(Debug, Clone)]
pub struct BoundarySamples {
    /// The body's name, for messages.
    pub name: String,
    /// Whether it is rigid.
    pub rigid: bool,
    loops: Vec<Vec<Sample>>,
}

/// The samples of a body at its current position.
#[derive(Debug, Clone)]
pub struct DeformedOutline {
    loops: Vec<Vec<Point>>,
    /// Per point, the curvature allowance of the reference boundary there.
    sag: Vec<Vec<f64>>,
    /// Per point, the reference length of the segment to the next one.
    spacing: Vec<Vec<f64>>,
    lo: Point,
    hi: Point,
    /// The segments by cell, for outlines of at least
    /// [`grid::MIN_GRID_SEGMENTS`] segments.
    grid: Option<SegmentGrid>,
}

impl BoundarySamples {
    /// A deformable body's boundary: nodes, vertices and midpoints.
    pub fn deformable(body: &BodyModel) -> Result<Self, Error> {
        let segments = body.domain.segments();
        let mut loops: Vec<Vec<Sample>> = vec![Vec::new(); body.domain.loops.len()];
        let on_node = |k: u32| Sample {
            x: body.nodes[k as usize],
            nodes: vec![k],
            n: vec![1.0],
        };
        let interpolated = |x: Point| -> Result<Sample, Error> {
            let s = body.shape_at(x)?;
            Ok(Sample {
                x,
                nodes: s.nodes,
                n: s.n,
            })
        };
        for (s, seg) in segments.iter().enumerate() {
            let on = &body.boundary.on_segment[s];
            let out = &mut loops[seg.loop_index];
            // The vertex at t = 0: a node when one sits there.
            match on.first() {
                Some(&(t, k)) if t <= 1e-12 => out.push(on_node(k)),
                _ => out.push(interpolated(seg.a)?),
            }
            for &(_, k) in on.iter().filter(|(t, _)| *t > 1e-12 && *t < 1.0 - 1e-12) {
                out.push(on_node(k));
            }
        }
        // Midpoints between neighbouring samples, through the RPIM field.
        let mut refined = Vec::with_capacity(loops.len());
        for l in loops {
            let mut r = Vec::with_capacity(2 * l.len());
            for i in 0..l.len() {
                let (a, b) = (l[i].x, l[(i + 1) % l.len()].x);
                r.push(l[i].clone());
                r.push(interpolated([(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0])?);
            }
            refined.push(r);
        }
        Ok(Self {
            name: body.name.clone(),
            rigid: false,
            loops: refined,
        })
    }

    /// A rigid body's outline, its segments cut into pieces of at most
    /// `spacing`.
    pub fn rigid(name: &str, domain: &Domain, spacing: f64) -> Self {
        let loops = domain
            .loops
            .iter()
            .map(|l| {
                let mut out = Vec::new();
                for i in 0..l.points.len() {
                    let (a, b) = (l.points[i], l.points[(i + 1) % l.points.len()]);
                    let len = (b[0] - a[0]).hypot(b[1] - a[1]);
                    let pieces = ((len / spacing).ceil() as usize).clamp(1, MAX_RIGID_SAMPLES);
                    for j in 0..pieces {
                        let t = j as f64 / pieces as f64;
                        out.push(Sample {
                            x: [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])],
                            nodes: Vec::new(),
                            n: Vec::new(),
                        });
                    }
                }
                out
            })
            .collect();
        Self {
            name: name.to_string(),
            rigid: true,
            loops,
        }
    }

    /// The smallest distance between neighbouring samples.
    pub fn min_spacing(&self) -> f64 {
        let mut h = f64::INFINITY;
        for l in &self.loops {
            for i in 0..l.len() {
                let (a, b) = (l[i].x, l[(i + 1) % l.len()].x);
                let d = (b[0] - a[0]).hypot(b[1] - a[1]);
                if d > 0.0 {
                    h = h.min(d);
                }
            }
        }
        h
    }

    /// The outline moved by the body's displacements `u` (2 per node) or,
    /// for a rigid body, by the translation `shift`.
    pub fn deformed(&self, u: &[f64], shift: Point) -> DeformedOutline {
        self.deformed_with(u, &|_| shift)
    }

    /// The outline where it is in the reference geometry.
    fn reference_outline(&self) -> DeformedOutline {
        let nodes = self
            .loops
            .iter()
            .flatten()
            .flat_map(|s| s.nodes.iter())
            .max()
            .map_or(0, |&k| k as usize + 1);
        self.deformed(&vec![0.0; 2 * nodes], [0.0; 2])
    }

    /// The outline moved by `u` and by the rigid displacement `rigid(x)`
    /// of each of its points `x`.
    pub fn deformed_with(&self, u: &[f64], rigid: &dyn Fn(Point) -> Point) -> DeformedOutline {
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        let spacing = self
            .loops
            .iter()
            .map(|l| {
                (0..l.len())
                    .map(|i| {
                        let (a, b) = (l[i].x, l[(i + 1) % l.len()].x);
                        (b[0] - a[0]).hypot(b[1] - a[1])
                    })
                    .collect()
            })
            .collect();
        let loops: Vec<Vec<Point>> = self
            .loops
            .iter()
            .map(|l| {
                l.iter()
                    .map(|s| {
                        let shift = rigid(s.x);
                        let mut p = [s.x[0] + shift[0], s.x[1] + shift[1]];
                        for (&k, &nk) in s.nodes.iter().zip(&s.n) {
                            p[0] += nk * u[2 * k as usize];
                            p[1] += nk * u[2 * k as usize + 1];
                        }
                        for d in 0..2 {
                            lo[d] = lo[d].min(p[d]);
                            hi[d] = hi[d].max(p[d]);
                        }
                        p
                    })
                    .collect()
            })
            .collect();
        let count: usize = loops.iter().map(Vec::len).sum();
        let grid = (count >= grid::MIN_GRID_SEGMENTS).then(|| SegmentGrid::new(&loops, lo, hi));
        DeformedOutline {
            loops,
            sag: self.loops.iter().map(|l| curvature_sag(l)).collect(),
            spacing,
            lo,
            hi,
            grid,
        }
    }
}

impl DeformedOutline {
    /// Whether `p` lies inside (even-odd rule over every loop).
    fn contains(&self, p: Point) -> bool {
        match &self.grid {
            Some(grid) => grid.contains(&self.loops, p),
            None => contains_by_loops(&self.loops, p),
        }
    }

    /// The point of the outline (its chords) nearest `p`, the first in
    /// loop order among equals.
    fn nearest_point(&self, p: Point) -> Point {
        let (d2, li, i) = match &self.grid {
            Some(grid) => grid.nearest(&self.loops, p, segment_distance2),
            None => nearest_by_loops(&self.loops, p),
        };
        if !d2.is_finite() {
            return p;
        }
        let l = &self.loops[li];
        closest_on_segment(l[i], l[(i + 1) % l.len()], p)
    }

    /// The distance from `p` to the outline, the reference length of the
    /// nearest segment, the curvature allowance at its start and the
    /// segment (loop, index).
    fn distance(&self, p: Point) -> (f64, f64, f64, (usize, usize)) {
        let (d2, li, i) = match &self.grid {
            Some(grid) => grid.nearest(&self.loops, p, segment_distance2),
            None => nearest_by_loops(&self.loops, p),
        };
        if !d2.is_finite() {
            return (d2, 0.0, 0.0, (0, 0));
        }
        let sl = &self.sag[li];
        let sag = sl[i].max(sl[(i + 1) % sl.len()]);
        (d2.sqrt(), self.spacing[li][i], sag, (li, i))
    }

    /// The mean reference length of the two segments at point `i` of loop
    /// `l`.
    fn spacing_at(&self, l: usize, i: usize) -> f64 {
        let s = &self.spacing[l];
        (s[i] + s[(i + s.len() - 1) % s.len()]) / 2.0
    }

    fn reaches(&self, p: Point) -> bool {
        p[0] >= self.lo[0] && p[0] <= self.hi[0] && p[1] >= self.lo[1] && p[1] <= self.hi[1]
    }
}

/// Per sample of a loop, the curvature allowance `CURVATURE_RTOL h theta`
/// of the reference boundary (zero at corners and on straight stretches).
fn curvature_sag(l: &[Sample]) -> Vec<f64> {
    let n = l.len();
    (0..n)
        .map(|i| {
            if n < 5 {
                return 0.0;
            }
            // Samples alternate nodes and midpoints: two samples are one
            // spacing.
            let (a, c, b) = (l[(i + n - 2) % n].x, l[i].x, l[(i + 2) % n].x);
            let (u, v) = ([c[0] - a[0], c[1] - a[1]], [b[0] - c[0], b[1] - c[1]]);
            let (lu, lv) = (u[0].hypot(u[1]), v[0].hypot(v[1]));
            if lu == 0.0 || lv == 0.0 {
                return 0.0;
            }
            let turn = (u[0] * v[1] - u[1] * v[0])
                .atan2(u[0] * v[0] + u[1] * v[1])
                .abs();
            if turn > SMOOTH_TURN {
                0.0
            } else {
                CURVATURE_RTOL * (lu + lv) / 2.0 * turn
            }
        })
        .collect()
}

/// The worst sample of one body inside another.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Overlap {
    /// Its depth over its bar.
    pub ratio: f64,
    /// `boundary point (x, y) of body 'a' lies d inside body 'b' (bar b)`.
    pub at: Option<String>,
}

/// The deformed position of a reference point of a deformable body (its
/// index among the bodies), through the RPIM interpolation; `None` where it
/// cannot be evaluated.
pub type DeformedAt<'a> = dyn Fn(usize, Point) -> Option<Point> + 'a;

/// A depth over this fraction of its bar is measured again on the RPIM
/// surface ([`refined_depth`]).
const REFINE_FRACTION: f64 = 0.25;
/// Pieces per sample interval of the RPIM surface in [`refined_depth`].
const REFINE_PIECES: usize = 16;

/// The depth of `p` inside body `b` measured on its RPIM surface rather
/// than on the chords between its samples: the three sample intervals
/// around the nearest one, `near`, each cut into [`REFINE_PIECES`] pieces
/// whose ends are moved by the interpolated displacements. Where the
/// deformed surface turns sharply between two samples (beside the corner
/// of a rigid punch, where it rises as the square root of the distance)
/// the chord lies below it by more than the pairs can control; the surface
/// itself is what the bodies share. Inside when `p` is on the interior
/// side (the left, loops run with the interior on their left) of the
/// nearest piece; 0 when outside. `INFINITY` when the surface cannot be
/// evaluated (the chords' depth stands).
fn refined_depth(
    bb: &BoundarySamples,
    b: usize,
    near: (usize, usize),
    p: Point,
    deformed_at: &DeformedAt<'_>,
) -> f64 {
    match refined_distance(bb, b, near, p, deformed_at) {
        (d, true) => d,
        _ => 0.0,
    }
}

/// The distance from `p` to body `b`'s RPIM surface around the sample
/// interval `near` ([`refined_depth`]) and whether `p` is on its interior
/// side; `INFINITY` when the surface cannot be evaluated.
fn refined_distance(
    bb: &BoundarySamples,
    b: usize,
    (l, i): (usize, usize),
    p: Point,
    deformed_at: &DeformedAt<'_>,
) -> (f64, bool) {
    let ring = &bb.loops[l];
    let n = ring.len();
    let mut best = (f64::INFINITY, true);
    for j in [i + n - 1, i, i + 1] {
        let (xa, xb) = (ring[j % n].x, ring[(j + 1) % n].x);
        let mut prev: Option<Point> = None;
        for k in 0..=REFINE_PIECES {
            let f = k as f64 / REFINE_PIECES as f64;
            let x = [xa[0] + f * (xb[0] - xa[0]), xa[1] + f * (xb[1] - xa[1])];
            let Some(y) = deformed_at(b, x) else {
                return (f64::INFINITY, true);
            };
            if let Some(a) = prev {
                let q = closest_on_segment(a, y, p);
                let d = (q[0] - p[0]).hypot(q[1] - p[1]);
                if d < best.0 {
                    let (ex, ey) = (y[0] - a[0], y[1] - a[1]);
                    best = (d, ex * (p[1] - a[1]) - ey * (p[0] - a[0]) > 0.0);
                }
            }
            prev = Some(y);
        }
    }
    best
}

/// The sample of any body inside any other whose depth is the largest
/// against its bar: `min(deformation_bar, SPACING_RTOL h) + floor`, `h`
/// the local spacing. Two rigid bodies are not compared (their motions are
/// prescribed).
pub fn worst_overlap(
    bodies: &[BoundarySamples],
    outlines: &[DeformedOutline],
    (deformation_bar, floor): (f64, f64),
    deformed_at: &DeformedAt<'_>,
) -> Overlap {
    let mut worst = Overlap::default();
    for (a, (ba, oa)) in bodies.iter().zip(outlines).enumerate() {
        for (b, (bb, ob)) in bodies.iter().zip(outlines).enumerate() {
            if a == b || (ba.rigid && bb.rigid) {
                continue;
            }
            for (l, pts) in oa.loops.iter().enumerate() {
                for (i, &p) in pts.iter().enumerate() {
                    if !ob.reaches(p) || !ob.contains(p) {
                        continue;
                    }
                    let (mut depth, h_b, sag_b, near) = ob.distance(p);
                    let h = oa.spacing_at(l, i).max(h_b);
                    // Both outlines are chords of their curves: where two
                    // curved boundaries conform, a vertex of one meets the
                    // chord of the other, and both sags add.
                    let sag = oa.sag[l][i] + sag_b;
                    let bar = deformation_bar.min(SPACING_RTOL * h) + sag + floor;
                    if !bb.rigid && depth > REFINE_FRACTION * bar {
                        let surface = refined_depth(bb, b, near, p, deformed_at);
                        if surface.is_finite() {
                            depth = surface;
                        }
                    }
                    if depth / bar > worst.ratio {
                        let x = ba.loops[l][i].x;
                        worst = Overlap {
                            ratio: depth / bar,
                            at: Some(format!(
                                "the boundary point of body '{}' at ({:.6}, {:.6}) (reference \
                                 ({:.6}, {:.6})) lies {depth:.3e} inside body '{}' (bar {bar:.3e})",
                                ba.name, p[0], p[1], x[0], x[1], bb.name
                            )),
                        };
                    }
                }
            }
        }
    }
    worst
}

/// A pair's slave point that carries compression, for [`worst_loaded_gap`].
#[derive(Debug, Clone)]
pub struct LoadedPoint {
    /// The slave body (index among the deformable bodies).
    pub slave: usize,
    /// The other body (index among all bodies: deformable, then rigid).
    pub master: usize,
    /// The point in the slave's reference geometry.
    pub x: Point,
    /// `interface 'base' pair 3`, for the message.
    pub label: String,
}

/// Pairs carrying compression below this fraction of the step's largest
/// are not asked to touch (the edge of a contact zone, where the pressure
/// falls to zero).
pub const LOADED_FRACTION: f64 = 1e-3;

/// The loaded pair whose slave point, where the displacements put it, is
/// farthest from the other body's deformed outline (outside it), over the
/// overlap check's bar there: a pair that carries compression must touch,
/// whatever its rows say. It does not use the pairs' rows: a pair built
/// on a master that is not where the motions put it (a rotation's lever
/// arm left out of detection, a review of 2026-12-25: closed pairs 0.04
/// from the disk they were said to press) is found here.
pub fn worst_loaded_gap(
    bodies: &[BoundarySamples],
    outlines: &[DeformedOutline],
    (deformation_bar, floor): (f64, f64),
    loaded: &[LoadedPoint],
    deformed_at: &DeformedAt<'_>,
) -> Overlap {
    let mut worst = Overlap::default();
    // The slaves' reference outlines (with their grids), built once each.
    let mut reference: Vec<Option<DeformedOutline>> = vec![None; bodies.len()];
    for lp in loaded {
        let (Some(ob), Some(bb)) = (outlines.get(lp.master), bodies.get(lp.master)) else {
            continue;
        };
        // A tributary pair's point is its tributary's centroid, off a
        // curved slave surface by its sag: the surface point nearest it is
        // the slave's.
        let x = match (bodies.get(lp.slave), reference.get_mut(lp.slave)) {
            (Some(sb), Some(slot)) => slot
                .get_or_insert_with(|| sb.reference_outline())
                .nearest_point(lp.x),
            _ => lp.x,
        };
        let Some(p) = deformed_at(lp.slave, x) else {
            continue;
        };
        if ob.contains(p) {
            continue;
        }
        let (mut gap, h, sag, near) = ob.distance(p);
        let bar = deformation_bar.min(SPACING_RTOL * h) + sag + floor;
        if !bb.rigid && gap > REFINE_FRACTION * bar {
            let (surface, inside) = refined_distance(bb, lp.master, near, p, deformed_at);
            if surface.is_finite() {
                gap = if inside { 0.0 } else { surface };
            }
        }
        if gap / bar > worst.ratio {
            worst = Overlap {
                ratio: gap / bar,
                at: Some(format!(
                    "{} (slave point ({:.6}, {:.6}), reference ({:.6}, {:.6})) carries \
                     compression {gap:.3e} away from body '{}' (bar {bar:.3e})",
                    lp.label, p[0], p[1], x[0], x[1], bb.name
                )),
            };
        }
    }
    worst
}

/// Whether `p` lies inside `loops` (even-odd rule, a ray towards `+x`),
/// over every segment.
fn contains_by_loops(loops: &[Vec<Point>], p: Point) -> bool {
    let mut inside = false;
    for l in loops {
        for i in 0..l.len() {
            let (a, b) = (l[i], l[(i + 1) % l.len()]);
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

/// The nearest segment to `p` as `(squared distance, loop, index)`, the
/// first in loop order among equals, over every segment.
fn nearest_by_loops(loops: &[Vec<Point>], p: Point) -> (f64, usize, usize) {
    let mut best = (f64::INFINITY, 0, 0);
    for (li, l) in loops.iter().enumerate() {
        for i in 0..l.len() {
            let d2 = segment_distance2(l[i], l[(i + 1) % l.len()], p);
            if d2 < best.0 {
                best = (d2, li, i);
            }
        }
    }
    best
}

/// The point of the segment `a b` nearest `p`.
fn closest_on_segment(a: Point, b: Point, p: Point) -> Point {
    let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
    let len2 = ex * ex + ey * ey;
    let t = if len2 > 0.0 {
        (((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    [a[0] + t * ex, a[1] + t * ey]
}

/// The squared distance from `p` to the segment `a b`.
fn segment_distance2(a: Point, b: Point, p: Point) -> f64 {
    let q = closest_on_segment(a, b, p);
    let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
    dx * dx + dy * dy
}

mod grid;
use grid::SegmentGrid;
mod scene;
pub use scene::{rigid_displacement, SceneOutlines};

#[cfg(test)]
mod tests;
