//! Nodes graded towards a point: the spacing function of a refinement zone
//! and the graded sector (disk, half or quarter cylinder) and rectangle
//! built with it.
//!
//! A graded rectangle is a tensor grid: its columns are equally spaced in
//! `int dx / h` along the row through the focus, its rows in `int dy / h`
//! along the column through it (the "bias" of a finite-element seed in
//! each direction). Cells in the focus's row far from it are `h_base`
//! long and `h_min` high; [`Refinement::rectangle_aspect`] is their ratio,
//! which the scene check bounds as for any grid.
//!
//! The spacing at `p` is `h(p) = min(h_base, h_min + growth |p - focus|)`:
//! `h_min` at the focus (e.g. the first contact point of a cylinder),
//! growing linearly with the distance (`growth = 0.25`: each spacing about
//! a quarter larger than the one before), up to the generator's base
//! spacing. A graded sector has rings at radii that are equally spaced in
//! `int dr / h` along the radius through the focus, and on each ring nodes
//! equally spaced in `int ds / h`: both the rings and the nodes on them
//! crowd towards the focus, where the cells are nearly square. The rings
//! are circles, so along the arc far from the focus they stay as close as
//! at the focus while the nodes on them spread: cells there are up to
//! `h_base / h_min` times longer than wide (a known limit of this layout;
//! an unstructured graded generator would not have it).

use super::domain::{Domain, Point};
use super::nodes::{rectangle_domain, sector_domain, NodeSet};
use crate::error::Error;
use std::f64::consts::PI;

/// Samples per ring or radius for the cumulative integrals.
const SAMPLES: usize = 4096;

/// A refinement zone: spacing `spacing` at `point`, growing by `growth`
/// per unit distance up to the base spacing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Refinement {
    /// The focus.
    pub point: Point,
    /// Spacing at the focus (`> 0`).
    pub spacing: f64,
    /// Spacing growth per unit distance from the focus (`> 0`).
    pub growth: f64,
}

impl Refinement {
    /// `h(p)` for a generator whose uniform spacing is `base`.
    pub fn spacing_at(&self, p: Point, base: f64) -> f64 {
        let d = (p[0] - self.point[0]).hypot(p[1] - self.point[1]);
        base.min(self.spacing + self.growth * d)
    }

    /// Nodes a graded sector of radius `r` and angular span `span` places
    /// ([`graded_sector`]), without placing them: what the resource guard
    /// counts before anything is built. The layout, not the area: rings
    /// spaced by `h` along the ray through the focus, and on each ring
    /// nodes spaced by `h` along it, so `1 + int dr / h(r, phi) * n(r)`
    /// with `n(r) = int r dtheta / h(r, theta)` (on a 400 x 400 grid). An
    /// area count `int dA / h^2` missed the rings that the focus's spacing
    /// packs where the nodes on them spread (Cattaneo-Mindlin's two graded
    /// half-disks: 8,468 counted, 18,200 placed).
    pub fn sector_node_estimate(&self, c: Point, r: f64, theta0: f64, span: f64, base: f64) -> f64 {
        let nr = 400;
        let full = (span - 2.0 * PI).abs() < 1e-12;
        let phi = focus_direction(c, self.point, theta0, theta0 + span, full);
        let at = |rad: f64, th: f64| [c[0] + rad * th.cos(), c[1] + rad * th.sin()];
        let mut n = 1.0;
        for i in 0..nr {
            let rad = r * (i as f64 + 0.5) / nr as f64;
            let rings = (r / nr as f64) / self.spacing_at(at(rad, phi), base);
            n += rings * self.ring_node_estimate(c, rad, theta0, span, base);
        }
        n
    }

    /// Nodes a graded sector places on its arc of radius `r` (the rim).
    pub fn sector_rim_estimate(&self, c: Point, r: f64, theta0: f64, span: f64, base: f64) -> f64 {
        self.ring_node_estimate(c, r, theta0, span, base)
    }

