//! Scene and node files: regular files of bounded size, read as text.

use std::fs::File;
use std::io::Read;
use std::path::Path;

use crate::error::Error;

/// Largest scene file read (bytes).
pub const MAX_SCENE_BYTES: u64 = 16 << 20;

/// Largest node file read (bytes); at least 4 bytes per node (`0 0\n`).
pub const MAX_NODE_FILE_BYTES: u64 = 1 << 30;

/// Opens `path` if it is a regular file of at most `max_bytes` (a FIFO,
/// a device or a directory is refused before anything is read); the error
/// names `field`.
pub fn open_regular_file(field: &str, path: &Path, max_bytes: u64) -> Result<File, Error> {
    let meta = std::fs::metadata(path).map_err(|e| Error::io(path, e))?;
    if !meta.is_file() {
        return Err(Error::scene(
            field,
            format!("{} is not a regular file", path.display()),
        ));
    }
    if meta.len() > max_bytes {
        return Err(Error::scene(
            field,
            format!(
                "{} holds {} bytes; at most {max_bytes} are read",
                path.display(),
                meta.len()
            ),
        ));
    }
    File::open(path).map_err(|e| Error::io(path, e))
}

/// Reads a regular file of at most `max_bytes` as UTF-8 text.
pub fn read_regular_file(field: &str, path: &Path, max_bytes: u64) -> Result<String, Error> {
    let mut text = String::new();
    open_regular_file(field, path, max_bytes)?
        .take(max_bytes + 1)
        .read_to_string(&mut text)
        .map_err(|e| Error::io(path, e))?;
    Ok(text)
}
