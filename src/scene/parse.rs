//! TOML text to the schema types.

use std::path::Path;

use super::files::{read_regular_file, MAX_SCENE_BYTES};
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
    let text = read_regular_file("scene", path, MAX_SCENE_BYTES)?;
    parse_scene(&text, path)
}