    /// Nodes on one ring of a graded sector: `int r dtheta / h`, at least
    /// 3 on a full circle, and the end node of an open arc.
    fn ring_node_estimate(&self, c: Point, rad: f64, theta0: f64, span: f64, base: f64) -> f64 {
        let nt = 400;
        let full = (span - 2.0 * PI).abs() < 1e-12;
        let mut intervals = 0.0;
        for j in 0..nt {
            let th = theta0 + span * (j as f64 + 0.5) / nt as f64;
            let p = [c[0] + rad * th.cos(), c[1] + rad * th.sin()];
            intervals += rad * (span / nt as f64) / self.spacing_at(p, base);
        }
        if full {
            intervals.max(3.0)
        } else {
            intervals.max(1.0) + 1.0
        }
    }
}

/// The direction from `c` towards the focus `point`, inside the span
/// `theta0 .. theta1` (outside it, the nearer end).
fn focus_direction(c: Point, point: Point, theta0: f64, theta1: f64, full: bool) -> f64 {
    let (fx, fy) = (point[0] - c[0], point[1] - c[1]);
    let mut phi = fy.atan2(fx);
    if !full {
        phi = theta0 + (phi - theta0).rem_euclid(2.0 * PI);
        if phi > theta1 {
            let (past_end, before_start) = (phi - theta1, theta0 + 2.0 * PI - phi);
            phi = if past_end <= before_start {
                theta1
            } else {
                theta0
            };
        }
    }
    phi
}

impl Refinement {
    /// `h` along the focus's row (`axis` 0) or column (`axis` 1): the
    /// spacing a graded rectangle's columns or rows follow.
    fn along(&self, axis: usize, base: f64) -> impl Fn(f64) -> f64 + '_ {
        move |t| {
            let mut p = self.point;
            p[axis] = t;
            self.spacing_at(p, base)
        }
    }

    /// The abscissae of a graded rectangle's columns, from `x0` to `x1`
    /// (`base`: the uniform grid's spacing along x).
    pub fn columns(&self, x0: f64, x1: f64, base: f64) -> Result<Vec<f64>, Error> {
        let focus = self.point[0];
        anchored(x0, x1, focus, 1, self.spacing, self.along(0, base))
    }

    /// The ordinates of its rows, from `y0` to `y1`.
    pub fn rows(&self, y0: f64, y1: f64, base: f64) -> Result<Vec<f64>, Error> {
        let focus = self.point[1];
        anchored(y0, y1, focus, 1, self.spacing, self.along(1, base))
    }

    /// How many columns [`Self::columns`] places, without placing them
    /// (for the resource guard; [`MAX_INTERVALS`] + 1 at most).
    pub fn column_count(&self, x0: f64, x1: f64, base: f64) -> usize {
        self.count(x0, x1, self.point[0], self.along(0, base))
    }

    /// How many rows [`Self::rows`] places.
    pub fn row_count(&self, y0: f64, y1: f64, base: f64) -> usize {
        self.count(y0, y1, self.point[1], self.along(1, base))
    }

    /// Points [`anchored`] places from `a` to `b` with spacing `h`.
    fn count(&self, a: f64, b: f64, focus: f64, h: impl Fn(f64) -> f64) -> usize {
        let pieces = pieces(a, b, focus, self.spacing);
        let interval_count: usize = pieces
            .windows(2)
            .map(|p| {
                let cum = cumulative(p[0], p[1], self.spacing, &h);
                intervals(cum.last().copied().unwrap_or(0.0), 1)
            })
            .sum();
        interval_count.min(MAX_INTERVALS) + 1
    }

    /// The largest ratio of a graded rectangle's cell sides: the base
    /// spacings over the smallest spacing of the other direction.
    pub fn rectangle_aspect(&self, base: [f64; 2]) -> f64 {
        let hx = self.spacing.min(base[0]);
        let hy = self.spacing.min(base[1]);
        (base[0] / hy).max(base[1] / hx)
    }
}

