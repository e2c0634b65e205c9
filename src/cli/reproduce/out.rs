//! The report being written by `lcrpim reproduce` (`report.md` and the
//! files beside it), shared by the sections that write into it.

use std::fmt::Write as _;

use crate::cli::reproduce::table::Table;
use lcrpim::error::Error;
use lcrpim::mechanics::PlaneMode;
use lcrpim::output::figure::{figure_svg, Panel};
use lcrpim::scene::Scene;

/// The report being written: `report.md` and the files beside it.
pub(crate) struct Out {
    pub(crate) md: String,
    pub(crate) files: Vec<(String, Vec<u8>)>,
}

impl Out {
    pub(crate) fn table(&mut self, name: &str, caption: &str, t: &Table) -> Result<(), Error> {
        let _ = writeln!(
            self.md,
            "{caption} ([`{name}`]({name})):\n\n{}",
            t.markdown()
        );
        self.files.push((name.to_string(), t.csv()?));
        Ok(())
    }
    pub(crate) fn figure(
        &mut self,
        name: &str,
        title: &str,
        panels: &[Panel],
    ) -> Result<(), Error> {
        let svg = figure_svg(title, panels, 900).map_err(|e| Error::Output {
            path: name.into(),
            message: e,
        })?;
        let _ = writeln!(self.md, "![{title}]({name})\n");
        self.files.push((name.to_string(), svg.into_bytes()));
        Ok(())
    }
}

/// `E*` of the scene's first body (plane strain: `E / (1 - nu^2)`).
pub(crate) fn e_star(scene: &Scene) -> f64 {
    let m = &scene.bodies[0].material;
    match scene.analysis.plane.mode() {
        PlaneMode::PlaneStrain => m.E / (1.0 - m.nu * m.nu),
        _ => m.E,
    }
}
