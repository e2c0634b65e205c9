//! `shape = "plate_with_hole"`: a rectangle with a circular hole inside;
//! edges bottom, right, top, left, hole.

use std::path::Path;

use super::checks::{check_rectangle, edges_with_hole, MAX_CELL_ASPECT};
use super::GeometryKind;
use crate::error::Error;
use crate::geometry::nodes::{self, NodeSet};
use crate::geometry::{Domain, HOLE_EDGE};
use crate::scene::numbers::{at_least, finite, positive};

pub(super) struct PlateWithHole {
    pub(super) origin: [f64; 2],
    pub(super) width: f64,
    pub(super) height: f64,
    pub(super) nx: usize,
    pub(super) ny: usize,
    pub(super) hole_centre: [f64; 2],
    pub(super) hole_radius: f64,
    pub(super) hole_nodes: usize,
}

impl GeometryKind for PlateWithHole {
    fn validate(&self, g: &str) -> Result<(), Error> {
        check_rectangle(g, &self.origin, self.width, self.height, self.nx, self.ny)?;
        finite(&format!("{g}.hole_centre[0]"), self.hole_centre[0])?;
        finite(&format!("{g}.hole_centre[1]"), self.hole_centre[1])?;
        positive(&format!("{g}.hole_radius"), self.hole_radius)?;
        at_least(&format!("{g}.hole_nodes"), self.hole_nodes, 8)?;
        // The ring of hole nodes meets the grid across a band about half a
        // grid spacing wide: its cells are grid spacing / arc spacing times
        // longer than wide, the rectangle's limit of cell shape applies.
        let arc = 2.0 * std::f64::consts::PI * self.hole_radius / self.hole_nodes as f64;
        let grid = (self.width / (self.nx - 1) as f64).min(self.height / (self.ny - 1) as f64);
        if grid / arc > MAX_CELL_ASPECT {
            return Err(Error::scene(
                format!("{g}.hole_nodes"),
                format!(
                    "the hole's node spacing 2 pi hole_radius / hole_nodes = {arc:.3e} is \
                     {:.1e} times finer than the grid spacing {grid:.3e}: the cells between \
                     the hole and the grid would be that much longer than wide, and RPIM \
                     supports sized by the short spacing leave K a mechanism; at most \
                     {MAX_CELL_ASPECT} (fewer hole_nodes, or a finer grid)",
                    grid / arc
                ),
            ));
        }
        Ok(())
    }

    fn domain_and_nodes(&self, _base: &Path) -> Result<(Domain, NodeSet), Error> {
        nodes::plate_with_hole(
            self.origin[0],
            self.origin[1],
            self.width,
            self.height,
            self.nx,
            self.ny,
            self.hole_centre,
            self.hole_radius,
            self.hole_nodes,
        )
    }

    fn node_estimate(&self, _field: &str, _base: &Path) -> Result<u64, Error> {
        Ok((self.nx as u64)
            .saturating_mul(self.ny as u64)
            .saturating_add(self.hole_nodes as u64))
    }

    fn edge_nodes(&self) -> Vec<(String, f64)> {
        vec![(HOLE_EDGE.to_string(), self.hole_nodes as f64)]
    }

    fn edge_names(&self) -> Vec<String> {
        edges_with_hole()
    }
}
