//! An output directory that a run owns from before its work starts until
//! its files are in place.
//!
//! [`OutputDir::open`] checks, before anything is solved, that the run may
//! and can write into the directory: it is absent (then created), empty, or
//! holds a [`MANIFEST`] of an earlier run (with `force`, any directory); a
//! file, a dangling symbolic link or a directory that cannot be written is
//! refused. It then takes an advisory lock on the directory itself
//! (`flock` on the directory, held by the open [`OutputDir`] and released
//! when the process ends, however it ends): a second run into the same
//! directory is refused at once, naming the process that holds it. With the
//! lock held, any staging directory there belongs to a run that is gone; it
//! is removed and reported ([`OutputDir::removed_stale`]).
//!
//! The files go into a staging directory inside it (so on its file
//! system); [`OutputDir::commit`] removes the files of the earlier
//! manifest that this run does not write again, renames the new ones in and
//! writes the new manifest. An [`OutputDir`] dropped without a commit
//! removes its staging directory (and the directory itself when this run
//! created it and it is empty), so a failed run leaves the directory as it
//! was. [`remove_staging_dirs`] does the same for every open one, for a
//! signal handler (`lcrpim` calls it on SIGINT and SIGTERM); a commit in
//! progress finishes first.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

use crate::error::Error;
use crate::output::write_atomic;

/// The manifest of a run's output directory: a JSON list of the files the
/// last run wrote there.
pub const MANIFEST: &str = ".lcrpim-manifest.json";

/// Staging directories are `DIR/.lcrpim-staging-<pid>`.
const STAGING_PREFIX: &str = ".lcrpim-staging-";

/// The open output directories of this process: `(staging directory, the
/// output directory when this process created it)`.
static ACTIVE: Mutex<Vec<(PathBuf, Option<PathBuf>)>> = Mutex::new(Vec::new());

fn active() -> MutexGuard<'static, Vec<(PathBuf, Option<PathBuf>)>> {
    ACTIVE.lock().unwrap_or_else(|e| e.into_inner())
}

/// Removes the staging directory of every open [`OutputDir`] of this
/// process (and each output directory the process created, if it is
/// empty), waiting for a commit in progress; for a signal handler, which
/// then ends the process. The directories' locks go with the process.
pub fn remove_staging_dirs() {
    let open = active();
    for (stage, created) in open.iter() {
        let _ = std::fs::remove_dir_all(stage);
        if let Some(dir) = created {
            let _ = std::fs::remove_dir(dir);
        }
    }
}

/// An output directory, locked, with its staging directory (see the module
/// docs).
#[derive(Debug)]
pub struct OutputDir {
    dir: PathBuf,
    stage: PathBuf,
    /// The directory opened for its lock (held while this lives).
    _lock: File,
    created: bool,
    names: Vec<String>,
    removed_stale: Vec<String>,
}

impl OutputDir {
    /// Opens `dir` for a run (see the module docs); `force` accepts a
    /// directory of files that lcrpim did not write (they are kept).
    pub fn open(dir: &Path, force: bool) -> Result<Self, Error> {
        let refuse = |message: String| Error::Output {
            path: dir.to_path_buf(),
            message,
        };
        let created = match std::fs::symlink_metadata(dir) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                std::fs::create_dir_all(dir)
                    .map_err(|e| refuse(format!("cannot be created: {e}")))?;
                true
            }
            Err(e) => return Err(refuse(format!("cannot be examined: {e}"))),
            Ok(meta) => {
                if meta.file_type().is_symlink() && std::fs::metadata(dir).is_err() {
                    let target = std::fs::read_link(dir)
                        .map(|t| t.display().to_string())
                        .unwrap_or_default();
                    return Err(refuse(format!(
                        "is a symbolic link to {target}, which does not exist: remove the link \
                         or create its target"
                    )));
                }
                if !dir.is_dir() {
                    return Err(refuse(
                        "is not a directory: --out names the directory the results go into".into(),
                    ));
                }
                false
            }
        };
        // From here on a failure removes what was created.
        let cleanup = |e: Error| {
            if created {
                let _ = std::fs::remove_dir(dir);
            }
            e
        };
        let lock = lock(dir).map_err(cleanup)?;
        check_contents(dir, force).map_err(cleanup)?;
        let removed_stale = remove_stale(dir).map_err(cleanup)?;
        let stage = dir.join(format!("{STAGING_PREFIX}{}", std::process::id()));
        {
            let mut open = active();
            std::fs::create_dir(&stage)
                .map_err(|e| refuse(format!("cannot be written: {e}")))
                .map_err(cleanup)?;
            open.push((stage.clone(), created.then(|| dir.to_path_buf())));
        }
        Ok(Self {
            dir: dir.to_path_buf(),
            stage,
            _lock: lock,
            created,
            names: Vec::new(),
            removed_stale,
        })
    }

    /// The output directory.
    pub fn path(&self) -> &Path {
        &self.dir
    }

    /// The staging directories of runs that were gone, removed by
    /// [`OutputDir::open`] (their names).
    pub fn removed_stale(&self) -> &[String] {
        &self.removed_stale
    }

    /// A sentence for each stale staging directory removed, for the user.
    pub fn stale_notes(&self) -> Vec<String> {
        self.removed_stale
            .iter()
            .map(|name| {
                format!(
                    "removed {}, the staging directory of a run that ended without cleaning up \
                     (process {})",
                    self.dir.join(name).display(),
                    &name[STAGING_PREFIX.len()..]
                )
            })
            .collect()
    }

    /// The files staged so far.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Stages file `name` (a plain file name, not starting with `.`).
    pub fn put(&mut self, name: &str, contents: &[u8]) -> Result<(), Error> {
        if name.is_empty() || name.contains(['/', '\\']) || name.starts_with('.') {
            return Err(Error::Output {
                path: self.dir.join(name),
                message: "an output name must be a plain file name".into(),
            });
        }
        write_atomic(&self.stage.join(name), contents)?;
        if !self.names.iter().any(|n| n == name) {
            self.names.push(name.to_string());
        }
        Ok(())
    }

    /// Puts the staged files in place: removes the earlier run's files that
    /// this run does not write again, renames the new ones in, writes the
    /// manifest; returns the files' paths.
    pub fn commit(self) -> Result<Vec<PathBuf>, Error> {
        // A signal handler waits until the files are in place.
        let mut open = active();
        for old in earlier_files(&self.dir) {
            let path = self.dir.join(&old);
            if !self.names.contains(&old) && path.is_file() {
                std::fs::remove_file(&path).map_err(|e| Error::io(&path, e))?;
            }
        }
        let mut files = Vec::new();
        for name in &self.names {
            let to = self.dir.join(name);
            std::fs::rename(self.stage.join(name), &to).map_err(|e| Error::io(&to, e))?;
            files.push(to);
        }
        let manifest = serde_json::to_vec_pretty(&self.names)
            .map_err(|e| Error::numerical(format!("{MANIFEST}: {e}")))?;
        write_atomic(&self.dir.join(MANIFEST), &manifest)?;
        let _ = std::fs::remove_dir_all(&self.stage);
        open.retain(|(s, _)| s != &self.stage);
        Ok(files)
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        let mut open = active();
        let was_open = open.iter().any(|(s, _)| s == &self.stage);
        open.retain(|(s, _)| s != &self.stage);
        if was_open {
            let _ = std::fs::remove_dir_all(&self.stage);
            if self.created {
                let _ = std::fs::remove_dir(&self.dir);
            }
        }
    }
}

