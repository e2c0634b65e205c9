//! `shape = "sector"`: a disk or a sector by rings, or nodes graded towards
//! a point; edges arc (+ start, end for a sector).

use std::path::Path;

use super::checks::check_refine;
use super::GeometryKind;
use crate::error::Error;
use crate::geometry::grading::graded_sector;
use crate::geometry::nodes::{self, NodeSet};
use crate::geometry::Domain;
use crate::scene::numbers::{at_least, finite, positive};
use crate::scene::schema::RefineSpec;
use crate::scene::shapes::refinement;

pub(super) struct Sector<'a> {
    pub(super) centre: [f64; 2],
    pub(super) radius: f64,
    pub(super) theta0: f64,
    pub(super) theta1: f64,
    pub(super) rings: usize,
    pub(super) arc_nodes: usize,
    pub(super) refine: Option<&'a RefineSpec>,
}

/// Nodes of `nodes::sector`, counted ring by ring; an upper bound when
/// the rings are too many to count one by one (each ring has at most half
/// the outer ring's segments on average plus the minimum and one).
fn sector_nodes(full: bool, rings: usize, arc_nodes: usize) -> u64 {
    if rings > 10_000_000 {
        let bound = rings as f64 * (arc_nodes as f64 / 2.0 + 5.0);
        return bound.min(u64::MAX as f64) as u64;
    }
    nodes::sector_node_count(full, rings, arc_nodes)
}

impl GeometryKind for Sector<'_> {
    fn validate(&self, g: &str) -> Result<(), Error> {
        let (centre, radius, theta0, theta1) = (self.centre, self.radius, self.theta0, self.theta1);
        finite(&format!("{g}.centre[0]"), centre[0])?;
        finite(&format!("{g}.centre[1]"), centre[1])?;
        positive(&format!("{g}.radius"), radius)?;
        finite(&format!("{g}.theta0"), theta0)?;
        finite(&format!("{g}.theta1"), theta1)?;
        let span = theta1 - theta0;
        if !(span > 0.0 && span <= 360.0) {
            return Err(Error::scene(
                format!("{g}.theta1"),
                "theta1 - theta0 must be in (0, 360] degrees",
            ));
        }
        at_least(&format!("{g}.rings"), self.rings, 1)?;
        at_least(&format!("{g}.arc_nodes"), self.arc_nodes, 3)?;
        if let Some(z) = self.refine {
            check_refine(
                &format!("{g}.refine"),
                z,
                (radius / self.rings as f64, "radius / rings"),
                (
                    [centre[0] - radius, centre[1] - radius],
                    [centre[0] + radius, centre[1] + radius],
                ),
            )?;
        }
        Ok(())
    }

    fn domain_and_nodes(&self, _base: &Path) -> Result<(Domain, NodeSet), Error> {
        match self.refine {
            None => nodes::sector(
                self.centre,
                self.radius,
                self.theta0.to_radians(),
                self.theta1.to_radians(),
                self.rings,
                self.arc_nodes,
            ),
            Some(z) => graded_sector(
                self.centre,
                self.radius,
                self.theta0.to_radians(),
                self.theta1.to_radians(),
                self.radius / self.rings as f64,
                &refinement(z),
            ),
        }
    }

    fn node_estimate(&self, _field: &str, _base: &Path) -> Result<u64, Error> {
        Ok(match self.refine {
            None => sector_nodes(
                self.theta1 - self.theta0 >= 360.0 - 1e-9,
                self.rings,
                self.arc_nodes,
            ),
            Some(z) => refinement(z)
                .sector_node_estimate(
                    self.centre,
                    self.radius,
                    self.theta0.to_radians(),
                    (self.theta1 - self.theta0).to_radians(),
                    self.radius / self.rings as f64,
                )
                .min(u64::MAX as f64) as u64,
        })
    }

    fn edge_nodes(&self) -> Vec<(String, f64)> {
        let on_arc = match self.refine {
            None => self.arc_nodes as f64,
            Some(z) => refinement(z).sector_rim_estimate(
                self.centre,
                self.radius,
                self.theta0.to_radians(),
                (self.theta1 - self.theta0).to_radians(),
                self.radius / self.rings as f64,
            ),
        };
        vec![("arc".to_string(), on_arc)]
    }

    fn edge_names(&self) -> Vec<String> {
        let v: &[&str] = if (self.theta1 - self.theta0 - 360.0).abs() < 1e-12 {
            &["arc"]
        } else {
            &["arc", "start", "end"]
        };
        v.iter().map(|s| s.to_string()).collect()
    }

    fn graded(&self) -> bool {
        self.refine.is_some()
    }

    fn polar(&self) -> bool {
        true
    }
}