/// Most intervals along one graded axis: a count that reaches it is
/// refused (the resource guard refuses bodies of far fewer nodes).
pub const MAX_INTERVALS: usize = 1_000_000_000;

/// Most samples of the cumulative integral of `1 / h`.
const MAX_SAMPLES: usize = 1 << 20;

/// The midpoint sums of `int_a^t ds / h(s)` at `samples + 1` equally
/// spaced `t`: at least [`SAMPLES`], and 8 per `finest` (the smallest
/// spacing) up to [`MAX_SAMPLES`], so that the finest cells are resolved.
fn cumulative(a: f64, b: f64, finest: f64, h: impl Fn(f64) -> f64) -> Vec<f64> {
    let wanted = 8.0 * (b - a) / finest;
    let samples = if wanted.is_finite() {
        (wanted.ceil() as usize).clamp(SAMPLES, MAX_SAMPLES)
    } else {
        MAX_SAMPLES
    };
    let dt = (b - a) / samples as f64;
    let mut cum = Vec::with_capacity(samples + 1);
    cum.push(0.0);
    for k in 0..samples {
        let t = a + (k as f64 + 0.5) * dt;
        cum.push(cum[k] + dt / h(t));
    }
    cum
}

/// `max(round(total), min)`, saturated at [`MAX_INTERVALS`] (also for a
/// total that is not finite).
fn intervals(total: f64, min: usize) -> usize {
    if total.is_finite() && total < MAX_INTERVALS as f64 {
        (total.round() as usize).max(min)
    } else {
        MAX_INTERVALS
    }
}

/// The ends of the pieces that [`anchored`] grades one by one: `[a, b]`,
/// or `[a, focus, b]` when the focus lies inside by at least half the
/// finest spacing (nearer an end, that end is the node at the focus).
fn pieces(a: f64, b: f64, focus: f64, finest: f64) -> Vec<f64> {
    if focus - a >= 0.5 * finest && b - focus >= 0.5 * finest {
        vec![a, focus, b]
    } else {
        vec![a, b]
    }
}

/// As [`equidistributed`], with a node at `focus` when it lies inside
/// ([`pieces`]): each side graded on its own, as a finite-element seed
/// places a node at the point it is biased towards. So a refinement
/// towards a feature (a punch corner, the first contact point) has a node
/// on it, whatever the spacing, and the node nearest the feature does not
/// wander with the spacing. At least `min` intervals in all.
fn anchored(
    a: f64,
    b: f64,
    focus: f64,
    min: usize,
    finest: f64,
    h: impl Fn(f64) -> f64,
) -> Result<Vec<f64>, Error> {
    let ends = pieces(a, b, focus, finest);
    if ends.len() == 2 {
        return equidistributed(a, b, min, finest, h);
    }
    let mut out = equidistributed(a, focus, 1, finest, &h)?;
    let right = equidistributed(focus, b, 1, finest, &h)?;
    out.extend_from_slice(&right[1..]);
    if out.len() - 1 < min {
        return equidistributed(a, b, min, finest, h);
    }
    Ok(out)
}

/// `count + 1` abscissae from `a` to `b` equally spaced in `int dt / h(t)`,
/// with `count = max(round(int dt / h), min)` ([`cumulative`]; `finest`
/// is the smallest `h`). Refuses [`MAX_INTERVALS`] or more.
fn equidistributed(
    a: f64,
    b: f64,
    min: usize,
    finest: f64,
    h: impl Fn(f64) -> f64,
) -> Result<Vec<f64>, Error> {
    let cum = cumulative(a, b, finest, h);
    let samples = cum.len() - 1;
    let dt = (b - a) / samples as f64;
    let total = cum[samples];
    let count = intervals(total, min);
    if count >= MAX_INTERVALS {
        return Err(Error::geometry(format!(
            "refinement: {total:.3e} nodes along one direction (at most {MAX_INTERVALS})"
        )));
    }
    let mut out = Vec::with_capacity(count + 1);
    let mut k = 0;
    for i in 0..=count {
        let target = total * i as f64 / count as f64;
        while k + 1 < samples && cum[k + 1] < target {
            k += 1;
        }
        let w = ((target - cum[k]) / (cum[k + 1] - cum[k])).clamp(0.0, 1.0);
        out.push(a + (k as f64 + w) * dt);
    }
    out[0] = a;
    out[count] = b;
    Ok(out)
}