/// Takes the directory's advisory lock, or says who holds it.
fn lock(dir: &Path) -> Result<File, Error> {
    let refuse = |message: String| Error::Output {
        path: dir.to_path_buf(),
        message,
    };
    let file = File::open(dir).map_err(|e| refuse(format!("cannot be opened: {e}")))?;
    match file.try_lock() {
        Ok(()) => Ok(file),
        Err(std::fs::TryLockError::WouldBlock) => {
            let holders = staging_dirs(dir)
                .into_iter()
                .map(|n| format!("process {}", &n[STAGING_PREFIX.len()..]))
                .collect::<Vec<_>>();
            let who = if holders.is_empty() {
                "another lcrpim run".to_string()
            } else {
                format!("another lcrpim run ({})", holders.join(", "))
            };
            Err(refuse(format!(
                "is in use by {who}: two runs into one directory would mix their files; wait \
                 for it to end or choose another directory"
            )))
        }
        Err(std::fs::TryLockError::Error(e)) => Err(refuse(format!("cannot be locked: {e}"))),
    }
}

/// Accepts an empty directory, one that holds [`MANIFEST`], or with `force`
/// any directory.
fn check_contents(dir: &Path, force: bool) -> Result<(), Error> {
    if force || dir.join(MANIFEST).is_file() {
        return Ok(());
    }
    let mut foreign = false;
    for entry in std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))? {
        let entry = entry.map_err(|e| Error::io(dir, e))?;
        foreign |= !is_staging(&entry.file_name().to_string_lossy());
    }
    if !foreign {
        return Ok(());
    }
    Err(Error::Output {
        path: dir.to_path_buf(),
        message: format!(
            "holds files that lcrpim did not write (no {MANIFEST}): choose an empty or new \
             directory, or pass --force to write into it anyway"
        ),
    })
}

/// Checks, before a run, that it may write into `out_dir`: absent, empty,
/// or written by an earlier run (it holds [`MANIFEST`]); with `force`, any
/// directory. A path that is a file is always refused. [`OutputDir::open`]
/// makes these checks and more; this one changes nothing.
pub fn check_output_dir(out_dir: &Path, force: bool) -> Result<(), Error> {
    if !out_dir.exists() {
        return Ok(());
    }
    if !out_dir.is_dir() {
        return Err(Error::Output {
            path: out_dir.to_path_buf(),
            message: "is not a directory: --out names the directory the results go into".into(),
        });
    }
    check_contents(out_dir, force)
}

/// Whether `name` is a staging directory of a run.
fn is_staging(name: &str) -> bool {
    name.starts_with(STAGING_PREFIX)
}

/// The staging directories in `dir` (names).
fn staging_dirs(dir: &Path) -> Vec<String> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut names: Vec<String> = entries
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| is_staging(n))
        .collect();
    names.sort();
    names
}

/// Removes the staging directories in `dir`, whose lock this process holds:
/// their runs are gone (a live run holds the lock while it stages).
fn remove_stale(dir: &Path) -> Result<Vec<String>, Error> {
    let mut removed = Vec::new();
    for name in staging_dirs(dir) {
        let path = dir.join(&name);
        if path.is_dir() {
            std::fs::remove_dir_all(&path).map_err(|e| Error::io(&path, e))?;
            removed.push(name);
        }
    }
    Ok(removed)
}

/// The files the earlier run's manifest lists (none without one).
fn earlier_files(out_dir: &Path) -> Vec<String> {
    std::fs::read(out_dir.join(MANIFEST))
        .ok()
        .and_then(|b| serde_json::from_slice::<Vec<String>>(&b).ok())
        .unwrap_or_default()
        .into_iter()
        // Only plain names in the directory itself.
        .filter(|n| !n.is_empty() && !n.contains(['/', '\\']) && n != ".." && n != ".")
        .collect()
}
