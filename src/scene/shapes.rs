//! The shapes of validated scene tables as geometry, shared by the
//! validation and the build (so that neither imports the other).

use super::contact::RigidSpec;
use super::schema::RefineSpec;
use crate::error::Error;
use crate::geometry::grading::Refinement;
use crate::geometry::RECTANGLE_EDGES;
use crate::geometry::{Domain, Loop};

/// The base spacings `[width / (nx - 1), height / (ny - 1)]` of a
/// rectangle's grid (`nx, ny >= 2`).
pub fn rectangle_base(width: f64, height: f64, nx: usize, ny: usize) -> [f64; 2] {
    [width / (nx - 1) as f64, height / (ny - 1) as f64]
}

/// The geometry's refinement zone from its scene table.
pub fn refinement(z: &RefineSpec) -> Refinement {
    Refinement {
        point: z.point,
        spacing: z.spacing,
        growth: z.growth,
    }
}

/// The domain of a validated `[[rigid]]` body: a rectangle with edges
/// bottom, right, top, left, or a polygon whose edges are numbered in order
/// of first appearance in `outer_edges`.
pub fn rigid_domain(spec: &RigidSpec) -> Result<Domain, Error> {
    if let (Some(o), Some(w), Some(h)) = (spec.origin, spec.width, spec.height) {
        let pts = vec![o, [o[0] + w, o[1]], [o[0] + w, o[1] + h], [o[0], o[1] + h]];
        return Domain::new(
            vec![Loop {
                points: pts,
                edge_of_segment: vec![0, 1, 2, 3],
            }],
            RECTANGLE_EDGES.map(String::from).to_vec(),
        );
    }
    let outer = spec.outer.clone().expect("validated: rectangle or polygon");
    let edges = spec
        .outer_edges
        .clone()
        .expect("validated: rectangle or polygon");
    Domain::from_named_segments(outer, edges)
}
