//! The scene's outlines ([`SceneOutlines`]): every body's boundary
//! samples, where the rigid bodies have been moved, and the check of one
//! step's displacements against them.

use super::{
    worst_loaded_gap, worst_overlap, BoundarySamples, DeformedOutline, LoadedPoint,
    COORDINATE_RTOL, OVERLAP_RTOL,
};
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
    /// Per rigid body, the centre of the edges it meets other bodies with
    /// ([`contact_centres`]): where detection takes its rotation's motion.
    contact_centre: Vec<Point>,
    /// A rotation whose motion at the contact centre is below this
    /// ([`SWEEP_RTOL`] of the smallest boundary spacing) is taken about the
    /// reference point, linearly, as before.
    sweep_floor: f64,
}

/// Detection takes a rigid body's rotation at its contact centre
/// ([`SceneOutlines::detection_shift`]) where the rotation moves that
/// centre by more than this fraction of the smallest boundary spacing of
/// the deformable bodies; below it the linear gaps about the reference
/// point are within a tenth of a spacing of where the master is (and the
/// bundled scenes' answers are those of before).
pub const SWEEP_RTOL: f64 = 0.1;

/// Per rigid body, the mean of its interface edges' segment midpoints
/// weighted by length (its reference point when it has no interface, or a
/// free rotation: the rotation each pass solves then enters the gaps
/// linearly about the reference point, as it enters `W`).
fn contact_centres(problem: &Problem) -> Vec<Point> {
    problem
        .rigids
        .iter()
        .map(|r| {
            if r.is_free(2) {
                return r.reference;
            }
            let edges: Vec<usize> = problem
                .interfaces
                .iter()
                .flat_map(|it| {
                    [(&it.body1, &it.edge1), (&it.body2, &it.edge2)]
                        .into_iter()
                        .filter(|(b, _)| **b == r.name)
                        .filter_map(|(_, e)| r.domain.edge_id(e))
                        .collect::<Vec<_>>()
                })
                .collect();
            let (mut sum, mut length) = ([0.0; 2], 0.0);
            for s in r
                .domain
                .segments()
                .iter()
                .filter(|s| edges.contains(&s.edge))
            {
                let l = s.length();
                sum[0] += l * 0.5 * (s.a[0] + s.b[0]);
                sum[1] += l * 0.5 * (s.a[1] + s.b[1]);
                length += l;
            }
            if length > 0.0 {
                [sum[0] / length, sum[1] / length]
            } else {
                r.reference
            }
        })
        .collect()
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
            contact_centre: contact_centres(problem),
            sweep_floor: SWEEP_RTOL * if spacing.is_finite() { spacing } else { 0.0 },
            samples,
        })
    }

    /// Where detection places the rigid bodies (scene order): each moved
    /// by its translation and by its rotation's motion at its contact
    /// centre, `d + theta e_z x (p - c)`. The rotation about `p` is left to
    /// the gaps, linearly ([`Self::turn_about_contact`]): about the
    /// reference point `c` instead, a rotation whose lever arm `|p - c|` is
    /// long slid the master by `theta |p - c|` where detection did not
    /// see it (a disk rotated 0.003 about a point 100 above it pressed the
    /// block 0.04 from where it was; a review, 2026-12-25).
    pub fn detection_shift(&self) -> Vec<Point> {
        self.rigid_shift
            .iter()
            .zip(&self.rigid_rotation)
            .zip(self.centres())
            .map(|((d, (theta, c)), p)| rigid_displacement(*d, *theta, *c, p))
            .collect()
    }

    /// Per rigid body, the point detection takes its rotation at: its
    /// contact centre where the rotation moves it by more than the sweep
    /// floor, else its reference point.
    fn centres(&self) -> Vec<Point> {
        self.rigid_rotation
            .iter()
            .zip(&self.contact_centre)
            .zip(self.taken_at_contact())
            .map(|(((_, c), p), at)| if at { *p } else { *c })
            .collect()
    }

    /// Per rigid body, whether detection takes its rotation at its contact
    /// centre (with the lever of the master's material point, `x - D`);
    /// otherwise about its reference point, with the lever at the pairs'
    /// points, as before.
    pub fn taken_at_contact(&self) -> Vec<bool> {
        self.rigid_rotation
            .iter()
            .zip(&self.contact_centre)
            .map(|((theta, c), p)| {
                theta.abs() * (p[0] - c[0]).hypot(p[1] - c[1]) > self.sweep_floor
            })
            .collect()
    }

    /// Per rigid body, the translation that turns its rotation so far
    /// about its reference point `c` into the same rotation about its
    /// contact centre where detection placed it, `p' = p + D`
    /// ([`Self::detection_shift`] `D`): `-theta e_z x (p' - c)`. With it, a
    /// move of the rotation (`free_rigid::turns`, whose lever is taken at
    /// the pairs' points where they are) is what `D` leaves: at a point
    /// `x` of the placed master, `theta e_z x (x - D - p)`, the linear map's
    /// `d + theta e_z x (x_0 - c)` at its material point `x_0 = x - D` less
    /// `D`.
    pub fn turn_about_contact(&self) -> Vec<Point> {
        self.rigid_rotation
            .iter()
            .zip(self.centres())
            .zip(self.detection_shift())
            .zip(self.taken_at_contact())
            .map(|((((theta, c), p), d), at)| {
                if !at {
                    return [0.0; 2];
                }
                let moved = [p[0] + d[0], p[1] + d[1]];
                let t = rigid_displacement([0.0; 2], *theta, *c, moved);
                [-t[0], -t[1]]
            })
            .collect()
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
        self.check_with_pairs((models, u_bodies), length, scales, &[])
            .0
    }

    /// [`Self::check`], and the loaded pairs' slave points against the
    /// other bodies' outlines ([`worst_loaded_gap`], same bar).
    pub fn check_with_pairs(
        &self,
        (models, u_bodies): (&[&BodyModel], &[Vec<f64>]),
        length: f64,
        scales: &CheckScales,
        loaded: &[LoadedPoint],
    ) -> (Worst, Worst) {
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
        let bars = (
            OVERLAP_RTOL * scales.deformation,
            COORDINATE_RTOL * (length + travel),
        );
        let worst = worst_overlap(&self.samples, &outlines, bars, &deformed_at);
        let loaded = worst_loaded_gap(&self.samples, &outlines, bars, loaded, &deformed_at);
        (
            Worst {
                value: worst.ratio,
                at: worst.at,
            },
            Worst {
                value: loaded.ratio,
                at: loaded.at,
            },
        )
    }

    /// Index of body `name` among the outlines (deformable, then rigid).
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.samples.iter().position(|s| s.name == name)
    }
}

/// A rigid body's displacement at `x` under the translation `d` and the
/// small rotation `theta` about `c`: `d + theta e_z x (x - c)`.
pub fn rigid_displacement(d: Point, theta: f64, c: Point, x: Point) -> Point {
    [d[0] - theta * (x[1] - c[1]), d[1] + theta * (x[0] - c[0])]
}
