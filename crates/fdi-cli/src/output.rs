//! Writing output files so that an error or an interrupt never leaves a half-written file,
//! and no output ever lands on what the command reads.
//!
//! - Every output is checked before any computation against the command's inputs
//!   ([`Inputs`]): an output that resolves (canonical path, or same device and inode: a hard
//!   link) to an input file, or that lies inside an input directory, is refused, and so are two
//!   outputs that name the same file.
//! - A regular file (or a new one) is written to a temporary file beside it and renamed into
//!   place. A symbolic link is followed: its target is replaced the same way and the link
//!   stays. An existing file that is not regular (a character device such as `/dev/null`, a
//!   FIFO) is written in place, never renamed over.
//! - `-` is standard output: at most one output of a run may be `-`, and it is written after
//!   every file is in place. Its text report then goes to standard error ([`report`]).

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};

/// What a command reads: no output may resolve to one of these files or lie in these
/// directories.
#[derive(Debug, Default)]
pub struct Inputs {
    files: Vec<(PathBuf, Option<FileId>)>,
    dirs: Vec<PathBuf>,
}

/// Device and inode of a file, so that a hard link to an input is recognised.
type FileId = (u64, u64);

#[cfg(unix)]
fn file_id(path: &Path) -> Option<FileId> {
    use std::os::unix::fs::MetadataExt;
    fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
}

#[cfg(not(unix))]
fn file_id(_path: &Path) -> Option<FileId> {
    None
}

/// `path` made absolute with every link resolved, as far as it exists: a file that does not
/// exist yet resolves through its parent directory.
fn resolved(path: &Path) -> PathBuf {
    if let Ok(p) = fs::canonicalize(path) {
        return p;
    }
    match (path.parent(), path.file_name()) {
        (Some(parent), Some(name)) => {
            let parent = if parent.as_os_str().is_empty() {
                Path::new(".")
            } else {
                parent
            };
            resolved(parent).join(name)
        }
        _ => std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf()),
    }
}

/// Whether `path` is `-`: standard input where a file is read, standard output where one is
/// written.
pub fn is_std(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// Whether any of `paths` is `-`.
pub fn any_std<'a>(paths: impl IntoIterator<Item = &'a Option<PathBuf>>) -> bool {
    paths.into_iter().flatten().any(|p| is_std(p))
}

impl Inputs {
    /// Adds a file the command reads (a missing file is left to the reader to report).
    pub fn file(mut self, path: &Path) -> Self {
        self.files.push((resolved(path), file_id(path)));
        self
    }

    /// Adds a directory the command reads files from.
    pub fn dir(mut self, path: &Path) -> Self {
        self.dirs.push(resolved(path));
        self
    }

    /// Adds a file or a directory, whichever `path` is.
    pub fn path(self, path: &Path) -> Self {
        if path.is_dir() {
            self.dir(path)
        } else {
            self.file(path)
        }
    }

    /// Fails unless every output (named by its option, such as `--json`) is safe to write:
    /// none is an input or inside an input directory, no two name the same file, and each one's
    /// directory exists (or, for a directory output `dir`, can be created).
    pub fn check(&self, outputs: &[(&str, &Path)]) -> Result<()> {
        let mut seen: Vec<(&str, PathBuf, Option<FileId>)> = Vec::new();
        let mut stdout: Option<&str> = None;
        for &(option, path) in outputs {
            if is_std(path) {
                if let Some(other) = stdout {
                    bail!(
                        "{other} and {option} both name standard output (-); give at most one \
                         output as -"
                    );
                }
                stdout = Some(option);
                continue;
            }
            let target = resolved(path);
            let id = file_id(path);
            for (input, input_id) in &self.files {
                if *input == target || (id.is_some() && id == *input_id) {
                    bail!(
                        "{option} {} would overwrite the input {}; write the output elsewhere",
                        path.display(),
                        input.display()
                    );
                }
            }
            if let Some(dir) = self.dirs.iter().find(|d| target.starts_with(d)) {
                bail!(
                    "{option} {} is inside the input directory {}; write the output elsewhere",
                    path.display(),
                    dir.display()
                );
            }
            if let Some((other, _, _)) = seen
                .iter()
                .find(|(_, p, i)| *p == target || (id.is_some() && id == *i))
            {
                bail!(
                    "{other} and {option} both name {}; give each output its own file",
                    path.display()
                );
            }
            seen.push((option, target, id));
        }
        Ok(())
    }
}

/// Fails unless the directory that `path` is to be written in exists.
pub fn check_parent(path: &Path) -> Result<()> {
    if is_std(path) {
        return Ok(());
    }
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty())
        && !parent.is_dir()
    {
        bail!(
            "cannot write {}: directory {} does not exist",
            path.display(),
            parent.display()
        );
    }
    Ok(())
}

