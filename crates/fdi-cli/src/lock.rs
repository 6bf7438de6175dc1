//! An advisory lock on the directories of an output set, so that two runs writing the same
//! JSON, report and plots cannot leave one run's JSON beside the other's report.
//!
//! Each directory that receives part of a set is locked (`flock` on the directory itself, so no
//! lock file is left behind), in one fixed order so that two runs cannot wait on each other,
//! from before the first temporary file is written until the last rename. A single file needs
//! no lock: its rename alone is atomic. Only runs of `fdi` take the lock; other programs are
//! not held back by it.

use std::fs::File;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

/// Held locks; released when dropped.
pub struct SetLock {
    _held: Vec<File>,
}

/// Locks the directories of `paths`, telling the user when another run holds one.
pub fn lock_set(paths: &[&Path]) -> Result<SetLock> {
    let mut dirs: Vec<PathBuf> = paths
        .iter()
        .map(|p| {
            let parent = p.parent().filter(|d| !d.as_os_str().is_empty());
            let dir = parent.unwrap_or(Path::new("."));
            std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf())
        })
        .collect();
    dirs.sort();
    dirs.dedup();
    let mut held = Vec::with_capacity(dirs.len());
    for dir in dirs {
        held.extend(lock_dir(&dir)?);
    }
    Ok(SetLock { _held: held })
}

#[cfg(unix)]
fn lock_dir(dir: &Path) -> Result<Option<File>> {
    let file = File::open(dir).with_context(|| format!("cannot open {}", dir.display()))?;
    match file.try_lock() {
        Ok(()) => {}
        Err(std::fs::TryLockError::WouldBlock) => {
            eprintln!(
                "note: another fdi run is writing to {}; waiting for it to finish",
                dir.display()
            );
            file.lock()
                .with_context(|| format!("cannot lock {}", dir.display()))?;
        }
        Err(std::fs::TryLockError::Error(e)) => {
            return Err(e).with_context(|| format!("cannot lock {}", dir.display()));
        }
    }
    Ok(Some(file))
}

/// Directories cannot be opened as files here: sets are written unlocked.
#[cfg(not(unix))]
fn lock_dir(_dir: &Path) -> Result<Option<File>> {
    Ok(None)
}
