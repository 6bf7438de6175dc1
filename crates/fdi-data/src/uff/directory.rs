//! A directory of Universal Files, one test per file.

use std::path::{Path, PathBuf};

use super::{UffChannels, UffInfo, read_uff};
use crate::error::{DataError, Result};
use crate::{RecordSource, TestRecord};

/// The Universal Files (`.uff` or `.unv`) of a directory, sorted by name, one test per file,
/// read when asked for.
#[derive(Debug, Clone)]
pub struct UffDirectory {
    files: Vec<PathBuf>,
    channels: UffChannels,
    hidden: usize,
}

impl UffDirectory {
    /// Lists the `.uff` and `.unv` files of `dir` (either case). Hidden files (a name starting
    /// with `.`, such as the `._test-001.uff` resource forks macOS leaves on shared drives) are
    /// skipped and counted.
    pub fn open(dir: &Path, channels: UffChannels) -> Result<Self> {
        let (files, hidden) = crate::listing::list_files(dir, &["uff", "unv"])?;
        if files.is_empty() {
            return Err(DataError::NoUffFiles {
                path: dir.to_path_buf(),
            });
        }
        Ok(Self {
            files,
            channels,
            hidden,
        })
    }

    /// How many hidden `.uff` and `.unv` files were skipped.
    pub fn hidden_skipped(&self) -> usize {
        self.hidden
    }

    /// The files, in test order.
    pub fn files(&self) -> &[PathBuf] {
        &self.files
    }

    /// Test `index` (0-based) and what its file says about its channels.
    pub fn load_with_info(&self, index: usize) -> Result<(TestRecord, UffInfo)> {
        let path = self.files.get(index).ok_or(DataError::NoTest {
            index,
            count: self.files.len(),
        })?;
        read_uff(path, &self.channels, index as u64)
    }
}

impl RecordSource for UffDirectory {
    fn len(&self) -> usize {
        self.files.len()
    }

    fn load(&self, index: usize) -> Result<TestRecord> {
        self.load_with_info(index).map(|(record, _)| record)
    }

    fn name(&self, index: usize) -> String {
        self.files.get(index).map_or_else(
            || format!("test {}", index + 1),
            |p| p.display().to_string(),
        )
    }
}
