//! `shape = "quarter_plate_with_hole"`: the quarter plate `[0, side]^2`
//! minus a quarter hole at the origin (the Kirsch model), a mapped grid;
//! edges bottom, right, top, left, hole.

use std::path::Path;

use super::checks::{edges_with_hole, MAX_CELL_ASPECT};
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

impl QuarterPlateWithHole {
    /// The mapped grid's cells at the hole and at the outer edges, on the
    /// shortest and the longest ray, are at most [`MAX_CELL_ASPECT`] times
    /// longer than wide (the rectangle's limit: RPIM supports sized by the
    /// short spacing leave `K` a mechanism beyond it).
    fn check_cell_shape(&self, g: &str) -> Result<(), Error> {
        let (m, n) = ((self.arc_nodes - 1) as f64, (self.radial_nodes - 1) as f64);
        let tangential_at_hole = 0.5 * std::f64::consts::PI * self.hole_radius / m;
        let tangential_at_edge = 2.0 * self.side / m;
        let first = (1.0 / n).powf(self.grading);
        let last = 1.0 - ((n - 1.0) / n).powf(self.grading);
        for ray in [
            self.side - self.hole_radius,
            std::f64::consts::SQRT_2 * self.side - self.hole_radius,
        ] {
            for (radial, tangential) in [
                (ray * first, tangential_at_hole),
                (ray * last, tangential_at_edge),
            ] {
                let aspect = (radial / tangential).max(tangential / radial);
                if aspect > MAX_CELL_ASPECT || !aspect.is_finite() {
                    let (field, short) = if tangential < radial {
                        ("arc_nodes", "along the arcs")
                    } else {
                        ("radial_nodes", "along the rays")
                    };
                    return Err(Error::scene(
                        format!("{g}.{field}"),
                        format!(
                            "the mapped grid's cells are {aspect:.1e} times longer than wide \
                             (spacing {radial:.3e} along a ray, {tangential:.3e} along the \
                             arc), the short one {short}: RPIM supports sized by it leave K a \
                             mechanism; at most {MAX_CELL_ASPECT} (choose arc_nodes, \
                             radial_nodes and grading so that the cells are nearly square)"
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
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
        self.check_cell_shape(g)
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