/// A sector around `c` of radius `r` from `theta0` to `theta1` (radians)
/// graded by `refine` from the base spacing `base` (the uniform
/// generator's `r / rings`). Edges as [`super::nodes::sector`].
pub fn graded_sector(
    c: Point,
    r: f64,
    theta0: f64,
    theta1: f64,
    base: f64,
    refine: &Refinement,
) -> Result<(Domain, NodeSet), Error> {
    let span = theta1 - theta0;
    if !(span > 0.0 && span <= 2.0 * PI + 1e-12) {
        return Err(Error::geometry("sector: need 0 < theta1 - theta0 <= 2 pi"));
    }
    if !(refine.spacing > 0.0 && refine.growth > 0.0 && base >= refine.spacing) {
        return Err(Error::geometry(
            "refinement: need 0 < spacing <= the base spacing and growth > 0",
        ));
    }
    let full = (span - 2.0 * PI).abs() < 1e-12;
    let at = |rad: f64, th: f64| [c[0] + rad * th.cos(), c[1] + rad * th.sin()];
    // The focus's direction, inside the span.
    let phi = focus_direction(c, refine.point, theta0, theta1, full);
    let radii = equidistributed(0.0, r, 1, refine.spacing, |rad| {
        refine.spacing_at(at(rad, phi), base)
    })?;
    let min = if full { 3 } else { 1 };
    let ring_angles = |rad: f64| {
        equidistributed(theta0, theta1, min, refine.spacing / rad, |th| {
            refine.spacing_at(at(rad, th), base) / rad
        })
    };
    // The boundary is the polygon through the outer ring's nodes, whose
    // chords lie inside the circle: an inner ring near the rim is drawn in
    // towards them, so that no node lies outside the domain.
    let rim = InscribedRim::new(&ring_angles(r)?, r);
    let mut points = vec![c];
    let mut outer = Vec::new();
    for (k, &rad) in radii.iter().enumerate().skip(1) {
        let angles = ring_angles(rad)?;
        let take = if full { angles.len() - 1 } else { angles.len() };
        for &th in &angles[..take] {
            let p = if k + 1 == radii.len() {
                at(r, th)
            } else {
                at(rim.radius(rad, th), th)
            };
            points.push(p);
            if k + 1 == radii.len() {
                outer.push(p);
            }
        }
    }
    Ok((
        sector_domain(c, outer, full)?,
        NodeSet {
            points,
            spacing: [base, base],
        },
    ))
}

/// The polygon through the rim nodes of a graded sector (at angles `a_i`
/// on radius `r`): its radius along a direction `th` is `r cos(d / 2) /
/// cos(th - m)` on the chord of angular width `d` and middle `m`. Inner
/// radii above the polygon's inscribed radius `r_in` are drawn in
/// smoothly, `rad (1 - (1 - rho / r) w)` with `w = (rad - r_in) / (r -
/// r_in)`: monotone along a ray (the sag `1 - rho / r` is small), on the
/// chord at `rad = r`, unchanged below `r_in`.
struct InscribedRim {
    angles: Vec<f64>,
    r: f64,
    r_in: f64,
}

impl InscribedRim {
    fn new(angles: &[f64], r: f64) -> Self {
        let widest = angles
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(0.0_f64, f64::max);
        Self {
            angles: angles.to_vec(),
            r,
            r_in: r * (widest / 2.0).cos(),
        }
    }

