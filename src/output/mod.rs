//! Output formatting: per-node and per-pair CSV, ParaView files (VTK XML
//! `.vtu` pieces and a `.pvd` collection), SVG plots of the contact
//! tractions; each file written atomically.
pub(crate) mod contact;
pub(crate) mod csv;
pub mod dir;
pub mod figure;
pub(crate) mod plot;
pub(crate) mod stress;
pub mod vtu;

use crate::error::Error;
use std::path::Path;

/// Writes `contents` to `path` through a temporary file and a rename, so
/// that a failed run never leaves a half-written output.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), Error> {
    let tmp = path.with_extension(format!(
        "{}.tmp",
        path.extension().and_then(|e| e.to_str()).unwrap_or("")
    ));
    std::fs::write(&tmp, contents).map_err(|e| Error::io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| Error::io(path, e))
}
