//! One owner per geometry kind of `[body.geometry]`: each kind checks its
//! table, generates its domain and nodes, and estimates its node counts
//! for the resource guard, so that the validation, the build and the
//! estimate dispatch on the kind in one place ([`of`]).

mod checks;
mod plate_with_hole;
mod polygon;
mod quarter_plate;
mod rectangle;
mod sector;

use std::path::Path;

use super::schema::GeometrySpec;
use crate::error::Error;
use crate::geometry::nodes::NodeSet;
use crate::geometry::Domain;

/// What a kind of geometry knows of itself.
pub(super) trait GeometryKind {
    /// Checks the table at path `g` (`body[i].geometry`), naming the field
    /// of each error.
    fn validate(&self, g: &str) -> Result<(), Error>;
    /// The domain and its nodes (node files relative to `base`).
    fn domain_and_nodes(&self, base: &Path) -> Result<(Domain, NodeSet), Error>;
    /// The nodes it will have, before generating them (a node file's node
    /// lines; `field` is the table's path).
    fn node_estimate(&self, field: &str, base: &Path) -> Result<u64, Error>;
    /// The nodes on each edge whose count it knows.
    fn edge_nodes(&self) -> Vec<(String, f64)>;
    /// Its edge names.
    fn edge_names(&self) -> Vec<String>;
    /// Whether its nodes are graded towards a point (`refine`).
    fn graded(&self) -> bool {
        false
    }
    /// Whether its nodes lie on rings about a centre (a sector, a quarter
    /// plate): the resource estimate counts more memory per node.
    fn polar(&self) -> bool {
        false
    }
}

/// The owner of `geometry`'s kind.
pub(super) fn of(geometry: &GeometrySpec) -> Box<dyn GeometryKind + '_> {
    match geometry {
        GeometrySpec::Rectangle {
            origin,
            width,
            height,
            nx,
            ny,
            refine,
        } => Box::new(rectangle::Rectangle {
            origin: *origin,
            width: *width,
            height: *height,
            nx: *nx,
            ny: *ny,
            refine: refine.as_ref(),
        }),
        GeometrySpec::Sector {
            centre,
            radius,
            theta0,
            theta1,
            rings,
            arc_nodes,
            refine,
        } => Box::new(sector::Sector {
            centre: *centre,
            radius: *radius,
            theta0: *theta0,
            theta1: *theta1,
            rings: *rings,
            arc_nodes: *arc_nodes,
            refine: refine.as_ref(),
        }),
        GeometrySpec::PlateWithHole {
            origin,
            width,
            height,
            nx,
            ny,
            hole_centre,
            hole_radius,
            hole_nodes,
        } => Box::new(plate_with_hole::PlateWithHole {
            origin: *origin,
            width: *width,
            height: *height,
            nx: *nx,
            ny: *ny,
            hole_centre: *hole_centre,
            hole_radius: *hole_radius,
            hole_nodes: *hole_nodes,
        }),
        GeometrySpec::QuarterPlateWithHole {
            side,
            hole_radius,
            arc_nodes,
            radial_nodes,
            grading,
        } => Box::new(quarter_plate::QuarterPlateWithHole {
            side: *side,
            hole_radius: *hole_radius,
            arc_nodes: *arc_nodes,
            radial_nodes: *radial_nodes,
            grading: *grading,
        }),
        GeometrySpec::Polygon {
            outer,
            outer_edges,
            holes,
            nodes_file,
        } => Box::new(polygon::Polygon {
            outer,
            outer_edges,
            holes,
            nodes_file,
        }),
    }
}