    /// The polygon's radius along `th`.
    fn chord_radius(&self, th: f64) -> f64 {
        let i = self
            .angles
            .partition_point(|&a| a <= th)
            .clamp(1, self.angles.len() - 1);
        let (a, b) = (self.angles[i - 1], self.angles[i]);
        self.r * ((b - a) / 2.0).cos() / (th - (a + b) / 2.0).cos()
    }

    fn radius(&self, rad: f64, th: f64) -> f64 {
        if rad <= self.r_in || self.r <= self.r_in {
            return rad;
        }
        let w = (rad - self.r_in) / (self.r - self.r_in);
        let sag = (1.0 - self.chord_radius(th) / self.r).max(0.0);
        rad * (1.0 - sag * w)
    }
}

/// The rectangle `[x0, x0 + w] x [y0, y0 + h]` graded by `refine` from the
/// base spacings `base` (the uniform grid's `w / (nx - 1)`, `h / (ny - 1)`).
/// Edges as [`super::nodes::rectangle`]; boundary nodes lie exactly on them.
pub fn graded_rectangle(
    [x0, y0]: Point,
    w: f64,
    h: f64,
    base: [f64; 2],
    refine: &Refinement,
) -> Result<(Domain, NodeSet), Error> {
    if !(refine.spacing > 0.0 && refine.growth > 0.0) {
        return Err(Error::geometry(
            "refinement: need spacing > 0 and growth > 0",
        ));
    }
    let xs = refine.columns(x0, x0 + w, base[0])?;
    let ys = refine.rows(y0, y0 + h, base[1])?;
    let points = ys
        .iter()
        .flat_map(|&y| xs.iter().map(move |&x| [x, y]))
        .collect();
    Ok((
        rectangle_domain(x0, y0, w, h)?,
        NodeSet {
            points,
            spacing: base,
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sector_estimate_follows_the_layout() {
        // Cattaneo-Mindlin's lower half-disk, Hertz's graded study, a full
        // disk and a quarter with the focus off its arc.
        let cases = [
            (
                [0.0, -1.0],
                1.0,
                0.0,
                PI,
                1.0 / 40.0,
                [0.0, 0.0],
                0.0015,
                0.05,
            ),
            (
                [0.0, 1.0],
                1.0,
                -PI,
                PI,
                1.0 / 16.0,
                [0.0, 0.0],
                0.00390625,
                0.1,
            ),
            ([0.0, 0.0], 2.0, 0.0, 2.0 * PI, 0.1, [0.0, -2.0], 0.01, 0.25),
            ([1.0, 1.0], 1.5, 0.0, 0.5 * PI, 0.1, [3.0, 1.0], 0.02, 0.5),
        ];
        for (c, r, t0, span, base, point, spacing, growth) in cases {
            let z = Refinement {
                point,
                spacing,
                growth,
            };
            let (_, nodes) = graded_sector(c, r, t0, t0 + span, base, &z).unwrap();
            let placed = nodes.points.len() as f64;
            let estimate = z.sector_node_estimate(c, r, t0, span, base);
            // Within the rounding of the ring count and of each ring's
            // (half a node per ring; a coarse sector has few rings).
            assert!(
                (estimate / placed - 1.0).abs() < 0.08,
                "{estimate} for {placed}"
            );
            let on_arc = nodes
                .points
                .iter()
                .filter(|p| ((p[0] - c[0]).hypot(p[1] - c[1]) - r).abs() < 1e-9 * r)
                .count() as f64;
            let rim_estimate = z.sector_rim_estimate(c, r, t0, span, base);
            assert!(
                (rim_estimate / on_arc - 1.0).abs() < 0.05,
                "{rim_estimate} for {on_arc}"
            );
        }
    }

    #[test]
    fn graded_nodes_crowd_towards_the_focus() {
        let refine = Refinement {
            point: [0.0, -1.0],
            spacing: 1.0 / 256.0,
            growth: 0.25,
        };
        let (_, set) = graded_sector([0.0, 0.0], 1.0, -PI / 2.0, 0.0, 1.0 / 16.0, &refine).unwrap();
        // The nearest neighbour of the node at the focus is about h_min away,
        // inside and far from it about the base spacing.
        let nearest = |p: Point| {
            set.points
                .iter()
                .filter(|q| **q != p)
                .map(|q| (q[0] - p[0]).hypot(q[1] - p[1]))
                .fold(f64::INFINITY, f64::min)
        };
        let focus = *set
            .points
            .iter()
            .min_by(|a, b| a[1].total_cmp(&b[1]))
            .unwrap();
        assert!((focus[1] + 1.0).abs() < 1e-12 && focus[0].abs() < 1e-12);
        let h0 = nearest(focus);
        assert!(h0 > 0.5 / 256.0 && h0 < 1.5 / 256.0, "{h0}");
        // Inside, far from the focus (the rings there are at the base
        // spacing; on the arc far from the focus they are not, see the
        // module docs).
        let far = *set
            .points
            .iter()
            .min_by(|a, b| {
                let d = |p: &&Point| (p[0] - 0.45).hypot(p[1] + 0.45);
                d(a).total_cmp(&d(b))
            })
            .unwrap();
        let hf = nearest(far);
        assert!(hf > 0.5 / 16.0 && hf < 1.5 / 16.0, "{hf}");
        let estimate =
            refine.sector_node_estimate([0.0, 0.0], 1.0, -PI / 2.0, PI / 2.0, 1.0 / 16.0);
        let n = set.points.len() as f64;
        assert!(
            estimate > 0.5 * n && estimate < 2.0 * n,
            "{estimate} vs {n}"
        );
    }
}

#[cfg(test)]
mod rectangle_tests {
    use super::*;

    #[test]
    fn a_graded_rectangle_is_a_tensor_grid_crowding_towards_the_focus() {
        // The block of Sec. 5.1 (4 x 4, base 0.2) graded towards its free
        // bottom corner (4, 0): spacing 0.02 there.
        let refine = Refinement {
            point: [4.0, 0.0],
            spacing: 0.02,
            growth: 0.25,
        };
        let base = [0.2, 0.2];
        let (domain, set) = graded_rectangle([0.0, 0.0], 4.0, 4.0, base, &refine).unwrap();
        let xs = refine.columns(0.0, 4.0, base[0]).unwrap();
        let ys = refine.rows(0.0, 4.0, base[1]).unwrap();
        assert_eq!(set.points.len(), xs.len() * ys.len());
        assert_eq!(xs.len(), refine.column_count(0.0, 4.0, base[0]));
        assert_eq!(ys.len(), refine.row_count(0.0, 4.0, base[1]));
        // Exact ends: the boundary nodes lie on the edges.
        assert_eq!((xs[0], *xs.last().unwrap()), (0.0, 4.0));
        assert_eq!((ys[0], *ys.last().unwrap()), (0.0, 4.0));
        assert!(set
            .points
            .iter()
            .all(|&p| domain.contains(p) || domain.boundary_distance(p) < 1e-12));
        // The spacing follows h: about 0.02 at the corner, the base far away.
        let n = xs.len();
        let near = xs[n - 1] - xs[n - 2];
        let far = xs[1] - xs[0];
        assert!(near > 0.5 * 0.02 && near < 1.5 * 0.02, "{near}");
        assert!((far - 0.2).abs() < 0.05, "{far}");
        assert!(xs.windows(2).all(|w| w[1] > w[0]));
        // Cells in the focus's row: 0.2 long, 0.02 high.
        assert!((refine.rectangle_aspect(base) - 10.0).abs() < 1e-12);
    }
}
