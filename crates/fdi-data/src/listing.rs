//! The test files of a data directory: one rule for every format, so that CSV and UFF
//! directories skip, count and order files alike.

use std::path::{Path, PathBuf};

use crate::{DataError, Result};

/// The files of `dir` whose extension is one of `extensions` (either case), sorted by name, and
/// how many hidden ones (a name starting with `.`, such as the `._test-001.csv` resource forks
/// macOS leaves on shared drives) were skipped.
pub(crate) fn list_files(dir: &Path, extensions: &[&str]) -> Result<(Vec<PathBuf>, usize)> {
    let unreadable = |error| DataError::UnreadableDirectory {
        path: dir.to_path_buf(),
        error,
    };
    let mut files = Vec::new();
    let mut hidden = 0;
    for entry in std::fs::read_dir(dir).map_err(unreadable)? {
        let path = entry.map_err(unreadable)?.path();
        let wanted = path
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| extensions.iter().any(|x| e.eq_ignore_ascii_case(x)));
        let is_hidden = path
            .file_name()
            .is_some_and(|n| n.to_string_lossy().starts_with('.'));
        if wanted && is_hidden {
            hidden += 1;
        } else if wanted && path.is_file() {
            files.push(path);
        }
    }
    files.sort();
    Ok((files, hidden))
}

/// Every extension of a supported format, for messages: `.csv, .txt, ...`.
pub(crate) fn known_extensions() -> String {
    let list: Vec<String> = crate::Format::ALL
        .iter()
        .flat_map(|f| f.extensions())
        .map(|x| format!(".{x}"))
        .collect();
    list.join(", ")
}
