//! `shape = "quarter_plate_with_hole"`: the quarter plate `[0, side]^2`
//! minus a quarter hole at the origin (the Kirsch model), a mapped grid;
//! edges bottom, right, top, left, hole.

use std::path::Path;

use super::checks::edges_with_hole;
use super::GeometryKind;
use crate::error::Error;
use crate::geometry::nodes::{self, NodeSet};
use crate::geometry::Domain;
use crate::scene::numbers::{at_least, positive};

pub(super) struct QuarterPlateWithHole {
    pub(super) side: f64,
    pub(super) hole_radius: f64,
    pub(super) arc_nodes: usize,
    pub(super) radial_nodes: usize,
    pub(super) grading: f64,
}

impl GeometryKind for QuarterPlateWithHole {
    fn validate(&self, g: &str) -> Result<(), Error> {
        let (side, hole_radius, arc_nodes) = (self.side, self.hole_radius, self.arc_nodes);
        positive(&format!("{g}.side"), side)?;
        positive(&format!("{g}.hole_radius"), hole_radius)?;
        if hole_radius >= side {
            return Err(Error::scene(
                format!("{g}.hole_radius"),
                "must be smaller than side",
            ));
        }
        at_least(&format!("{g}.arc_nodes"), arc_nodes, 3)?;
        if arc_nodes.is_multiple_of(2) {
            return Err(Error::scene(
                format!("{g}.arc_nodes"),
                format!("must be odd, got {arc_nodes}"),
            ));
        }
        at_least(&format!("{g}.radial_nodes"), self.radial_nodes, 2)?;
        positive(&format!("{g}.grading"), self.grading)?;
        Ok(())
    }

    fn domain_and_nodes(&self, _base: &Path) -> Result<(Domain, NodeSet), Error> {
        nodes::quarter_plate_with_hole(
            self.side,
            self.hole_radius,
            self.arc_nodes,
            self.radial_nodes,
            self.grading,
        )
    }

    fn node_estimate(&self, _field: &str, _base: &Path) -> Result<u64, Error> {
        Ok((self.arc_nodes as u64).saturating_mul(self.radial_nodes as u64))
    }

    fn edge_nodes(&self) -> Vec<(String, f64)> {
        Vec::new()
    }

    fn edge_names(&self) -> Vec<String> {
        edges_with_hole()
    }

    fn polar(&self) -> bool {
        true
    }
}
