//! TOML text to the schema types.

use std::path::Path;

use super::schema::Scene;
use super::validate::validate;
use crate::error::Error;

/// Parses a scene from TOML text and validates it (`path` is only used in
/// messages).
pub fn parse_scene(text: &str, path: &Path) -> Result<Scene, Error> {
    let scene: Scene = toml::from_str(text).map_err(|e| Error::Parse {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    validate(&scene)?;
    Ok(scene)
}

/// Reads, parses and validates a scene file.
pub fn load_scene(path: &Path) -> Result<Scene, Error> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    parse_scene(&text, path)
}
