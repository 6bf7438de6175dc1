//! Writing output files so that an error or an interrupt never leaves a half-written file.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

/// Writes `contents` to a temporary file next to `path`, then renames it into place.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    write_all_atomic(&[(path, contents)])
}

/// Writes several files as one: every file goes to a temporary file first, and only when all
/// are written are they renamed into place. A failure while writing leaves every target as it
/// was and removes the temporary files.
pub fn write_all_atomic<P: AsRef<Path>, C: AsRef<[u8]>>(files: &[(P, C)]) -> Result<()> {
    if let Some((path, _)) = files.iter().find(|(p, _)| p.as_ref().is_dir()) {
        let path = path.as_ref();
        anyhow::bail!("cannot write {}: it is a directory", path.display());
    }
    let mut written: Vec<PathBuf> = Vec::with_capacity(files.len());
    for (path, contents) in files {
        let path = path.as_ref();
        let tmp = temporary_path(path);
        let result = (|| -> std::io::Result<()> {
            let mut file = fs::File::create(&tmp)?;
            written.push(tmp.clone());
            file.write_all(contents.as_ref())?;
            file.sync_all()
        })();
        if let Err(e) = result {
            for t in &written {
                let _ = fs::remove_file(t);
            }
            return Err(e).with_context(|| format!("cannot write {}", path.display()));
        }
    }
    for (k, (path, _)) in files.iter().enumerate() {
        let path = path.as_ref();
        if let Err(e) = fs::rename(&written[k], path) {
            for t in &written[k..] {
                let _ = fs::remove_file(t);
            }
            return Err(e).with_context(|| format!("cannot write {}", path.display()));
        }
    }
    Ok(())
}

fn temporary_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".to_string());
    path.with_file_name(format!(".{name}.tmp-{}", std::process::id()))
}

/// Writes to stdout; a closed pipe ends the program with success (the reader has what it
/// wanted), any other failure is ignored like `print!` would not be able to report it either.
pub fn emit(text: &str) {
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(text.as_bytes()).and_then(|()| out.flush())
        && e.kind() == std::io::ErrorKind::BrokenPipe
    {
        std::process::exit(0);
    }
}

/// Creates `dir` (and parents) if needed.
pub fn ensure_dir(dir: &Path) -> Result<()> {
    fs::create_dir_all(dir).with_context(|| format!("cannot create directory {}", dir.display()))
}
