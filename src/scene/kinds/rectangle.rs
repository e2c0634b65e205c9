//! `shape = "rectangle"`: a regular `nx x ny` grid, or a tensor grid
//! graded towards a point; edges bottom, right, top, left.

use std::path::Path;

use super::checks::{check_rectangle, check_refine, MAX_CELL_ASPECT};
use super::GeometryKind;
use crate::error::Error;
use crate::geometry::grading::graded_rectangle;
use crate::geometry::nodes::{self, NodeSet};
use crate::geometry::{Domain, RECTANGLE_EDGES};
use crate::scene::schema::RefineSpec;
use crate::scene::shapes::{rectangle_base, refinement};

pub(super) struct Rectangle<'a> {
    pub(super) origin: [f64; 2],
    pub(super) width: f64,
    pub(super) height: f64,
    pub(super) nx: usize,
    pub(super) ny: usize,
    pub(super) refine: Option<&'a RefineSpec>,
}

impl Rectangle<'_> {
    /// The columns and rows of the grid (validated: `nx, ny >= 2`), graded
    /// as [`graded_rectangle`] places them.
    fn grid(&self) -> (usize, usize) {
        match self.refine {
            None => (self.nx, self.ny),
            Some(z) => {
                let r = refinement(z);
                let base = rectangle_base(self.width, self.height, self.nx, self.ny);
                (
                    r.column_count(self.origin[0], self.origin[0] + self.width, base[0]),
                    r.row_count(self.origin[1], self.origin[1] + self.height, base[1]),
                )
            }
        }
    }
}

impl GeometryKind for Rectangle<'_> {
    fn validate(&self, g: &str) -> Result<(), Error> {
        let (origin, width, height, nx, ny) =
            (&self.origin, self.width, self.height, self.nx, self.ny);
        check_rectangle(g, origin, width, height, nx, ny)?;
        if let Some(z) = self.refine {
            let f = format!("{g}.refine");
            let base = rectangle_base(width, height, nx, ny);
            check_refine(
                &f,
                z,
                (
                    base[0].min(base[1]),
                    "min(width / (nx - 1), height / (ny - 1))",
                ),
                (*origin, [origin[0] + width, origin[1] + height]),
            )?;
            let aspect = refinement(z).rectangle_aspect(base);
            if aspect > MAX_CELL_ASPECT {
                return Err(Error::scene(
                    format!("{f}.spacing"),
                    format!(
                        "the graded grid's cells in the focus's row and column are up to \
                         {aspect:.1e} times longer than across (base spacing {:.3e} x {:.3e} \
                         against {:e}): at most {MAX_CELL_ASPECT}",
                        base[0], base[1], z.spacing
                    ),
                ));
            }
        }
        Ok(())
    }

    fn domain_and_nodes(&self, _base: &Path) -> Result<(Domain, NodeSet), Error> {
        match self.refine {
            None => nodes::rectangle(
                self.origin[0],
                self.origin[1],
                self.width,
                self.height,
                self.nx,
                self.ny,
            ),
            Some(z) => graded_rectangle(
                self.origin,
                self.width,
                self.height,
                rectangle_base(self.width, self.height, self.nx, self.ny),
                &refinement(z),
            ),
        }
    }

    fn node_estimate(&self, _field: &str, _base: &Path) -> Result<u64, Error> {
        let (cols, rows) = self.grid();
        Ok((cols as u64).saturating_mul(rows as u64))
    }

    fn edge_nodes(&self) -> Vec<(String, f64)> {
        let (cols, rows) = self.grid();
        RECTANGLE_EDGES
            .iter()
            .map(|&e| {
                let n = if matches!(e, "bottom" | "top") {
                    cols
                } else {
                    rows
                };
                (e.to_string(), n as f64)
            })
            .collect()
    }

    fn edge_names(&self) -> Vec<String> {
        RECTANGLE_EDGES.map(String::from).to_vec()
    }

    fn graded(&self) -> bool {
        self.refine.is_some()
    }
}