/// Where the bytes for `path` go: the file itself, or the target of the link it is.
enum Destination {
    /// Replaced by a temporary file renamed over it.
    Replace(PathBuf),
    /// Written in place: an existing device, FIFO or other non-regular file.
    InPlace(PathBuf),
}

fn destination(path: &Path) -> Result<Destination> {
    let target = match fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => fs::canonicalize(path)
            .with_context(|| format!("cannot write {}: a link to nothing", path.display()))?,
        _ => path.to_path_buf(),
    };
    match fs::metadata(&target) {
        Ok(m) if m.is_dir() => bail!("cannot write {}: it is a directory", path.display()),
        Ok(m) if !m.is_file() => Ok(Destination::InPlace(target)),
        _ => Ok(Destination::Replace(target)),
    }
}

/// Writes `contents` to a temporary file next to `path`, then renames it into place.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    write_all_atomic(&[(path, contents)])
}

/// Writes several files as one: every file goes to a temporary file first, and only when all
/// are written are they renamed into place. A failure while writing leaves every target as it
/// was and removes the temporary files.
pub fn write_all_atomic<P: AsRef<Path>, C: AsRef<[u8]>>(files: &[(P, C)]) -> Result<()> {
    let mut regular: Vec<(PathBuf, &[u8])> = Vec::with_capacity(files.len());
    let mut in_place: Vec<(PathBuf, &[u8])> = Vec::new();
    let mut stdout: Vec<&[u8]> = Vec::new();
    for (path, contents) in files {
        if is_std(path.as_ref()) {
            stdout.push(contents.as_ref());
            continue;
        }
        match destination(path.as_ref())? {
            Destination::Replace(p) => regular.push((p, contents.as_ref())),
            Destination::InPlace(p) => in_place.push((p, contents.as_ref())),
        }
    }
    let targets: Vec<&Path> = regular.iter().map(|(p, _)| p.as_path()).collect();
    let _lock = if targets.len() > 1 {
        Some(crate::lock::lock_set(&targets)?)
    } else {
        None
    };
    replace_all(&regular)?;
    for (path, contents) in &in_place {
        fs::OpenOptions::new()
            .write(true)
            .open(path)
            .and_then(|mut f| f.write_all(contents))
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    for contents in stdout {
        emit_bytes(contents);
    }
    Ok(())
}

/// Writes every file to a temporary file, then renames them all into place.
fn replace_all(files: &[(PathBuf, &[u8])]) -> Result<()> {
    let mut written: Vec<PathBuf> = Vec::with_capacity(files.len());
    for (path, contents) in files {
        let tmp = temporary_path(path);
        let result = (|| -> std::io::Result<()> {
            let mut file = fs::File::create(&tmp)?;
            written.push(tmp.clone());
            file.write_all(contents)?;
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
        if let Err(e) = fs::rename(&written[k], path) {
            for t in &written[k..] {
                let _ = fs::remove_file(t);
            }
            return Err(e).with_context(|| format!("cannot write {}", path.display()));
        }
    }
    Ok(())
}

/// A hidden name beside `path`, short enough for any file system (a 255-byte output name
/// leaves no room for a prefix and a suffix): the process id and a counter keep it unique.
fn temporary_path(path: &Path) -> PathBuf {
    static COUNTER: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    path.with_file_name(format!(".fdi-tmp-{}-{k}", std::process::id()))
}

/// Writes to stdout; a closed pipe ends the program with success (the reader has what it
/// wanted), any other failure is ignored like `print!` would not be able to report it either.
pub fn emit(text: &str) {
    emit_bytes(text.as_bytes());
}

/// [`emit`] of bytes.
fn emit_bytes(bytes: &[u8]) {
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(bytes).and_then(|()| out.flush())
        && e.kind() == std::io::ErrorKind::BrokenPipe
    {
        std::process::exit(0);
    }
}

/// Creates `dir` (and parents) if needed.
pub fn ensure_dir(dir: &Path) -> Result<()> {
    fs::create_dir_all(dir).with_context(|| format!("cannot create directory {}", dir.display()))
}

/// Prints a command's text report: on standard output, or on standard error when `stdout_taken`
/// (an output such as `--json -` is written there).
pub fn report(text: &str, stdout_taken: bool) {
    if stdout_taken {
        eprint!("{text}");
    } else {
        emit(text);
    }
}

/// The text of `path`, or of standard input for `-`.
pub fn read_text(path: &Path) -> Result<String> {
    if is_std(path) {
        return std::io::read_to_string(std::io::stdin()).context("cannot read standard input");
    }
    fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))
}
