//! The scene's outlines ([`SceneOutlines`]): every body's boundary
//! samples, where the rigid bodies have been moved, and the check of one
//! step's displacements against them.

use super::{worst_overlap, BoundarySamples, DeformedOutline, COORDINATE_RTOL, OVERLAP_RTOL};
use crate::error::Error;
use crate::geometry::Point;
use crate::model::BodyModel;
use crate::scene::{BuiltBody, Problem, RigidMove};
use crate::simulation::verify::{CheckScales, Worst};

/// Where the rigid bodies are ([`SceneOutlines::rigid_placement`]).
#[derive(Debug, Clone)]
pub struct RigidPlacement {
    /// Their translations so far (scene order).
    pub shift: Vec<Point>,
    /// Their small rotations so far and their reference points.
    rotation: Vec<(f64, Point)>,
}

impl RigidPlacement {
    /// The rotations so far (scene order).
    pub fn rotation(&self) -> Vec<f64> {
        self.rotation.iter().map(|r| r.0).collect()
    }
}

/// Every body of a scene as boundary samples, the rigid ones with their
/// translations so far.
pub struct SceneOutlines {
    samples: Vec<BoundarySamples>,
    rigid_shift: Vec<Point>,
    /// The rigid bodies' small rotations so far and their reference points.
    rigid_rotation: Vec<(f64, Point)>,
}

impl SceneOutlines {
    /// The deformable bodies (in order) then the rigid ones.
    pub fn new(problem: &Problem, built: &[BuiltBody]) -> Result<Self, Error> {
        let mut samples = built
            .iter()
            .map(|b| BoundarySamples::deformable(&b.model))
            .collect::<Result<Vec<_>, _>>()?;
        let spacing = samples
            .iter()
            .map(BoundarySamples::min_spacing)
            .fold(f64::INFINITY, f64::min);
        for r in &problem.rigids {
            let domain = &r.domain;
            let (lo, hi) = domain.bbox();
            let h = if spacing.is_finite() {
                spacing
            } else {
                (hi[0] - lo[0]).hypot(hi[1] - lo[1]) / 100.0
            };
            samples.push(BoundarySamples::rigid(&r.name, domain, h));
        }
        Ok(Self {
            rigid_shift: vec![[0.0; 2]; problem.rigids.len()],
            rigid_rotation: problem.rigids.iter().map(|r| (0.0, r.reference)).collect(),
            samples,
        })
    }

    /// The rigid bodies' translations so far (scene order).
    pub fn rigid_shift(&self) -> &[Point] {
        &self.rigid_shift
    }

    /// The rigid bodies' rotations so far (scene order).
    pub fn rigid_rotation(&self) -> Vec<f64> {
        self.rigid_rotation.iter().map(|r| r.0).collect()
    }

    /// Where the rigid bodies are, to go back to ([`Self::place_rigid`]).
    pub fn rigid_placement(&self) -> RigidPlacement {
        RigidPlacement {
            shift: self.rigid_shift.clone(),
            rotation: self.rigid_rotation.clone(),
        }
    }

    /// Puts the rigid bodies back where a [`SceneOutlines::rigid_placement`]
    /// had them.
    pub fn place_rigid(&mut self, placement: RigidPlacement) {
        self.rigid_shift = placement.shift;
        self.rigid_rotation = placement.rotation;
    }

    /// Adds a step's rigid translations and rotations.
    pub fn move_rigid(&mut self, moves: &[RigidMove]) {
        let first = self.samples.len() - self.rigid_shift.len();
        for m in moves {
            if let Some(r) = self.samples[first..].iter().position(|s| s.name == m.body) {
                self.rigid_shift[r][0] += m.displacement[0];
                self.rigid_shift[r][1] += m.displacement[1];
                self.rigid_rotation[r].0 += m.rotation;
            }
        }
    }

    /// The worst overlap with the deformable bodies' total displacements
    /// `u_bodies`, over its bar: the smaller of `OVERLAP_RTOL` times the
    /// largest deformation of the run so far and `SPACING_RTOL` times the
    /// local spacing, plus the round-off of the coordinates (`length` the
    /// scene's length scale).
    pub fn check(
        &self,
        (models, u_bodies): (&[&BodyModel], &[Vec<f64>]),
        length: f64,
        scales: &CheckScales,
    ) -> Worst {
        let n_deformable = self.samples.len() - self.rigid_shift.len();
        let mut travel: f64 = 0.0;
        let outlines: Vec<DeformedOutline> = self
            .samples
            .iter()
            .enumerate()
            .map(|(i, s)| {
                if i < n_deformable {
                    travel = travel.max(u_bodies[i].iter().fold(0.0, |m, v| m.max(v.abs())));
                    s.deformed(&u_bodies[i], [0.0; 2])
                } else {
                    let d = self.rigid_shift[i - n_deformable];
                    let (theta, c) = self.rigid_rotation[i - n_deformable];
                    travel = travel.max(d[0].abs()).max(d[1].abs());
                    s.deformed_with(&[], &|x| rigid_displacement(d, theta, c, x))
                }
            })
            .collect();
        let deformed_at = |b: usize, x: Point| -> Option<Point> {
            let s = models.get(b)?.shape_at(x).ok()?;
            let u = u_bodies.get(b)?;
            let mut y = x;
            for (&k, &nk) in s.nodes.iter().zip(&s.n) {
                y[0] += nk * u[2 * k as usize];
                y[1] += nk * u[2 * k as usize + 1];
            }
            Some(y)
        };
        let worst = worst_overlap(
            &self.samples,
            &outlines,
            (
                OVERLAP_RTOL * scales.deformation,
                COORDINATE_RTOL * (length + travel),
            ),
            &deformed_at,
        );
        Worst {
            value: worst.ratio,
            at: worst.at,
        }
    }
}

/// A rigid body's displacement at `x` under the translation `d` and the
/// small rotation `theta` about `c`: `d + theta e_z x (x - c)`.
pub fn rigid_displacement(d: Point, theta: f64, c: Point, x: Point) -> Point {
    [d[0] - theta * (x[1] - c[1]), d[1] + theta * (x[0] - c[0])]
}
